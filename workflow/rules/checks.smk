# Stage 8 of docs/design.md: reproduced values against the published ones of config/paper.yaml.


rule checks:
    input:
        paper="config/paper.yaml",
        solver=SOURCES.solver,
        code=["src/narrowbackfill/reporting/paper_checks.py", "src/narrowbackfill/runs/decision.py"],
        runs=contracts.RUN_TABLE.format(fidelity=FIDELITY),
        angles=contracts.SCENE_ANGLES.format(fidelity=FIDELITY),
        calibration=contracts.CALIBRATION_TABLE.format(fidelity=FIDELITY),
    output:
        report(contracts.CHECKS, caption="../../report/checks.rst", category="Tables"),
    log:
        "logs/checks.log",
    benchmark:
        contracts.BENCHMARKS["checks"]
    conda:
        "../envs/narrowbackfill.yaml"
    params:
        width_scenes=PLAN.dem["figures"]["width_scenes"],
    script:
        "../scripts/checks.py"


# Fails, with one line per failed strict check, after the report (which shows every check)
# has been built.
rule regression:
    input:
        checks=contracts.CHECKS,
        report=contracts.REPORT,
    output:
        contracts.REGRESSION_OK,
    log:
        "logs/regression.log",
    conda:
        "../envs/narrowbackfill.yaml"
    script:
        "../scripts/regression.py"

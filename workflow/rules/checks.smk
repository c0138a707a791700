# Stage 7: reproduced values against the published ones of config/paper.yaml.


rule checks:
    input:
        paper="config/paper.yaml",
        solver=SOLVER_SOURCES,
    output:
        "results/checks.csv",
    log:
        "logs/checks.log",
    benchmark:
        "results/benchmarks/checks.tsv"
    script:
        "../scripts/checks.py"


# Fails, with one line per failed strict check, after the report (which shows every check)
# has been built.
rule regression:
    input:
        checks="results/checks.csv",
        report="results/report/index.html",
    output:
        "results/regression.ok",
    log:
        "logs/regression.log",
    script:
        "../scripts/regression.py"

# Stage 10 of docs/design.md: the DEM's speed/accuracy trade. Each study point is a fidelity
# study-<point> run by the ordinary DEM rules on the reference scene at every seed (scenes
# study-seed<n>); nothing here runs YADE. `snakemake study` builds the table and its figure; the
# default target does not depend on them unless fidelity_study.include_in_report is true.


rule study_table:
    input:
        unpack(study_table_inputs),
    output:
        table=contracts.STUDY_TABLE,
        points=contracts.STUDY_POINTS,
        recommendation=contracts.STUDY_RECOMMENDATION,
    log:
        "logs/study/table.log",
    benchmark:
        contracts.BENCHMARKS["study_table"]
    conda:
        "../envs/narrowbackfill.yaml"
    params:
        runs=PLAN.study_table_runs(),
        study=PLAN.study,
        fidelities=PLAN.fidelities,
        gamma_kN_m3=PLAN.dem["material"]["gamma"],
        basis=PLAN.calibration["basis"],
    script:
        "../scripts/study_table.py"


# The DEM runs of the study only (their meta.json and slip.json): to launch them early.
rule study_dem:
    input:
        PLAN.study_run_outputs(),


rule study:
    input:
        contracts.STUDY_TABLE,
        expand(contracts.FIGURE.format(figure="figStudy") + ".{ext}", ext=["png", "pdf", "csv"]),

# Stage 9 of docs/design.md: the self-contained HTML report.


rule report:
    input:
        unpack(report_inputs),
    output:
        contracts.REPORT,
    log:
        "logs/report.log",
    benchmark:
        contracts.BENCHMARKS["report"]
    conda:
        "../envs/narrowbackfill.yaml"
    params:
        config=PLAN.report_config(),
    script:
        "../scripts/report.py"

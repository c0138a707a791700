# Stage 8: the self-contained HTML report.


rule report:
    input:
        unpack(report_inputs),
    output:
        "results/report/index.html",
    log:
        "logs/report.log",
    params:
        config=canonical(config),
    conda:
        "../envs/narrowbackfill.yaml"
    script:
        "../scripts/report.py"

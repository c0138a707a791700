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
    script:
        "../scripts/report.py"

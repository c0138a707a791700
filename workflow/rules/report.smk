# Stage 8: the self-contained HTML report.


rule report:
    input:
        unpack(report_inputs),
    output:
        "results/report/index.html",
    log:
        "logs/report.log",
    benchmark:
        "results/benchmarks/report.tsv"
    conda:
        "../envs/narrowbackfill.yaml"
    params:
        config=REPORT_CONFIG,
    script:
        "../scripts/report.py"

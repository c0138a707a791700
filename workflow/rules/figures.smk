# Stage 6: one papermill-executed notebook per figure, reading the CSV a rule wrote.


rule figure:
    input:
        unpack(figure_inputs),
    output:
        png=report("results/figures/{figure}.png", caption="../../report/figure.rst", category="Figures"),
        pdf="results/figures/{figure}.pdf",
        csv="results/figures/{figure}.csv",
        notebook="results/notebooks/{figure}.ipynb",
    log:
        "logs/figures/{figure}.log",
    benchmark:
        contracts.BENCHMARKS["figure"]
    conda:
        "../envs/narrowbackfill.yaml"
    params:
        parameters=figure_parameters,
    script:
        "../scripts/figure.py"

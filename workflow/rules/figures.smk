# Stage 7 of docs/design.md: one papermill-executed notebook per figure, reading a rule's CSV.


rule figure:
    input:
        unpack(figure_inputs),
    output:
        png=report(f"{contracts.FIGURE}.png", caption="../../report/figure.rst", category="Figures"),
        pdf=f"{contracts.FIGURE}.pdf",
        csv=f"{contracts.FIGURE}.csv",
        notebook=contracts.FIGURE_NOTEBOOK,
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

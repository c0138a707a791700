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


# The host's YADE rate (benchmarks/bench_dem.py, its bare loop) before the first YADE job and
# after the last: locally each job holds every core, so it runs alone and reads an idle host.
rule host_rate:
    input:
        unpack(host_rate_inputs),
    output:
        contracts.HOST_RATE,
    log:
        "logs/dem/{fidelity}/host_rate_{moment}.log",
    benchmark:
        contracts.BENCHMARKS["host_rate"]
    priority: host_rate_priority
    conda:
        "../envs/narrowbackfill.yaml"
    threads: every_core()
    params:
        yade_python=YADE_PYTHON,
    script:
        "../scripts/host_rate.py"

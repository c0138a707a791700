# Stage 6 of docs/design.md: the analytical method and the classic theories -> CSV tables.


rule analytic_case:
    input:
        solver=SOURCES.solver,
    output:
        profiles=contracts.ANALYTIC_CASE_PROFILES,
        resultants=contracts.ANALYTIC_CASE_RESULTANTS,
    log:
        "logs/analytic/case_{case}.log",
    benchmark:
        contracts.BENCHMARKS["analytic_case"]
    conda:
        "../envs/narrowbackfill.yaml"
    params:
        parameters=case_parameters,
        points=PLAN.analytic["profile_points"],
    script:
        "../scripts/analytic_case.py"


rule analytic_sweep:
    input:
        solver=SOURCES.solver,
    output:
        contracts.ANALYTIC_SWEEP,
    log:
        "logs/analytic/sweep_{sweep}.log",
    benchmark:
        contracts.BENCHMARKS["analytic_sweep"]
    conda:
        "../envs/narrowbackfill.yaml"
    params:
        study=PLAN.analytic["study"],
        values=sweep_values,
        points=PLAN.analytic["profile_points"],
    script:
        "../scripts/analytic_sweep.py"


rule analytic_location:
    input:
        solver=SOURCES.solver,
    output:
        contracts.ANALYTIC_LOCATION,
    log:
        "logs/analytic/location_{parameter}.log",
    benchmark:
        contracts.BENCHMARKS["analytic_location"]
    conda:
        "../envs/narrowbackfill.yaml"
    params:
        study=PLAN.analytic["study"],
        span=location_range,
    script:
        "../scripts/analytic_location.py"


rule analytic_table2:
    input:
        solver=SOURCES.solver,
    output:
        report(contracts.TABLE2, caption="../../report/table2.rst", category="Tables"),
    log:
        "logs/analytic/table2.log",
    benchmark:
        contracts.BENCHMARKS["analytic_table2"]
    conda:
        "../envs/narrowbackfill.yaml"
    params:
        study=PLAN.analytic["study"],
        widths=PLAN.analytic["table2_widths"],
    script:
        "../scripts/analytic_table2.py"


# Figures 7 and 8: the block, the layers and the Mohr circle of the study case, to scale.
rule analytic_schematic:
    input:
        solver=SOURCES.solver,
    output:
        contracts.SCHEMATIC,
    log:
        "logs/analytic/schematic.log",
    benchmark:
        contracts.BENCHMARKS["analytic_schematic"]
    conda:
        "../envs/narrowbackfill.yaml"
    params:
        case=PLAN.analytic["study"],
        points=PLAN.analytic["profile_points"],
    script:
        "../scripts/analytic_schematic.py"

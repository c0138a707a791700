# Stages 2-3 of docs/design.md: layered deposition and wall translation in YADE, one job each,
# single-threaded, so that --cores 2 runs two side by side.


rule dem_deposit:
    input:
        unpack(deposit_inputs),
    output:
        spec=f"{contracts.DEPOSIT}/spec.json",
        state=f"{contracts.DEPOSIT}/state.yade.gz",
        sample=f"{contracts.DEPOSIT}/sample.json",
    log:
        "logs/dem/{fidelity}/deposit_{deposit}.log",
    benchmark:
        contracts.BENCHMARKS["dem_deposit"]
    # The deposits first, the costliest first: each gates its scenes' wall runs (Plan.deposit_priority).
    priority: deposit_priority
    conda:
        "../envs/narrowbackfill.yaml"
    threads: 1
    resources:
        runtime=dem_runtime("dem_deposit"),
        mem_mb=dem_mem_mb("dem_deposit"),
    params:
        spec=deposit_spec_of,
        source=deposit_source_of,
        yade_python=YADE_PYTHON,
    script:
        "../scripts/dem_deposit.py"


rule dem_translate:
    input:
        unpack(translate_inputs),
    output:
        spec=f"{contracts.RUN}/spec.json",
        profile=f"{contracts.RUN}/profile.csv",
        history=f"{contracts.RUN}/history.csv",
        field=f"{contracts.RUN}/field.npz",
        meta=f"{contracts.RUN}/meta.json",
    log:
        "logs/dem/{fidelity}/translate_{scene}_seed{seed}_{stop}.log",
    benchmark:
        contracts.BENCHMARKS["dem_translate"]
    conda:
        "../envs/narrowbackfill.yaml"
    threads: 1
    resources:
        runtime=dem_runtime("dem_translate"),
        mem_mb=dem_mem_mb("dem_translate"),
    params:
        settings=translate_settings_of,
        mu_s=translate_mu_s,
        yade_python=YADE_PYTHON,
    script:
        "../scripts/dem_translate.py"


rule dem_summary:
    input:
        unpack(dem_summary_inputs),
    output:
        contracts.SUMMARY,
    log:
        "logs/dem/{fidelity}/summary.log",
    benchmark:
        contracts.BENCHMARKS["dem_summary"]
    conda:
        "../envs/narrowbackfill.yaml"
    params:
        runs=planned_runs,
    script:
        "../scripts/dem_summary.py"


# Every DEM result as an ensemble over the seeds (issue 15): per scene and stop the seed mean, the
# scatter, the standard error, n and the 95 % interval, of the scalars and of the wall profiles.
rule dem_ensemble:
    input:
        unpack(dem_ensemble_inputs),
    output:
        scenes=contracts.ENSEMBLE,
        profiles=contracts.ENSEMBLE_PROFILES,
        runs=contracts.RUN_TABLE,
    log:
        "logs/dem/{fidelity}/ensemble.log",
    benchmark:
        contracts.BENCHMARKS["dem_ensemble"]
    conda:
        "../envs/narrowbackfill.yaml"
    params:
        runs=planned_runs,
    script:
        "../scripts/dem_ensemble.py"


# Seeds on demand (issue 29): after each round, the scenes whose claims are still undecided get
# the next seeds (runs.sequential.plan_round); the next round's deposits and wall runs follow.
checkpoint seed_round:
    input:
        unpack(seed_round_inputs),
    output:
        contracts.SEED_ROUND,
    log:
        "logs/dem/{fidelity}/seed_round{round}.log",
    benchmark:
        contracts.BENCHMARKS["seed_round"]
    conda:
        "../envs/narrowbackfill.yaml"
    params:
        round=seed_round_parameters,
    script:
        "../scripts/seed_round.py"


# Stage 4 of docs/design.md: the slip surface read off each run's displacement field.
rule slip:
    input:
        field=f"{contracts.RUN}/field.npz",
        meta=f"{contracts.RUN}/meta.json",
        code="src/narrowbackfill/runs/slip_surface.py",
    output:
        f"{contracts.RUN}/slip.json",
    log:
        "logs/dem/{fidelity}/slip_{scene}_seed{seed}_{stop}.log",
    benchmark:
        contracts.BENCHMARKS["slip"]
    conda:
        "../envs/narrowbackfill.yaml"
    params:
        settings=PLAN.slip,
    script:
        "../scripts/slip.py"

# Stages 2-3 of DESIGN.md: layered deposition and wall translation in YADE, one job each,
# single-threaded, so that --cores 2 runs two side by side.


rule dem_deposit:
    input:
        engine=DEM_ENGINE_SOURCES,
    output:
        spec="results/dem/{fidelity}/deposits/{deposit}/spec.json",
        state="results/dem/{fidelity}/deposits/{deposit}/state.yade.gz",
        sample="results/dem/{fidelity}/deposits/{deposit}/sample.json",
    log:
        "logs/dem/{fidelity}/deposit_{deposit}.log",
    benchmark:
        "results/benchmarks/dem_deposit/{fidelity}_{deposit}.tsv"
    params:
        spec=deposit_spec_of,
        yade_python=YADE_PYTHON,
    threads: 1
    resources:
        runtime=dem_runtime("dem_deposit"),
        mem_mb=dem_mem_mb("dem_deposit"),
    # The deposits first: they are the longest jobs, and each one gates its scenes' wall runs.
    priority: 10
    conda:
        "../envs/narrowbackfill.yaml"
    script:
        "../scripts/dem_deposit.py"


rule dem_translate:
    input:
        unpack(translate_inputs),
    output:
        spec="results/dem/{fidelity}/scenes/{scene}/{stop}/spec.json",
        profile="results/dem/{fidelity}/scenes/{scene}/{stop}/profile.csv",
        history="results/dem/{fidelity}/scenes/{scene}/{stop}/history.csv",
        field="results/dem/{fidelity}/scenes/{scene}/{stop}/field.npz",
        meta="results/dem/{fidelity}/scenes/{scene}/{stop}/meta.json",
    log:
        "logs/dem/{fidelity}/translate_{scene}_{stop}.log",
    benchmark:
        "results/benchmarks/dem_translate/{fidelity}_{scene}_{stop}.tsv"
    params:
        settings=translate_settings_of,
        calibration_basis=CALIBRATION["basis"],
        yade_python=YADE_PYTHON,
    threads: 1
    resources:
        runtime=dem_runtime("dem_translate"),
        mem_mb=dem_mem_mb("dem_translate"),
    conda:
        "../envs/narrowbackfill.yaml"
    script:
        "../scripts/dem_translate.py"


rule dem_summary:
    input:
        unpack(dem_summary_inputs),
    output:
        "results/dem/{fidelity}/summary.csv",
    log:
        "logs/dem/{fidelity}/summary.log",
    benchmark:
        "results/benchmarks/dem_summary/{fidelity}.tsv"
    params:
        runs=dem_runs,
    conda:
        "../envs/narrowbackfill.yaml"
    script:
        "../scripts/dem_summary.py"


# Stage 4: the slip surface read off each run's displacement field.
rule slip:
    input:
        field="results/dem/{fidelity}/scenes/{scene}/{stop}/field.npz",
        meta="results/dem/{fidelity}/scenes/{scene}/{stop}/meta.json",
        code="src/narrowbackfill/slip.py",
    output:
        "results/dem/{fidelity}/scenes/{scene}/{stop}/slip.json",
    log:
        "logs/dem/{fidelity}/slip_{scene}_{stop}.log",
    benchmark:
        "results/benchmarks/slip/{fidelity}_{scene}_{stop}.tsv"
    params:
        settings=SLIP,
    conda:
        "../envs/narrowbackfill.yaml"
    script:
        "../scripts/slip.py"

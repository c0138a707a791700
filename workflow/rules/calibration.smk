# Stage 1 of DESIGN.md: biaxial tests over a grid of mu_s and confining pressures, then the
# phi(mu_s) table that turns a scene's phi into its mu_s. The isotropic compression runs at
# mu_deposit whatever mu_s, so one compressed sample per pressure and seed serves every mu_s.


rule calibration_sample:
    input:
        engine=CALIBRATION_ENGINE_SOURCES,
    output:
        spec="results/calibration/samples/{fidelity}/{sample}/spec.json",
        state="results/calibration/samples/{fidelity}/{sample}/state.yade.gz",
        sample="results/calibration/samples/{fidelity}/{sample}/sample.json",
    log:
        "logs/calibration/{fidelity}/sample_{sample}.log",
    benchmark:
        contracts.BENCHMARKS["calibration_sample"]
    conda:
        "../envs/narrowbackfill.yaml"
    threads: 1
    resources:
        runtime=dem_runtime("calibration_sample"),
        mem_mb=dem_mem_mb("calibration_sample"),
    params:
        spec=biaxial_sample_spec_of,
        yade_python=YADE_PYTHON,
    script:
        "../scripts/calibration_sample.py"


rule calibration_biaxial:
    input:
        unpack(biaxial_inputs),
    output:
        spec="results/calibration/biaxial/{fidelity}/{test}/spec.json",
        curve="results/calibration/biaxial/{fidelity}/{test}/curve.csv",
        meta="results/calibration/biaxial/{fidelity}/{test}/meta.json",
    log:
        "logs/calibration/{fidelity}/biaxial_{test}.log",
    benchmark:
        contracts.BENCHMARKS["calibration_biaxial"]
    conda:
        "../envs/narrowbackfill.yaml"
    threads: 1
    resources:
        runtime=dem_runtime("calibration_biaxial"),
        mem_mb=dem_mem_mb("calibration_biaxial"),
    params:
        spec=biaxial_spec_of,
        yade_python=YADE_PYTHON,
    script:
        "../scripts/calibration_biaxial.py"


rule calibration_table:
    input:
        unpack(calibration_inputs),
    output:
        table="results/calibration/{fidelity}/phi_of_mu.csv",
        by_pressure="results/calibration/{fidelity}/phi_by_pressure.csv",
    log:
        "logs/calibration/{fidelity}/table.log",
    benchmark:
        contracts.BENCHMARKS["calibration_table"]
    conda:
        "../envs/narrowbackfill.yaml"
    script:
        "../scripts/calibration_table.py"


# The friction angle of every wall scene: declared, or from the calibration at its mu_s. A
# checkpoint: the wall runs take their scene's mu_s from it as a parameter once it is built, so
# that a new calibration reruns only the wall runs whose mu_s moved (common.smk, translate_inputs).
checkpoint scene_angles:
    input:
        table="results/calibration/{fidelity}/phi_of_mu.csv",
        code="src/narrowbackfill/runs/calibration.py",
    output:
        "results/dem/{fidelity}/scene_angles.csv",
    log:
        "logs/dem/{fidelity}/scene_angles.log",
    benchmark:
        contracts.BENCHMARKS["scene_angles"]
    conda:
        "../envs/narrowbackfill.yaml"
    params:
        scenes=DEM["scenes"],
        basis=CALIBRATION["basis"],
    script:
        "../scripts/scene_angles.py"

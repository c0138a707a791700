# Stage 1 of docs/design.md: biaxial tests over a grid of mu_s and confining pressures, then the
# phi(mu_s) table that turns a scene's phi into its mu_s. The isotropic compression runs at
# mu_deposit whatever mu_s, so one compressed sample per pressure and seed serves every mu_s.


rule calibration_sample:
    input:
        engine=SOURCES.calibration_engine,
    output:
        spec=f"{contracts.BIAXIAL_SAMPLE}/spec.json",
        state=f"{contracts.BIAXIAL_SAMPLE}/state.yade.gz",
        sample=f"{contracts.BIAXIAL_SAMPLE}/sample.json",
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
        spec=f"{contracts.BIAXIAL_TEST}/spec.json",
        curve=f"{contracts.BIAXIAL_TEST}/curve.csv",
        meta=f"{contracts.BIAXIAL_TEST}/meta.json",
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
        table=contracts.CALIBRATION_TABLE,
        by_pressure=contracts.CALIBRATION_BY_PRESSURE,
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
        table=contracts.CALIBRATION_TABLE,
        code="src/narrowbackfill/runs/calibration.py",
    output:
        contracts.SCENE_ANGLES,
    log:
        "logs/dem/{fidelity}/scene_angles.log",
    benchmark:
        contracts.BENCHMARKS["scene_angles"]
    conda:
        "../envs/narrowbackfill.yaml"
    params:
        scenes=PLAN.dem["scenes"],
        basis=PLAN.calibration["basis"],
    script:
        "../scripts/scene_angles.py"

"""Scheduler resources of the DEM jobs (issue 8): run time and memory that a cluster
scheduler can reserve, estimated from the job's spec (scenes.deposit_spec, translate_settings,
biaxial_spec) before the job runs.

The estimate is particle-steps times a measured cost per particle-step:

- particles: the spec's area x the packing's solid fraction / the mean disc area (radii
  uniform in [r_min, r_max], so the mean area is pi (r_min^2 + r_min r_max + r_max^2) / 3);
- steps: the simulated time of the job over the time step. The time step is the one YADE's
  stepper chooses, DT_FACTOR x dt_safety x r_min sqrt(pi rho / k_n) (the critical step of
  the lightest disc); the simulated time is n_layers x LAYER_SETTLE_S for a deposit, the
  wall's travel at its speed plus TRANSLATE_SETTLE_S for a translation, and the preparation
  plus the axial strain at its rate for a biaxial test;
- cost: seconds per particle-step of one YADE job on one core, per stage.

Every constant was measured on this project's machine (2 cores, 2 DEM jobs side by side)
from the 6 deposits, 16 wall runs and 15 biaxial tests of the default fidelity and the same
set at the smoke fidelity (results/benchmarks/dem_*/ and the runs' meta.json / sample.json):

- solid fraction of a deposit 0.758 (porosity 0.2417 at every width); the biaxial cell's
  disc area over its nominal width x height 0.82 (0.819-0.820: the cell settles a little
  larger than nominal under the confining pressure);
- DT_FACTOR 0.69: measured time step / (dt_safety r_min sqrt(pi rho / k_n)) 0.692-0.784
  (the smallest, so steps are not under-counted);
- LAYER_SETTLE_S 7.5 s: simulated time per layer 3.2-7.2 s (grows with the width);
  TRANSLATE_SETTLE_S 2.5 s: at rest and relaxation 0.08-2.2 s; the preparation of a
  biaxial test 5 + 120 / p s (p the confining pressure in kPa; measured 3.5-16.9 s, at most
  0.95 of it); the wall's travel and the axial loading take the simulated time of the
  formula to within 1 % and 6 %;
- cost per particle-step (benchmark wall-clock / particle-steps, median of the default
  fidelity): deposit 2.6e-7 s (2.4-2.9e-7), translate 6.3e-7 s (4.4-7.1e-7: recording the
  history and the zones), biaxial 7.3e-7 s (4.1e-7-1.1e-6: the servo, and the other
  engineers' jobs sharing the 2 cores);
- START_S 30 s: YADE and Snakemake start-up (about 2 s measured for the job, a few seconds
  for the executor's Snakemake processes around it on a cluster).

The run time asked for is RUNTIME_SAFETY (3) x the estimate, rounded up to whole minutes
and at least RUNTIME_FLOOR_MIN (5): every measured job got at least 2.3 times its run time
(the slowest, a biaxial test at 10 kPa sharing the cores; tests/plan/test_resources.py checks
measured points). A scheduler kills a job at its
time limit; a job killed there resumes from its last checkpoint (60 s of wall-clock) when
rerun with --rerun-incomplete.

Memory: the measured peak resident memory of a DEM job (YADE's Python, the Snakemake
script process) is 281 MB at 212 particles to 310 MB at 4,891, i.e. MEMORY_BASE_MB 280 +
MEMORY_PER_PARTICLE_MB 0.0067 per particle; on a cluster two Snakemake processes (the job
and its step) add about MEMORY_EXECUTOR_MB 400. The request is MEMORY_SAFETY (1.5) x their
sum, rounded up to 64 MB, at least MEMORY_FLOOR_MB (1024).
"""

from __future__ import annotations

import math

from narrowbackfill.dem import analysis, biaxial
from narrowbackfill.plan import scenes

DEPOSIT_SOLID_FRACTION = 0.758
BIAXIAL_FILL_FRACTION = 0.82
BIAXIAL_DENSITY_KG_M3 = biaxial.BIAXIAL["density_kg_m3"].default  # the biaxial spec's default
DT_FACTOR = 0.69
LAYER_SETTLE_S = 7.5
TRANSLATE_SETTLE_S = 2.5
BIAXIAL_PREPARATION_S = 5.0
BIAXIAL_PREPARATION_KPA_S = 120.0
COST_S_PER_PARTICLE_STEP = {"deposit": 2.6e-7, "translate": 6.3e-7, "biaxial": 7.3e-7}
START_S = 30.0
RUNTIME_SAFETY = 3.0
RUNTIME_FLOOR_MIN = 5
MEMORY_BASE_MB = 280.0
MEMORY_PER_PARTICLE_MB = 0.0067
MEMORY_EXECUTOR_MB = 400.0
MEMORY_SAFETY = 1.5
MEMORY_FLOOR_MB = 1024


def mean_disc_area(radius_min_m: float, radius_max_m: float) -> float:
    """Mean area (m2) of a disc whose radius is uniform in [radius_min_m, radius_max_m]."""
    if not 0 < radius_min_m <= radius_max_m:
        raise ValueError(f"radii = ({radius_min_m!r}, {radius_max_m!r}) m: need 0 < radius_min <= radius_max")
    return math.pi * analysis.mean_square_radius_uniform(radius_min_m, radius_max_m)


def particle_count(area_m2: float, solid_fraction: float, radius_min_m: float, radius_max_m: float) -> int:
    """Discs that fill area_m2 at a solid fraction."""
    if area_m2 <= 0 or not 0 < solid_fraction < 1:
        raise ValueError(f"area = {area_m2!r} m2, solid fraction = {solid_fraction!r}: need area > 0, 0 < fraction < 1")
    return max(1, round(area_m2 * solid_fraction / mean_disc_area(radius_min_m, radius_max_m)))


def deposit_particles(spec: dict) -> int:
    """Discs of a deposit: the fill and the cushion, b x (H + cushion)."""
    area = spec["b_m"] * (spec["H_m"] + spec["cushion_m"])
    return particle_count(area, DEPOSIT_SOLID_FRACTION, spec["radius_min_m"], spec["radius_max_m"])


def biaxial_particles(spec: dict) -> int:
    """Discs of a biaxial test: the periodic cell, width x height."""
    return particle_count(
        spec["width_m"] * spec["height_m"], BIAXIAL_FILL_FRACTION, spec["radius_min_m"], spec["radius_max_m"]
    )


def fill_density(gamma_kN_m3: float) -> float:
    """Particle density (kg/m3) that gives the unit weight gamma at the deposit's solid fraction."""
    return analysis.density_for_unit_weight(gamma_kN_m3, 1.0 - DEPOSIT_SOLID_FRACTION)


def time_step(radius_min_m: float, density_kg_m3: float, kn_N_m: float, dt_safety: float) -> float:
    """The time step (s) of the stepper: critical step of the lightest disc (1 m thick) x safety."""
    return DT_FACTOR * dt_safety * radius_min_m * math.sqrt(math.pi * density_kg_m3 / kn_N_m)


def deposit_steps(spec: dict) -> int:
    dt = time_step(
        spec["radius_min_m"], fill_density(spec["gamma_target_kN_m3"]), spec["kn_particle_N_m"], spec["dt_safety"]
    )
    return math.ceil(spec["n_layers"] * LAYER_SETTLE_S / dt)


def wall_speed(deposit: dict, settings: dict) -> float:
    """The wall speed (m/s) of a translation before its deposit exists: scenes.wall_motion at the
    deposits' typical particle density (fill_density) and the target unit weight."""
    gamma = deposit["gamma_target_kN_m3"]
    return scenes.wall_motion(settings, deposit, fill_density(gamma), gamma)["wall_speed_m_s"]


def translate_steps(deposit: dict, settings: dict) -> int:
    dt = time_step(
        deposit["radius_min_m"],
        fill_density(deposit["gamma_target_kN_m3"]),
        deposit["kn_particle_N_m"],
        settings["dt_safety"],
    )
    travel_s = settings["displacement_m"] / wall_speed(deposit, settings)
    return math.ceil((travel_s + TRANSLATE_SETTLE_S) / dt)


def _with_density(spec: dict) -> dict:
    """The spec with the biaxial script's particle density filled in when it is not given."""
    return {"density_kg_m3": BIAXIAL_DENSITY_KG_M3, **spec}


def _biaxial_time_step(spec: dict) -> float:
    return time_step(
        spec["radius_min_m"], _with_density(spec)["density_kg_m3"], spec["kn_particle_N_m"], spec["dt_safety"]
    )


def _biaxial_preparation_s(spec: dict) -> float:
    return BIAXIAL_PREPARATION_S + BIAXIAL_PREPARATION_KPA_S / spec["confining_kPa"]


def biaxial_sample_steps(spec: dict) -> int:
    """Steps of the compression of a shared biaxial sample (the preparation)."""
    return math.ceil(_biaxial_preparation_s(spec) / _biaxial_time_step(spec))


def biaxial_steps(spec: dict) -> int:
    """Steps of a biaxial test: the axial loading, plus the preparation's time as the allowance
    for the relaxation after the friction change (a test from a shared sample runs no
    compression; the friction relaxation took at most 15,800 steps, mu_s = 0 at 10 kPa)."""
    rate = biaxial.strain_rate_of(_with_density(spec))  # the script's rate from the inertial number
    return math.ceil((_biaxial_preparation_s(spec) + spec["axial_strain_max"] / rate) / _biaxial_time_step(spec))


def runtime_minutes(particle_steps: float, stage: str) -> int:
    """Minutes to reserve for particle_steps of a stage (deposit, translate, biaxial)."""
    if stage not in COST_S_PER_PARTICLE_STEP:
        raise ValueError(f"stage = {stage!r}: one of {', '.join(COST_S_PER_PARTICLE_STEP)}")
    seconds = START_S + particle_steps * COST_S_PER_PARTICLE_STEP[stage]
    return max(RUNTIME_FLOOR_MIN, math.ceil(RUNTIME_SAFETY * seconds / 60.0))


def memory_mb(particles: int) -> int:
    """MB to reserve for a DEM job of this many particles."""
    need = MEMORY_SAFETY * (MEMORY_BASE_MB + MEMORY_EXECUTOR_MB + MEMORY_PER_PARTICLE_MB * particles)
    return max(MEMORY_FLOOR_MB, 64 * math.ceil(need / 64))


def job_resources(particles: int, steps: int, stage: str) -> dict:
    """{"runtime": minutes, "mem_mb": MB, "particles": n, "steps": n} of a job of a stage
    (a key of COST_S_PER_PARTICLE_STEP) that advances so many particles so many steps."""
    return {
        "runtime": runtime_minutes(particles * steps, stage),
        "mem_mb": memory_mb(particles),
        "particles": particles,
        "steps": steps,
    }


def deposit_resources(spec: dict) -> dict:
    """The resources of a dem_deposit job."""
    return job_resources(deposit_particles(spec), deposit_steps(spec), "deposit")


def translate_resources(deposit: dict, settings: dict) -> dict:
    """The same for a dem_translate job: the deposit's particles, the wall run's steps."""
    return job_resources(deposit_particles(deposit), translate_steps(deposit, settings), "translate")


def biaxial_sample_resources(spec: dict) -> dict:
    """The same for a calibration_sample job (the compression of a shared sample)."""
    return job_resources(biaxial_particles(spec), biaxial_sample_steps(spec), "biaxial")


def biaxial_resources(spec: dict) -> dict:
    """The same for a calibration_biaxial job."""
    return job_resources(biaxial_particles(spec), biaxial_steps(spec), "biaxial")

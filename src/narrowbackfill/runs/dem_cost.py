"""Cost of DEM jobs in particle-steps (one disc advanced by one time step), from what each
YADE stage records: sample.json of a deposit, meta.json of a wall run or a biaxial test.

A deposit grows layer by layer, so each phase counts the discs present during it (the fixed
cushion and the layers already placed), not the final count.
"""

from __future__ import annotations

import re

import pandas as pd

_LAYER = re.compile(r"layer (\d+)/\d+")

#: Issue 15's cost target: the ensemble build's particle-steps at most this times ONE_SEED_BUILD's.
COST_TARGET_RATIO = 1.2
#: Particle-steps per stage of the default build with one seed per scene before issue 15
#: (commit 53409c6): the reference of issue 15's cost target.
ONE_SEED_BUILD = {
    "calibration (compressed samples)": 2.387e8,
    "calibration (biaxial tests)": 1.375e9,
    "deposition": 3.054e9,
    "wall translation": 6.148e8,
    "total": 5.282e9,
}


def deposit_particle_steps(sample: dict) -> float:
    """Particle-steps of a deposition: sum over phases of steps x discs present. The cushion is
    no layer of its own: it is the part of the first layers below cushion_m, fixed after the trim,
    so layer_counts already hold its discs. A resumed run records the interrupted phase's steps
    from the resume only: the phases are then scaled to the run's total steps."""
    total, phase_steps = 0.0, 0
    for phase in sample["phase_steps"]:
        match = _LAYER.fullmatch(phase["phase"])
        present = sum(sample["layer_counts"][: int(match.group(1))]) if match else sample["n_particles"]
        total += phase["steps"] * present
        phase_steps += phase["steps"]
    return float(total * sample["steps"] / phase_steps) if phase_steps else 0.0


def run_particle_steps(meta: dict) -> float:
    """Particle-steps of a wall run or a biaxial test (a fixed number of discs throughout).
    A biaxial test started from a shared compressed sample counts only the steps it ran
    (steps.this_job): the compression is the sample's."""
    steps = meta["steps"]
    return float(meta["n_particles"] * steps.get("this_job", steps["total"]))


def sample_particle_steps(sample: dict) -> float:
    """Particle-steps of the compression of a shared biaxial sample."""
    return float(sample["n_particles"] * sample["steps"])


def cost_rows(
    samples: list[dict], wall_runs: list[dict], biaxial_tests: list[dict], biaxial_samples: list[dict] = ()
) -> pd.DataFrame:
    """One row per stage (calibration: the compressed samples and the tests; deposition; wall
    translation) and a total: runs, particle-steps and YADE wall-clock seconds."""
    stages = [
        ("calibration (compressed samples)", list(biaxial_samples), sample_particle_steps),
        ("calibration (biaxial tests)", biaxial_tests, run_particle_steps),
        ("deposition", samples, deposit_particle_steps),
        ("wall translation", wall_runs, run_particle_steps),
    ]
    rows = [
        {
            "stage": name,
            "runs": len(records),
            "particle_steps": sum(map(cost, records)),
            "wall_clock_s": sum(record["timing"]["wall_clock_s"] for record in records),
        }
        for name, records, cost in stages
    ]
    rows.append(
        {
            "stage": "total",
            "runs": sum(row["runs"] for row in rows),
            "particle_steps": sum(row["particle_steps"] for row in rows),
            "wall_clock_s": sum(row["wall_clock_s"] for row in rows),
        }
    )
    frame = pd.DataFrame(rows, columns=["stage", "runs", "particle_steps", "wall_clock_s"])
    frame["one_seed_build"] = [ONE_SEED_BUILD.get(stage, float("nan")) for stage in frame["stage"]]
    frame["ratio_to_one_seed_build"] = frame["particle_steps"] / frame["one_seed_build"]
    return frame


def unavoidable_deposits(samples: list[dict]) -> list[dict]:
    """The deposits no route that serves every width from one packing can spare: per seed and
    particle size (the radii), the widest. Fills cut from it (sample.json's cut_from) or tiled
    from a periodic packing still settle against their new walls, so the least such a route costs
    is these deposits alone."""
    widest: dict[tuple, dict] = {}
    for sample in samples:
        key = (sample["seed"], sample["radius_min_m"], sample["radius_max_m"])
        if key not in widest or sample["b_m"] > widest[key]["b_m"]:
            widest[key] = sample
    return list(widest.values())


def cost_floor(samples: list[dict], table: pd.DataFrame) -> dict:
    """The build's particle-steps if every narrower fill of a seed and particle size came free:
    the calibration and the wall runs as built (cost_rows' table) and the unavoidable deposits,
    with its ratio to ONE_SEED_BUILD. What sharing packings between widths can save, with each
    packing deposited as the build deposits it; fewer steps per deposit lower it further."""
    stages = table.set_index("stage")["particle_steps"]
    kept = unavoidable_deposits(samples)
    deposition = sum(map(deposit_particle_steps, kept))
    total = float(stages["total"] - stages["deposition"] + deposition)
    return {
        "deposits": len(kept),
        "deposition_particle_steps": float(deposition),
        "particle_steps": total,
        "ratio_to_one_seed_build": total / ONE_SEED_BUILD["total"],
    }


def yade_throughput(wall_runs: list[dict], biaxial_tests: list[dict]) -> float | None:
    """Median particle-steps per second of one YADE process over the wall runs' moving phase and
    the biaxial tests: the host's rate as the build measured it (None without records). Jobs ran
    side by side, so it is the rate of one core of a busy host."""
    import statistics

    rates = [run["timing"]["phases"]["moving"]["particle_steps_per_s"] for run in wall_runs]
    rates += [test["timing"]["particle_steps_per_s"] for test in biaxial_tests]
    rates = [rate for rate in rates if rate]
    return float(statistics.median(rates)) if rates else None


def seed_costs(runs, wall_runs: list[dict], deposit_of: dict, samples: dict) -> tuple[dict, dict]:
    """What one more seed would cost, from the seeds run (particle-steps): per deposit width key
    the mean of its deposits, per scene the mean over its seeds of the wall runs of one seed (both
    stops). runs: (scene, seed, stop) of each wall run, wall_runs: their meta.json, in that order;
    deposit_of: scene -> width key; samples: (width key, seed) -> the deposit's sample.json."""
    per_seed: dict = {}
    for (scene, seed, _stop), meta in zip(runs, wall_runs):
        per_seed.setdefault(scene, {}).setdefault(int(seed), 0.0)
        per_seed[scene][int(seed)] += run_particle_steps(meta)
    run_cost = {scene: sum(seeds.values()) / len(seeds) for scene, seeds in per_seed.items()}
    per_width: dict = {}
    for (width, _seed), sample in samples.items():
        per_width.setdefault(width, []).append(deposit_particle_steps(sample))
    deposit_cost = {width: sum(costs) / len(costs) for width, costs in per_width.items()}
    missing = sorted(set(deposit_of.values()) - set(deposit_cost))
    if missing:
        raise ValueError(f"no deposit of width {missing[0]!r} has run: its cost cannot be projected")
    return deposit_cost, run_cost

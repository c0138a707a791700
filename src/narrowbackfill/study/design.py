"""The fidelity study's design (issue 7): its points as fidelity levels, its scenes and runs.

A study point is a fidelity: a base level of ``dem.fidelities`` with overrides, run as the
fidelity ``study-<point>`` on the reference scene at several seeds (scenes
``study-seed<n>``). Snakemake imports this module to build the DAG; pure functions on the
config, no YADE.
"""

from __future__ import annotations

import copy

PREFIX = "study-"
SCENE_PREFIX = "study-seed"
# Keys of a fidelity level that a point can override; the speed keys replace each other.
SPEED_KEYS = ("wall_speed", "inertial_number")


def fidelity_name(point: str) -> str:
    return f"{PREFIX}{point}"


def scene_name(seed: int) -> str:
    return f"{SCENE_PREFIX}{seed}"


def point_seeds(study: dict, point: str) -> list[int]:
    """The seeds a point runs at: its own ``seeds`` or the study's."""
    return list(study["points"][point].get("seeds", study["seeds"]))


def study_fidelities(dem: dict, study: dict) -> dict:
    """{study-<point>: fidelity level}: the base level with the point's overrides. A speed
    override (wall_speed or inertial_number) replaces the base's speed choice."""
    levels = {}
    for point in sorted(study["points"]):
        entry = study["points"][point]
        level = copy.deepcopy(dem["fidelities"][entry["base"]])
        overrides = entry.get("overrides", {})
        if any(key in overrides for key in SPEED_KEYS):
            for key in SPEED_KEYS:
                level.pop(key, None)
        level.update(copy.deepcopy(overrides))
        levels[fidelity_name(point)] = level
    return levels


def study_scenes(study: dict) -> dict:
    """{study-seed<n>: scene}: the reference scene with each seed of any point."""
    seeds = sorted({seed for point in study["points"] for seed in point_seeds(study, point)})
    return {scene_name(seed): {**study["reference_scene"], "seed": int(seed)} for seed in seeds}


def study_runs(study: dict) -> list[tuple[str, str, str, str, int]]:
    """(point, fidelity, scene, stop, seed) of every run of the study, point by point."""
    return [
        (point, fidelity_name(point), scene_name(seed), stop, seed)
        for point in sorted(study["points"])
        for seed in point_seeds(study, point)
        for stop in study["stops"]
    ]


def describe_point(level: dict, base: str, overrides: dict) -> str:
    """A short label of a point: its base level and what it overrides."""
    short = {
        "radius_scale": "radii x",
        "inertial_number": "I",
        "wall_speed": "v",
        "tolerance": "tol",
        "layer_tolerance": "layer tol",
        "n_layers": "layers",
        "damping": "damping",
        "dt_safety": "dt safety",
        "min_particles_across": "min across",
        "deposition_damping": "deposition damping",
        "deposition_tolerance": "deposition tol",
        "deposition_shear_stiffness": "deposition ks",
        "wall_run_body_order": "wall-run bodies",
        "deposition_body_order": "deposition bodies",
    }
    parts = [
        f"{short[key]} {value:g}" if isinstance(value, (int, float)) else f"{short[key]} {value}"
        for key, value in sorted(overrides.items())
        if key in short and isinstance(value, (int, float, str))
    ]
    return base + (f" ({', '.join(parts)})" if parts else "")


def named_levels(study_levels: dict, levels: dict) -> dict:
    """{point: name of the dem.fidelities level it equals} for the points that equal one."""
    out = {}
    for name, level in study_levels.items():
        for level_name, other in levels.items():
            if not level_name.startswith(PREFIX) and other == level:
                out[name[len(PREFIX) :]] = level_name
    return out

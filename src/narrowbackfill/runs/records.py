"""The one reader of a wall run's records (workflow/yade/README.md gives their keys): meta.json of
the translation, sample.json of its deposit and slip.json of its slip surface, flattened once into
the quantities the tables use, under one vocabulary of column names (summary.csv's).

Forces per metre of wall (kN/m), lengths in m, angles in degrees, costs in steps and
particle-steps, wall-clock in s. Pure functions on the parsed JSON, no YADE.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

from narrowbackfill.runs.dem_cost import deposit_particle_steps, run_particle_steps

#: The quantities of wall_run, in the order of summary.csv's columns after scene, seed and stop.
WALL_RUN_COLUMNS = (
    "b_m",
    "H_m",
    "n_particles",
    "gamma_kN_m3",
    "porosity",
    "mu_s",
    "mu_w",
    "wall_speed_m_s",
    "shear_length_m",
    "inertial_number",
    "dt_s",
    "wall_displacement_m",
    "displacement_over_H",
    "K0",
    "E_at_rest_kN_per_m",
    "E_end_of_motion_kN_per_m",
    "E_relaxed_kN_per_m",
    "K_relaxed",
    "h0_over_H_relaxed",
    "mobilised_friction_retaining",
    "mobilised_friction_stable",
    "plateau_reached",
    "plateau_onset_m",
    "translate_steps",
    "translate_particle_steps",
    "translate_wall_clock_s",
    "translate_resumed",
    "particle_steps_per_s_moving",
)
#: summary.csv: one row per wall run (scene x seed x stop).
SUMMARY_COLUMNS = ("scene", "seed", "stop", *WALL_RUN_COLUMNS)


def read_json(path) -> dict:
    return json.loads(Path(path).read_text())


def wall_run(meta: dict) -> dict:
    """The measured quantities of one translation (meta.json)."""
    retaining = meta["relaxed"]["retaining"]
    H = meta["H_m"]  # the height the deposit was built at (a scaled study point has its own)
    # meta.json stores a null resultant height when no contact touches the wall after relaxation
    resultant = retaining["resultant_height_m"]
    return {
        "b_m": meta["b_m"],
        "H_m": H,
        "n_particles": meta["n_particles"],
        "gamma_kN_m3": meta["gamma_kN_m3"],
        "porosity": meta["porosity"],
        "mu_s": meta["spec"]["mu_s"],
        "mu_w": meta["spec"]["mu_w"],
        "wall_speed_m_s": meta["spec"]["wall_speed_m_s"],
        # runs recorded before the wedge rule sheared over b
        "shear_length_m": meta.get("inertial_number_inputs", {}).get("shear_length_m", meta["b_m"]),
        "inertial_number": meta["inertial_number"],
        "dt_s": meta["dt_s"],
        "wall_displacement_m": meta["wall_displacement_m"],
        "displacement_over_H": meta["wall_displacement_m"] / H,
        "K0": meta["K0"],
        "E_at_rest_kN_per_m": meta["at_rest"]["retaining"]["normal_force_kN_per_m"],
        "E_end_of_motion_kN_per_m": meta["wall_force_end_of_motion_kN_per_m"],
        "E_relaxed_kN_per_m": meta["wall_force_relaxed_kN_per_m"],
        "K_relaxed": retaining["K"],
        "h0_over_H_relaxed": resultant / H if resultant is not None else math.nan,
        "mobilised_friction_retaining": meta["mobilised_wall_friction"]["retaining"],
        "mobilised_friction_stable": meta["mobilised_wall_friction"]["stable"],
        "plateau_reached": bool(meta["plateau"]["reached"]),
        "plateau_onset_m": meta["plateau"]["onset_displacement_m"],
        "translate_steps": meta["steps"]["total"],
        "translate_particle_steps": run_particle_steps(meta),
        "translate_wall_clock_s": meta["timing"]["wall_clock_s"],
        "translate_resumed": bool(meta["timing"].get("resumed", 0)),
        "particle_steps_per_s_moving": meta["timing"]["phases"]["moving"]["particle_steps_per_s"],
    }


def deposit(sample: dict) -> dict:
    """The quantities of the deposit a run started from (sample.json); its porosity, unit weight
    and disc count are the wall run's (meta.json copies them)."""
    return {
        "mu_deposit": sample["spec"]["mu_deposit"] if "spec" in sample else math.nan,
        "diameter_mean_m": sample["radius_min_m"] + sample["radius_max_m"],
        "deposit_steps": int(sample["steps"]),
        "deposit_particle_steps": deposit_particle_steps(sample),
        "deposit_wall_clock_s": sample["timing"]["wall_clock_s"],
        "deposit_resumed": bool(sample["timing"].get("resumed", 0)),
    }


def slip(record: dict | None) -> dict:
    """The slip angle of a run (slip.json; None: not extracted): theta_deg of a surface or of a
    diffuse band's centre line, theta_kind 'surface', 'band' or 'none', and theta_surface_deg,
    the angle of a found surface only (nan otherwise)."""
    record = record or {}
    if record.get("found"):
        theta, kind = float(record["theta_deg"]), "surface"
    elif record.get("diffuse_band"):
        theta, kind = float(record["diffuse_band"]["theta_deg"]), "band"
    else:
        theta, kind = math.nan, "none"
    return {"theta_deg": theta, "theta_kind": kind, "theta_surface_deg": theta if kind == "surface" else math.nan}


def summary_row(meta: dict, scene: str, seed: int, stop: str) -> dict:
    """One row of summary.csv."""
    return {"scene": scene, "seed": int(seed), "stop": stop, **wall_run(meta)}


def read_wall_run(meta_path, sample_path=None, slip_path=None) -> dict:
    """wall_run, deposit and slip of the files given, in one flat dict (a missing slip.json
    reads as none found)."""
    row = wall_run(read_json(meta_path))
    if sample_path is not None:
        row.update(deposit(read_json(sample_path)))
    if slip_path is not None:
        row.update(slip(read_json(slip_path) if Path(slip_path).exists() else None))
    return row

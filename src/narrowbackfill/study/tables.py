"""From the study runs' records (meta.json, sample.json, slip.json through runs.records;
profile.csv; Snakemake's benchmark TSVs) to the study's tables: one row per run, one per point,
and the recommendation."""

from __future__ import annotations

import numpy as np
import pandas as pd

from narrowbackfill.runs import records
from narrowbackfill.study.design import describe_point, fidelity_name, named_levels
from narrowbackfill.study.statistics import point_summary, rankine_sigma_x_kPa, recommend, run_errors


def read_benchmark_wall_s(path) -> float:
    """Wall-clock seconds of one Snakemake benchmark TSV (first repeat). Its cpu_time is not
    read: Snakemake polls the process tree and misses most of a short job's CPU time (a wall run
    of a minute read 0.5 x its own clock), and each YADE job is one single-threaded process, so
    its own wall_clock_s (the runs' records) is its CPU time."""
    frame = pd.read_csv(path, sep="\t")
    return float(frame["s"].iloc[0])


#: The quantities of a study run from runs.records (its one vocabulary), beside the profile's.
RUN_QUANTITIES = (
    "n_particles",
    "mu_deposit",
    "porosity",
    "diameter_mean_m",
    "deposit_steps",
    "deposit_particle_steps",
    "translate_steps",
    "deposit_wall_clock_s",
    "translate_wall_clock_s",
    "translate_particle_steps",
    "dt_s",
    "wall_speed_m_s",
    "inertial_number",
    "plateau_reached",
    "K0",
    "E_relaxed_kN_per_m",
    "E_end_of_motion_kN_per_m",
    "h0_over_H_relaxed",
    "theta_surface_deg",
)


def run_row(run: dict, profile: pd.DataFrame) -> dict:
    """The numbers of one wall run that the study compares. run: runs.records.read_wall_run of
    its meta.json, sample.json and slip.json (h0/H over the height the deposit was built at, a
    scaled point's own; theta of a found surface only: a diffuse band is not the study's slip
    surface); profile: its profile.csv."""
    retaining = profile[profile["wall"] == "retaining"]
    return {
        **{key: run[key] for key in RUN_QUANTITIES},
        "delta_retaining_deg": float(np.degrees(np.arctan(run["mobilised_friction_retaining"]))),
        "delta_stable_deg": float(np.degrees(np.arctan(run["mobilised_friction_stable"]))),
        "resumed": bool(run["deposit_resumed"] or run["translate_resumed"]),
        "contacts_per_zone_mean": float(retaining["contacts"].mean()),
        "contacts_per_zone_min": int(retaining["contacts"].min()),
    }


def study_tables(
    run_files: list[dict], study: dict, levels: dict, gamma_kN_m3: float, rankine_phi_deg: float | None = None
):
    """(runs table, point summary, recommendation) from the run files of the workflow:
    each entry has point, seed, stop and the paths meta, sample, slip, profile,
    deposit_benchmark, translate_benchmark. Only the first stop of study.stops is compared.
    rankine_phi_deg (deg): the friction angle of the Rankine normalisation when
    study.rankine_phi is not given (the calibration's phi at the reference scene's mu_s)."""
    stop = study["stops"][-1] if "plateau" not in study["stops"] else "plateau"
    rows, profiles = [], []
    for record in run_files:
        if record["stop"] != stop:
            continue
        run = records.read_wall_run(record["meta"], record["sample"], record["slip"])
        profile = pd.read_csv(record["profile"])
        deposit_wall_s = read_benchmark_wall_s(record["deposit_benchmark"])
        translate_wall_s = read_benchmark_wall_s(record["translate_benchmark"])
        row = {
            "point": record["point"],
            "seed": int(record["seed"]),
            "stop": stop,
            "deposit_wall_s": deposit_wall_s,
            "translate_wall_s": translate_wall_s,
            "wall_s": deposit_wall_s + translate_wall_s,
            **run_row(run, profile),
        }
        row["particle_steps"] = row["deposit_particle_steps"] + row["translate_particle_steps"]
        row["engine_wall_s"] = row["deposit_wall_clock_s"] + row["translate_wall_clock_s"]
        rows.append(row)
        retaining = profile[profile["wall"] == "retaining"].sort_values("zone")
        profiles.append(retaining["sigma_x_kPa"].to_numpy(dtype=float))
        z_centre = retaining["z_centre_m"].to_numpy(dtype=float)
    table = pd.DataFrame(rows)
    profiles = np.stack(profiles)
    phi = study.get("rankine_phi")
    phi = rankine_phi_deg if phi is None else phi
    if phi is None:
        raise ValueError("fidelity_study.rankine_phi is not set and no calibrated angle was given")
    rankine = rankine_sigma_x_kPa(z_centre, gamma_kN_m3, phi)
    reference = study["reference_point"]
    table = table.merge(run_errors(table, profiles, reference, rankine), on=["point", "seed"])
    points = point_summary(table, profiles, reference, rankine)
    study_levels = {fidelity_name(point): levels[fidelity_name(point)] for point in study["points"]}
    names = named_levels(study_levels, levels)
    points.insert(
        1,
        "label",
        [
            describe_point(
                levels[fidelity_name(p)], study["points"][p]["base"], study["points"][p].get("overrides", {})
            )
            for p in points["point"]
        ],
    )
    points.insert(2, "named_level", [names.get(p, "") for p in points["point"]])
    recommendation = recommend(points, reference)
    recommendation["rankine_phi_deg"] = float(phi)
    return table, points, recommendation

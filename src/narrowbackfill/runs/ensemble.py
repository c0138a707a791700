"""Seed ensembles (issue 15): a DEM number is a sample, so every DEM result is reported as the
mean over its seeds (a seed is a deposit: the packing is what varies) with the scatter of the
seeds, the standard error of the mean, n, and a two-sided 95 % Student-t interval of the mean.

Pure functions on tables (pandas), no YADE. Angles in degrees, forces in kN/m, lengths in m.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping

import numpy as np

from narrowbackfill.runs import records

#: Confidence of the intervals the checks decide on.
CONFIDENCE = 0.95

STATISTICS_DEFINITION = (
    "over the seeds of a scene and stop: mean, std (sample standard deviation: what one run can "
    "be off by), se = std / sqrt(n) (the uncertainty of the mean), n, and the 95 % interval of the "
    "mean, mean +- t(0.975, n - 1) se (nan with one seed)"
)


def t_quantile(n: int, confidence: float = CONFIDENCE) -> float:
    """Two-sided Student-t factor of a mean over n samples (nan for n < 2)."""
    if n < 2:
        return float("nan")
    from scipy.stats import t

    return float(t.ppf(0.5 + confidence / 2.0, n - 1))


def seed_statistics(values: Iterable[float]) -> dict:
    """n, mean, std, se and the 95 % interval (low, high) of the finite values; nan where
    undefined (no value: every entry nan; one value: no scatter)."""
    array = np.asarray([v for v in values if v is not None], dtype=float)
    array = array[np.isfinite(array)]
    n = int(array.size)
    if n == 0:
        return {"n": 0, "mean": math.nan, "std": math.nan, "se": math.nan, "low": math.nan, "high": math.nan}
    mean = float(array.mean())
    std = float(array.std(ddof=1)) if n > 1 else math.nan
    se = std / math.sqrt(n) if n > 1 else math.nan
    half = t_quantile(n) * se
    return {"n": n, "mean": mean, "std": std, "se": se, "low": mean - half, "high": mean + half}


#: Scalar columns of the per-run summary (runs.records) that the ensemble table averages.
RUN_QUANTITIES = {
    "E_relaxed_kN_per_m": "relaxed wall force E_h (kN/m)",
    "h0_over_H_relaxed": "resultant height h0/H of the relaxed wall force",
    "delta_mobilised_deg": "mobilised wall friction atan(shear / normal) on the retaining wall (deg)",
    "delta_stable_deg": "mobilised wall friction atan(shear / normal) on the stable wall (deg; downward drag positive)",
    "plateau_onset_over_H": "wall displacement where the active plateau starts, over H",
    "E_end_of_motion_kN_per_m": "wall force at the end of the motion (kN/m)",
    "gamma_kN_m3": "measured unit weight of the deposit (kN/m3)",
    "porosity": "porosity of the deposit",
    "K0": "at-rest coefficient of the preparation, E0 / (gamma H^2 / 2)",
    "wall_speed_m_s": "wall speed (m/s)",
}


def run_quantities(summary) -> pandas.DataFrame:  # noqa: F821
    """The per-run table with the derived columns of RUN_QUANTITIES (mobilised delta of both walls
    in deg, plateau onset over H)."""
    runs = summary.copy()
    runs["delta_mobilised_deg"] = np.degrees(np.arctan(runs["mobilised_friction_retaining"].astype(float)))
    runs["delta_stable_deg"] = np.degrees(np.arctan(runs["mobilised_friction_stable"].astype(float)))
    runs["plateau_onset_over_H"] = runs["plateau_onset_m"].astype(float) / runs["H_m"].astype(float)
    return runs


#: Columns of runs.csv: one row per wall run, what the checks decide on (the seed is the unit).
RUN_TABLE_COLUMNS = (
    "scene",
    "seed",
    "stop",
    "b_m",
    "H_m",
    "mu_s",
    *RUN_QUANTITIES,
    "plateau_reached",
    "theta_deg",
    "theta_kind",
)


def run_table(summary, slips: Mapping) -> pandas.DataFrame:  # noqa: F821
    """One row per wall run (RUN_TABLE_COLUMNS): run_quantities and the run's slip angle (theta of a
    surface or of a band's centre line, theta_kind surface, band or none). summary: summary.csv's
    table with a seed column; slips: (scene, seed, stop) -> slip.json (read by runs.records.slip)."""
    runs = run_quantities(summary)
    angles = [records.slip(slips[(row.scene, int(row.seed), row.stop)]) for row in runs.itertuples()]
    runs["theta_deg"] = [angle["theta_deg"] for angle in angles]
    runs["theta_kind"] = [angle["theta_kind"] for angle in angles]
    return runs[list(RUN_TABLE_COLUMNS)]


def scene_ensemble(summary, slips: Mapping) -> pandas.DataFrame:  # noqa: F821
    """One row per scene and stop: n and the seed statistics of RUN_QUANTITIES, and of theta over
    the seeds with a surface or band (n_surface, n_band, n_none counted). summary: summary.csv's
    table with a seed column; slips: (scene, seed, stop) -> slip.json (read by runs.records.slip)."""
    import pandas as pd

    runs = run_table(summary, slips)
    rows = []
    for (scene, stop), group in runs.groupby(["scene", "stop"], sort=False):
        row = {
            "scene": scene,
            "stop": stop,
            "b_m": float(group["b_m"].iloc[0]),
            "H_m": float(group["H_m"].iloc[0]),
            "mu_s": float(group["mu_s"].iloc[0]),
            "n_seeds": int(group["seed"].nunique()),
            "seeds": ";".join(str(int(seed)) for seed in sorted(group["seed"])),
        }
        for column in RUN_QUANTITIES:
            for key, value in seed_statistics(group[column]).items():
                row[f"{column}_{key}"] = value
        kinds = list(group["theta_kind"])
        row.update({"n_surface": kinds.count("surface"), "n_band": kinds.count("band"), "n_none": kinds.count("none")})
        for key, value in seed_statistics(group["theta_deg"]).items():
            row[f"theta_deg_{key}"] = value
        row["plateau_reached"] = int(group["plateau_reached"].astype(bool).sum())
        rows.append(row)
    return pd.DataFrame(rows)


#: The wall's zones are merged until a merged zone holds at least this many contacts on average:
#: at the default radii a zone of H/20 holds about 2.3, and its stress is then mostly the noise of
#: two or three force chains.
MIN_CONTACTS_PER_ZONE = 10.0


def merge_zones(profiles, min_contacts: float = MIN_CONTACTS_PER_ZONE) -> pandas.DataFrame:  # noqa: F821
    """The runs' profile.csv rows with neighbouring zones merged, per scene, stop and wall, by the
    smallest divisor of the zone count that gives at least ``min_contacts`` contacts per merged zone
    (mean over that group's runs and zones; every zone in one zone when none does). Zones are
    equally high, so a merged zone's sigma_x and tau are the means of its zones' and its contacts
    the sum; zones_merged says by how much."""
    import pandas as pd

    out = []
    for _, group in profiles.groupby(["scene", "stop", "wall"], sort=False):
        n_zones = int(group["zone"].nunique())
        mean_contacts = float(group["contacts"].mean())
        factor = next(
            (f for f in range(1, n_zones + 1) if n_zones % f == 0 and f * mean_contacts >= min_contacts), n_zones
        )
        merged = group.assign(zone=group["zone"] // factor)
        keys = ["scene", "stop", "wall", "seed", "zone"]
        coarse = merged.groupby(keys, sort=False).agg(
            z_top_m=("z_top_m", "min"),
            z_bottom_m=("z_bottom_m", "max"),
            sigma_x_kPa=("sigma_x_kPa", "mean"),
            tau_kPa=("tau_kPa", "mean"),
            contacts=("contacts", "sum"),
        )
        coarse = coarse.reset_index()
        coarse["z_centre_m"] = 0.5 * (coarse["z_top_m"] + coarse["z_bottom_m"])
        coarse["zones_merged"] = factor
        out.append(coarse)
    return pd.concat(out, ignore_index=True)


def profile_ensemble(profiles, min_contacts: float = MIN_CONTACTS_PER_ZONE) -> pandas.DataFrame:  # noqa: F821
    """Per scene, stop, wall and (merged: merge_zones) zone: the seed statistics of sigma_x and tau
    (kPa), the mean contacts of a merged zone and how many zones it merges. profiles: the runs'
    profile.csv rows with scene, stop and seed columns."""
    import pandas as pd

    rows = []
    keys = ["scene", "stop", "wall", "zone"]
    for key, group in merge_zones(profiles, min_contacts).groupby(keys, sort=False):
        row = dict(zip(keys, key))
        row.update(
            {
                "z_top_m": float(group["z_top_m"].iloc[0]),
                "z_bottom_m": float(group["z_bottom_m"].iloc[0]),
                "z_centre_m": float(group["z_centre_m"].iloc[0]),
                "zones_merged": int(group["zones_merged"].iloc[0]),
                "contacts_mean": float(group["contacts"].mean()),
            }
        )
        for column in ("sigma_x_kPa", "tau_kPa"):
            for name, value in seed_statistics(group[column]).items():
                row[f"{column}_{name}"] = value
        rows.append(row)
    return pd.DataFrame(rows)

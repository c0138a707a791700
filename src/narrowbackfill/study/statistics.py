"""The fidelity study's statistics (issue 7): errors of every point against the reference point
(mean over its seeds), noise floors (the standard error of the difference of the two means, from
both seed scatters), the Pareto front of cost against score, and the recommendation per use.

Units are in the names: s (wall-clock or CPU seconds), kPa, kN/m, m, deg; ``_frac`` is
dimensionless. Pure functions on tables, no YADE.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from narrowbackfill.theory import classic

# Scalar results compared with the reference: column -> (label, unit).
METRICS = {
    "E_relaxed_kN_per_m": ("E_h", "kN/m"),
    "h0_over_H_relaxed": ("h0/H", "-"),
    "theta_surface_deg": ("theta", "deg"),
    # The wall friction each wall mobilises: what the method is given (the wall speed moves it
    # more than the relaxed force, so a fidelity must get it right too).
    "delta_retaining_deg": ("wall friction, retaining", "deg"),
    "delta_stable_deg": ("wall friction, stable", "deg"),
}
# A point agrees with the reference when every error is at most NOISE_K noise floors (about a
# 95 % band for normally distributed seed scatter).
NOISE_K = 2.0
# Quick look: the cheapest point whose E_h is within QUICK_LOOK_FRAC of the reference's and whose
# h0/H is within QUICK_LOOK_H0 of it (the zone stresses scatter by tens of percent from seed to
# seed, so the profile enters the quick look only through E_h and h0).
QUICK_LOOK_FRAC = 0.10
QUICK_LOOK_H0 = 0.03
# The figures: within the noise floors is not enough on its own, because a point whose seeds
# scatter widely passes the test of a difference with three seeds whatever its bias; its errors
# must also stay below what the figures resolve: E_h within FIGURES_FRAC, h0/H within
# FIGURES_H0 (the tolerance of Table 2's h0/H checks, config/paper.yaml), theta within
# FIGURES_THETA_DEG (the slip-angle check's tolerance).
FIGURES_FRAC = 0.05
FIGURES_H0 = 0.012
FIGURES_THETA_DEG = 3.0
# The cost the front and the recommendation use: particle-steps (deposit + wall run), which do
# not depend on what else the machine runs; the seconds are recorded alongside: the jobs'
# wall-clock (Snakemake's benchmark) and the engine's own clock (the runs' records; a YADE job is
# one single-threaded process, so this is its CPU time).
COST = "particle_steps"
COST_COLUMNS = [
    "deposit_wall_s",
    "translate_wall_s",
    "wall_s",
    "deposit_wall_clock_s",
    "translate_wall_clock_s",
    "engine_wall_s",
    "deposit_particle_steps",
    "translate_particle_steps",
    "particle_steps",
]


def rankine_sigma_x_kPa(z_m, gamma_kN_m3: float, phi_deg: float):
    """Rankine's active sigma_x = K_a gamma z (kPa; z in m, gamma in kN/m3, phi in deg)."""
    return classic.rankine_coefficient(phi_deg) * gamma_kN_m3 * np.asarray(z_m, dtype=float)


def _rms(values, axis=-1):
    return np.sqrt(np.nanmean(np.square(values), axis=axis))


def run_errors(table: pd.DataFrame, profiles: np.ndarray, reference: str, rankine_kPa: np.ndarray) -> pd.DataFrame:
    """Errors of every run against the reference point's mean over its seeds.

    table: one row per run (columns point, seed and METRICS); profiles: sigma_x (kPa) of the
    runs, shape (runs, zones), in the order of table; rankine_kPa: the Rankine profile on the
    same zones. A reference run is compared with the mean of the other reference seeds
    (leave one out), so that its error is a sample of the seed scatter, not zero.
    """
    is_ref = (table["point"] == reference).to_numpy()
    n_ref = int(is_ref.sum())
    if n_ref == 0:
        raise ValueError(f"reference point {reference!r} has no runs")
    values = table[list(METRICS)].to_numpy(dtype=float)
    ref_sum, ref_profile_sum = np.nansum(values[is_ref], axis=0), profiles[is_ref].sum(axis=0)
    ref_count = np.sum(np.isfinite(values[is_ref]), axis=0).astype(float)
    # Reference of each run: the mean of all reference seeds, or of the others for a reference run.
    own = np.where(is_ref[:, None] & np.isfinite(values), values, 0.0)
    count = ref_count[None, :] - (is_ref[:, None] & np.isfinite(values))
    with np.errstate(invalid="ignore", divide="ignore"):
        ref_values = np.where(count > 0, (ref_sum[None, :] - own) / count, np.nan)
    profile_count = n_ref - is_ref.astype(float)
    with np.errstate(invalid="ignore", divide="ignore"):
        ref_profiles = (ref_profile_sum[None, :] - np.where(is_ref[:, None], profiles, 0.0)) / profile_count[:, None]
    difference = profiles - ref_profiles
    out = table[["point", "seed"]].copy()
    rms = _rms(difference)
    out["sigma_x_rms_kPa"] = rms
    out["sigma_x_rms_frac_rankine"] = rms / _rms(rankine_kPa)
    out["sigma_x_rms_frac_reference"] = rms / _rms(ref_profiles)
    for index, column in enumerate(METRICS):
        out[f"error_{column}"] = values[:, index] - ref_values[:, index]
    out["error_E_relaxed_frac"] = (
        out["error_E_relaxed_kN_per_m"] / ref_values[:, list(METRICS).index("E_relaxed_kN_per_m")]
    )
    return out


def noise_floor(sigma_ref, n_point, n_ref, sigma_point=None):
    """Standard deviation of the difference of a point's mean over n_point seeds and the
    reference's mean over n_ref seeds (Welch's standard error). Each mean scatters with its
    own seed-to-seed standard deviation: sigma_point for the point where it is known (finite),
    the reference's sigma_ref where it is not (NaN or None)."""
    n_point, n_ref = np.asarray(n_point, dtype=float), np.asarray(n_ref, dtype=float)
    sigma_ref = np.asarray(sigma_ref, dtype=float)
    sigma_point = sigma_ref if sigma_point is None else np.asarray(sigma_point, dtype=float)
    sigma_point = np.where(np.isfinite(sigma_point), sigma_point, sigma_ref)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.sqrt(sigma_point**2 / n_point + sigma_ref**2 / n_ref)


# Points whose mean disc counts differ by at most this fraction share a seed scatter: the
# scatter comes from the packing, whose size is what the disc count measures.
SAME_DISCS = 0.05


def stand_in_scatter(scatter, n_seeds, n_particles, names):
    """(scatter, source) per point: its own seed scatter where it has at least two seeds; for
    a point with one seed the pooled scatter (root mean variance) of the points of at least two
    seeds with the same disc count (within SAME_DISCS), named in source; NaN (the reference's
    scatter stands in, see noise_floor) when there is none."""
    scatter = np.asarray(scatter, dtype=float)
    n_seeds, n_particles = np.asarray(n_seeds), np.asarray(n_particles, dtype=float)
    measured = (n_seeds >= 2) & np.isfinite(scatter)
    out, source = scatter.copy(), np.where(measured, "own", "reference").astype(object)
    for i in np.flatnonzero(~measured):
        same = measured & (np.abs(n_particles / n_particles[i] - 1.0) <= SAME_DISCS)
        out[i] = np.sqrt(np.mean(scatter[same] ** 2)) if same.any() else np.nan
        if same.any():
            source[i] = "pooled: " + ", ".join(np.asarray(names)[same])
    return out, source


def pareto_front(cost, error) -> np.ndarray:
    """True where no other point is at most as costly and at most as wrong, one of them
    strictly (NaN errors are never on the front)."""
    cost, error = np.asarray(cost, dtype=float), np.asarray(error, dtype=float)
    valid = np.isfinite(cost) & np.isfinite(error)
    c, e = cost[:, None], error[:, None]
    dominated = (
        (cost[None, :] <= c) & (error[None, :] <= e) & ((cost[None, :] < c) | (error[None, :] < e)) & valid[None, :]
    ).any(axis=1)
    return valid & ~dominated


def point_summary(table: pd.DataFrame, profiles: np.ndarray, reference: str, rankine_kPa: np.ndarray) -> pd.DataFrame:
    """One row per point: mean cost, mean results, their seed-to-seed scatter (scatter_*:
    standard deviation over the point's seeds, NaN for one seed), errors of the seed mean
    against the reference's, their noise floors (noise_floor of both scatters; a one-seed
    point's scatter from stand_in_scatter, named in scatter_source), the score (largest error
    in noise floors), whether it agrees with the reference (score <= NOISE_K) and whether it is
    on the Pareto front of particle-steps against score among the points with at least the
    reference's seeds."""
    points = list(dict.fromkeys(table["point"]))
    groups = table.groupby("point", sort=False)
    cost_columns = [c for c in COST_COLUMNS if c in table.columns]
    means = (
        groups[cost_columns + list(METRICS) + ["contacts_per_zone_mean", "inertial_number", "n_particles"]]
        .mean()
        .loc[points]
    )
    out = means.reset_index()
    out["n_seeds"] = groups.size().loc[points].to_numpy()
    out["plateau_reached_fraction"] = groups["plateau_reached"].mean().loc[points].to_numpy()
    labels = np.array([table["point"].iloc[i] for i in range(len(table))])
    mean_profiles = np.stack([profiles[labels == point].mean(axis=0) for point in points])
    ref_runs = profiles[labels == reference]
    n_ref = len(ref_runs)
    ref_profile = ref_runs.mean(axis=0)
    ref_values = table.loc[table["point"] == reference, list(METRICS)]
    ref_mean, ref_std = ref_values.mean(), ref_values.std(ddof=1)
    out["sigma_x_rms_kPa"] = _rms(mean_profiles - ref_profile[None, :])
    out["sigma_x_rms_frac_rankine"] = out["sigma_x_rms_kPa"] / _rms(rankine_kPa)
    out["sigma_x_rms_frac_reference"] = out["sigma_x_rms_kPa"] / _rms(ref_profile)
    profile_std = _rms(ref_runs.std(axis=0, ddof=1)) if n_ref > 1 else np.nan
    # A point's own scatter enters its noise floor: a coarse point's seeds scatter more than the
    # fine reference's, and judging its mean by the reference's scatter alone is judging noise
    # as bias. The profile's scatter is the RMS over zones of the per-zone standard deviation.
    point_profile_std = np.array(
        [
            _rms(profiles[labels == point].std(axis=0, ddof=1)) if (labels == point).sum() > 1 else np.nan
            for point in points
        ]
    )
    # A one-seed point has no scatter of its own; a multi-seed point of the same packing size
    # lends its scatter (the fine reference's would make every coarse one-seed point look biased).
    n_particles = out["n_particles"].to_numpy()
    profile_scatter, source = stand_in_scatter(point_profile_std, out["n_seeds"], n_particles, points)
    out["scatter_source"] = source
    out["noise_sigma_x_rms_kPa"] = noise_floor(profile_std, out["n_seeds"], n_ref, profile_scatter)
    ratios = [out["sigma_x_rms_kPa"] / out["noise_sigma_x_rms_kPa"]]
    counts = groups[list(METRICS)].count().loc[points]
    stds = groups[list(METRICS)].std(ddof=1).loc[points]
    ref_count = ref_values.count()
    for column in METRICS:
        out[f"error_{column}"] = out[column] - ref_mean[column]
        out[f"scatter_{column}"] = stds[column].to_numpy()
        scatter, _ = stand_in_scatter(stds[column].to_numpy(), counts[column].to_numpy(), n_particles, points)
        out[f"noise_{column}"] = noise_floor(ref_std[column], counts[column].to_numpy(), ref_count[column], scatter)
        ratios.append(out[f"error_{column}"].abs() / out[f"noise_{column}"])
    out["error_E_relaxed_frac"] = out["error_E_relaxed_kN_per_m"] / ref_mean["E_relaxed_kN_per_m"]
    out["noise_E_relaxed_frac"] = out["noise_E_relaxed_kN_per_m"] / ref_mean["E_relaxed_kN_per_m"]
    out["scatter_E_relaxed_frac"] = out["scatter_E_relaxed_kN_per_m"] / ref_mean["E_relaxed_kN_per_m"]
    ratio = np.column_stack([np.asarray(r, dtype=float) for r in ratios])
    with np.errstate(invalid="ignore"):
        out["score"] = np.where(
            np.isfinite(ratio).any(axis=1), np.nanmax(np.where(np.isfinite(ratio), ratio, -np.inf), axis=1), np.nan
        )
    out.loc[out["point"] == reference, "score"] = 0.0
    out["within_noise"] = out["score"] <= NOISE_K
    # The front of the points measured at the reference's seeds: a one-seed score is too uncertain
    # to dominate a point (the recommendation ignores one-seed points for the same reason).
    eligible = out["n_seeds"].to_numpy() >= n_ref
    out["pareto"] = pareto_front(out[COST], np.where(eligible, out["score"], np.nan))
    return out


def recommend(points: pd.DataFrame, reference: str) -> dict:
    """The level for each use, from the point summary: 'figures' is the cheapest point that
    agrees with the reference within NOISE_K noise floors and whose errors are within the
    FIGURES_* tolerances (the candidate default), 'quick_look'
    the cheapest whose E_h is within QUICK_LOOK_FRAC of the reference's and whose h0/H is within
    QUICK_LOOK_H0 of it, 'publication' the reference (the finest fidelity measured). Only points
    with at least as many seeds as the reference qualify."""
    # Only points with as many seeds as the reference can show that they are within its scatter
    # (a one-seed point's noise floor is wider, not its accuracy better).
    n_ref = int(points.set_index("point").loc[reference, "n_seeds"])
    by_cost = points[points["n_seeds"] >= n_ref].sort_values(COST)
    # A point without a slip surface cannot show that its theta is right.
    theta_error = by_cost["error_theta_surface_deg"].abs().where(by_cost["point"] != reference, 0.0).fillna(np.inf)
    agree = by_cost[
        by_cost["within_noise"]
        & (by_cost["error_E_relaxed_frac"].abs() <= FIGURES_FRAC)
        & (by_cost["error_h0_over_H_relaxed"].abs() <= FIGURES_H0)
        & (theta_error <= FIGURES_THETA_DEG)
    ]
    quick = by_cost[
        (by_cost["error_E_relaxed_frac"].abs() <= QUICK_LOOK_FRAC)
        & (by_cost["error_h0_over_H_relaxed"].abs() <= QUICK_LOOK_H0)
    ]

    def entry(row, why):
        return {
            "point": row["point"],
            "particle_steps": float(row["particle_steps"]),
            "engine_wall_s": float(row["engine_wall_s"]),
            "wall_s": float(row["wall_s"]),
            "score": float(row["score"]),
            "error_E_relaxed_frac": float(row["error_E_relaxed_frac"]),
            "sigma_x_rms_frac_rankine": float(row["sigma_x_rms_frac_rankine"]),
            "why": why,
        }

    ref_row = points.set_index("point").loc[reference].to_dict()
    ref_row["point"] = reference
    return {
        "quick_look": entry(
            quick.iloc[0], f"cheapest with |E_h error| <= {QUICK_LOOK_FRAC:.0%} and |h0/H error| <= {QUICK_LOOK_H0:g}"
        )
        if len(quick)
        else None,
        "figures": entry(
            agree.iloc[0],
            f"cheapest within {NOISE_K:g} noise floors of the reference "
            f"in every metric and with |E_h error| <= {FIGURES_FRAC:.0%}, |h0/H error| "
            f"<= {FIGURES_H0:g}, |theta error| <= {FIGURES_THETA_DEG:g} deg",
        )
        if len(agree)
        else None,
        "publication": entry(ref_row, "the reference: the finest fidelity measured"),
        "noise_k": NOISE_K,
        "quick_look_frac": QUICK_LOOK_FRAC,
        "quick_look_h0": QUICK_LOOK_H0,
        "min_seeds": n_ref,
        "figures_frac": FIGURES_FRAC,
        "figures_h0": FIGURES_H0,
        "figures_theta_deg": FIGURES_THETA_DEG,
    }


def _seed_deviations(reference: pd.DataFrame, other: pd.DataFrame, column: str, relative: bool, by_scene: bool = True):
    """Each side's runs against the reference's mean of their scene (``value / mean - 1`` when
    relative, else ``value - mean``), over the scenes both sides have, averaged per seed (NaN runs
    left out): (scenes, reference's seed series, other's seed series), indexed by seed. With
    ``by_scene`` false, against the reference's mean over all those scenes (the fidelity study's
    scenes are its seeds, one run each, whose own means would leave the reference no scatter)."""
    scenes = sorted(set(reference["scene"]) & set(other["scene"]))
    reference = reference[reference["scene"].isin(scenes)]
    means = reference.groupby("scene")[column].mean()
    if not by_scene:
        means[:] = reference[column].astype(float).mean()

    def seed_averages(runs: pd.DataFrame) -> pd.Series:
        runs = runs[runs["scene"].isin(scenes)]
        scene_mean = runs["scene"].map(means).astype(float)
        values = runs[column].astype(float)
        deviation = values / scene_mean - 1.0 if relative else values - scene_mean
        averages = deviation.groupby(runs["seed"]).mean()
        return averages[np.isfinite(averages)]

    return scenes, seed_averages(reference), seed_averages(other)


def _interval(result: dict, difference: float, se: float, dof: float) -> dict:
    from scipy.stats import t

    from narrowbackfill.runs.ensemble import CONFIDENCE

    half = float(t.ppf(0.5 + CONFIDENCE / 2.0, dof)) * se
    return {
        **result,
        "difference": difference,
        "se": se,
        "dof": dof,
        "low": difference - half,
        "high": difference + half,
    }


def _undefined(result: dict) -> dict:
    return {**result, "difference": np.nan, "se": np.nan, "dof": np.nan, "low": np.nan, "high": np.nan}


def pooled_difference(
    reference: pd.DataFrame, other: pd.DataFrame, column: str, relative: bool, by_scene: bool = True
) -> dict:
    """A lever's bias pooled over scenes, with the packing as the unit of replication.

    reference, other: one row per run (columns scene, seed and ``column``), one stop. Each run is
    taken against the reference's mean of its scene (``value / mean - 1`` when relative, else
    ``value - mean``), over the scenes both sides have; each seed's runs are averaged over those
    scenes (NaN runs left out), and the two sides' seed averages are compared: the difference of
    their means, Welch's standard error, the Welch-Satterthwaite degrees of freedom and the 95 %
    interval. A seed is the unit because the runs of one seed are not independent: the scenes
    of one width share a deposit, and fills cut from one deposit share its discs. ``by_scene`` as
    in ``_seed_deviations``.
    """
    scenes, a, b = _seed_deviations(reference, other, column, relative, by_scene)
    a, b = a.to_numpy(), b.to_numpy()
    result = {"scenes": len(scenes), "n_reference": int(a.size), "n_other": int(b.size)}
    if a.size < 2 or b.size < 2:
        return _undefined(result)
    var_a, var_b = a.var(ddof=1) / a.size, b.var(ddof=1) / b.size
    se = float(np.sqrt(var_a + var_b))
    dof = float((var_a + var_b) ** 2 / (var_a**2 / (a.size - 1) + var_b**2 / (b.size - 1))) if se > 0 else np.inf
    return _interval(result, float(b.mean() - a.mean()), se, dof)


def paired_difference(reference: pd.DataFrame, other: pd.DataFrame, column: str, relative: bool) -> dict:
    """The same bias when the two sides share each seed's packing (a lever of the wall run alone,
    run on the reference's deposits): the per-seed difference of the seed averages of
    ``pooled_difference``, over the seeds where both are finite, its mean, the standard error
    sd / sqrt(pairs), n - 1 degrees of freedom and the 95 % interval. The packing's own scatter,
    common to both runs of a pair, cancels; what remains is what the lever and the run's chaos
    add. ``n_reference`` and ``n_other`` are both the number of pairs."""
    scenes, a, b = _seed_deviations(reference, other, column, relative)
    differences = (b - a).dropna().to_numpy()
    pairs = int(differences.size)
    result = {"scenes": len(scenes), "n_reference": pairs, "n_other": pairs}
    if pairs < 2:
        return _undefined(result)
    se = float(differences.std(ddof=1) / np.sqrt(pairs))
    return _interval(result, float(differences.mean()), se, float(pairs - 1))


def covariate_adjusted_difference(
    reference: pd.DataFrame, other: pd.DataFrame, column: str, covariate: str, relative: bool, by_scene: bool = True
) -> dict:
    """A lever's bias in ``column`` at equal ``covariate`` (analysis of covariance, the seed as the
    unit): each side's seed averages of ``column`` (as ``pooled_difference`` makes them) and of the
    covariate (absolute deviations from the reference's scene means), fitted by least squares as
    value = a + difference * (other side) + slope * covariate. Returns the difference at equal
    covariate, its standard error (n - 3 degrees of freedom), the 95 % interval, the common slope,
    and the squared correlation of value and covariate within each side (the share of the
    seed-to-seed scatter the covariate explains). ``by_scene`` as in ``_seed_deviations``.

    Where the lever moves the covariate too, the difference here is its effect *beside* that move,
    not its whole effect (which adds slope times the covariate's own difference): a design that
    decides by it must decide the covariate as well. Used to say how many seeds such a design
    would save, not to decide."""
    _, y_ref, y_other = _seed_deviations(reference, other, column, relative, by_scene)
    _, x_ref, x_other = _seed_deviations(reference, other, covariate, False, by_scene)
    sides = []
    for y, x in ((y_ref, x_ref), (y_other, x_other)):
        both = pd.concat([y.rename("y"), x.rename("x")], axis=1, join="inner").dropna()
        sides.append(both)
    result = {"n_reference": len(sides[0]), "n_other": len(sides[1])}
    undefined = {**_undefined(result), "slope": np.nan, "r2_reference": np.nan, "r2_other": np.nan}
    n = len(sides[0]) + len(sides[1])
    if min(len(sides[0]), len(sides[1])) < 3:
        return undefined
    y = np.concatenate([side["y"].to_numpy() for side in sides])
    x = np.concatenate([side["x"].to_numpy() for side in sides])
    lever = np.concatenate([np.zeros(len(sides[0])), np.ones(len(sides[1]))])
    design = np.column_stack([np.ones(n), lever, x])
    coefficients, _, rank, _ = np.linalg.lstsq(design, y, rcond=None)
    if rank < 3:
        return undefined
    residual = y - design @ coefficients
    dof = float(n - 3)
    variance = float(residual @ residual) / dof
    se = float(np.sqrt(variance * np.linalg.inv(design.T @ design)[1, 1]))

    def explained(side):
        if side["x"].std() == 0 or side["y"].std() == 0:  # a constant explains or is explained by nothing
            return np.nan
        r = np.corrcoef(side["x"], side["y"])[0, 1]
        return float(r * r)

    return {
        **_interval(result, float(coefficients[1]), se, dof),
        "slope": float(coefficients[2]),
        "r2_reference": explained(sides[0]),
        "r2_other": explained(sides[1]),
    }

"""Stage 1 (calibration): the friction angle of each biaxial test -> the phi(mu_s) table ->
the mu_s of a scene that declares phi.

Runs in the project's venv (scipy and pandas are imported inside the functions that need
them). The biaxial spec and the curve summary the YADE script uses are in
narrowbackfill.dem.biaxial.

The friction angle of a set of (p, q) states is the least-squares slope through the origin
of q against p (the paper's "inclination of the q-p' line", Eq. 2), phi = asin(slope).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence

import numpy as np

from narrowbackfill.dem.biaxial import curve_summary

#: The largest peak friction angle of the dense (frictionless-prepared) disc assemblies of
#: this model at any grain friction: 39.9 +- 0.5 deg (three seeds, 40.9 the largest) at
#: mu_s = 10, the schema's largest, at 40 kPa (34.99 at mu_s 1.5, 38.2 at 3.0; BIAXIAL.md,
#: "Reach"). Discs without rolling resistance roll instead of sliding: a scene declaring more
#: is refused by the config check, before any job.
DISC_PHI_LIMIT_DEG = 40.0


# --- friction angle from several states ------------------------------------------------


def fit_friction_angle(p_kPa: Sequence[float], q_kPa: Sequence[float]) -> dict:
    """Least-squares line through the origin of q against p: slope = sum(p q) / sum(p^2)
    = sin(phi). Standard error of the slope sqrt(sum(r^2) / (n - 1) / sum(p^2)) (nan for
    one point); that of phi by the delta method, se_slope / cos(phi), in degrees."""
    p = np.asarray(p_kPa, dtype=float).reshape(-1)
    q = np.asarray(q_kPa, dtype=float).reshape(-1)
    if p.size == 0 or p.size != q.size:
        raise ValueError(f"need equally many p and q values (got {p.size} and {q.size})")
    if not (np.all(np.isfinite(p)) and np.all(np.isfinite(q))):
        raise ValueError("p and q must be finite")
    spp = float(np.sum(p * p))
    if not spp > 0:
        raise ValueError("all p are zero")
    slope = float(np.sum(p * q) / spp)
    if not 0.0 <= slope < 1.0:
        raise ValueError(f"q/p slope {slope:.6g} outside [0, 1): no friction angle")
    n = p.size
    resid = q - slope * p
    se = math.sqrt(float(np.sum(resid * resid)) / (n - 1) / spp) if n > 1 else float("nan")
    phi = math.asin(slope)
    return {
        "sin_phi": slope,
        "sin_phi_se": se,
        "phi_deg": math.degrees(phi),
        "phi_se_deg": math.degrees(se / math.cos(phi)) if n > 1 else float("nan"),
        "n": n,
    }


def record_of_test(meta: Mapping, curve=None) -> dict:
    """One biaxial test as a flat record: mu_s, seed, confining_kPa, the peak and residual
    (p, q) (from meta.json, or recomputed from curve (axial_strain, q_kPa, p_kPa) when given,
    so that the table follows the current peak estimator), and what the lateral servo held
    (meta.json's sigma_3_held; nan for a test that did not record it)."""
    spec = meta["spec"]
    if curve is not None:
        ended_after_peak = bool(meta.get("phases", {}).get("loading", {}).get("ended_after_peak", False))
        summary = curve_summary(
            curve, spec["axial_strain_max"], spec.get("residual_from_fraction", 0.8), ended_after_peak=ended_after_peak
        )
    else:
        summary = {"peak": meta["peak"], "residual": meta["residual"]}
    held = meta.get("sigma_3_held") or {}

    def measured(value):  # a test that ended after its peak has no residual (None in meta.json)
        return float("nan") if value is None else float(value)

    return {
        "mu_s": float(spec["mu_s"]),
        "seed": int(spec["seed"]),
        "confining_kPa": float(spec["confining_kPa"]),
        "peak_p_kPa": summary["peak"]["p_kPa"],
        "peak_q_kPa": summary["peak"]["q_kPa"],
        "peak_axial_strain": summary["peak"]["axial_strain"],
        "residual_p_kPa": measured(summary["residual"]["p_kPa"]),
        "residual_q_kPa": measured(summary["residual"]["q_kPa"]),
        "sigma_3_mean_abs_rel_deviation": float(held.get("mean_abs_rel_deviation", float("nan"))),
        "sigma_3_max_abs_rel_deviation": float(held.get("max_abs_rel_deviation", float("nan"))),
    }


TABLE_COLUMNS = [
    "mu_s",
    "phi_peak_deg",
    "phi_peak_std_deg",
    "phi_peak_se_deg",
    "phi_residual_deg",
    "phi_residual_std_deg",
    "phi_residual_se_deg",
    "sin_phi_peak",
    "sin_phi_peak_se",
    "sin_phi_residual",
    "sin_phi_residual_se",
    "n_seeds",
    "n_tests",
    "peak_axial_strain_mean",
    "pressures_kPa",
    "sigma_3_mean_abs_rel_deviation",
    "sigma_3_max_abs_rel_deviation",
]

TABLE_DEFINITION = (
    "per mu_s and seed, phi is the fit through the origin of q against p over that seed's "
    "pressures (sin phi = the slope); phi_*_deg and sin_phi_* are the means over seeds, *_std "
    "the sample standard deviation over seeds, *_se the standard error of the mean (std / "
    "sqrt(n_seeds); nan with one seed); sigma_3_*: the mean over the tests of the mean absolute "
    "relative deviation of sigma_3 from the confining stress during loading, and the largest "
    "deviation of any test"
)


def _fit_if_measured(p_kPa, q_kPa) -> dict:
    """fit_friction_angle, or nan when a test of the seed did not measure the state (the
    residual of a test that ended after its peak)."""
    if not (
        np.all(np.isfinite(np.asarray(p_kPa, dtype=float))) and np.all(np.isfinite(np.asarray(q_kPa, dtype=float)))
    ):
        return {"phi_deg": float("nan"), "sin_phi": float("nan")}
    return fit_friction_angle(p_kPa, q_kPa)


def _seed_statistics(values) -> tuple[float, float, float]:
    """Mean, sample standard deviation and standard error of per-seed values (nan for one)."""
    values = np.asarray(values, dtype=float)
    if values.size < 2:
        return float(values.mean()), float("nan"), float("nan")
    std = float(np.std(values, ddof=1))
    return float(values.mean()), std, std / math.sqrt(values.size)


def phi_of_mu_table(records: Iterable[Mapping]):
    """Table (pandas DataFrame, TABLE_COLUMNS, sorted by mu_s) of the friction angles per mu_s
    by TABLE_DEFINITION."""
    import pandas as pd

    frame = pd.DataFrame(list(records))
    if frame.empty:
        raise ValueError("no biaxial test records")
    for column in ("sigma_3_mean_abs_rel_deviation", "sigma_3_max_abs_rel_deviation"):
        if column not in frame:
            frame[column] = float("nan")
    rows = []
    for mu, group in frame.groupby("mu_s", sort=True):
        row = {
            "mu_s": float(mu),
            "n_seeds": int(group["seed"].nunique()),
            "n_tests": int(len(group)),
            "peak_axial_strain_mean": float(group["peak_axial_strain"].mean()),
            "pressures_kPa": ";".join(f"{v:g}" for v in sorted(group["confining_kPa"].unique())),
            "sigma_3_mean_abs_rel_deviation": float(group["sigma_3_mean_abs_rel_deviation"].mean()),
            "sigma_3_max_abs_rel_deviation": float(group["sigma_3_max_abs_rel_deviation"].max()),
        }
        for basis in ("peak", "residual"):
            fits = [
                _fit_if_measured(g[f"{basis}_p_kPa"], g[f"{basis}_q_kPa"]) for _, g in group.groupby("seed", sort=True)
            ]
            row[f"phi_{basis}_deg"], row[f"phi_{basis}_std_deg"], row[f"phi_{basis}_se_deg"] = _seed_statistics(
                [fit["phi_deg"] for fit in fits]
            )
            row[f"sin_phi_{basis}"], _, row[f"sin_phi_{basis}_se"] = _seed_statistics([fit["sin_phi"] for fit in fits])
        rows.append(row)
    return pd.DataFrame(rows, columns=TABLE_COLUMNS)


PRESSURE_COLUMNS = [
    "mu_s",
    "confining_kPa",
    "phi_peak_deg",
    "phi_peak_se_deg",
    "phi_residual_deg",
    "phi_residual_se_deg",
    "n_seeds",
]


def phi_by_pressure(records: Iterable[Mapping]):
    """Peak and residual phi per mu_s and confining pressure (asin(q/p) of each test; mean over
    seeds and its standard error): whether the friction angle depends on the stress level."""
    import pandas as pd

    frame = pd.DataFrame(list(records))
    rows = []
    for (mu, pressure), group in frame.groupby(["mu_s", "confining_kPa"], sort=True):
        row = {"mu_s": float(mu), "confining_kPa": float(pressure), "n_seeds": int(group["seed"].nunique())}
        for basis in ("peak", "residual"):
            phi = np.degrees(np.arcsin(group[f"{basis}_q_kPa"] / group[f"{basis}_p_kPa"]))
            row[f"phi_{basis}_deg"], _, row[f"phi_{basis}_se_deg"] = _seed_statistics(phi)
        rows.append(row)
    return pd.DataFrame(rows, columns=PRESSURE_COLUMNS)


# --- monotone inverse: mu_s for a target phi -------------------------------------------

MONOTONE_RULE = (
    "phi must not decrease with mu_s. A measured table that decreases somewhere (scatter) "
    "is replaced by its weighted isotonic (pool-adjacent-violators) least-squares fit, "
    "weights n_seeds; each block of equal fitted phi is then merged into one point at the "
    "weighted mean mu_s of the block, so that phi is strictly increasing and the inverse "
    "mu_s(phi) is single-valued"
)


def isotonic_increasing(y: Sequence[float], w: Sequence[float] | None = None) -> np.ndarray:
    """Weighted least-squares non-decreasing fit (pool adjacent violators)."""
    y = np.asarray(y, dtype=float)
    w = np.ones_like(y) if w is None else np.asarray(w, dtype=float)
    blocks = []  # [mean, weight, count]
    for yi, wi in zip(y, w):
        blocks.append([yi, wi, 1])
        while len(blocks) > 1 and blocks[-2][0] > blocks[-1][0]:
            m2, w2, c2 = blocks.pop()
            m1, w1, c1 = blocks.pop()
            blocks.append([(m1 * w1 + m2 * w2) / (w1 + w2), w1 + w2, c1 + c2])
    return np.concatenate([np.full(c, m) for m, _, c in blocks]) if blocks else y


def monotone_curve(mu_s, phi_deg, weights=None) -> dict:
    """Strictly increasing (mu_s, phi_deg) points for interpolation, by MONOTONE_RULE.
    Returns mu_s, phi_deg (arrays), adjusted (bool: the measured points were changed) and
    the rule."""
    mu = np.asarray(mu_s, dtype=float)
    phi = np.asarray(phi_deg, dtype=float)
    if mu.size != phi.size or mu.size < 2:
        raise ValueError(f"need at least two (mu_s, phi) points, got {mu.size}")
    if not (np.all(np.isfinite(mu)) and np.all(np.isfinite(phi))):
        raise ValueError("mu_s and phi must be finite")
    w = np.ones_like(mu) if weights is None else np.asarray(weights, dtype=float)
    order = np.argsort(mu, kind="stable")
    mu, phi, w = mu[order], phi[order], w[order]
    if np.any(np.diff(mu) <= 0):
        raise ValueError(f"mu_s values repeat: {mu.tolist()} (aggregate seeds first)")
    fitted = isotonic_increasing(phi, w)
    adjusted = bool(np.any(np.abs(fitted - phi) > 1e-12))
    out_mu, out_phi = [], []
    i = 0
    while i < mu.size:
        j = i
        while j + 1 < mu.size and abs(fitted[j + 1] - fitted[i]) <= 1e-12:
            j += 1
        sl = slice(i, j + 1)
        out_mu.append(float(np.sum(mu[sl] * w[sl]) / np.sum(w[sl])))
        out_phi.append(float(fitted[i]))
        i = j + 1
    if len(out_mu) < 2:
        raise ValueError("the friction angle does not increase with mu_s anywhere in the table: no inverse")
    return {"mu_s": np.array(out_mu), "phi_deg": np.array(out_phi), "adjusted": adjusted, "rule": MONOTONE_RULE}


def _basis_column(basis: str) -> str:
    if basis not in ("peak", "residual"):
        raise ValueError(f"basis = {basis!r}; allowed 'peak' or 'residual'")
    return f"phi_{basis}_deg"


def _curve_from_table(table, basis):
    column = _basis_column(basis)
    if hasattr(table, "columns"):
        mu = table["mu_s"].to_numpy(dtype=float)
        phi = table[column].to_numpy(dtype=float)
        w = table["n_seeds"].to_numpy(dtype=float) if "n_seeds" in table.columns else None
    else:
        mu = np.asarray(table["mu_s"], dtype=float)
        phi = np.asarray(table[column], dtype=float)
        w = np.asarray(table["n_seeds"], dtype=float) if "n_seeds" in table else None
    if not np.all(np.isfinite(phi)):
        missing = ", ".join(f"{m:g}" for m in mu[~np.isfinite(phi)])
        raise ValueError(
            f"the calibration table has no {basis} phi at mu_s {missing}: its tests ended after the peak "
            "(biaxial key peak_hold_strain); the residual basis needs peak_hold_strain: 0"
        )
    return monotone_curve(mu, phi, w)


def mu_for_phi(table, target_phi_deg: float, basis: str = "peak") -> float:
    """mu_s giving the target friction angle (degrees): the inverse of the monotone (PCHIP)
    interpolation of phi against mu_s on the table (made monotone by MONOTONE_RULE if needed).

    basis='peak' uses the peak friction angle (what the paper's q-p' line is; the wall
    reaches its active state at 0.1 % H of wall movement, i.e. at small strain, where the
    dense fill mobilises its peak strength); basis='residual' uses the large-strain
    value, which is much lower for discs and would need far larger mu_s, or rolling
    resistance, for the same phi. A target outside the table's range raises ValueError.
    """
    from scipy.interpolate import PchipInterpolator

    curve = _curve_from_table(table, basis)
    lo, hi = float(curve["phi_deg"][0]), float(curve["phi_deg"][-1])
    target = float(target_phi_deg)
    if not math.isfinite(target) or target < lo - 1e-9 or target > hi + 1e-9:
        message = (
            f"target phi = {target_phi_deg!r} deg ({basis}) is outside the reachable "
            f"range [{lo:.3f}, {hi:.3f}] deg of the calibration table (mu_s "
            f"{curve['mu_s'][0]:g} .. {curve['mu_s'][-1]:g})"
        )
        if math.isfinite(target) and target > hi and target >= DISC_PHI_LIMIT_DEG - 2.0:
            message += (
                f"; the discs of this model reach about {DISC_PHI_LIMIT_DEG:g} deg at most (mu_s "
                "= 10): beyond, only rolling resistance would help (spec key "
                "rolling_resistance, not implemented)"
            )
        elif math.isfinite(target) and target > hi:
            message += (
                "; extend the table to larger mu_s (if phi has levelled off with "
                "mu_s, only rolling resistance or a denser preparation raises it)"
            )
        else:
            message += "; extend the table to smaller mu_s"
        raise ValueError(message)
    target = min(max(target, lo), hi)
    # The inverse of the forward interpolant (phi against mu_s, monotone: PCHIP keeps the
    # monotone points monotone), so that phi_for_mu of the result gives the target back; a
    # PCHIP of mu_s against phi is another curve (0.9 deg apart on a three-point table).
    from scipy.optimize import brentq

    forward = PchipInterpolator(curve["mu_s"], curve["phi_deg"])
    if target <= lo or target >= hi:
        return float(curve["mu_s"][0] if target <= lo else curve["mu_s"][-1])
    return float(
        brentq(lambda mu: float(forward(mu)) - target, curve["mu_s"][0], curve["mu_s"][-1], xtol=1e-12, rtol=1e-12)
    )


def phi_for_mu(table, mu_s: float, basis: str = "peak") -> float:
    """Forward interpolation: phi (deg) at mu_s, PCHIP through the measured points of the
    table. The forward relation needs no monotone adjustment (that is for the inverse, where
    merging tied points would otherwise shrink the mu_s range a measured value can have)."""
    from scipy.interpolate import PchipInterpolator

    column = _basis_column(basis)
    mu = np.asarray(table["mu_s"], dtype=float)
    phi = np.asarray(table[column], dtype=float)
    order = np.argsort(mu, kind="stable")
    mu, phi = mu[order], phi[order]
    if not mu[0] - 1e-12 <= mu_s <= mu[-1] + 1e-12:
        raise ValueError(f"mu_s = {mu_s!r} is outside the table range [{mu[0]:g}, {mu[-1]:g}]")
    return float(PchipInterpolator(mu, phi)(mu_s))


def phi_se_for_mu(table, mu_s: float, basis: str = "peak") -> float:
    """Standard error (deg) of the table's phi at mu_s: linear between the measured points'
    standard errors (nan where the table has one seed)."""
    column = f"phi_{basis}_se_deg"
    _basis_column(basis)
    if column not in table:
        return float("nan")
    mu = np.asarray(table["mu_s"], dtype=float)
    se = np.asarray(table[column], dtype=float)
    order = np.argsort(mu, kind="stable")
    return float(np.interp(mu_s, mu[order], se[order]))


SCENE_ANGLE_COLUMNS = ["scene", "b_m", "declared", "phi_declared_deg", "mu_s", "phi_deg", "phi_se_deg", "phi_source"]


def scene_angle_rows(scenes: Mapping, table, basis: str) -> list[dict]:
    """Friction of every wall scene (SCENE_ANGLE_COLUMNS): a declared phi gives mu_s by
    mu_for_phi (a phi outside the table raises ValueError naming the scene and the reachable
    range); phi_deg is then the calibrated friction angle of that mu_s (phi_for_mu, the
    measured points), the one the checks and figures compare with, and phi_se_deg its standard
    error from the table's seed scatter. A declared mu_s gives phi the same way, or nan (with
    the reason) outside the table."""
    rows = []
    for name, scene in scenes.items():
        declared_phi = scene.get("phi")
        if declared_phi is not None:
            try:
                mu_s = mu_for_phi(table, declared_phi, basis)
            except ValueError as error:
                raise ValueError(f"dem.scenes.{name}.phi = {declared_phi!r}: {error}") from None
            declared = f"phi = {declared_phi:g} deg"
        else:
            mu_s, declared = float(scene["mu_s"]), f"mu_s = {scene['mu_s']:g}"
        try:
            phi, source = phi_for_mu(table, mu_s, basis), f"calibration ({basis})"
            se = phi_se_for_mu(table, mu_s, basis)
        except ValueError as error:
            phi, se, source = float("nan"), float("nan"), f"not calibrated: {error}"
        rows.append(
            {
                "scene": name,
                "b_m": scene["b"],
                "declared": declared,
                "phi_declared_deg": float("nan") if declared_phi is None else float(declared_phi),
                "mu_s": mu_s,
                "phi_deg": phi,
                "phi_se_deg": se,
                "phi_source": source,
            }
        )
    return rows


def scene_mu_s(path, scene: str) -> float:
    """The grain friction mu_s of a wall scene from a scene-angle table (SCENE_ANGLE_COLUMNS,
    scene_angles.csv): the one value the scene's wall runs take and the report shows. Read
    without pandas (Snakemake reads it for every wall run while it builds the DAG). A scene the
    table does not hold raises KeyError naming it and the table."""
    import csv

    with open(path, newline="") as handle:
        for row in csv.DictReader(handle):
            if row["scene"] == scene:
                return float(row["mu_s"])
    raise KeyError(f"scene {scene!r} is not in {path}")


def table_matches_calibration(table, calibration: Mapping) -> bool:
    """Whether a built phi(mu_s) table is the one the calibration config asks for (its mu_s grid,
    pressures and seed count): only then may a dry run judge the scenes by it."""
    mu = sorted(float(v) for v in table["mu_s"])
    wanted = sorted(float(v) for v in calibration["pressures"])
    pressures = [sorted(float(v) for v in str(entry).split(";")) for entry in table["pressures_kPa"]]
    return (
        mu == sorted(float(v) for v in calibration["mu_s"])
        and all(p == wanted for p in pressures)
        and all(int(n) == len(calibration["seeds"]) for n in table["n_seeds"])
    )


def read_table(path) -> dict:
    """A phi_of_mu.csv as columns (numbers as float arrays, pressures_kPa as text), without
    pandas: what Snakemake reads while it builds the DAG."""
    import csv

    with open(path, newline="") as stream:
        rows = list(csv.DictReader(stream))
    if not rows:
        raise ValueError(f"{path}: an empty calibration table")
    return {
        key: (
            [row[key] for row in rows]
            if key == "pressures_kPa"
            else np.array([float(row[key]) if row[key] != "" else np.nan for row in rows])
        )
        for key in rows[0]
    }


def unreachable_scenes(scenes: Mapping, table, basis: str) -> list[str]:
    """One line per scene whose declared phi lies outside the table's reachable range."""
    curve = _curve_from_table(table, basis)
    lo, hi = float(curve["phi_deg"][0]), float(curve["phi_deg"][-1])
    return [
        f"dem.scenes.{name}.phi = {scene['phi']!r} deg is outside the reachable range [{lo:.2f}, "
        f"{hi:.2f}] deg of the built calibration table (mu_s {curve['mu_s'][0]:g} .. {curve['mu_s'][-1]:g}, "
        f"{basis})"
        for name, scene in scenes.items()
        if scene.get("phi") is not None and not lo - 1e-9 <= scene["phi"] <= hi + 1e-9
    ]

"""Stage 1 (calibration): biaxial DEM tests -> friction angle of the assembly -> mu_s.

Pure functions, importable in two interpreters:

- Debian's /usr/bin/python3 next to YADE (numpy 1.24, no scipy/pandas): the biaxial spec
  (``BIAXIAL``, ``validate_biaxial``) and the curve summary (``peak_state``,
  ``residual_state``, ``curve_summary``) used by workflow/yade/biaxial.py;
- the project's venv: everything, including the table and the interpolation (scipy and
  pandas are imported inside the functions that need them).

Conventions (see workflow/yade/BIAXIAL.md): compression positive; sigma_1 is the axial
(vertical, strain-controlled) stress and sigma_3 the lateral (servo-controlled) one, both
per metre of thickness (force / (length x 1 m)), kPa; q = (sigma_1 - sigma_3) / 2,
p = (sigma_1 + sigma_3) / 2 (2-D Mohr circle: centre p, radius q), so a cohesionless
failure line through the origin has q / p = sin(phi).

The friction angle of a set of (p, q) states is the least-squares slope through the origin
of q against p (the paper's "inclination of the q-p' line", Eq. 2), phi = asin(slope).
"""

from __future__ import annotations

import math
from typing import Iterable, Mapping, Sequence

import numpy as np

from narrowbackfill.dem import spec as _spec

Param = _spec.Param
REQUIRED = _spec.REQUIRED
SpecError = _spec.SpecError

#: Above this friction angle, disc assemblies without rolling resistance are not expected
#: to reach the target (measured here: peak about 24-31 deg at mu_s = 1.5, see BIAXIAL.md).
ROLLING_RESISTANCE_HINT_DEG = 36.0

RESIDUAL_DEFINITION = (
    "mean of q/p (and of q and p) over the curve rows with axial strain in "
    "[residual_from_fraction x axial_strain_max, axial_strain_max]; phi_deg = asin(mean q/p)")
PEAK_DEFINITION = (
    "the curve row (after the start of axial loading) with the largest q/p; at constant "
    "sigma_3 this is also the row of the largest q; phi_deg = asin(q/p)")
INERTIAL_NUMBER_DEFINITION = (
    "I = strain_rate x d x sqrt(density / p), d = radius_min_m + radius_max_m (mean "
    "diameter), p = confining pressure (Pa), density = particle density (kg/m3)")


def _p(kind, lower, upper, lower_open=False, upper_open=False, default=REQUIRED, doc=""):
    return Param(kind, lower, upper, lower_open, upper_open, default, doc)


#: Keys of the biaxial spec (workflow/yade/biaxial.py). Ranges: see describe_range.
BIAXIAL = {
    "width_m": _p(float, 0.0, 1000.0, lower_open=True,
                  doc="target sample width after compression, m (paper 4.2); with "
                      "height_m and porosity_guess it sets the number of discs"),
    "height_m": _p(float, 0.0, 1000.0, lower_open=True,
                   doc="target sample height after compression, m (paper 8.4)"),
    "radius_min_m": _p(float, 0.0, 1.0, lower_open=True, doc="smallest disc radius, m"),
    "radius_max_m": _p(float, 0.0, 1.0, lower_open=True, doc="largest disc radius, m"),
    "seed": _p(int, 0, 20_000_000, doc="random seed of the particle cloud"),
    "mu_deposit": _p(float, 0.0, 10.0,
                     doc="grain-grain friction during the isotropic compression (as "
                         "mu_deposit of the wall deposits)"),
    "mu_s": _p(float, 0.0, 10.0, doc="grain-grain friction during the axial loading"),
    "kn_particle_N_m": _p(float, 0.0, 1e12, lower_open=True,
                          doc="particle normal stiffness (material value), N/m"),
    "ks_particle_N_m": _p(float, 0.0, 1e12, lower_open=True,
                          doc="particle shear stiffness (material value), N/m"),
    "confining_kPa": _p(float, 0.0, 1e5, lower_open=True,
                        doc="isotropic compression stress and constant lateral stress, kPa"),
    "axial_strain_max": _p(float, 0.0, 0.5, lower_open=True,
                           doc="axial (engineering) strain at the end of loading"),
    "strain_rate_1_s": _p(float, 0.0, 10.0, lower_open=True, default=None,
                          doc="axial true strain rate, 1/s (give this or inertial_number)"),
    "inertial_number": _p(float, 0.0, 0.1, lower_open=True, default=None,
                          doc="inertial number that sets the strain rate (give this or "
                              "strain_rate_1_s); see INERTIAL_NUMBER_DEFINITION"),
    "damping": _p(float, 0.0, 1.0, upper_open=True,
                  doc="local (non-viscous) damping of NewtonIntegrator"),
    "dt_safety": _p(float, 0.0, 100.0, lower_open=True,
                    doc="GlobalStiffnessTimeStepper safety factor; > 1 is unstable "
                        "(allowed so that the blow-up guard can be tested)"),
    "tolerance": _p(float, 0.0, 1.0, lower_open=True, upper_open=True,
                    doc="equilibrium: unbalancedForce() at or below this value"),
    "checkpoint_every_s": _p(float, 0.0, 1e6, lower_open=True,
                             doc="wall-clock seconds between checkpoints"),
    "max_steps": _p(int, 1, 1e10, doc="cap on the total number of steps; reaching it is "
                                      "an error"),
    "output_points": _p(int, 2, 100_000,
                        doc="curve rows after the start row, at regular axial strain "
                            "intervals axial_strain_max / output_points"),
    "rolling_resistance": _p(float, 0.0, 0.0, default=0.0,
                             doc="rolling resistance coefficient; only 0 (none) is "
                                 "implemented (ViscElMat has no rolling law)"),
    "check_every_steps": _p(int, 1, 1e6, default=200,
                            doc="steps between equilibrium / blow-up checks"),
    "density_kg_m3": _p(float, 100.0, 20000.0, default=1900.0,
                        doc="particle density, kg/m3 (no gravity: it sets the inertia "
                            "only)"),
    "porosity_guess": _p(float, 0.05, 0.6, default=0.18,
                         doc="porosity assumed to size the sample: N = width x height x "
                             "(1 - porosity_guess) / (pi E[r^2])"),
    "cloud_solid_fraction": _p(float, 0.05, 0.6, default=0.35,
                               doc="solid area fraction of the initial (loose) cloud"),
    "compression_strain_rate_1_s": _p(float, 0.0, 10.0, lower_open=True, default=0.1,
                                      doc="cap of the cell's strain rate during the "
                                          "isotropic compression, 1/s (limits the "
                                          "overshoot of the dynamic cell)"),
    "stress_tolerance": _p(float, 0.0, 0.5, lower_open=True, default=0.01,
                           doc="compression / relaxation end: |sigma_ii / p - 1| <= this "
                               "on both axes (and the unbalanced force criterion)"),
    "residual_from_fraction": _p(float, 0.0, 1.0, upper_open=True, default=0.8,
                                 doc="residual window starts at this fraction of "
                                     "axial_strain_max"),
}


def validate_biaxial(spec) -> dict:
    """Validated biaxial spec (defaults filled) or SpecError naming key, value and range."""
    out = _spec.validate(spec, BIAXIAL, "biaxial")
    r_min, r_max = out["radius_min_m"], out["radius_max_m"]
    if r_min > r_max:
        raise SpecError(f"biaxial spec: key 'radius_min_m' = {r_min!r} exceeds radius_max_m "
                        f"= {r_max!r}; allowed (0, radius_max_m]")
    for key in ("width_m", "height_m"):
        if out[key] < 10.0 * r_max:
            raise SpecError(f"biaxial spec: key '{key}' = {out[key]!r} is below 10 "
                            f"radius_max_m = {10 * r_max:g}; allowed [10 radius_max_m, 1000]")
    given = [k for k in ("strain_rate_1_s", "inertial_number") if out[k] is not None]
    if len(given) != 1:
        detail = ("neither is given" if not given else
                  f"both are given (strain_rate_1_s = {out['strain_rate_1_s']!r}, "
                  f"inertial_number = {out['inertial_number']!r})")
        raise SpecError(f"biaxial spec: key 'strain_rate_1_s' or 'inertial_number': exactly "
                        f"one must be given, {detail}; allowed strain_rate_1_s "
                        f"{_spec.describe_range(BIAXIAL['strain_rate_1_s'])} or "
                        f"inertial_number {_spec.describe_range(BIAXIAL['inertial_number'])}")
    rows_in_window = out["output_points"] * (1.0 - out["residual_from_fraction"])
    if rows_in_window < 1.0 - 1e-9:
        raise SpecError(f"biaxial spec: key 'output_points' = {out['output_points']!r} "
                        f"leaves no curve row in the residual window (residual_from_fraction "
                        f"= {out['residual_from_fraction']!r}); allowed [ceil(1 / (1 - "
                        f"residual_from_fraction)), 100000]")
    n = particle_count(out)
    if n < 20:
        raise SpecError(f"biaxial spec: keys 'width_m' = {out['width_m']!r}, 'height_m' = "
                        f"{out['height_m']!r} give {n} discs; allowed at least 20")
    return out


def mean_square_radius(r_min_m: float, r_max_m: float) -> float:
    """E[r^2] (m2) of radii uniform in [r_min, r_max]."""
    return (r_min_m ** 2 + r_min_m * r_max_m + r_max_m ** 2) / 3.0


def particle_count(spec: Mapping) -> int:
    """Discs filling width x height at porosity_guess (radii uniform)."""
    solid = spec["width_m"] * spec["height_m"] * (1.0 - spec["porosity_guess"])
    return max(1, int(round(solid / (math.pi * mean_square_radius(
        spec["radius_min_m"], spec["radius_max_m"])))))


def strain_rate_of(spec: Mapping) -> float:
    """Axial true strain rate (1/s): strain_rate_1_s, or the one giving inertial_number."""
    if spec.get("strain_rate_1_s") is not None:
        return float(spec["strain_rate_1_s"])
    d = spec["radius_min_m"] + spec["radius_max_m"]
    return float(spec["inertial_number"]) / (
        d * math.sqrt(spec["density_kg_m3"] / (spec["confining_kPa"] * 1000.0)))


def inertial_number(strain_rate_1_s, d_m, density_kg_m3, p_kPa) -> float:
    """I = strain_rate x d x sqrt(rho / p), p in kPa."""
    return float(strain_rate_1_s) * d_m * math.sqrt(density_kg_m3 / (p_kPa * 1000.0))


# --- one test: peak and residual ------------------------------------------------------

def _curve_arrays(curve):
    if hasattr(curve, "to_dict") and hasattr(curve, "columns"):  # pandas DataFrame
        curve = {c: curve[c].to_numpy() for c in curve.columns}
    out = {}
    for key in ("axial_strain", "q_kPa", "p_kPa"):
        if key not in curve:
            raise ValueError(f"curve lacks the column '{key}'")
        out[key] = np.asarray(curve[key], dtype=float)
    if not (len(out["axial_strain"]) == len(out["q_kPa"]) == len(out["p_kPa"])):
        raise ValueError("curve columns differ in length")
    return out


def peak_state(curve) -> dict:
    """Row of the largest q/p after the start of loading (rows with axial_strain > 0).
    curve: mapping (or DataFrame) with axial_strain, q_kPa, p_kPa."""
    c = _curve_arrays(curve)
    ratio = np.divide(c["q_kPa"], c["p_kPa"], out=np.full_like(c["q_kPa"], np.nan),
                      where=c["p_kPa"] > 0)
    loaded = np.flatnonzero((c["axial_strain"] > 0) & np.isfinite(ratio))
    if loaded.size == 0:
        raise ValueError("curve has no loaded row (axial_strain > 0 with p > 0)")
    i = int(loaded[np.argmax(ratio[loaded])])
    qp = float(ratio[i])
    return {"row": i, "axial_strain": float(c["axial_strain"][i]), "q_kPa": float(c["q_kPa"][i]),
            "p_kPa": float(c["p_kPa"][i]), "q_over_p": qp,
            "phi_deg": math.degrees(math.asin(min(max(qp, -1.0), 1.0))),
            "definition": PEAK_DEFINITION}


def residual_state(curve, axial_strain_max: float, from_fraction: float = 0.8) -> dict:
    """Mean state over the rows with axial strain in [from_fraction, 1] x axial_strain_max
    (rows fall on whole time steps: a tolerance of 1e-3 x axial_strain_max admits rows
    that are one step short of a window edge)."""
    c = _curve_arrays(curve)
    lo, hi = from_fraction * axial_strain_max, axial_strain_max
    eps = 1e-3 * axial_strain_max
    keep = (c["axial_strain"] >= lo - eps) & (c["axial_strain"] <= hi + eps) & (c["p_kPa"] > 0)
    if not np.any(keep):
        raise ValueError(f"no curve row with axial strain in [{lo:g}, {hi:g}]")
    ratio = c["q_kPa"][keep] / c["p_kPa"][keep]
    qp = float(np.mean(ratio))
    return {"window_axial_strain": [lo, hi], "n_rows": int(np.count_nonzero(keep)),
            "q_over_p": qp, "q_over_p_std": float(np.std(ratio, ddof=1)) if ratio.size > 1
            else float("nan"), "q_kPa": float(np.mean(c["q_kPa"][keep])),
            "p_kPa": float(np.mean(c["p_kPa"][keep])),
            "phi_deg": math.degrees(math.asin(min(max(qp, -1.0), 1.0))),
            "definition": RESIDUAL_DEFINITION}


def curve_summary(curve, axial_strain_max: float, from_fraction: float = 0.8) -> dict:
    return {"peak": peak_state(curve),
            "residual": residual_state(curve, axial_strain_max, from_fraction)}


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
    return {"sin_phi": slope, "sin_phi_se": se, "phi_deg": math.degrees(phi),
            "phi_se_deg": math.degrees(se / math.cos(phi)) if n > 1 else float("nan"),
            "n": n}


def record_of_test(meta: Mapping, curve=None) -> dict:
    """One biaxial test as a flat record: mu_s, seed, confining_kPa and the peak and
    residual (p, q) from meta.json, or recomputed from curve (axial_strain, q_kPa, p_kPa)
    when given."""
    spec = meta["spec"]
    if curve is not None:
        summary = curve_summary(curve, spec["axial_strain_max"],
                                spec.get("residual_from_fraction", 0.8))
    else:
        summary = {"peak": meta["peak"], "residual": meta["residual"]}
    return {"mu_s": float(spec["mu_s"]), "seed": int(spec["seed"]),
            "confining_kPa": float(spec["confining_kPa"]),
            "peak_p_kPa": summary["peak"]["p_kPa"], "peak_q_kPa": summary["peak"]["q_kPa"],
            "peak_axial_strain": summary["peak"]["axial_strain"],
            "residual_p_kPa": summary["residual"]["p_kPa"],
            "residual_q_kPa": summary["residual"]["q_kPa"]}


TABLE_COLUMNS = ["mu_s", "phi_peak_deg", "phi_peak_std_deg", "phi_peak_se_deg",
                 "phi_residual_deg", "phi_residual_std_deg", "phi_residual_se_deg",
                 "n_seeds", "n_tests", "sin_phi_peak", "sin_phi_residual",
                 "peak_axial_strain_mean", "pressures_kPa"]


def phi_of_mu_table(records: Iterable[Mapping]):
    """Table (pandas DataFrame, TABLE_COLUMNS, sorted by mu_s) of the friction angles per
    mu_s. phi_*_deg: one fit through the origin over every (p, q) of that mu_s (all
    pressures and seeds); phi_*_se_deg: its standard error; phi_*_std_deg: sample standard
    deviation over seeds of the per-seed fits (nan with one seed)."""
    import pandas as pd
    frame = pd.DataFrame(list(records))
    if frame.empty:
        raise ValueError("no biaxial test records")
    rows = []
    for mu, group in frame.groupby("mu_s", sort=True):
        row = {"mu_s": float(mu), "n_seeds": int(group["seed"].nunique()),
               "n_tests": int(len(group)),
               "peak_axial_strain_mean": float(group["peak_axial_strain"].mean()),
               "pressures_kPa": ";".join(f"{v:g}" for v in sorted(group["confining_kPa"].unique()))}
        for basis in ("peak", "residual"):
            fit = fit_friction_angle(group[f"{basis}_p_kPa"], group[f"{basis}_q_kPa"])
            per_seed = [fit_friction_angle(g[f"{basis}_p_kPa"], g[f"{basis}_q_kPa"])["phi_deg"]
                        for _, g in group.groupby("seed", sort=True)]
            row[f"phi_{basis}_deg"] = fit["phi_deg"]
            row[f"phi_{basis}_se_deg"] = fit["phi_se_deg"]
            row[f"sin_phi_{basis}"] = fit["sin_phi"]
            row[f"phi_{basis}_std_deg"] = (float(np.std(per_seed, ddof=1)) if len(per_seed) > 1
                                           else float("nan"))
        rows.append(row)
    return pd.DataFrame(rows, columns=TABLE_COLUMNS)


# --- monotone inverse: mu_s for a target phi -------------------------------------------

MONOTONE_RULE = (
    "phi must not decrease with mu_s. A measured table that decreases somewhere (scatter) "
    "is replaced by its weighted isotonic (pool-adjacent-violators) least-squares fit, "
    "weights n_seeds; each block of equal fitted phi is then merged into one point at the "
    "weighted mean mu_s of the block, so that phi is strictly increasing and the inverse "
    "mu_s(phi) is single-valued")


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
        raise ValueError("the friction angle does not increase with mu_s anywhere in the "
                         "table: no inverse")
    return {"mu_s": np.array(out_mu), "phi_deg": np.array(out_phi), "adjusted": adjusted,
            "rule": MONOTONE_RULE}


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
    return monotone_curve(mu, phi, w)


def mu_for_phi(table, target_phi_deg: float, basis: str = "peak") -> float:
    """mu_s giving the target friction angle (degrees) by monotone (PCHIP) interpolation
    of mu_s against phi on the table (made monotone by MONOTONE_RULE if needed).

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
        message = (f"target phi = {target_phi_deg!r} deg ({basis}) is outside the reachable "
                   f"range [{lo:.3f}, {hi:.3f}] deg of the calibration table (mu_s "
                   f"{curve['mu_s'][0]:g} .. {curve['mu_s'][-1]:g})")
        if math.isfinite(target) and target > hi and target >= ROLLING_RESISTANCE_HINT_DEG - 1.0:
            message += ("; disc assemblies without rolling resistance rarely exceed about "
                        "36-37 deg at any mu_s: the documented option is rolling resistance "
                        "(spec key rolling_resistance, not implemented in the ViscElMat model)")
        elif math.isfinite(target) and target > hi:
            message += ("; extend the table to larger mu_s (if phi has levelled off with "
                        "mu_s, only rolling resistance or a denser preparation raises it)")
        else:
            message += "; extend the table to smaller mu_s"
        raise ValueError(message)
    target = min(max(target, lo), hi)
    return float(PchipInterpolator(curve["phi_deg"], curve["mu_s"])(target))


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


def scene_angle_rows(scenes: Mapping, table, basis: str) -> list[dict]:
    """Friction angle and mu_s of every wall scene: a declared phi gives mu_s by mu_for_phi;
    a declared mu_s gives phi by phi_for_mu, or nan (with the reason) outside the table."""
    rows = []
    for name, scene in scenes.items():
        if scene.get("phi") is not None:
            rows.append({"scene": name, "b_m": scene["b"], "mu_s": mu_for_phi(table, scene["phi"], basis),
                         "phi_deg": float(scene["phi"]), "phi_source": "declared"})
            continue
        try:
            phi, source = phi_for_mu(table, scene["mu_s"], basis), f"calibration ({basis})"
        except ValueError as error:
            phi, source = float("nan"), f"not calibrated: {error}"
        rows.append({"scene": name, "b_m": scene["b"], "mu_s": float(scene["mu_s"]), "phi_deg": phi,
                     "phi_source": source})
    return rows

"""Regression checks of reproduced values against the published ones (config/paper.yaml)."""

from __future__ import annotations

import numpy as np

from narrowbackfill.runs.ensemble import interval_verdict, t_quantile
from narrowbackfill.theory import analytic, classic
from narrowbackfill.theory.methods import get_method

COLUMNS = (
    "check",
    "reproduced",
    "published",
    "deviation",
    "tolerance",
    "strict",
    "passed",
    "source",
    "n",
    "interval_low",
    "interval_high",
    "verdict",
    "claim",
    "scene",
    "stop",
)

#: Interval columns of a check that is not a DEM ensemble (the analytic checks reproduce exact numbers).
NO_INTERVAL = {
    "n": float("nan"),
    "interval_low": float("nan"),
    "interval_high": float("nan"),
    "verdict": "",
    "claim": "",
    "scene": "",
    "stop": "",
}

#: The paper's claims that the DEM ensemble checks test (the claim column of a check).
CLAIMS = {
    "slip_angle": "the slip surface rises at theta = 45 + phi/2 (equation 3)",
    "slip_angle_width": "theta does not depend on the width b (section 3)",
    "method_E_h": "the presented approach gives the DEM's active force E_h",
    "method_h0": "the presented approach gives the DEM's resultant height h0/H",
    "calibration": "the biaxial q/p' is 0.588 at mu_s = 1.5 (equation 2)",
}


def _broadcast(parameters: dict) -> dict:
    return {key: np.asarray(value, dtype=float) for key, value in parameters.items()}


def reproduce(check: dict) -> float:
    """The reproduced value of one check, recomputed from its own parameters."""
    quantity = check["quantity"]
    p = _broadcast(check["parameters"])
    if quantity == "min_width_rankine":
        values = classic.full_wedge_width(p["H"], analytic.slip_angle_deg(p["phi"]))
    elif quantity == "min_width_coulomb":
        values = classic.full_wedge_width(p["H"], classic.coulomb_slip_angle_deg(p["phi"], p["delta"]))
    else:
        args = (p["H"], p["b"], p["gamma"], p["phi"], p["delta"], p.get("q", 0.0))
        result = get_method(check["method"]).solve(*args)
        if quantity == "E_h_over_rankine":
            values = result.E_h / classic.rankine(*args).E_h
        elif quantity in result._fields:
            values = getattr(result, quantity)
        else:
            raise ValueError(f"quantity = {quantity!r} is not a known check quantity")
    values = np.atleast_1d(np.asarray(values, dtype=float))
    reduce = check.get("reduce")
    if reduce == "mean":
        return float(values.mean())
    if reduce == "max_deviation":
        return float(values.flat[np.argmax(np.abs(values - check["published"]))])
    if values.size != 1:
        raise ValueError(f"check {check['name']!r} gives {values.size} values: set reduce")
    return float(values[0])


def run_checks(checks: list[dict]) -> list[dict]:
    rows = []
    for check in checks:
        reproduced = reproduce(check)
        deviation = reproduced - check["published"]
        rows.append(
            {
                "check": check["name"],
                "reproduced": reproduced,
                "published": check["published"],
                "deviation": deviation,
                "tolerance": check["tolerance"],
                "strict": bool(check["strict"]),
                "passed": bool(abs(deviation) <= check["tolerance"]),
                "source": check.get("source", ""),
                **NO_INTERVAL,
            }
        )
    return rows


def failed_strict(rows) -> list[str]:
    """One readable line per strict check that failed."""
    return [
        f"{row['check']}: reproduced {row['reproduced']:.6g}, published {row['published']:.6g}, "
        f"deviation {row['deviation']:+.3g} exceeds +-{row['tolerance']:g}"
        for row in rows
        if row["strict"] and not row["passed"]
    ]


def ensemble_check(
    name: str,
    statistics: dict,
    claim: float,
    tolerance: float,
    source: str,
    tag: str = "",
    scene: str = "",
    stop: str = "",
) -> dict:
    """A reported (not strict) check of a DEM seed ensemble against a claimed value: reproduced is
    the seed mean; it passes when its 95 % interval reaches within the tolerance of the claim (with
    one seed: when the one value does); verdict says whether that interval contains the claim
    itself, excludes it, or cannot tell (one seed)."""
    mean, low, high = statistics["mean"], statistics["low"], statistics["high"]
    if not np.isfinite(mean):
        passed = False
    elif np.isfinite(low) and np.isfinite(high):
        passed = bool(high >= claim - tolerance and low <= claim + tolerance)
    else:
        passed = bool(abs(mean - claim) <= tolerance)
    return {
        "check": name,
        "reproduced": mean,
        "published": claim,
        "deviation": mean - claim,
        "tolerance": tolerance,
        "strict": False,
        "passed": passed,
        "source": source,
        "n": statistics["n"],
        "interval_low": low,
        "interval_high": high,
        "verdict": interval_verdict(low, high, claim) if np.isfinite(mean) else "no value",
        "claim": tag,
        "scene": scene,
        "stop": stop,
    }


def _stats(row, column: str) -> dict:
    return {key: float(row[f"{column}_{key}"]) for key in ("mean", "low", "high")} | {"n": int(row[f"{column}_n"])}


def slip_checks(ensemble, scene_phi: dict, width_scenes, tolerance_deg: float) -> list[dict]:
    """Reported checks of the DEM slip angle against theta = 45 + phi/2 (equation 3), one per scene
    and stop, on the seed ensemble (ensemble.scene_ensemble: theta over the seeds with a surface or
    a band, how many of each); and per stop the slope of theta against b over the scenes of Figure
    5 (the paper: theta does not depend on the width), its interval from the per-scene means and
    standard errors. scene_phi: scene -> the calibrated phi (deg) or None."""
    rows = []
    source = "Section 3, equation 3: theta = 45 + phi/2"
    for row in ensemble.to_dict("records"):
        phi = scene_phi.get(row["scene"])
        if phi is None or not np.isfinite(phi):
            continue
        n, surfaces, bands = int(row["n_seeds"]), int(row["n_surface"]), int(row["n_band"])
        kinds = f"{surfaces} surface(s), {bands} diffuse band(s), {n - surfaces - bands} neither, of {n} seeds"
        name = f"DEM slip angle, {row['scene']} at the {row['stop']} stop (deg; {kinds})"
        rows.append(
            ensemble_check(
                name,
                _stats(row, "theta_deg"),
                45.0 + phi / 2.0,
                tolerance_deg,
                source,
                "slip_angle",
                row["scene"],
                row["stop"],
            )
        )
    for stop in sorted(ensemble["stop"].unique()):
        shown = ensemble[
            (ensemble["stop"] == stop) & ensemble["scene"].isin(list(width_scenes)) & (ensemble["theta_deg_n"] > 0)
        ]
        if len(shown) < 3:
            continue
        slope = _weighted_slope(
            shown["b_m"].to_numpy(float), shown["theta_deg_mean"].to_numpy(float), shown["theta_deg_se"].to_numpy(float)
        )
        span = float(shown["b_m"].max() - shown["b_m"].min())
        name = (
            f"DEM slip angle against the width, {stop} stop: change of theta over b = {shown['b_m'].min():g}-"
            f"{shown['b_m'].max():g} m (deg; slope x width range, {len(shown)} widths)"
        )
        rows.append(
            ensemble_check(
                name,
                {key: value * span if key != "n" else value for key, value in slope.items()},
                0.0,
                tolerance_deg,
                "Section 3: theta is independent of the width",
                "slip_angle_width",
                "",
                stop,
            )
        )
    return rows


def _weighted_slope(x, y, se) -> dict:
    """Least-squares slope of y on x (weights 1 / se^2 where every se is known, else equal), with a
    95 % t interval from the residual scatter (n - 2 degrees of freedom)."""
    from scipy.stats import t

    weights = 1.0 / se**2 if np.all(np.isfinite(se)) and np.all(se > 0) else np.ones_like(x)
    xm, ym = np.average(x, weights=weights), np.average(y, weights=weights)
    sxx = float(np.sum(weights * (x - xm) ** 2))
    slope = float(np.sum(weights * (x - xm) * (y - ym)) / sxx)
    residual = y - ym - slope * (x - xm)
    n = x.size
    scale = float(np.sum(weights * residual**2) / (n - 2)) if n > 2 else float("nan")
    half = float(t.ppf(0.975, n - 2) * np.sqrt(scale / sxx)) if n > 2 else float("nan")
    return {"mean": slope, "low": slope - half, "high": slope + half, "n": n}


def method_checks(
    ensemble, scene_phi: dict, scenes, stop: str, e_h_tolerance: float, h0_tolerance: float
) -> list[dict]:
    """The presented approach against the DEM ensemble, per scene of Figure 5 at one stop: E_h
    (as the ratio DEM / method, claim 1) and h0/H (claim: the method's value), the method at the
    DEM's measured unit weight (seed mean), the calibrated phi and the mobilised wall friction
    (seed mean, at most phi)."""
    from narrowbackfill.theory.analytic import solve

    rows = []
    source = "Sections 5-6: the presented approach close to the DEM (tolerances: config/paper.yaml)"
    for row in ensemble[(ensemble["stop"] == stop) & ensemble["scene"].isin(list(scenes))].to_dict("records"):
        phi = scene_phi.get(row["scene"])
        if phi is None or not np.isfinite(phi):
            continue
        delta = min(float(row["delta_mobilised_deg_mean"]), phi)
        result = solve(row["H_m"], row["b_m"], row["gamma_kN_m3_mean"], phi, delta)
        method_e, method_h0 = float(result.E_h), float(result.h0_over_H)
        ratio = {key: float(row[f"E_relaxed_kN_per_m_{key}"]) / method_e for key in ("mean", "low", "high")}
        ratio["n"] = int(row["E_relaxed_kN_per_m_n"])
        label = f"{row['scene']} at the {stop} stop (phi {phi:.1f}, delta {delta:.1f} deg)"
        rows.append(
            ensemble_check(
                f"DEM E_h / presented approach E_h ({method_e:.1f} kN/m), {label}",
                ratio,
                1.0,
                e_h_tolerance,
                source,
                "method_E_h",
                row["scene"],
                stop,
            )
        )
        rows.append(
            ensemble_check(
                f"DEM h0/H against the presented approach, {label}",
                _stats(row, "h0_over_H_relaxed"),
                method_h0,
                h0_tolerance,
                source,
                "method_h0",
                row["scene"],
                stop,
            )
        )
    return rows


def calibration_check(table, spec: dict) -> dict:
    """The biaxial q/p' (sin of the peak phi, seed mean) at the paper's mu_s against equation 2;
    the check's name gives n and the standard error of the seed mean."""
    row = table[np.isclose(table["mu_s"], spec["mu_s"])]
    reproduced = float(row["sin_phi_peak"].iloc[0]) if len(row) else float("nan")
    seeds = int(row["n_seeds"].iloc[0]) if len(row) else 0
    se = float(row["sin_phi_peak_se"].iloc[0]) if len(row) and "sin_phi_peak_se" in row else float("nan")
    scatter = f"standard error {se:.3f}" if np.isfinite(se) else "no seed scatter"
    deviation = reproduced - spec["published"]
    half = t_quantile(seeds) * se if np.isfinite(se) else float("nan")
    return {
        "check": f"Biaxial q/p' at the peak, mu_s = {spec['mu_s']:g} (mean of {seeds} seeds, {scatter})",
        "reproduced": reproduced,
        "published": spec["published"],
        "deviation": deviation,
        "tolerance": spec["tolerance"],
        "strict": False,
        "passed": bool(abs(deviation) <= spec["tolerance"]),
        "source": spec["source"],
        "n": seeds,
        "interval_low": reproduced - half,
        "interval_high": reproduced + half,
        "verdict": interval_verdict(reproduced - half, reproduced + half, spec["published"]),
        "claim": "calibration",
        "scene": "",
        "stop": "",
    }

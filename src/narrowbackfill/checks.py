"""Regression checks of reproduced values against the published ones (config/paper.yaml)."""

from __future__ import annotations

import numpy as np

from . import classic
from .methods import get_method

COLUMNS = ("check", "reproduced", "published", "deviation", "tolerance", "strict", "passed", "source")


def _broadcast(parameters: dict) -> dict:
    return {key: np.asarray(value, dtype=float) for key, value in parameters.items()}


def reproduce(check: dict) -> float:
    """The reproduced value of one check, recomputed from its own parameters."""
    quantity = check["quantity"]
    p = _broadcast(check["parameters"])
    if quantity == "min_width_rankine":
        values = classic.full_wedge_width(p["H"], 45.0 + p["phi"] / 2.0)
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
        rows.append({
            "check": check["name"], "reproduced": reproduced, "published": check["published"],
            "deviation": deviation, "tolerance": check["tolerance"], "strict": bool(check["strict"]),
            "passed": bool(abs(deviation) <= check["tolerance"]), "source": check.get("source", ""),
        })
    return rows


def failed_strict(rows) -> list[str]:
    """One readable line per strict check that failed."""
    return [f"{row['check']}: reproduced {row['reproduced']:.6g}, published {row['published']:.6g}, "
            f"deviation {row['deviation']:+.3g} exceeds +-{row['tolerance']:g}"
            for row in rows if row["strict"] and not row["passed"]]


def slip_checks(slips: dict, scene_phi: dict, width_scenes, tolerance_deg: float = 3.0) -> list[dict]:
    """Reported (not strict) checks of the DEM slip surfaces against theta = 45 + phi/2.

    slips maps (scene, stop) to a slip.json dict; scene_phi maps a scene to its declared phi
    (deg) or None. A run without a clear surface is reported as such, with no number, unless
    its field shows a diffuse band: then the band's centre line is reported, named as a band.
    """
    rows = []
    for (scene, stop), slip in slips.items():
        phi = scene_phi.get(scene)
        if phi is None:
            continue
        name = f"DEM slip angle, {scene} at the {stop} stop (deg)"
        published = 45.0 + phi / 2.0
        source = "Section 3, equation 3: theta = 45 + phi/2"
        if slip["found"]:
            deviation = slip["theta_deg"] - published
            rows.append({"check": name, "reproduced": slip["theta_deg"], "published": published,
                         "deviation": deviation, "tolerance": tolerance_deg, "strict": False,
                         "passed": bool(abs(deviation) <= tolerance_deg), "source": source})
        elif slip.get("diffuse_band"):
            band = slip["diffuse_band"]
            deviation = band["theta_deg"] - published
            rows.append({"check": name + f": diffuse band {band['band_width_m']:.2f} m wide, not a surface "
                                         f"(contrast {band['contrast']:.2f})",
                         "reproduced": band["theta_deg"], "published": published, "deviation": deviation,
                         "tolerance": tolerance_deg, "strict": False, "passed": bool(abs(deviation) <= tolerance_deg),
                         "source": source})
        else:
            rows.append({"check": name + f": no clear surface ({slip['reason']})", "reproduced": float("nan"),
                         "published": published, "deviation": float("nan"), "tolerance": tolerance_deg,
                         "strict": False, "passed": False, "source": source})
    for stop in sorted({stop for _, stop in slips}):
        thetas = [slips[(scene, stop)]["theta_deg"] for scene in width_scenes
                  if (scene, stop) in slips and slips[(scene, stop)]["found"]]
        if len(thetas) >= 2:
            spread = float(np.max(thetas) - np.min(thetas))
            rows.append({"check": f"DEM slip angle spread over the widths of Figure 5, {stop} stop (deg)",
                         "reproduced": spread, "published": 0.0, "deviation": spread,
                         "tolerance": tolerance_deg, "strict": False, "passed": bool(spread <= tolerance_deg),
                         "source": "Section 3: theta is independent of the width"})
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
    return {"check": f"Biaxial q/p' at the peak, mu_s = {spec['mu_s']:g} (mean of {seeds} seeds, {scatter})",
            "reproduced": reproduced, "published": spec["published"], "deviation": deviation,
            "tolerance": spec["tolerance"], "strict": False, "passed": bool(abs(deviation) <= spec["tolerance"]),
            "source": spec["source"]}

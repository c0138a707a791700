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

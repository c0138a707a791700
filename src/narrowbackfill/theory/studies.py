"""Tables of the analytical stage: profiles, sweeps, h0/H curves and Table 2 (pandas, long format).

Units in the column names: z_m (m), sigma_x_kPa (kPa), E_h_kN_per_m (kN/m), M_kNm_per_m
(kN m/m), h0_m (m); angles in degrees.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from narrowbackfill.theory.methods import METHODS, get_method

PARAMETER_NAMES = ("H", "b", "gamma", "phi", "delta", "q")
# The config names the width sweep "width"; the solvers call it b.
SWEEP_PARAMETER = {"width": "b", "phi": "phi", "delta": "delta"}


def _arguments(parameters: dict) -> tuple:
    return tuple(parameters.get(name, 0.0) for name in PARAMETER_NAMES)


def resultant_rows(parameters: dict, methods=tuple(METHODS)) -> pd.DataFrame:
    """One row per method: K, theta_deg, b0, h_m, E_h_kN_per_m, M_kNm_per_m, h0_m, h0_over_H."""
    rows = []
    for name in methods:
        result = get_method(name).solve(*_arguments(parameters))
        rows.append(
            {
                "method": name,
                "label": METHODS[name].label,
                "K": float(result.K),
                "theta_deg": float(result.theta_deg),
                "b0": float(result.b0),
                "h_m": float(result.h),
                "E_h_kN_per_m": float(result.E_h),
                "M_kNm_per_m": float(result.M),
                "h0_m": float(result.h0),
                "h0_over_H": float(result.h0_over_H),
            }
        )
    return pd.DataFrame(rows)


def profile_rows(parameters: dict, points: int, methods=tuple(METHODS)) -> pd.DataFrame:
    """sigma_x(z) on the wall for each method: columns method, label, z_m, sigma_x_kPa."""
    z = np.linspace(0.0, parameters["H"], points)
    frames = [
        pd.DataFrame(
            {
                "method": name,
                "label": METHODS[name].label,
                "z_m": z,
                "sigma_x_kPa": get_method(name).lateral_stress(z, *_arguments(parameters)),
            }
        )
        for name in methods
    ]
    return pd.concat(frames, ignore_index=True)


def sweep_rows(study: dict, sweep: str, values, points: int) -> pd.DataFrame:
    """Profiles of the paper's method while one parameter takes each of values:
    columns parameter, value, z_m, sigma_x_kPa, E_h_kN_per_m, h0_over_H."""
    parameter = SWEEP_PARAMETER[sweep]
    frames = []
    for value in values:
        case = {**study, parameter: float(value)}
        profile = profile_rows(case, points, methods=("paper",))
        result = get_method("paper").solve(*_arguments(case))
        frames.append(
            profile.assign(
                parameter=parameter,
                value=float(value),
                E_h_kN_per_m=float(result.E_h),
                h0_over_H=float(result.h0_over_H),
            )[["parameter", "value", "z_m", "sigma_x_kPa", "E_h_kN_per_m", "h0_over_H"]]
        )
    return pd.concat(frames, ignore_index=True)


def location_rows(study: dict, parameter: str, start: float, stop: float, points: int) -> pd.DataFrame:
    """h0/H of the paper's method (one vectorised call) and of Coulomb as parameter varies."""
    values = np.linspace(start, stop, points)
    case = {**study, parameter: values}
    paper = get_method("paper").solve(*_arguments(case))
    coulomb = get_method("coulomb").solve(*_arguments(case))
    return pd.DataFrame(
        {
            "parameter": parameter,
            "value": values,
            "h0_over_H": np.broadcast_to(paper.h0_over_H, values.shape),
            "E_h_kN_per_m": np.broadcast_to(paper.E_h, values.shape),
            "coulomb_h0_over_H": np.broadcast_to(coulomb.h0_over_H, values.shape),
        }
    )


def table2_rows(study: dict, widths, methods=("paper", "coulomb", "rankine")) -> pd.DataFrame:
    """Table 2: h0/H and E_h against the width b: columns b_m, method, h0_over_H, E_h_kN_per_m."""
    widths = np.asarray(widths, dtype=float)
    frames = []
    for name in methods:
        result = get_method(name).solve(*_arguments({**study, "b": widths}))
        frames.append(
            pd.DataFrame(
                {
                    "b_m": widths,
                    "method": name,
                    "h0_over_H": np.broadcast_to(result.h0_over_H, widths.shape),
                    "E_h_kN_per_m": np.broadcast_to(result.E_h, widths.shape),
                }
            )
        )
    return pd.concat(frames, ignore_index=True)

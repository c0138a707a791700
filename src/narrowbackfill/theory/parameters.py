"""Validation of the physical parameters shared by every earth-pressure method.

Units at the interface: H and b in m, gamma in kN/m3, q in kPa, phi and delta in degrees.
"""

from __future__ import annotations

import numpy as np

# name: (lower, upper, lower_open, upper_open, unit). A wall friction's upper bound (None) is phi:
# beyond it equation 5 has no real root (the Mohr circle cannot reach the wall's obliquity).
RANGES = {
    "H": (0.0, np.inf, True, True, "m"),
    "b": (0.0, np.inf, True, False, "m"),
    "gamma": (0.0, np.inf, True, True, "kN/m3"),
    "phi": (0.0, 90.0, True, True, "deg"),
    "delta": (0.0, None, False, False, "deg"),
    "delta_stable": (0.0, None, False, False, "deg"),
    "q": (0.0, np.inf, False, True, "kPa"),
}


def describe_range(name: str) -> str:
    """Human-readable allowed range of a parameter, e.g. '(0, 90) deg'."""
    lower, upper, lower_open, upper_open, unit = RANGES[name]
    upper_text = "phi" if upper is None else ("inf" if np.isinf(upper) else f"{upper:g}")
    return f"{'(' if lower_open else '['}{lower:g}, {upper_text}{')' if upper_open else ']'} {unit}"


def check_range(name: str, values, phi=None) -> np.ndarray:
    """Return values as a float array, or raise ValueError naming the parameter, its
    first offending value and the allowed range. phi (deg) bounds delta from above."""
    array = np.asarray(values, dtype=float)
    lower, upper, lower_open, upper_open, _ = RANGES[name]
    if upper is None:
        upper = np.asarray(phi, dtype=float)
    bad = np.isnan(array) | ((array <= lower) if lower_open else (array < lower))
    bad = bad | ((array >= upper) if upper_open else (array > upper))
    if np.any(bad):
        first = np.asarray(array[bad] if array.ndim else array).flat[0]
        count = int(np.count_nonzero(bad))
        where = f" ({count} of {bad.size} values)" if bad.size > 1 else ""
        context = ""
        if phi is not None:
            context = f" with phi = {np.broadcast_to(phi, bad.shape)[bad].flat[0]:g}"
        raise ValueError(f"{name} = {first:g} is outside the allowed range {describe_range(name)}{context}{where}")
    return array


def check_parameters(H, b, gamma, phi, delta, q=0.0):
    """Validate and broadcast the six parameters; returns float arrays (H, b, gamma, phi, delta, q)."""
    H, b, gamma, phi, q = (
        check_range(name, value) for name, value in (("H", H), ("b", b), ("gamma", gamma), ("phi", phi), ("q", q))
    )
    delta = check_range("delta", delta, phi=phi)
    return np.broadcast_arrays(H, b, gamma, phi, delta, q)

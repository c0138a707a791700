"""Exponential helper functions that stay accurate where textbook forms cancel.

phi_k(-x) = sum_n (-x)^n / (n + k)!  for x >= 0 (the "phi functions" of exponential
integrators): phi_1(-x) = (1 - e^-x)/x, phi_2(-x) = (e^-x - 1 + x)/x^2,
phi_3(-x) = (1/2 - phi_2(-x))/x. The closed forms lose every digit as x -> 0 (a wall
friction delta -> 0 gives x -> 0), so small arguments use the Taylor series.
"""

from __future__ import annotations

from math import factorial

import numpy as np

_SERIES_LIMIT = 1.0
# 1/(20 + k)! < 1e-18: twenty terms reach machine precision for x < 1.
_SERIES_TERMS = 20


def _series(x: np.ndarray, k: int) -> np.ndarray:
    total = np.full_like(x, 1.0 / factorial(_SERIES_TERMS - 1 + k))
    for n in range(_SERIES_TERMS - 2, -1, -1):
        total = total * (-x) + 1.0 / factorial(n + k)
    return total


def phi_functions(x) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(phi_1(-x), phi_2(-x), phi_3(-x)) for x >= 0 (x may be +inf), elementwise."""
    x = np.asarray(x, dtype=float)
    small = x < _SERIES_LIMIT
    phi1 = np.empty_like(x)
    phi2 = np.empty_like(x)
    phi3 = np.empty_like(x)
    xs = x[small]
    phi1[small], phi2[small], phi3[small] = _series(xs, 1), _series(xs, 2), _series(xs, 3)
    xl = x[~small]
    p1 = -np.expm1(-xl) / xl
    p2 = (1.0 - p1) / xl
    phi1[~small], phi2[~small], phi3[~small] = p1, p2, (0.5 - p2) / xl
    return phi1, phi2, phi3


def one_minus_power_over_exponent(r, c) -> np.ndarray:
    """(1 - r^c)/c for r in [0, 1] and c >= 0, finite and accurate as c -> 0 (limit -ln r).

    Written as l * phi_1(-c l) with l = -ln r; at r = 0 the value is 1/c (inf for c = 0).
    """
    r, c = np.broadcast_arrays(np.asarray(r, dtype=float), np.asarray(c, dtype=float))
    with np.errstate(divide="ignore", invalid="ignore"):
        log_inverse = -np.log(r)
        phi1, _, _ = phi_functions(np.where(r > 0, c * log_inverse, 0.0))
        value = log_inverse * phi1
        return np.where(r > 0, value, 1.0 / c)

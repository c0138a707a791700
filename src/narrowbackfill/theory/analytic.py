"""The thin-layer limit-equilibrium method of Yang & Deng (2019), section 4, equations 4-17.

A trapezoid block slides on a plane rising from the heel at theta = 45 + phi/2. Above
the point where that plane meets the stable wall (depth h = H - b tan(theta)) a horizontal
layer spans the full width b and carries Janssen arching on both walls (equations 7-10);
below it the layer shortens to (H - z)/tan(theta) and equilibrium with the slip plane gives
d(sigma_z)/dz = gamma + b0 sigma_z / (H - z) (equations 11-14). sigma_x = K sigma_z
throughout, with K of equation 5. E_h and its moment about the heel integrate in closed
form over both parts (equations 15-17). A uniform surcharge q on the fill (sigma_z(0) = q)
extends the paper.

The paper puts one wall friction delta on both walls (2 tan delta in equations 4, 7 and 8). The
two-wall form (solve_two_walls, lateral_stress_two_walls) gives each wall its own: the upper
rectangle's layer rubs on the retaining wall (delta) and on the stable wall (delta_stable), so
its equilibrium carries K (tan delta + tan delta_stable) sigma_z / b; the wedge's layers end on
the slip plane and touch the retaining wall only, and K is the retaining wall's (equation 5), so
the wedge keeps delta. At delta_stable = delta it is the paper's method exactly.

Units: H, b, z, h, h0 in m; gamma in kN/m3; q, stresses in kPa; E_h in kN/m; M in kN m/m;
angles in degrees at the interface, radians inside. Every function broadcasts numpy arrays.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from narrowbackfill.theory._special import one_minus_power_over_exponent, phi_functions
from narrowbackfill.theory.parameters import check_parameters, check_range


class EarthPressure(NamedTuple):
    """Resultant of the lateral earth pressure on the retaining wall (arrays broadcast)."""

    K: np.ndarray  # lateral pressure coefficient sigma_x / sigma_z (-)
    theta_deg: np.ndarray  # inclination of the slip plane from the horizontal (deg)
    b0: np.ndarray  # coefficient of equation 13 (-)
    h: np.ndarray  # depth of the upper, full-width rectangle (m)
    E_h: np.ndarray  # horizontal resultant (kN/m)
    M: np.ndarray  # its moment about the heel (kN m/m)
    h0: np.ndarray  # height of the resultant above the heel (m)
    h0_over_H: np.ndarray  # the same, normalised (-)


def lateral_coefficient(phi_deg, delta_deg) -> np.ndarray:
    """K of equation 5 (active, at a wall of friction delta), in a form without cancellation.

    Equation 5 is rationalised into K = cos^2 phi / (1 + sin^2 phi + 2 w) with
    w = cos phi sqrt(tan^2 phi - tan^2 delta): at delta = phi the root is exactly zero, and
    at delta = 0 K equals the Rankine coefficient (1 - sin phi)/(1 + sin phi).
    """
    phi = np.radians(phi_deg)
    tan_phi, tan_delta = np.tan(phi), np.tan(np.radians(delta_deg))
    root = np.cos(phi) * np.sqrt(np.maximum((tan_phi - tan_delta) * (tan_phi + tan_delta), 0.0))
    return np.cos(phi) ** 2 / (1.0 + np.sin(phi) ** 2 + 2.0 * root)


def slip_angle_deg(phi_deg) -> np.ndarray:
    """Inclination of the slip plane from the horizontal, theta = 45 + phi/2 (equation 3), deg."""
    return 45.0 + 0.5 * np.asarray(phi_deg, dtype=float)


def wedge_coefficient(phi_deg, delta_deg) -> np.ndarray:
    """b0 of equation 13, b0 = 1 - K [tan d tan t + (tan t + tan p tan^2 t)/(tan t - tan p)].

    With theta = 45 + phi/2 the bracket's second term is tan^2 theta, and 1 - K tan^2 theta
    simplifies so that b0 = -K tan(delta) [tan(theta) + 2 tan(delta) / (w + sin(phi))]
    (w as in lateral_coefficient): b0 <= 0 everywhere, exactly 0 at delta = 0.
    """
    phi = np.radians(phi_deg)
    tan_phi, tan_delta = np.tan(phi), np.tan(np.radians(delta_deg))
    root = np.cos(phi) * np.sqrt(np.maximum((tan_phi - tan_delta) * (tan_phi + tan_delta), 0.0))
    tan_theta = np.tan(np.radians(slip_angle_deg(phi_deg)))
    K = lateral_coefficient(phi_deg, delta_deg)
    return -K * tan_delta * (tan_theta + 2.0 * tan_delta / (root + np.sin(phi)))


def arching_decay(K, delta_deg, b, delta_stable_deg=None) -> np.ndarray:
    """Rate K (tan(delta) + tan(delta_stable)) / b (1/m) at which arching between two walls b apart
    relieves sigma_z; 2 K tan(delta) / b when both walls mobilise delta (delta_stable None)."""
    tan_delta = np.tan(np.radians(delta_deg))
    tan_stable = tan_delta if delta_stable_deg is None else np.tan(np.radians(delta_stable_deg))
    return K * (tan_delta + tan_stable) / b


def arching_vertical_stress(z, gamma, q, decay) -> np.ndarray:
    """sigma_z = gamma z phi_1(-decay z) + q exp(-decay z) (kPa): equation 9 with a surcharge."""
    phi1, _, _ = phi_functions(decay * z)
    return gamma * z * phi1 + q * np.exp(-decay * z)


def arching_integrals(h, gamma, q, decay) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The arching sigma_z at z = h (kPa) and, in closed form, its integrals over 0 <= z <= h:
    of sigma_z (kN/m per unit K) and of sigma_z (h - z), the moment about z = h (kN m/m per
    unit K). One evaluation of the phi functions serves all three."""
    phi1, phi2, phi3 = phi_functions(decay * h)
    return (
        gamma * h * phi1 + q * np.exp(-decay * h),
        gamma * h**2 * phi2 + q * h * phi1,
        gamma * h**3 * phi3 + q * h**2 * phi2,
    )


class _State(NamedTuple):
    K: np.ndarray
    theta_deg: np.ndarray
    b0: np.ndarray
    h: np.ndarray  # depth of the upper rectangle (m)
    wedge_height: np.ndarray  # H - h = min(b tan theta, H) (m)
    decay: np.ndarray  # arching rate K (tan(delta) + tan(delta_stable)) / b (1/m)
    sigma_z_h: np.ndarray  # vertical stress at z = h (kPa)
    upper_integral: np.ndarray  # integral of sigma_z over the upper rectangle (kN/m)
    upper_moment_about_h: np.ndarray  # its moment about z = h (kN m/m)


def _state(H, b, gamma, phi, delta, q, delta_stable=None) -> _State:
    K = lateral_coefficient(phi, delta)
    theta_deg = slip_angle_deg(phi)
    b0 = wedge_coefficient(phi, delta)
    wedge_height = np.minimum(b * np.tan(np.radians(theta_deg)), H)
    h = H - wedge_height
    decay = arching_decay(K, delta, b, delta_stable)
    sigma_z_h, integral, moment = arching_integrals(h, gamma, q, decay)
    return _State(K, theta_deg, b0, h, wedge_height, decay, sigma_z_h, integral, moment)


def solve(H, b, gamma, phi, delta, q=0.0) -> EarthPressure:
    """K, theta, b0, h, E_h, M, h0 and h0/H of the paper's method (equations 5, 13-17).

    Upper rectangle (x = decay h): integral of sigma_z = gamma h^2 phi_2(-x) + q h phi_1(-x).
    Wedge (p = -b0, wedge height u_h): integral = u_h (sigma_z(h) + gamma u_h / 2) / (1 + p),
    first moment about the heel = u_h^2 (sigma_z(h) + gamma u_h / 3) / (2 + p); no division
    by b0 + 1, which vanishes inside the valid domain.
    """
    H, b, gamma, phi, delta, q = check_parameters(H, b, gamma, phi, delta, q)
    return _resultant(H, gamma, _state(H, b, gamma, phi, delta, q))


def solve_two_walls(H, b, gamma, phi, delta, delta_stable, q=0.0) -> EarthPressure:
    """The method with each wall's own friction: delta on the retaining wall, delta_stable
    (deg, 0 <= delta_stable <= phi) on the stable wall; solve() is its case delta_stable = delta."""
    H, b, gamma, phi, delta, q, delta_stable = _check_two_walls(H, b, gamma, phi, delta, q, delta_stable)
    return _resultant(H, gamma, _state(H, b, gamma, phi, delta, q, delta_stable))


def _check_two_walls(H, b, gamma, phi, delta, q, delta_stable):
    H, b, gamma, phi, delta, q = check_parameters(H, b, gamma, phi, delta, q)
    delta_stable = check_range("delta_stable", delta_stable, phi=phi)
    return (*np.broadcast_arrays(H, b, gamma, phi, delta, q, delta_stable),)


def _resultant(H, gamma, s: _State) -> EarthPressure:
    upper_force = s.K * s.upper_integral
    upper_moment = s.wedge_height * upper_force + s.K * s.upper_moment_about_h
    p = -s.b0
    u = s.wedge_height
    wedge_force = s.K * u * (s.sigma_z_h + 0.5 * gamma * u) / (1.0 + p)
    wedge_moment = s.K * u**2 * (s.sigma_z_h + gamma * u / 3.0) / (2.0 + p)
    E_h = upper_force + wedge_force
    M = upper_moment + wedge_moment
    h0 = M / E_h
    return EarthPressure(s.K, s.theta_deg, s.b0, s.h, E_h, M, h0, h0 / H)


def vertical_stress(z, H, b, gamma, phi, delta, q=0.0) -> np.ndarray:
    """sigma_z(z) in kPa at depth z (m, 0 <= z <= H) below the top of the fill.

    Upper part: sigma_z = gamma z phi_1(-decay z) + q exp(-decay z) (equation 9 with q).
    Wedge, r = (H - z)/u_h: sigma_z = sigma_z(h) r^p + gamma u_h r^min(p,1) (1 - r^|1-p|)/|1-p|,
    the solution of equation 13 in a form that stays finite as b0 + 1 -> 0. For delta > 0
    it vanishes at the heel like r^p.
    """
    H, b, gamma, phi, delta, q = check_parameters(H, b, gamma, phi, delta, q)
    return _vertical_stress(z, H, gamma, q, _state(H, b, gamma, phi, delta, q))


def _vertical_stress(z, H, gamma, q, s: _State) -> np.ndarray:
    z = np.asarray(z, dtype=float)
    if np.any((z < 0) | (z > H) | np.isnan(z)):
        raise ValueError("z must lie on the wall, 0 <= z <= H (m)")
    upper = arching_vertical_stress(np.minimum(z, s.h), gamma, q, s.decay)
    p = -s.b0
    with np.errstate(divide="ignore", invalid="ignore"):
        r = np.clip((H - z) / s.wedge_height, 0.0, 1.0)
    wedge = s.sigma_z_h * r**p + gamma * s.wedge_height * r ** np.minimum(p, 1.0) * np.where(
        r > 0, one_minus_power_over_exponent(r, np.abs(1.0 - p)), 0.0
    )
    # At the heel r^min(p,1) * (1/|1-p|) is 0 for p > 0 and 1 for p = 0 (Rankine: gamma u_h).
    wedge = np.where((r == 0) & (p == 0), s.sigma_z_h + gamma * s.wedge_height, wedge)
    return np.where(z <= s.h, upper, wedge)


def lateral_stress(z, H, b, gamma, phi, delta, q=0.0) -> np.ndarray:
    """sigma_x(z) = K sigma_z(z) in kPa on the retaining wall (equations 10 and 14)."""
    return lateral_coefficient(phi, delta) * vertical_stress(z, H, b, gamma, phi, delta, q)


def lateral_stress_two_walls(z, H, b, gamma, phi, delta, delta_stable, q=0.0) -> np.ndarray:
    """sigma_x(z) in kPa on the retaining wall of the two-wall method (solve_two_walls)."""
    H, b, gamma, phi, delta, q, delta_stable = _check_two_walls(H, b, gamma, phi, delta, q, delta_stable)
    s = _state(H, b, gamma, phi, delta, q, delta_stable)
    return s.K * _vertical_stress(z, H, gamma, q, s)

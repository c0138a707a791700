"""Classic earth-pressure theories with the interface of narrowbackfill.theory.analytic.

Each method has a solver returning an EarthPressure and a lateral_stress(z, ...) profile,
with the same arguments (H, b, gamma, phi, delta, q) even where a theory ignores some of
them: Rankine ignores b and delta, Coulomb ignores b. Units as in narrowbackfill.theory.analytic.
Fields a theory does not define (b0, and theta for arching) are NaN.
"""

from __future__ import annotations

import numpy as np

from narrowbackfill.theory import analytic
from narrowbackfill.theory.analytic import EarthPressure
from narrowbackfill.theory.parameters import check_parameters


def _linear_pressure(coefficient, theta_deg, H, gamma, q) -> EarthPressure:
    """Resultant of sigma_x = coefficient (gamma z + q) over 0 <= z <= H."""
    E_h = coefficient * (0.5 * gamma * H**2 + q * H)
    M = coefficient * (gamma * H**3 / 6.0 + 0.5 * q * H**2)
    h0 = M / E_h
    nan = np.full_like(E_h, np.nan)
    return EarthPressure(coefficient, theta_deg, nan, np.zeros_like(E_h), E_h, M, h0, h0 / H)


def rankine_coefficient(phi_deg) -> np.ndarray:
    """Ka = (1 - sin phi)/(1 + sin phi) = tan^2(45 - phi/2)."""
    sin_phi = np.sin(np.radians(phi_deg))
    return (1.0 - sin_phi) / (1.0 + sin_phi)


def rankine(H, b, gamma, phi, delta, q=0.0) -> EarthPressure:
    """Rankine active pressure on a smooth vertical wall, horizontal fill; theta = 45 + phi/2."""
    H, b, gamma, phi, delta, q = check_parameters(H, b, gamma, phi, delta, q)
    return _linear_pressure(rankine_coefficient(phi), analytic.slip_angle_deg(phi), H, gamma, q)


def rankine_lateral_stress(z, H, b, gamma, phi, delta, q=0.0) -> np.ndarray:
    H, b, gamma, phi, delta, q = check_parameters(H, b, gamma, phi, delta, q)
    return rankine_coefficient(phi) * (gamma * np.asarray(z, dtype=float) + q)


def coulomb_coefficient(phi_deg, delta_deg) -> np.ndarray:
    """Horizontal component Ka cos(delta) of Coulomb's coefficient, vertical wall, level fill."""
    phi, delta = np.radians(phi_deg), np.radians(delta_deg)
    root = np.sqrt(np.sin(phi + delta) * np.sin(phi) / np.cos(delta))
    return np.cos(phi) ** 2 / (1.0 + root) ** 2


def coulomb_slip_angle_deg(phi_deg, delta_deg) -> np.ndarray:
    """Inclination from the horizontal of Coulomb's critical plane (vertical wall, level fill).

    The stationary point of the wedge force P(rho) = W sin(rho - phi)/cos(rho - phi - delta):
    tan(rho - phi) = (-tan phi + sqrt(tan phi (tan phi + cot phi)(1 + tan delta cot phi)))
                     / (1 + tan delta (tan phi + cot phi)).
    """
    phi = np.radians(phi_deg)
    tan_phi, cot_phi, tan_delta = np.tan(phi), 1.0 / np.tan(phi), np.tan(np.radians(delta_deg))
    numerator = -tan_phi + np.sqrt(tan_phi * (tan_phi + cot_phi) * (1.0 + tan_delta * cot_phi))
    return np.degrees(phi + np.arctan(numerator / (1.0 + tan_delta * (tan_phi + cot_phi))))


def full_wedge_width(H, theta_deg) -> np.ndarray:
    """Smallest backfill width (m) in which a plane from the heel at theta reaches the surface."""
    return np.asarray(H, dtype=float) / np.tan(np.radians(theta_deg))


def coulomb(H, b, gamma, phi, delta, q=0.0) -> EarthPressure:
    """Coulomb active thrust (horizontal component) on a rough vertical wall, level fill."""
    H, b, gamma, phi, delta, q = check_parameters(H, b, gamma, phi, delta, q)
    return _linear_pressure(coulomb_coefficient(phi, delta), coulomb_slip_angle_deg(phi, delta), H, gamma, q)


def coulomb_lateral_stress(z, H, b, gamma, phi, delta, q=0.0) -> np.ndarray:
    H, b, gamma, phi, delta, q = check_parameters(H, b, gamma, phi, delta, q)
    return coulomb_coefficient(phi, delta) * (gamma * np.asarray(z, dtype=float) + q)


def arching(H, b, gamma, phi, delta, q=0.0) -> EarthPressure:
    """Janssen / Spangler-Handy arching between two walls (equation 6, K of equation 5),
    over the whole wall height: the paper's upper rectangle extended to the heel."""
    H, b, gamma, phi, delta, q = check_parameters(H, b, gamma, phi, delta, q)
    K = analytic.lateral_coefficient(phi, delta)
    _, force, moment = analytic.arching_integrals(H, gamma, q, analytic.arching_decay(K, delta, b))
    E_h, M = K * force, K * moment
    h0 = M / E_h
    nan = np.full_like(E_h, np.nan)
    return EarthPressure(K, nan, nan, H, E_h, M, h0, h0 / H)


def arching_lateral_stress(z, H, b, gamma, phi, delta, q=0.0) -> np.ndarray:
    """sigma_x = K [gamma z phi_1(-decay z) + q exp(-decay z)], equation 6 with a surcharge."""
    H, b, gamma, phi, delta, q = check_parameters(H, b, gamma, phi, delta, q)
    K = analytic.lateral_coefficient(phi, delta)
    return K * analytic.arching_vertical_stress(
        np.asarray(z, dtype=float), gamma, q, analytic.arching_decay(K, delta, b)
    )


def full_width(H, b, gamma, phi, delta, q=0.0) -> EarthPressure:
    """The paper's method as b -> infinity: the wedge alone (the b argument is ignored)."""
    return analytic.solve(H, np.inf, gamma, phi, delta, q)


def full_width_lateral_stress(z, H, b, gamma, phi, delta, q=0.0) -> np.ndarray:
    return analytic.lateral_stress(z, H, np.inf, gamma, phi, delta, q)

"""The geometry and the forces of Figures 7 and 8, computed for an actual case.

Figure 7: a horizontal layer between two rigid walls b apart (Janssen arching, equation 4)
and the Mohr circle of the soil beside the retaining wall, whose wall point
(sigma_x, sigma_x tan delta) gives K of equation 5. Figure 8: the trapezoid block ABCD
above the slip plane, split at E into the rectangle AECD and the triangle EBD, and a thin
layer of the triangle with the stresses its equilibrium (equations 11-13) carries.

Coordinates: x (m) from the retaining wall towards the stable wall, z (m) depth below the
top of the fill. Stresses in kPa; angles in degrees at the interface, radians inside.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from narrowbackfill.theory import analytic
from narrowbackfill.theory.parameters import check_parameters


class MohrCircle(NamedTuple):
    """Mohr circle (kPa) of the active soil beside a wall of friction delta."""

    centre: float  # mean stress p
    radius: float  # p sin(phi): the circle touches the failure line tau = sigma tan(phi)
    sigma_x: float  # normal stress on the wall (vertical plane)
    sigma_z: float  # normal stress on the horizontal plane
    tau: float  # shear stress on both planes, sigma_x tan(delta) on the wall
    K: float  # sigma_x / sigma_z


class LayerStresses(NamedTuple):
    """Stresses (kPa) on a thin horizontal layer at depth z of the paper's method."""

    part: str  # "rectangle" (full width, arching on both walls) or "triangle" (above the slip plane)
    z: float  # depth (m)
    width: float  # length of the layer (m): b, or (H - z) / tan(theta)
    sigma_z: float  # vertical stress on its top
    dsigma_z_dz: float  # kPa/m, from equation 8 or 13
    sigma_x: float  # normal stress on the retaining wall
    tau_wall: float  # shear stress on the walls, sigma_x tan(delta), upwards on the soil
    sigma_n: float  # normal stress on the slip plane, R of equation 11 (nan in the rectangle)
    tau_slip: float  # shear stress on the slip plane, T = R tan(phi) (nan in the rectangle)


def trapezoid_vertices(H, b, phi_deg) -> dict[str, tuple[float, float]]:
    """(x, z) in m of the block's corners: A top and B heel of the retaining wall, C top of the
    stable wall, D where the slip plane from B at theta = 45 + phi/2 meets the stable wall (or
    the fill surface when the wedge is fully developed) and E on the retaining wall level with D."""
    tan_theta = np.tan(np.radians(analytic.slip_angle_deg(phi_deg)))
    reach = min(float(b), float(H) / tan_theta)
    h = float(H) - reach * tan_theta
    return {
        "A": (0.0, 0.0),
        "B": (0.0, float(H)),
        "C": (reach, 0.0),
        "D": (reach, max(h, 0.0)),
        "E": (0.0, max(h, 0.0)),
    }


def wall_mohr_circle(phi_deg, delta_deg, sigma_z_kPa) -> MohrCircle:
    """The limit Mohr circle through the wall point (sigma_x, sigma_x tan delta) and the
    horizontal-plane point (sigma_z, -tau), which are diametrically opposite.

    With p the centre and s = sin(phi), sigma_x = p (1 - s cos w), tau = p s sin(w), and
    tan(delta) = tau / sigma_x gives sin(w + delta) = sin(delta) / s; the active branch is
    w = asin(sin(delta) / s) - delta (w = 0, Rankine, at delta = 0).
    """
    phi, delta = np.radians(phi_deg), np.radians(delta_deg)
    s = np.sin(phi)
    if not 0.0 <= delta <= phi:
        raise ValueError(f"delta = {delta_deg} deg must lie in [0, phi = {phi_deg}] deg")
    omega = np.arcsin(np.sin(delta) / s) - delta
    centre = sigma_z_kPa / (1.0 + s * np.cos(omega))
    radius = centre * s
    sigma_x = centre * (1.0 - s * np.cos(omega))
    return MohrCircle(
        float(centre),
        float(radius),
        float(sigma_x),
        float(sigma_z_kPa),
        float(radius * np.sin(omega)),
        float(sigma_x / sigma_z_kPa),
    )


def slip_plane_stresses(sigma_x_kPa, phi_deg, theta_deg) -> tuple[np.ndarray, np.ndarray]:
    """(R, T) on the slip plane beside a triangle layer: horizontal equilibrium (equation 11),
    sigma_x - R + T / tan(theta) = 0, with the limit T = R tan(phi)."""
    tan_phi, tan_theta = np.tan(np.radians(phi_deg)), np.tan(np.radians(theta_deg))
    normal = np.asarray(sigma_x_kPa, dtype=float) * tan_theta / (tan_theta - tan_phi)
    return normal, normal * tan_phi


def layer_stresses(z, H, b, gamma, phi, delta, q=0.0) -> LayerStresses:
    """The stresses on the layer at depth z (m) of the case, from the method's solution."""
    H, b, gamma, phi, delta, q = (float(value) for value in check_parameters(H, b, gamma, phi, delta, q))
    solution = analytic.solve(H, b, gamma, phi, delta, q)
    sigma_z = float(analytic.vertical_stress(z, H, b, gamma, phi, delta, q))
    K, theta = float(solution.K), float(solution.theta_deg)
    sigma_x = K * sigma_z
    tau_wall = sigma_x * np.tan(np.radians(delta))
    if z <= float(solution.h):
        decay = float(analytic.arching_decay(K, delta, b))
        return LayerStresses(
            "rectangle", float(z), b, sigma_z, gamma - decay * sigma_z, sigma_x, tau_wall, float("nan"), float("nan")
        )
    width = (H - z) / np.tan(np.radians(theta))
    sigma_n, tau_slip = slip_plane_stresses(sigma_x, phi, theta)
    slope = gamma + float(solution.b0) * sigma_z / (H - z)
    return LayerStresses(
        "triangle", float(z), float(width), sigma_z, slope, sigma_x, tau_wall, float(sigma_n), float(tau_slip)
    )


def layer_residuals(layer: LayerStresses, gamma, phi, delta, theta_deg) -> tuple[float, float]:
    """Horizontal and vertical force balance of the drawn layer, per unit thickness (kN/m per m):
    both vanish when the drawn stresses are in equilibrium."""
    tan_theta, tan_delta = np.tan(np.radians(theta_deg)), np.tan(np.radians(delta))
    if layer.part == "rectangle":
        return 0.0, gamma * layer.width - layer.width * layer.dsigma_z_dz - 2.0 * layer.tau_wall
    horizontal = layer.sigma_x - layer.sigma_n + layer.tau_slip / tan_theta
    vertical = (
        gamma * layer.width
        - layer.width * layer.dsigma_z_dz
        + layer.sigma_z / tan_theta
        - layer.sigma_x * tan_delta
        - layer.sigma_n / tan_theta
        - layer.tau_slip
    )
    return float(horizontal), float(vertical)


def schematic(case: dict) -> dict:
    """Everything Figures 7 and 8 draw for a case {H, b, gamma, phi, delta, q}: the block's
    corners, the solution's K, theta, b0, E_h and h0, one layer at mid-depth of the rectangle
    (Figure 7 and 8b) and one at mid-depth of the triangle (Figure 8b), the Mohr circle at the
    rectangle layer, and the equilibrium residuals of both layers."""
    H, b, gamma, phi, delta, q = (float(case[key]) for key in ("H", "b", "gamma", "phi", "delta", "q"))
    solution = analytic.solve(H, b, gamma, phi, delta, q)
    h = float(solution.h)
    theta = float(solution.theta_deg)
    layers = {
        "rectangle": layer_stresses(0.5 * h if h > 0 else 0.5 * H, H, b, gamma, phi, delta, q),
        "triangle": layer_stresses(h + 0.5 * (H - h), H, b, gamma, phi, delta, q),
    }
    # With a fully developed wedge there is no rectangle: Figure 7 then shows the layer at H/2,
    # which lies in the triangle; its Mohr circle is the same construction.
    mohr = wall_mohr_circle(phi, delta, layers["rectangle"].sigma_z)
    return {
        "case": {"H": H, "b": b, "gamma": gamma, "phi": phi, "delta": delta, "q": q},
        "vertices": trapezoid_vertices(H, b, phi),
        "solution": {
            "K": float(solution.K),
            "theta_deg": theta,
            "b0": float(solution.b0),
            "h": h,
            "E_h": float(solution.E_h),
            "h0": float(solution.h0),
        },
        # JSON has no NaN: the rectangle's slip-plane stresses are null.
        "layers": {
            name: {
                key: None if isinstance(value, float) and np.isnan(value) else value
                for key, value in layer._asdict().items()
            }
            for name, layer in layers.items()
        },
        "residuals": {name: layer_residuals(layer, gamma, phi, delta, theta) for name, layer in layers.items()},
        "mohr": mohr._asdict(),
    }

"""Pure computations of the DEM stages: packing measures, wall-force zones, plateau test,
inertial number. numpy only. Discs are 1 m thick (out of plane); forces per disc contact are
therefore forces per metre run (N/m), stresses N/m / m = Pa, reported in kPa.

Heights y are measured upwards from the bottom wall (y = 0); depths z are measured
downwards from the top of the fill (z = 0 at y = cushion + H, z = H at the cushion top).
"""

from __future__ import annotations

import math

import numpy as np

G_M_S2 = 9.81  # gravity used by the DEM stages (paper: 9.81 m/s2)


# --- discs and packings ---------------------------------------------------------------


def disc_mass_kg(density_kg_m3, radius_m):
    """Mass of a disc of 1 m thickness: rho pi r^2 (kg)."""
    return density_kg_m3 * math.pi * np.square(radius_m)


def disc_inertia_kg_m2(mass_kg, radius_m):
    """Polar moment of inertia of a uniform disc: m r^2 / 2 (kg m2)."""
    return 0.5 * mass_kg * np.square(radius_m)


def mean_square_radius_uniform(r_min_m: float, r_max_m: float) -> float:
    """E[r^2] (m2) of radii uniform in [r_min, r_max]: (a^2 + a b + b^2) / 3."""
    return (r_min_m**2 + r_min_m * r_max_m + r_max_m**2) / 3.0


def layer_particle_count(width_m, height_m, porosity, r_min_m, r_max_m) -> int:
    """Number of discs (uniform radii) that fill width x height at the given porosity."""
    solid = width_m * height_m * (1.0 - porosity)
    return max(1, int(round(solid / (math.pi * mean_square_radius_uniform(r_min_m, r_max_m)))))


def disc_area_below(y_centre_m, radius_m, level_m):
    """Area (m2 per m thickness) of each disc lying below the horizontal line y = level."""
    y = np.asarray(y_centre_m, dtype=float)
    r = np.asarray(radius_m, dtype=float)
    h = np.clip(level_m - (y - r), 0.0, 2.0 * r)  # height of the part below the line
    d = r - h
    ratio = np.divide(d, r, out=np.zeros_like(d), where=r > 0)
    return r * r * np.arccos(np.clip(ratio, -1.0, 1.0)) - d * np.sqrt(np.maximum(2.0 * r * h - h * h, 0.0))


def disc_area_in_strip(y_centre_m, radius_m, y_low_m, y_high_m) -> float:
    """Total disc area (m2 per m thickness) between the horizontal lines y_low < y_high."""
    return float(
        np.sum(disc_area_below(y_centre_m, radius_m, y_high_m) - disc_area_below(y_centre_m, radius_m, y_low_m))
    )


def porosity_in_strip(y_centre_m, radius_m, width_m, y_low_m, y_high_m) -> float:
    """Area porosity of the full-width strip y_low < y < y_high of a box of width_m."""
    if not y_high_m > y_low_m or not width_m > 0:
        raise ValueError(f"empty strip: y from {y_low_m} to {y_high_m} m, width {width_m} m")
    solid = disc_area_in_strip(y_centre_m, radius_m, y_low_m, y_high_m)
    return 1.0 - solid / (width_m * (y_high_m - y_low_m))


def unit_weight_kN_m3(density_kg_m3: float, porosity: float, g_m_s2: float = G_M_S2) -> float:
    """Bulk unit weight rho g (1 - n) in kN/m3."""
    return density_kg_m3 * g_m_s2 * (1.0 - porosity) / 1000.0


def density_for_unit_weight(gamma_kN_m3: float, porosity: float, g_m_s2: float = G_M_S2) -> float:
    """Particle density (kg/m3) giving a bulk unit weight gamma (kN/m3) at porosity n."""
    if not 0.0 <= porosity < 1.0:
        raise ValueError(f"porosity {porosity} outside [0, 1)")
    return gamma_kN_m3 * 1000.0 / (g_m_s2 * (1.0 - porosity))


# --- wall forces ----------------------------------------------------------------------


def zone_edges_depth_m(H_m: float, n_zones: int) -> np.ndarray:
    """Depths (m below the fill top) of the n_zones + 1 zone edges, zone 0 at the top."""
    return np.linspace(0.0, H_m, n_zones + 1)


def bin_wall_forces(contact_y_m, normal_N, shear_N, fill_base_m: float, H_m: float, n_zones: int) -> dict:
    """Bin one wall's contact forces into n_zones equal zones over the fill height.

    contact_y_m: contact point heights above the bottom (m); normal_N / shear_N: the force
    each contact exerts on the wall normal to it (positive = pushing the wall away from
    the fill) and along it (positive = dragging the wall downwards), N per m run.
    Contacts above the fill top go to zone 0; contacts below the fill base (cushion) are
    not in any zone and are summed separately. Stresses are zone force / (zone height x
    1 m), in kPa.
    """
    y = np.asarray(contact_y_m, dtype=float).reshape(-1)
    fn = np.asarray(normal_N, dtype=float).reshape(-1)
    fs = np.asarray(shear_N, dtype=float).reshape(-1)
    dz = H_m / n_zones
    depth = fill_base_m + H_m - y
    in_fill = depth <= H_m
    zone = np.clip(np.floor(depth / dz).astype(int), 0, n_zones - 1)
    zone_fill = zone[in_fill]
    normal = np.bincount(zone_fill, weights=fn[in_fill], minlength=n_zones)
    shear = np.bincount(zone_fill, weights=fs[in_fill], minlength=n_zones)
    count = np.bincount(zone_fill, minlength=n_zones)
    return {
        "sigma_kPa": normal / dz / 1000.0,
        "tau_kPa": shear / dz / 1000.0,
        "contacts": count.astype(int),
        "normal_N": float(np.sum(normal)),
        "shear_N": float(np.sum(shear)),
        "below_fill_normal_N": float(np.sum(fn[~in_fill])),
        "below_fill_shear_N": float(np.sum(fs[~in_fill])),
        "below_fill_contacts": int(np.count_nonzero(~in_fill)),
    }


def resultant_height_m(contact_y_m, normal_N, fill_base_m: float) -> float:
    """Height above the fill base (m) of the resultant of the normal forces; nan if none."""
    y = np.asarray(contact_y_m, dtype=float).reshape(-1)
    fn = np.asarray(normal_N, dtype=float).reshape(-1)
    keep = y >= fill_base_m
    total = float(np.sum(fn[keep]))
    if total == 0.0:
        return float("nan")
    return float(np.sum(fn[keep] * (y[keep] - fill_base_m)) / total)


def earth_pressure_coefficient(force_kN_m: float, gamma_kN_m3: float, H_m: float) -> float:
    """K = E / (0.5 gamma H^2): a wall's normal force (kN/m) over the hydrostatic one."""
    return force_kN_m / (0.5 * gamma_kN_m3 * H_m * H_m)


# --- loading --------------------------------------------------------------------------

PLATEAU_CRITERION = (
    "mean retaining-wall normal force over a trailing window of plateau_window_fraction x "
    "displacement_m against its mean over the window before it; the force has levelled off "
    "where |difference| / |mean of the trailing window| <= plateau_rel_change (the means "
    "average out the stick-slip fluctuations of a granular wall force). reached: the "
    "criterion holds for the windows ending at the end of motion; onset_displacement_m: the "
    "smallest window end at which the trailing-window mean force first comes within "
    "plateau_rel_change of the final one, plateau_force (null if not reached)"
)


def plateau_relative_change(displacement_m, force, window_m: float) -> np.ndarray:
    """For each row at displacement d, |mean(F over [d - w, d]) - mean(F over [d - 2w, d - w))|
    / |mean(F over [d - w, d])|; nan where the two windows do not fit (d < 2 w) or either
    holds fewer than 3 rows."""
    d = np.asarray(displacement_m, dtype=float)
    f = np.asarray(force, dtype=float)
    out = np.full(d.shape, np.nan)
    tiny = 1e-12 * max(window_m, 1e-300)
    for j in range(d.size):
        if d[j] < 2.0 * window_m - tiny:
            continue
        last = (d >= d[j] - window_m - tiny) & (d <= d[j])
        before = (d >= d[j] - 2.0 * window_m - tiny) & (d < d[j] - window_m - tiny)
        if np.count_nonzero(last) < 3 or np.count_nonzero(before) < 3:
            continue
        mean_last = f[last].mean()
        if mean_last == 0.0:
            continue
        out[j] = abs(mean_last - f[before].mean()) / abs(mean_last)
    return out


def trailing_mean(displacement_m, force, window_m: float) -> np.ndarray:
    """Mean force over rows with displacement in [d - window, d], per row (nan before d = window)."""
    d = np.asarray(displacement_m, dtype=float)
    f = np.asarray(force, dtype=float)
    tiny = 1e-12 * max(window_m, 1e-300)
    out = np.full(d.shape, np.nan)
    for j in range(d.size):
        if d[j] >= window_m - tiny:
            out[j] = f[(d >= d[j] - window_m - tiny) & (d <= d[j])].mean()
    return out


def detect_plateau(
    displacement_m, force, total_displacement_m: float, window_fraction: float, rel_change: float
) -> dict:
    """Active-plateau test of a force-displacement history (see PLATEAU_CRITERION)."""
    d = np.asarray(displacement_m, dtype=float)
    window = window_fraction * total_displacement_m
    rel = plateau_relative_change(d, force, window)
    finite = np.flatnonzero(np.isfinite(rel))
    final = float(rel[finite[-1]]) if finite.size else float("nan")
    reached = bool(finite.size and rel[finite[-1]] <= rel_change)
    onset = None
    if reached:
        means = trailing_mean(d, force, window)
        level = means[finite[-1]]
        near = np.isfinite(means) & (np.abs(means - level) <= rel_change * abs(level))
        onset = float(d[np.flatnonzero(near)[0]])
    return {
        "reached": reached,
        "onset_displacement_m": onset,
        "plateau_force": float(level) if reached else None,
        "final_relative_change": final,
        "window_m": float(window),
        "window_fraction": float(window_fraction),
        "threshold": float(rel_change),
        "criterion": PLATEAU_CRITERION,
    }


#: Columns of a wall run's profile.csv: one row per wall and zone (workflow/yade/README.md).
PROFILE_COLUMNS = ("wall", "zone", "z_top_m", "z_bottom_m", "z_centre_m", "sigma_x_kPa", "tau_kPa", "contacts")


def history_columns(n_zones: int) -> list[str]:
    """Columns of a wall run's history.csv: the wall totals of a row, then sigma_x of every zone."""
    return [
        "step",
        "time_s",
        "wall_displacement_m",
        "wall_force_kN_per_m",
        "resultant_height_m",
        "phase",
        "stable_wall_force_kN_per_m",
        "retaining_shear_kN_per_m",
        "stable_shear_kN_per_m",
        "unbalanced_force",
        "kinetic_energy_J_per_m",
    ] + [f"sigma_x_kPa_zone{z:02d}" for z in range(n_zones)]


INERTIAL_NUMBER_DEFINITION = (
    "I = gamma_dot d sqrt(rho / p) with gamma_dot = v / L (wall speed over the shear length "
    "L = min(b, H cot theta), theta = 45 + phi/2; L = b when phi is not known), "
    "d = mean particle diameter r_min + r_max, rho = particle density, p = vertical stress "
    "gamma H / 2 at mid-depth of the fill"
)


def shear_length_m(b_m: float, H_m: float, theta_deg: float | None = None) -> float:
    """Length L (m) over which the moving wall shears the fill, the L of I = (v / L) d sqrt(rho / p).

    The backfill width b, or the width H cot theta of the sliding wedge at the surface where that
    is narrower: beyond it a wider fill adds no moving soil, so v / b would understate the rate at
    which the wedge is sheared (at b = 8 m a 0.61 x slower wall moved the mobilised wall friction by
    5 noise floors, README "Levers of the ensemble build"). theta None (not known): b.
    """
    if theta_deg is None:
        return float(b_m)
    return float(min(b_m, H_m / math.tan(math.radians(theta_deg))))


# The one home of the inertial number I = gamma_dot d sqrt(rho / p) and its inverses: the wall run's
# shear rate is v / L (L = shear_length_m: b, or the wedge's H cot theta), the biaxial test's its
# axial strain rate (narrowbackfill.dem.biaxial).
def inertial_number_of_rate(rate_1_s, diameter_m, density_kg_m3, pressure_kPa):
    """Inertial number I = gamma_dot d sqrt(rho / p) of a shear rate (1/s); p in kPa, converted to Pa."""
    return rate_1_s * diameter_m * np.sqrt(density_kg_m3 / (pressure_kPa * 1000.0))


def rate_for_inertial_number(inertial, diameter_m, density_kg_m3, pressure_kPa):
    """Shear rate (1/s) at which the inertial number equals the given value."""
    return inertial / (diameter_m * np.sqrt(density_kg_m3 / (pressure_kPa * 1000.0)))


def inertial_number(speed_m_s, width_m, diameter_m, density_kg_m3, pressure_kPa):
    """Inertial number of a wall run, I = (v / L) d sqrt(rho / p) over the shear length L = width_m (p in kPa)."""
    return inertial_number_of_rate(speed_m_s / width_m, diameter_m, density_kg_m3, pressure_kPa)


def speed_for_inertial_number(inertial, width_m, diameter_m, density_kg_m3, pressure_kPa):
    """Wall speed (m/s) at which the inertial number equals the given value."""
    # Written out rather than as rate x b: the same rounding as the runs built before the refactor.
    return inertial * width_m / (diameter_m * np.sqrt(density_kg_m3 / (pressure_kPa * 1000.0)))


def motion_steps(displacement_m: float, speed_m_s: float, dt_max_s: float) -> tuple[int, float]:
    """Whole number of steps n and time step dt <= dt_max with n v dt = displacement."""
    n = max(1, int(math.ceil(displacement_m / (speed_m_s * dt_max_s) - 1e-9)))
    return n, displacement_m / (speed_m_s * n)

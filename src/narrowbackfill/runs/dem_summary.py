"""One row per DEM wall run (scene x stop) from its meta.json, for tables and the report."""

from __future__ import annotations

COLUMNS = (
    "scene",
    "seed",
    "stop",
    "b_m",
    "H_m",
    "n_particles",
    "gamma_kN_m3",
    "porosity",
    "mu_s",
    "mu_w",
    "wall_speed_m_s",
    "shear_length_m",
    "inertial_number",
    "wall_displacement_m",
    "displacement_over_H",
    "K0",
    "E_at_rest_kN_per_m",
    "E_end_of_motion_kN_per_m",
    "E_relaxed_kN_per_m",
    "K_relaxed",
    "h0_over_H_relaxed",
    "mobilised_friction_retaining",
    "mobilised_friction_stable",
    "plateau_reached",
    "plateau_onset_m",
    "steps",
    "wall_clock_s",
    "particle_steps_per_s_moving",
)


def summary_row(meta: dict, scene: str, seed: int, stop: str) -> dict:
    """Measured quantities of one translate run; forces per metre of wall (kN/m)."""
    retaining = meta["relaxed"]["retaining"]
    H = meta["H_m"]
    return {
        "scene": scene,
        "seed": int(seed),
        "stop": stop,
        "b_m": meta["b_m"],
        "H_m": H,
        "n_particles": meta["n_particles"],
        "gamma_kN_m3": meta["gamma_kN_m3"],
        "porosity": meta["porosity"],
        "mu_s": meta["spec"]["mu_s"],
        "mu_w": meta["spec"]["mu_w"],
        "wall_speed_m_s": meta["spec"]["wall_speed_m_s"],
        # runs recorded before the wedge rule sheared over b
        "shear_length_m": meta.get("inertial_number_inputs", {}).get("shear_length_m", meta["b_m"]),
        "inertial_number": meta["inertial_number"],
        "wall_displacement_m": meta["wall_displacement_m"],
        "displacement_over_H": meta["wall_displacement_m"] / H,
        "K0": meta["K0"],
        "E_at_rest_kN_per_m": meta["at_rest"]["retaining"]["normal_force_kN_per_m"],
        "E_end_of_motion_kN_per_m": meta["wall_force_end_of_motion_kN_per_m"],
        "E_relaxed_kN_per_m": meta["wall_force_relaxed_kN_per_m"],
        "K_relaxed": retaining["K"],
        "h0_over_H_relaxed": (
            retaining["resultant_height_m"] / H if retaining["resultant_height_m"] is not None else float("nan")
        ),
        "mobilised_friction_retaining": meta["mobilised_wall_friction"]["retaining"],
        "mobilised_friction_stable": meta["mobilised_wall_friction"]["stable"],
        "plateau_reached": bool(meta["plateau"]["reached"]),
        "plateau_onset_m": meta["plateau"]["onset_displacement_m"],
        "steps": meta["steps"]["total"],
        "wall_clock_s": meta["timing"]["wall_clock_s"],
        "particle_steps_per_s_moving": meta["timing"]["phases"]["moving"]["particle_steps_per_s"],
    }

"""Synthetic run records for the tests: a translation's meta.json and a deposit's sample.json with
the keys that narrowbackfill.runs.records reads (workflow/yade/README.md documents them all)."""


def run_meta(
    n_particles=1000,
    steps=10_000,
    relaxed_kN_per_m=150.0,
    end_of_motion_kN_per_m=140.0,
    resultant_height_m=3.4,
    wall_clock_s=20.0,
    reached=True,
    H_m=8.5,
    b_m=2.0,
):
    """The meta.json of a wall run."""
    return {
        "b_m": b_m,
        "H_m": H_m,
        "n_particles": n_particles,
        "gamma_kN_m3": 15.2,
        "porosity": 0.165,
        "spec": {"mu_s": 0.7, "mu_w": 1.0, "wall_speed_m_s": 1e-3},
        "inertial_number": 1e-5,
        "inertial_number_inputs": {"shear_length_m": b_m},
        "dt_s": 1e-4,
        "wall_displacement_m": 0.004 * H_m,
        "K0": 0.7,
        "at_rest": {"retaining": {"normal_force_kN_per_m": 400.0}},
        "wall_force_end_of_motion_kN_per_m": end_of_motion_kN_per_m,
        "wall_force_relaxed_kN_per_m": relaxed_kN_per_m,
        "relaxed": {"retaining": {"K": 0.3, "resultant_height_m": resultant_height_m}},
        "mobilised_wall_friction": {"retaining": 0.45, "stable": 0.2},
        "plateau": {"reached": reached, "onset_displacement_m": 0.02 if reached else None},
        "steps": {"total": steps},
        "timing": {"wall_clock_s": wall_clock_s, "phases": {"moving": {"particle_steps_per_s": 2e6}}},
    }


def deposit_sample(n_particles=1000, n_cushion=100, steps=5000, wall_clock_s=10.0):
    """The sample.json of a one-layer deposit (no spec)."""
    return {
        "radius_min_m": 0.03,
        "radius_max_m": 0.05,
        "steps": steps,
        "n_particles": n_particles,
        "n_cushion": n_cushion,
        "layer_counts": [n_particles],  # the cushion is the lower part of the first layer
        "phase_steps": [{"phase": "layer 1/1", "steps": steps}],
        "timing": {"particle_steps_per_s": 2e6, "wall_clock_s": wall_clock_s},
    }

"""From the workflow's configuration to the spec of each DEM job (workflow/yade/README.md).

A scene declares its geometry and material; a fidelity level (config dem.fidelities) is a
set of numerical choices. These functions combine the two into the JSON spec the YADE
scripts validate again. Units: m, m/s, N/m, kN/m3; friction as coefficients.
"""

from __future__ import annotations

from narrowbackfill.dem import analysis, biaxial
from narrowbackfill.dem.spec import CUT_KEYS
from narrowbackfill.plan.contracts import deposit_name
from narrowbackfill.runs import sequential
from narrowbackfill.theory import analytic

#: Particle-steps between the DEM runs' sync points (workflow/yade/_scene.Checkpointer): about
#: 3 min of YADE at the build's rate of 1e6 particle-steps/s per process, so a killed job loses at
#: most that, and a deposit of 4e8 particle-steps syncs twice. The save, the reload and the two state
#: digests cost about a second at 5,000 discs (docs/dem.md, "Checkpoints and sync points").
SYNC_EVERY_PARTICLE_STEPS = 2e8


def sync_every_particle_steps(fidelity: dict) -> float:
    """The fidelity's particle-steps between sync points (its key sync_every_particle_steps, else
    SYNC_EVERY_PARTICLE_STEPS). A sync point reloads the state, which perturbs the trajectory in
    its last bits: the interval is part of what a result depends on, like the time step."""
    return float(fidelity.get("sync_every_particle_steps") or SYNC_EVERY_PARTICLE_STEPS)


def cut_source(dem: dict, fidelity: dict, b_m: float, seed: int, widths) -> str | None:
    """The deposit a fill of width b_m (configured, unscaled) at this seed is cut from when the
    fidelity sets deposit_cut: the widest of widths whose deposit spec equals this one's but for
    b_m (the same particles: a fill whose radius scale the across-b cap lowered is deposited on its
    own); None when there is no such wider deposit or the level deposits every width."""
    if not fidelity.get("deposit_cut"):
        return None
    own = deposit_spec(dem, fidelity, b_m, seed)
    for width in sorted(widths, reverse=True):
        if width <= b_m:
            return None
        other = deposit_spec(dem, fidelity, width, seed)
        if all(other[key] == value for key, value in own.items() if key not in CUT_KEYS):
            return deposit_name(width, seed)
    return None


def radius_scale(dem: dict, fidelity: dict, b_m: float) -> float:
    """The fidelity's radius scale, reduced so that at least min_particles_across mean
    diameters fit across the scaled width b (narrow fills keep enough particles across)."""
    material = dem["material"]
    mean_diameter = material["radius_min"] + material["radius_max"]
    scale = fidelity["radius_scale"]
    across = fidelity["min_particles_across"]
    if across > 0:
        scale = min(scale, b_m * fidelity["geometry_scale"] / (across * mean_diameter))
    return scale


#: Strip width (in r_max) of wall_run_body_order and deposition_body_order: strips, the fastest of 4, 8 and 16 in
#: benchmarks/bench_contact_order.py on a 4,287-disc packing (docs/performance.md).
BODY_STRIP_R_MAX = 4.0


def deposit_spec(dem: dict, fidelity: dict, b_m: float, seed: int) -> dict:
    """Spec of the layered deposition of the configured width b_m (before geometry_scale)."""
    material, geometry = dem["material"], dem["geometry"]
    scale = fidelity["geometry_scale"]
    radii = radius_scale(dem, fidelity, b_m)
    return {
        "b_m": b_m * scale,
        "H_m": geometry["H"] * scale,
        "cushion_m": geometry["cushion"] * scale,
        "radius_min_m": material["radius_min"] * radii,
        "radius_max_m": material["radius_max"] * radii,
        "seed": seed,
        "n_layers": fidelity["n_layers"],
        "gamma_target_kN_m3": material["gamma"],
        "mu_deposit": material["mu_deposit"],
        "kn_particle_N_m": material["kn_particle"],
        "ks_particle_N_m": material["ks_particle"],
        "kn_wall_N_m": material["kn_wall"],
        "ks_wall_N_m": material["ks_wall"],
        # the deposition's own damping and tolerance where the level gives them (levers of the
        # deposition alone: the wall runs keep damping and tolerance)
        "damping": fidelity.get("deposition_damping", fidelity["damping"]),
        "dt_safety": fidelity["dt_safety"],
        "tolerance": fidelity.get("deposition_tolerance", fidelity["tolerance"]),
        **{key: fidelity[key] for key in ("layer_tolerance", "cloud_solid_fraction") if fidelity.get(key) is not None},
        **({"ks_while_frictionless_N_m": 0.0} if fidelity.get("deposition_shear_stiffness") == "zero" else {}),
        **({"rebuild_strip_r_max": BODY_STRIP_R_MAX} if fidelity.get("deposition_body_order") == "strips" else {}),
        "sync_every_particle_steps": sync_every_particle_steps(fidelity),
        "max_steps": fidelity["max_steps"],
    }


def translate_settings(dem: dict, fidelity: dict, scene: dict, stop: str) -> dict:
    """Everything of the translate spec that the configuration fixes; the wall speed may
    still depend on the deposit (see translate_spec)."""
    H = dem["geometry"]["H"] * fidelity["geometry_scale"]
    displacement = dem["loading"]["stops"][stop] * H
    return {
        "mu_s": scene.get("mu_s"),  # None: from the calibration at the scene's phi
        "phi": scene.get("phi"),
        "mu_w": dem["material"]["mu_wall"],
        "displacement_m": displacement,
        "n_zones": dem["loading"]["zones"],
        "history_every_m": displacement / fidelity["history_points"],
        "damping": fidelity["damping"],
        "dt_safety": fidelity["dt_safety"],
        "tolerance": fidelity["tolerance"],
        "sync_every_particle_steps": sync_every_particle_steps(fidelity),
        "max_steps": fidelity["max_steps"],
        "wall_speed": fidelity.get("wall_speed"),
        "inertial_number": fidelity.get("inertial_number"),
        **({"rebuild_strip_r_max": BODY_STRIP_R_MAX} if fidelity.get("wall_run_body_order") == "strips" else {}),
    }


def translate_shear_length_m(settings: dict, deposit: dict) -> tuple[float, str]:
    """Shear length L (m) of a wall run's inertial number and what set it: the width b, or the
    sliding wedge's H cot theta with theta = 45 + phi/2 at the scene's declared phi where that is
    narrower. A scene that declares mu_s has no phi at job time (only through the calibration,
    which its runs do not depend on): its L is b."""
    if settings.get("phi") is None:
        return float(deposit["b_m"]), "b (the scene declares mu_s, not phi)"
    theta = float(analytic.slip_angle_deg(settings["phi"]))
    length = analysis.shear_length_m(deposit["b_m"], deposit["H_m"], theta)
    if length < deposit["b_m"]:
        return length, f"H cot theta, theta = 45 + phi/2 = {theta:g} deg (narrower than b)"
    return length, f"b (narrower than H cot theta, theta = 45 + phi/2 = {theta:g} deg)"


def wall_motion(settings: dict, deposit: dict, density_kg_m3: float, gamma_kN_m3: float) -> dict:
    """The wall speed (m/s) of a translation and the inertial number it gives, with how they were
    chosen: the settings' wall_speed, or the speed I L / (d sqrt(rho / p)) of their
    inertial_number I, with the shear rate v/L over the shear length L = min(b, H cot theta)
    (translate_shear_length_m), the mean diameter d, the particle density rho (kg/m3) and p the
    mean vertical stress gamma H / 2 of the fill (kPa). The one home of the wall speed: the spec
    (with the sample's density and unit weight), the scheduler's estimate and the config check
    (with the deposits' typical density, before the deposit exists) call it."""
    diameter = deposit["radius_min_m"] + deposit["radius_max_m"]
    pressure_kPa = 0.5 * gamma_kN_m3 * deposit["H_m"]
    length, length_from = translate_shear_length_m(settings, deposit)
    given = settings.get("wall_speed") is not None
    if given:
        speed = float(settings["wall_speed"])
    else:
        inertial = settings["inertial_number"]
        speed = float(analysis.speed_for_inertial_number(inertial, length, diameter, density_kg_m3, pressure_kPa))
    return {
        "wall_speed_m_s": speed,
        "inertial_number": float(analysis.inertial_number(speed, length, diameter, density_kg_m3, pressure_kPa)),
        "chosen_by": "wall_speed" if given else "inertial_number",
        "shear_length_m": length,
        "shear_length_from": length_from,
        "definition": analysis.INERTIAL_NUMBER_DEFINITION,
    }


def translate_spec(settings: dict, deposit: dict, sample: dict, mu_s: float | None = None) -> tuple[dict, dict]:
    """The translate spec, and how its wall speed was chosen (wall_motion at the sample's particle
    density and unit weight). mu_s (from the calibration) replaces the settings' when the scene
    declares phi instead."""
    spec = {key: value for key, value in settings.items() if key not in ("wall_speed", "inertial_number", "phi")}
    if mu_s is not None:
        spec["mu_s"] = float(mu_s)
    if spec["mu_s"] is None:
        raise ValueError(f"the scene declares phi = {settings['phi']!r} deg: its mu_s comes from the calibration")
    choice = wall_motion(settings, deposit, sample["density_kg_m3"], sample["gamma_kN_m3"])
    spec["wall_speed_m_s"] = choice["wall_speed_m_s"]
    spec["shear_length_m"] = choice["shear_length_m"]
    return spec, choice


def seed_choice(dem: dict, fidelity: dict) -> list | dict:
    """The wall scenes' seeds as configured at a fidelity: its seeds, else dem.seeds; a list (fixed
    seeds) or a mapping (seeds on demand)."""
    return fidelity.get("seeds") or dem["seeds"]


def wall_seeds(dem: dict, fidelity: dict) -> list[int]:
    """The deposit seeds of the wall scenes at a fidelity; with seeds on demand, the first round's,
    1..min."""
    seeds = seed_choice(dem, fidelity)
    if isinstance(seeds, dict):
        return list(range(1, int(seeds["min"]) + 1))
    return list(seeds)


#: Keys of a seeds-on-demand mapping -> fields of runs.sequential.Design (absent keys: its defaults).
DESIGN_FIELDS = {
    "min": "min_seeds",
    "max": "max_seeds",
    "round": "round_seeds",
    "alpha": "alpha",
    "futility": "futility",
}


def seed_design(dem: dict, fidelity: dict) -> sequential.Design | None:
    """The sequential design of seeds on demand at a fidelity ({min, max, round, alpha, futility}),
    or None: a fixed list of seeds."""
    seeds = seed_choice(dem, fidelity)
    if not isinstance(seeds, dict):
        return None
    return sequential.Design(**{field: seeds[key] for key, field in DESIGN_FIELDS.items() if key in seeds})


def seed_claims(dem: dict, fidelity: dict) -> list[str] | None:
    """The claim tags seeds on demand decide on (their decide_on), or None: every claim."""
    seeds = seed_choice(dem, fidelity)
    claims = seeds.get("decide_on") if isinstance(seeds, dict) else None
    return None if claims is None else list(claims)


def seed_ceiling(dem: dict, fidelity: dict) -> float | None:
    """The particle-steps no round of seeds on demand may take the build beyond (None: none)."""
    seeds = seed_choice(dem, fidelity)
    ceiling = seeds.get("ceiling_particle_steps") if isinstance(seeds, dict) else None
    return None if ceiling is None else float(ceiling)


def calibration_seeds(calibration: dict, fidelity: dict) -> list[int]:
    """The seeds of the biaxial tests at a fidelity: its biaxial.seeds, else calibration.seeds
    (the number of seeds is a numerical choice: the smoke level runs one)."""
    return list(fidelity["biaxial"].get("seeds") or calibration["seeds"])


def biaxial_sample_spec(dem: dict, fidelity: dict, pressure_kPa: float, seed: int) -> dict:
    """Spec of the compressed sample of the biaxial tests at this pressure and seed: a test's
    spec without the keys that act after the compression (biaxial.LOADING_KEYS)."""
    any_mu_s = 0.0  # the compression runs at mu_deposit: mu_s does not enter the sample
    test = biaxial_spec(dem, fidelity, any_mu_s, pressure_kPa, seed)
    return biaxial.sample_spec(test)


def biaxial_spec(dem: dict, fidelity: dict, mu_s: float, pressure_kPa: float, seed: int) -> dict:
    """Spec of one biaxial test (workflow/yade/BIAXIAL.md): the wall scenes' material and radii
    at this fidelity, prepared with the same mu_deposit, in the fidelity's periodic sample."""
    material, biaxial = dem["material"], fidelity["biaxial"]
    return {
        "width_m": biaxial["width"],
        "height_m": biaxial["height"],
        "radius_min_m": material["radius_min"] * fidelity["radius_scale"],
        "radius_max_m": material["radius_max"] * fidelity["radius_scale"],
        "seed": seed,
        "mu_deposit": material["mu_deposit"],
        "mu_s": mu_s,
        "kn_particle_N_m": material["kn_particle"],
        "ks_particle_N_m": material["ks_particle"],
        "confining_kPa": pressure_kPa,
        "axial_strain_max": biaxial["axial_strain_max"],
        "inertial_number": biaxial["inertial_number"],
        "damping": fidelity["damping"],
        "dt_safety": fidelity["dt_safety"],
        "tolerance": fidelity["tolerance"],
        "sync_every_particle_steps": sync_every_particle_steps(fidelity),
        "max_steps": fidelity["max_steps"],
        "output_points": biaxial["output_points"],
        **{
            key: biaxial[key]
            for key in ("sigma_3_tolerance", "peak_hold_strain", "peak_drop")
            if biaxial.get(key) is not None
        },
    }

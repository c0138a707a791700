"""Validation of the workflow configuration before any job starts.

The JSON schema (workflow/schemas/config.schema.yaml) checks names, types and ranges and
fills defaults; the physical cross-checks it cannot express (delta <= phi, a range's end
after its start) follow. Every failure is one line that names the key, the value and what
is allowed.
"""

from __future__ import annotations

import re
from pathlib import Path

import jsonschema
import yaml

from narrowbackfill.dem import spec
from narrowbackfill.plan import resources, scenes
from narrowbackfill.plan.jobs import Plan
from narrowbackfill.runs.calibration import DISC_PHI_LIMIT_DEG
from narrowbackfill.study import design
from narrowbackfill.theory.parameters import check_parameters


class ConfigError(ValueError):
    """A configuration value that the workflow refuses; the message is one line."""


def _key_path(path) -> str:
    return ".".join(str(part) for part in path) or "(top level)"


def _with_defaults(validator_class):
    """A validator that also writes each property's schema default into the instance."""
    validate_properties = validator_class.VALIDATORS["properties"]

    def set_defaults(validator, properties, instance, schema):
        if isinstance(instance, dict):
            for name, subschema in properties.items():
                if isinstance(subschema, dict) and "default" in subschema:
                    instance.setdefault(name, subschema["default"])
        yield from validate_properties(validator, properties, instance, schema)

    return jsonschema.validators.extend(validator_class, {"properties": set_defaults})


def _exponent_hint(value) -> str:
    """YAML 1.1 (PyYAML) reads 2.0e10 as text and only 2.0e+10 as a number: say so where a number
    was refused that Python would have read."""
    if isinstance(value, str) and _UNSIGNED_EXPONENT.fullmatch(value.strip()):
        return " (YAML reads an exponent without its sign as text: write e.g. 2.0e+10, not 2.0e10)"
    return ""


#: What PyYAML reads as text and Python as a number: digits with an exponent without its sign
#: ('nan', 'inf' or '1_000' parse in Python too but are not what the hint is about).
_UNSIGNED_EXPONENT = re.compile(r"[+-]?(\d+\.?\d*|\.\d+)[eE]\d+")


def _describe(error: jsonschema.ValidationError) -> str:
    key = _key_path(error.absolute_path)
    if error.validator == "additionalProperties":
        allowed = ", ".join(sorted(error.schema.get("properties", {})))
        unknown = sorted(set(error.instance) - set(error.schema.get("properties", {})))
        return f"{_key_path([*error.absolute_path, unknown[0]]) if unknown else key}: unknown key" + (
            f" (allowed here: {allowed})" if allowed else ""
        )
    if error.validator == "required":
        return f"{key}: {error.message}"
    if error.validator == "oneOf":
        choices = " or ".join(option["required"][0] for option in error.validator_value)
        return f"{key}: give exactly one of {choices}"
    if error.validator == "type":
        return f"{key} = {error.instance!r}: must be of type {error.validator_value}" + _exponent_hint(error.instance)
    bounds = {
        name: error.schema[name]
        for name in ("minimum", "maximum", "exclusiveMinimum", "exclusiveMaximum", "type", "enum")
        if name in error.schema
    }
    lower = bounds.get("minimum", bounds.get("exclusiveMinimum"))
    upper = bounds.get("maximum", bounds.get("exclusiveMaximum"))
    if lower is not None or upper is not None:
        left = "(" if "exclusiveMinimum" in bounds else "["
        right = ")" if "exclusiveMaximum" in bounds else "]"
        unit = f" {error.schema['description']}" if "description" in error.schema else ""
        allowed = (
            f"allowed range {left}{lower if lower is not None else '-inf'}, "
            f"{upper if upper is not None else 'inf'}{right}{unit}"
        )
    elif "enum" in bounds:
        allowed = f"allowed values {bounds['enum']}"
    else:
        allowed = error.message
    return f"{key} = {error.instance!r}: {allowed}"


def _parameter_sets(config: dict):
    """(key, parameters) for every physical parameter set the analytic stage will evaluate."""
    analytic = config["analytic"]
    study = analytic["study"]
    for name, case in analytic["cases"].items():
        yield f"analytic.cases.{name}", {k: case[k] for k in ("H", "b", "gamma", "phi", "delta", "q")}
    yield "analytic.study", study
    for name, values in analytic["sweeps"].items():
        key = {"width": "b"}.get(name, name)
        for index, value in enumerate(values):
            yield f"analytic.sweeps.{name}[{index}]", {**study, key: value}
    for name, span in analytic["location"].items():
        if span["to"] <= span["from"]:
            raise ConfigError(f"analytic.location.{name}.to = {span['to']!r}: must exceed from = {span['from']!r}")
        for end in ("from", "to"):
            yield f"analytic.location.{name}.{end}", {**study, name: span[end]}
    for index, width in enumerate(analytic["table2_widths"]):
        yield f"analytic.table2_widths[{index}]", {**study, "b": width}


#: Fidelity keys whose value holds only for a frictionless deposition: key -> (value, why,
#: the value to use instead).
FRICTIONLESS_ONLY = {
    "deposition_shear_stiffness": ("zero", "shear springs carry force once the deposition has friction", "configured"),
    **{
        key: ("strips", "the deposit's contacts carry shear forces that re-created contacts would lose", "as_deposited")
        for key in ("wall_run_body_order", "deposition_body_order")
    },
}


def _check_dem(config: dict, schema: dict) -> None:
    """Every DEM job's spec, at the selected fidelity, as the YADE scripts will check it."""
    dem, fidelity_name = config["dem"], config["fidelity"]
    levels = {**dem["fidelities"], **_study_levels(config, schema)}
    if fidelity_name not in levels:
        raise ConfigError(
            f"fidelity = {fidelity_name!r}: not a level of dem.fidelities (allowed: {', '.join(sorted(levels))})"
        )
    material = dem["material"]
    if material["radius_min"] > material["radius_max"]:
        raise ConfigError(
            f"dem.material.radius_min = {material['radius_min']!r}: must not exceed "
            f"radius_max = {material['radius_max']!r}"
        )
    stops = dem["loading"]["stops"]
    if stops["plateau"] <= stops["paper"]:
        raise ConfigError(
            f"dem.loading.stops.plateau = {stops['plateau']!r}: must exceed stops.paper = {stops['paper']!r}"
        )
    figures = dem["figures"]
    for key in ("model_scene", "profile_scene"):
        if figures[key] not in dem["scenes"]:
            raise ConfigError(
                f"dem.figures.{key} = {figures[key]!r}: not a scene of dem.scenes "
                f"(allowed: {', '.join(sorted(dem['scenes']))})"
            )
    for key in ("width_scenes", "phi_scenes"):
        for index, name in enumerate(figures[key]):
            if name not in dem["scenes"]:
                raise ConfigError(
                    f"dem.figures.{key}[{index}] = {name!r}: not a scene of dem.scenes "
                    f"(allowed: {', '.join(sorted(dem['scenes']))})"
                )
    if figures["profile_delta"] > figures["profile_phi"]:
        raise ConfigError(
            f"dem.figures.profile_delta = {figures['profile_delta']!r}: must not exceed "
            f"profile_phi = {figures['profile_phi']!r} deg"
        )
    calibration = config["calibration"]
    if calibration["check_mu_s"] not in calibration["mu_s"]:
        raise ConfigError(
            f"calibration.check_mu_s = {calibration['check_mu_s']!r}: must be one of "
            f"calibration.mu_s {calibration['mu_s']}"
        )
    mu_deposit = dem["material"]["mu_deposit"]
    for name, level in levels.items():
        for key, (value, reason, otherwise) in FRICTIONLESS_ONLY.items():
            if level.get(key) == value and mu_deposit != 0:
                raise ConfigError(
                    f"fidelity {name!r}: {key} = {value!r} with dem.material.mu_deposit = {mu_deposit!r}: "
                    f"{reason}; allowed {value!r} only with mu_deposit 0, else {otherwise!r}"
                )
    _check_seed_designs(dem, levels)
    hold = levels[fidelity_name]["biaxial"].get("peak_hold_strain") or 0.0
    if calibration["basis"] == "residual" and hold > 0:
        raise ConfigError(
            f"dem.fidelities.{fidelity_name}.biaxial.peak_hold_strain = {hold!r} with calibration.basis = "
            "'residual': a test that ends after its peak measures no residual; allowed 0 with the residual basis"
        )
    for name, scene in dem["scenes"].items():
        if scene.get("phi") is not None and scene["phi"] > DISC_PHI_LIMIT_DEG:
            raise ConfigError(
                f"dem.scenes.{name}.phi = {scene['phi']!r}: above {DISC_PHI_LIMIT_DEG:g} deg, the "
                f"peak friction angle that dense discs without rolling resistance reach at any mu_s "
                f"(workflow/yade/BIAXIAL.md); allowed (0, {DISC_PHI_LIMIT_DEG:g}] deg"
            )
    plan = Plan(config)
    for key, scene, level, deposit in plan.first_deposits():
        try:
            _check_scale(spec.validate_deposit(deposit), plan.fidelities[level], dem, scene.get("phi"))
        except spec.SpecError as error:
            raise ConfigError(f"{key} (b = {scene['b']!r} m) at fidelity {level!r}: {error}") from None


def _check_seed_designs(dem: dict, levels: dict) -> None:
    """Seeds on demand: a design that can decide (2 <= min <= max), and no fill cut from a wider
    deposit (which deposit a cut comes from would then depend on the rounds' verdicts)."""
    for name, level in levels.items():
        key = f"dem.fidelities.{name}.seeds" if level.get("seeds") else "dem.seeds"
        seeds = scenes.seed_choice(dem, level)
        if not isinstance(seeds, dict):
            continue
        try:
            scenes.seed_design(dem, level)
        except ValueError as error:
            raise ConfigError(f"{key}: {str(error).removeprefix('seeds: ')}") from None
        if level.get("deposit_cut"):
            raise ConfigError(
                f"{key} = {seeds!r} with dem.fidelities.{name}.deposit_cut = true: seeds on demand deposit "
                "every width on its own; allowed a fixed list of seeds, or deposit_cut: false"
            )


# Extremes of the model (issue 7), refused before any job. MAX_PARTICLES: the estimated disc
# count of one deposit (at the measured 2-3e6 particle-steps/s, 50,000 discs run 40-60 steps/s:
# a wall run of 1e5-1e6 steps would take hours to days on one core). QUASI_STATIC_I: the
# inertial number above which dense granular flow leaves the quasi-static regime (GDR MiDi,
# Eur. Phys. J. E 14, 341 (2004); da Cruz et al., Phys. Rev. E 72, 021309 (2005): I < 1e-3);
# the wall run must stay quasi-static for an active earth pressure to mean anything.
MAX_PARTICLES = 50_000
QUASI_STATIC_I = 1.0e-3
# Fewer mean diameters across b than this leave a column of grains, not a fill: no continuum
# stress profile, no slip surface to resolve (min_particles_across keeps the default and smoke
# levels above it by shrinking the radii; the paper level keeps its radii and is refused).
MIN_DIAMETERS_ACROSS = 5.0


def estimated_inertial_number(deposit: dict, level: dict, gamma_kN_m3: float, phi_deg: float | None = None) -> float:
    """Inertial number of a wall run before the deposit exists: scenes.wall_motion of the level's
    wall_speed or inertial_number at the scene's phi, with the particle density of the deposits'
    measured solid fraction (resources.fill_density)."""
    settings = {"phi": phi_deg, "wall_speed": level.get("wall_speed"), "inertial_number": level.get("inertial_number")}
    return scenes.wall_motion(settings, deposit, resources.fill_density(gamma_kN_m3), gamma_kN_m3)["inertial_number"]


def _check_scale(deposit: dict, level: dict, dem: dict, phi_deg: float | None) -> None:
    across = deposit["b_m"] / (deposit["radius_min_m"] + deposit["radius_max_m"])
    if across < MIN_DIAMETERS_ACROSS:
        raise spec.SpecError(
            f"only {across:.2f} mean disc diameters fit across b = {deposit['b_m']:g} m "
            f"(radii {deposit['radius_min_m']:.3g}-{deposit['radius_max_m']:.3g} m); at least "
            f"{MIN_DIAMETERS_ACROSS:g} are needed: a wider b, a smaller radius_scale or "
            f"min_particles_across >= {MIN_DIAMETERS_ACROSS:g}"
        )
    count = resources.deposit_particles(deposit)
    if count > MAX_PARTICLES:
        raise spec.SpecError(
            f"about {count:,.0f} discs (radii {deposit['radius_min_m']:.3g}-"
            f"{deposit['radius_max_m']:.3g} m), above the cap of {MAX_PARTICLES:,} discs per "
            f"deposit; allowed: a wider b or a larger radius_scale / smaller min_particles_across"
        )
    inertial = estimated_inertial_number(deposit, level, dem["material"]["gamma"], phi_deg)
    if inertial > QUASI_STATIC_I:
        raise spec.SpecError(
            f"inertial number {inertial:.3g} of the wall motion is above the quasi-static "
            f"limit {QUASI_STATIC_I:g} (GDR MiDi 2004); allowed: a lower wall_speed or "
            f"inertial_number"
        )


def _study_levels(config: dict, schema: dict) -> dict:
    """The fidelity levels of the study points (study.design), each validated like a level of
    dem.fidelities."""
    study = config.get("fidelity_study")
    if not study:
        return {}
    dem = config["dem"]
    for point, entry in study["points"].items():
        if entry["base"] not in dem["fidelities"]:
            raise ConfigError(
                f"fidelity_study.points.{point}.base = {entry['base']!r}: not a level of "
                f"dem.fidelities (allowed: {', '.join(sorted(dem['fidelities']))})"
            )
    if study["reference_point"] not in study["points"]:
        raise ConfigError(
            f"fidelity_study.reference_point = {study['reference_point']!r}: not a point "
            f"of fidelity_study.points (allowed: {', '.join(sorted(study['points']))})"
        )
    levels = design.study_fidelities(dem, study)
    validator = jsonschema.Draft202012Validator({"$defs": schema["$defs"], "$ref": "#/$defs/fidelity_level"})
    for name, level in levels.items():
        errors = sorted(validator.iter_errors(level), key=lambda e: list(map(str, e.absolute_path)))
        if errors:
            point = name[len(design.PREFIX) :]
            raise ConfigError(f"fidelity_study.points.{point} (fidelity {name!r}): {_describe(errors[0])}")
    return levels


def validate_config(config: dict, schema_path) -> dict:
    """Validate config in place (defaults filled) and return it; raise ConfigError if invalid."""
    schema = yaml.safe_load(Path(schema_path).read_text())
    validator = _with_defaults(jsonschema.Draft202012Validator)(schema)
    errors = sorted(validator.iter_errors(config), key=lambda e: list(map(str, e.absolute_path)))
    if errors:
        raise ConfigError(_describe(errors[0]) + (f" (and {len(errors) - 1} more)" if len(errors) > 1 else ""))
    for key, parameters in _parameter_sets(config):
        try:
            check_parameters(*(parameters[k] for k in ("H", "b", "gamma", "phi", "delta")), parameters.get("q", 0.0))
        except ValueError as error:
            raise ConfigError(f"{key}: {error}") from None
    _check_dem(config, schema)
    return config

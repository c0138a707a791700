"""Validation of the workflow configuration before any job starts.

The JSON schema (workflow/schemas/config.schema.yaml) checks names, types and ranges and
fills defaults; the physical cross-checks it cannot express (delta <= phi, a range's end
after its start) follow. Every failure is one line that names the key, the value and what
is allowed.
"""

from __future__ import annotations

from pathlib import Path

import jsonschema
import yaml

from .parameters import check_parameters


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


def _describe(error: jsonschema.ValidationError) -> str:
    key = _key_path(error.absolute_path)
    if error.validator == "additionalProperties":
        allowed = ", ".join(sorted(error.schema.get("properties", {})))
        unknown = sorted(set(error.instance) - set(error.schema.get("properties", {})))
        return f"{_key_path([*error.absolute_path, unknown[0]]) if unknown else key}: unknown key" + \
            (f" (allowed here: {allowed})" if allowed else "")
    if error.validator == "required":
        return f"{key}: {error.message}"
    if error.validator == "oneOf":
        choices = " or ".join(option["required"][0] for option in error.validator_value)
        return f"{key}: give exactly one of {choices}"
    if error.validator == "type":
        return f"{key} = {error.instance!r}: must be of type {error.validator_value}"
    bounds = {name: error.schema[name] for name in
              ("minimum", "maximum", "exclusiveMinimum", "exclusiveMaximum", "type", "enum")
              if name in error.schema}
    lower = bounds.get("minimum", bounds.get("exclusiveMinimum"))
    upper = bounds.get("maximum", bounds.get("exclusiveMaximum"))
    if lower is not None or upper is not None:
        left = "(" if "exclusiveMinimum" in bounds else "["
        right = ")" if "exclusiveMaximum" in bounds else "]"
        unit = f" {error.schema['description']}" if "description" in error.schema else ""
        allowed = f"allowed range {left}{lower if lower is not None else '-inf'}, " \
                  f"{upper if upper is not None else 'inf'}{right}{unit}"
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
            raise ConfigError(f"analytic.location.{name}.to = {span['to']!r}: must exceed "
                              f"from = {span['from']!r}")
        for end in ("from", "to"):
            yield f"analytic.location.{name}.{end}", {**study, name: span[end]}
    for index, width in enumerate(analytic["table2_widths"]):
        yield f"analytic.table2_widths[{index}]", {**study, "b": width}


def _check_dem(config: dict) -> None:
    """Every DEM job's spec, at the selected fidelity, as the YADE scripts will check it."""
    from . import scenes
    from .dem import spec

    dem, fidelity_name = config["dem"], config["fidelity"]
    if fidelity_name not in dem["fidelities"]:
        raise ConfigError(f"fidelity = {fidelity_name!r}: not a level of dem.fidelities "
                          f"(allowed: {', '.join(sorted(dem['fidelities']))})")
    material = dem["material"]
    if material["radius_min"] > material["radius_max"]:
        raise ConfigError(f"dem.material.radius_min = {material['radius_min']!r}: must not exceed "
                          f"radius_max = {material['radius_max']!r}")
    stops = dem["loading"]["stops"]
    if stops["plateau"] <= stops["paper"]:
        raise ConfigError(f"dem.loading.stops.plateau = {stops['plateau']!r}: must exceed "
                          f"stops.paper = {stops['paper']!r}")
    figures = dem["figures"]
    for key in ("model_scene", "profile_scene"):
        if figures[key] not in dem["scenes"]:
            raise ConfigError(f"dem.figures.{key} = {figures[key]!r}: not a scene of dem.scenes "
                              f"(allowed: {', '.join(sorted(dem['scenes']))})")
    for key in ("width_scenes", "phi_scenes"):
        for index, name in enumerate(figures[key]):
            if name not in dem["scenes"]:
                raise ConfigError(f"dem.figures.{key}[{index}] = {name!r}: not a scene of dem.scenes "
                                  f"(allowed: {', '.join(sorted(dem['scenes']))})")
    if figures["profile_delta"] > figures["profile_phi"]:
        raise ConfigError(f"dem.figures.profile_delta = {figures['profile_delta']!r}: must not exceed "
                          f"profile_phi = {figures['profile_phi']!r} deg")
    calibration = config["calibration"]
    if calibration["check_mu_s"] not in calibration["mu_s"]:
        raise ConfigError(f"calibration.check_mu_s = {calibration['check_mu_s']!r}: must be one of "
                          f"calibration.mu_s {calibration['mu_s']}")
    fidelity = dem["fidelities"][fidelity_name]
    for name, scene in dem["scenes"].items():
        try:
            spec.validate_deposit(scenes.deposit_spec(dem, fidelity, scene["b"], dem["seed"]))
        except spec.SpecError as error:
            raise ConfigError(f"dem.scenes.{name} (b = {scene['b']!r} m) at fidelity {fidelity_name!r}: "
                              f"{error}") from None


def validate_config(config: dict, schema_path) -> dict:
    """Validate config in place (defaults filled) and return it; raise ConfigError if invalid."""
    schema = yaml.safe_load(Path(schema_path).read_text())
    validator = _with_defaults(jsonschema.Draft202012Validator)(schema)
    errors = sorted(validator.iter_errors(config), key=lambda e: list(map(str, e.absolute_path)))
    if errors:
        raise ConfigError(_describe(errors[0]) + (f" (and {len(errors) - 1} more)" if len(errors) > 1 else ""))
    for key, parameters in _parameter_sets(config):
        try:
            check_parameters(*(parameters[k] for k in ("H", "b", "gamma", "phi", "delta")),
                             parameters.get("q", 0.0))
        except ValueError as error:
            raise ConfigError(f"{key}: {error}") from None
    _check_dem(config)
    return config

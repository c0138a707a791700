"""Validation of the spec JSON of the two DEM stages, before anything is built.

Every failure is a SpecError whose one-line message names the key, the value and the
allowed range. Unknown keys and missing required keys are errors too. Units are in the key
names (m, m/s, N/m, kN/m3, s); friction values are coefficients (tan of the angle).
"""

from __future__ import annotations

import hashlib
import json
import math
from typing import NamedTuple

REQUIRED = object()
#: The default of a key that stays out of the validated spec when it is not given: a lever added
#: this way leaves the specs (and their hashes) of every run that does not use it as they were.
ABSENT = object()

#: Keys of a deposit spec in which a fill cut from a wider deposit may differ from its source
#: (workflow/yade/cut.py): the width, and the sync interval (the source ran with its own, the
#: cut's settles use the cut's; both are in the cut's hash).
CUT_KEYS = ("b_m", "sync_every_particle_steps")


class SpecError(ValueError):
    """A spec value the DEM stage refuses; the message is one line."""


class Param(NamedTuple):
    kind: type  # float or int
    lower: float
    upper: float
    lower_open: bool
    upper_open: bool
    default: object
    doc: str


def param(kind, lower, upper, lower_open=False, upper_open=False, default=REQUIRED, doc=""):
    return Param(kind, lower, upper, lower_open, upper_open, default, doc)


#: Run-control keys shared by every DEM stage (deposit, translate and the biaxial test).
RUN_CONTROL = {
    "damping": param(
        float, 0.0, 1.0, upper_open=True, doc="local (non-viscous) damping of NewtonIntegrator, dimensionless"
    ),
    "dt_safety": param(
        float,
        0.0,
        100.0,
        lower_open=True,
        doc="GlobalStiffnessTimeStepper safety factor; > 1 is unstable "
        "(kept allowed so the blow-up detector can be tested)",
    ),
    "tolerance": param(
        float,
        0.0,
        1.0,
        lower_open=True,
        upper_open=True,
        doc="equilibrium criterion: YADE unbalancedForce() (mean residual force "
        "over mean contact force) at or below this value",
    ),
    "sync_every_particle_steps": param(
        float,
        1.0,
        1e13,
        doc="particle-steps (discs x time steps) between sync points, at which every run saves its "
        "state and continues from the saved file, so that a resumed run gives the bytes of an "
        "uninterrupted one; checkpoints exist only there. It changes the trajectory in its last bits "
        "(a reload reorders the contacts), so it is part of the result",
    ),
    "max_steps": param(
        int, 1, 1e10, doc="safety cap on the total number of time steps of the run; reaching it is an error"
    ),
    "check_every_steps": param(int, 1, 1e6, default=200, doc="steps between equilibrium / blow-up checks"),
}

DEPOSIT = {
    "b_m": param(float, 0.0, 100.0, lower_open=True, doc="backfill width between the walls, m"),
    "H_m": param(float, 0.0, 100.0, lower_open=True, doc="fill height above the cushion, m"),
    "cushion_m": param(float, 0.0, 10.0, lower_open=True, doc="height of the fixed cushion layer under the fill, m"),
    "radius_min_m": param(float, 0.0, 1.0, lower_open=True, doc="smallest disc radius, m"),
    "radius_max_m": param(float, 0.0, 1.0, lower_open=True, doc="largest disc radius, m"),
    "seed": param(int, 0, 20_000_000, doc="random seed; layer k uses seed*100 + k + 1"),
    "n_layers": param(int, 1, 99, doc="number of horizontal layers deposited one after another"),
    "gamma_target_kN_m3": param(float, 1.0, 30.0, doc="unit weight the particle density is scaled to, kN/m3"),
    "mu_deposit": param(
        float,
        0.0,
        10.0,
        doc="grain-grain friction coefficient during deposition (walls are frictionless during deposition)",
    ),
    "kn_particle_N_m": param(float, 0.0, 1e12, lower_open=True, doc="particle normal stiffness (material value), N/m"),
    "ks_particle_N_m": param(float, 0.0, 1e12, lower_open=True, doc="particle shear stiffness (material value), N/m"),
    "kn_wall_N_m": param(float, 0.0, 1e13, lower_open=True, doc="wall normal stiffness (material value), N/m"),
    "ks_wall_N_m": param(float, 0.0, 1e13, lower_open=True, doc="wall shear stiffness (material value), N/m"),
    **RUN_CONTROL,
    "layer_tolerance": param(
        float,
        0.0,
        1.0,
        lower_open=True,
        upper_open=True,
        default=None,
        doc="equilibrium criterion of the layers before the last two: the "
        "next layer is placed once unbalancedForce() <= this value; the "
        "last two layers, the trim and the rescale settle to tolerance "
        "(none: tolerance for every layer)",
    ),
    "density_nominal_kg_m3": param(
        float,
        100.0,
        20000.0,
        default=1900.0,
        doc="particle density during deposition before the rescaling to gamma_target, kg/m3",
    ),
    "porosity_guess": param(
        float,
        0.05,
        0.6,
        default=0.18,
        doc="first guess of the settled porosity, used to size layer 1 (later layers use the porosity measured so far)",
    ),
    "cloud_solid_fraction": param(
        float, 0.05, 0.5, default=0.35, doc="solid area fraction of each generated (loose) layer cloud"
    ),
    "ks_while_frictionless_N_m": param(
        float,
        0.0,
        1e13,
        default=ABSENT,
        doc="shear stiffness of both materials while the deposition is frictionless (mu_deposit 0: "
        "the shear springs carry no force, and only the time step sees them), N/m; the wall run "
        "restores the configured ks on the materials and on every contact. Absent: ks as configured",
    ),
    "rebuild_strip_r_max": param(
        float,
        1.0,
        1000.0,
        default=ABSENT,
        doc="at the start of every phase after the first, re-create every disc in strips this many "
        "radius_max_m wide across x, by height in a strip, and let the collider find the contacts "
        "again (docs/performance.md, 'The order of contacts'); only with mu_deposit 0, where the "
        "contacts keep no memory. Absent: the discs stay in the order they were added",
    ),
}

TRANSLATE = {
    "mu_s": param(float, 0.0, 10.0, doc="grain-grain friction coefficient during loading"),
    "mu_w": param(float, 0.0, 10.0, doc="grain-wall friction coefficient (both walls)"),
    "wall_speed_m_s": param(
        float, 0.0, 10.0, lower_open=True, doc="speed of the retaining wall moving away from the fill, m/s"
    ),
    "displacement_m": param(float, 0.0, 1.0, lower_open=True, doc="total wall displacement, m (paper: 0.001 H)"),
    "shear_length_m": param(
        float,
        0.0,
        100.0,
        lower_open=True,
        default=None,
        doc="length L of the recorded inertial number I = (v / L) d sqrt(rho / p), m (analysis.shear_length_m); "
        "absent: the backfill width b",
    ),
    "rebuild_strip_r_max": param(
        float,
        1.0,
        1000.0,
        default=ABSENT,
        doc="before friction is set, re-create every disc in strips this many radius_max_m wide across "
        "x, by height in a strip, and let the collider find the contacts again: the contact loop then "
        "walks the packing in memory order (docs/performance.md, 'The order of contacts'); only from a "
        "frictionless deposit, whose contacts keep no memory. Absent: the deposit's order",
    ),
    "n_zones": param(int, 1, 1000, doc="number of equal measurement zones over the fill height"),
    "history_every_m": param(
        float, 0.0, 1.0, lower_open=True, doc="wall displacement between history rows while moving, m"
    ),
    **RUN_CONTROL,
    "plateau_window_fraction": param(
        float,
        0.0,
        0.5,
        lower_open=True,
        default=0.15,
        doc="each of the two trailing windows of the plateau test, as a fraction of the total displacement",
    ),
    "plateau_rel_change": param(
        float,
        0.0,
        1.0,
        lower_open=True,
        default=0.05,
        doc="plateau reached when the mean retaining-wall force of "
        "the last window differs from that of the window before "
        "by at most this fraction",
    ),
}


def describe_range(param: Param) -> str:
    """Allowed range as text, e.g. '(0, 100] (float)'."""

    def fmt(value):
        return f"{value:g}" if isinstance(value, float) else str(value)

    left = "(" if param.lower_open else "["
    right = ")" if param.upper_open else "]"
    return f"{left}{fmt(param.lower)}, {fmt(param.upper)}{right} ({param.kind.__name__})"


def _coerce(name: str, key: str, value, param: Param):
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise SpecError(f"{name} spec: key '{key}' = {value!r} is not a number; allowed {describe_range(param)}")
    if param.kind is int:
        if isinstance(value, float) and not value.is_integer():
            raise SpecError(f"{name} spec: key '{key}' = {value!r} is not an integer; allowed {describe_range(param)}")
        value = int(value)
    else:
        value = float(value)
        if not math.isfinite(value):
            raise SpecError(f"{name} spec: key '{key}' = {value!r} is not finite; allowed {describe_range(param)}")
    below = value <= param.lower if param.lower_open else value < param.lower
    above = value >= param.upper if param.upper_open else value > param.upper
    if below or above:
        raise SpecError(f"{name} spec: key '{key}' = {value!r} is outside the allowed range {describe_range(param)}")
    return value


def validate(spec, params: dict, name: str) -> dict:
    """Return a copy of spec with defaults filled and numbers coerced, or raise SpecError."""
    if not isinstance(spec, dict):
        raise SpecError(f"{name} spec: expected a JSON object, got {type(spec).__name__}")
    unknown = sorted(set(spec) - set(params))
    if unknown:
        raise SpecError(
            f"{name} spec: unknown key '{unknown[0]}' = {spec[unknown[0]]!r}; allowed keys: {', '.join(sorted(params))}"
        )
    out = {}
    for key, param in params.items():
        if key not in spec:
            if param.default is REQUIRED:
                raise SpecError(f"{name} spec: missing required key '{key}' (allowed {describe_range(param)})")
            if param.default is not ABSENT:
                out[key] = param.default
        else:
            out[key] = _coerce(name, key, spec[key], param)
    return out


#: Deposit keys that hold only for a frictionless deposition -> why.
FRICTIONLESS_ONLY = {
    "ks_while_frictionless_N_m": "the shear springs carry force once there is friction",
    "rebuild_strip_r_max": "the contacts carry shear forces that re-created ones would lose",
}


def validate_deposit(spec) -> dict:
    """Validated deposit spec (see DEPOSIT), including the cross-key checks."""
    out = validate(spec, DEPOSIT, "deposit")
    r_min, r_max = out["radius_min_m"], out["radius_max_m"]
    if r_min > r_max:
        raise SpecError(
            f"deposit spec: key 'radius_min_m' = {r_min!r} exceeds radius_max_m = {r_max!r}; allowed (0, radius_max_m]"
        )
    if out["b_m"] < 4.0 * r_max:
        raise SpecError(
            f"deposit spec: key 'b_m' = {out['b_m']!r} is narrower than "
            f"4 radius_max_m = {4 * r_max!r}; allowed [4 radius_max_m, 100]"
        )
    if out["cushion_m"] < 2.0 * r_max:
        raise SpecError(
            f"deposit spec: key 'cushion_m' = {out['cushion_m']!r} is below "
            f"2 radius_max_m = {2 * r_max!r}; allowed [2 radius_max_m, 10]"
        )
    layer = (out["H_m"] + out["cushion_m"]) / out["n_layers"]
    if layer < 4.0 * r_max:
        raise SpecError(
            f"deposit spec: key 'n_layers' = {out['n_layers']!r} gives layers of "
            f"{layer:g} m, thinner than 4 radius_max_m = {4 * r_max:g} m; allowed "
            f"[1, (H_m + cushion_m) / (4 radius_max_m)]"
        )
    if out["layer_tolerance"] is not None and out["layer_tolerance"] < out["tolerance"]:
        raise SpecError(
            f"deposit spec: key 'layer_tolerance' = {out['layer_tolerance']!r} is "
            f"below tolerance = {out['tolerance']!r}; allowed [tolerance, 1)"
        )
    for key, reason in FRICTIONLESS_ONLY.items():
        if key in out and out["mu_deposit"] != 0.0:
            raise SpecError(
                f"deposit spec: key '{key}' = {out[key]!r} with mu_deposit = {out['mu_deposit']!r}: {reason}; "
                "allowed only with mu_deposit 0"
            )
    if out["H_m"] < 4.0 * r_max:
        raise SpecError(
            f"deposit spec: key 'H_m' = {out['H_m']!r} is below 4 radius_max_m "
            f"= {4 * r_max!r}; allowed [4 radius_max_m, 100]"
        )
    return out


def validate_translate(spec, b_m: float | None = None) -> dict:
    """Validated translate spec (see TRANSLATE). b_m (m), when given, bounds the wall
    displacement from above (the wall may not move further than the backfill width)."""
    out = validate(spec, TRANSLATE, "translate")
    if out["history_every_m"] > out["displacement_m"]:
        raise SpecError(
            f"translate spec: key 'history_every_m' = {out['history_every_m']!r} "
            f"exceeds displacement_m = {out['displacement_m']!r}; allowed "
            f"(0, displacement_m]"
        )
    if b_m is not None and out["shear_length_m"] is not None and out["shear_length_m"] > b_m * (1 + 1e-12):
        raise SpecError(
            f"translate spec: key 'shear_length_m' = {out['shear_length_m']!r} "
            f"exceeds the deposit width b_m = {b_m!r}; allowed (0, b_m]"
        )
    if b_m is not None and out["displacement_m"] > b_m:
        raise SpecError(
            f"translate spec: key 'displacement_m' = {out['displacement_m']!r} "
            f"exceeds the deposit width b_m = {b_m!r}; allowed (0, b_m]"
        )
    return out


def load_json(path) -> object:
    """Parse a JSON file; a syntax error becomes a SpecError naming the file."""
    try:
        with open(path, encoding="utf-8") as handle:
            return json.load(handle)
    except json.JSONDecodeError as error:
        raise SpecError(f"spec file {path}: invalid JSON ({error})") from None
    except OSError as error:
        raise SpecError(f"spec file {path}: cannot read ({error.strerror})") from None


def spec_hash(spec: dict) -> str:
    """sha256 of the canonical JSON of a spec (sorted keys): identifies a run's inputs."""
    text = json.dumps(spec, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode("utf-8")).hexdigest()

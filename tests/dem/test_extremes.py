"""Stability at the edges of the fidelity study's range (issue 7): the narrowest width each
fidelity supports, the quasi-static limit of the wall speed, and the time-step safety factor
above which a run fails clearly. The config checks run before any job; the time-step check
runs the smoke scene in YADE (a few seconds per run)."""

from __future__ import annotations

import copy
import json
from pathlib import Path

import pytest
import yaml
from dem_helpers import SMOKE_TRANSLATE, run_script, write_spec

from narrowbackfill.plan.config import ConfigError, validate_config

ROOT = Path(__file__).resolve().parents[2]
SCHEMA = ROOT / "workflow/schemas/config.schema.yaml"
DEFAULT = yaml.safe_load((ROOT / "config/config.yaml").read_text())


def with_scene(b, fidelity="default", level_changes=None, study=None):
    config = copy.deepcopy(DEFAULT)
    config["fidelity"] = fidelity
    config["dem"]["scenes"]["edge"] = {"b": b, "mu_s": 1.5}
    config["dem"]["fidelities"][fidelity].update(level_changes or {})
    if study is not None:
        config["fidelity_study"] = study
    return validate_config(config, SCHEMA)


def accepted(b, fidelity):
    try:
        with_scene(b, fidelity)
        return True
    except ConfigError:
        return False


# The narrowest width of each fidelity level (m): paper keeps Table 1's radii, so b needs
# MIN_DIAMETERS_ACROSS = 5 mean diameters of 0.08 m; default and smoke shrink the radii to keep 16
# and 5 diameters across, down to the schema's 0.1 m.
NARROWEST = {"paper": 0.4, "default": 0.1, "smoke": 0.1}


@pytest.mark.parametrize("fidelity", sorted(NARROWEST))
def test_narrowest_width_of_each_fidelity(fidelity):
    """Accepted at the narrowest width, refused 5 mm below it (validating the config takes a
    quarter of a second, so no bisection)."""
    assert accepted(NARROWEST[fidelity], fidelity)
    assert not accepted(NARROWEST[fidelity] - 0.005, fidelity)


def test_too_few_particles_across_is_refused_with_a_message():
    with pytest.raises(ConfigError) as error:
        with_scene(0.35, "paper")
    message = str(error.value)
    assert message.startswith("dem.scenes.edge (b = 0.35 m) at fidelity 'paper':")
    assert "4.38 mean disc diameters fit across b = 0.35 m" in message and "at least 5" in message


def test_particle_cap_is_refused_with_a_message():
    # 100 diameters across a 1 m fill: radii x 0.125, about 92,000 discs.
    with pytest.raises(
        ConfigError,
        match=r"dem.scenes.\w+ \(b = 1.0 m\) at fidelity 'default': about [\d,]+ discs .* above the cap of 50,000",
    ):
        with_scene(1.0, "default", {"min_particles_across": 100})
    with_scene(1.0, "default", {"min_particles_across": 60})  # about 33,000: accepted


def test_estimated_particle_count_matches_a_deposit():
    """The estimate against the default deposit at b = 2 m (1,202 discs, porosity 0.227)."""
    from narrowbackfill.plan import resources, scenes

    spec = scenes.deposit_spec(DEFAULT["dem"], DEFAULT["dem"]["fidelities"]["default"], 2.0, 1)
    assert resources.deposit_particles(spec) == pytest.approx(1202, rel=0.1)


@pytest.mark.parametrize(
    "changes, refused",
    [
        ({"inertial_number": 1.0e-3}, False),
        ({"inertial_number": 1.5e-3}, True),
        ({"inertial_number": None, "wall_speed": 0.02}, False),  # I about 4e-4 at b = 1 m
        ({"inertial_number": None, "wall_speed": 0.2}, True),  # I about 4e-3 at b = 1 m
    ],
)
def test_wall_speed_above_the_quasi_static_limit_is_refused(changes, refused):
    level = {key: value for key, value in changes.items() if value is not None}
    config = copy.deepcopy(DEFAULT)
    default = config["dem"]["fidelities"]["default"]
    for key in [key for key, value in changes.items() if value is None]:
        default.pop(key)
    default.update(level)
    if refused:
        with pytest.raises(
            ConfigError,
            match=r"inertial number [\d.e+-]+ of the wall motion is above the "
            r"quasi-static limit 0.001",
        ):
            validate_config(config, SCHEMA)
    else:
        validate_config(config, SCHEMA)


def test_study_points_are_checked_like_fidelities():
    study = copy.deepcopy(DEFAULT["fidelity_study"])
    study["points"]["fast"] = {"base": "default", "overrides": {"inertial_number": 2e-3}}
    with pytest.raises(ConfigError, match=r"fidelity_study.reference_scene \(seed 1\) .* 'study-fast'.*quasi-static"):
        with_scene(1.0, study=study)
    study["points"]["fast"] = {"base": "nope"}
    with pytest.raises(ConfigError, match=r"fidelity_study.points.fast.base = 'nope': not a level"):
        with_scene(1.0, study=study)
    study["points"]["fast"] = {"base": "default", "overrides": {"radius_scale": 0.05}}
    with pytest.raises(ConfigError, match=r"fidelity_study.points.fast.overrides.radius_scale = 0.05: allowed range"):
        with_scene(1.0, study=study)
    study["points"].pop("fast")
    study["reference_point"] = "nothing"
    with pytest.raises(ConfigError, match=r"fidelity_study.reference_point = 'nothing': not a point"):
        with_scene(1.0, study=study)
    config = copy.deepcopy(DEFAULT)
    config["fidelity"] = "study-r25"  # a study level can be selected for the whole workflow
    validate_config(config, SCHEMA)


# Time-step safety factor. GlobalStiffnessTimeStepper's factor is 0.8 in every level and the
# config refuses more than 1 (schema); the spec accepts up to 100 so the edge can be probed.
# Measured on the smoke scene (262 discs, benchmarks scan in the README): 1.0 runs; from
# 1.05 to 2.0 the run never reaches equilibrium (at rest or relaxed; unbalanced force 0.005 to
# 0.7, an instability the damping bounds: no blow-up, max_steps stops it and says so); from 2.25
# the blow-up guard stops it (after 18,600 steps at 2.25, within 1,400 from 2.5: kinetic energy
# above the potential energy, or discs leaving the box).
STABLE_DT_SAFETY = 1.0


def test_config_refuses_a_time_step_safety_factor_above_one():
    config = copy.deepcopy(DEFAULT)
    config["dem"]["fidelities"]["default"]["dt_safety"] = 1.2
    with pytest.raises(ConfigError, match=r"dem.fidelities.default.dt_safety = 1.2: allowed range \(0, 1\]"):
        validate_config(config, SCHEMA)


@pytest.mark.parametrize(
    "dt_safety, outcome",
    [
        (STABLE_DT_SAFETY, "passes"),
        (1.5, "no equilibrium"),
        (3.0, "blow-up"),
    ],
)
def test_time_step_safety_factor_edges(dt_safety, outcome, deposit_copy, tmp_path):
    # max_steps counts from the deposit's last step: give the wall run 20,000 steps.
    deposit_steps = json.loads((Path(deposit_copy) / "sample.json").read_text())["steps"]
    max_steps = deposit_steps + 20_000
    spec = write_spec(tmp_path / "spec.json", SMOKE_TRANSLATE, dt_safety=dt_safety, max_steps=max_steps)
    out = tmp_path / "translate"
    proc = run_script("translate.py", "--spec", spec, "--deposit", deposit_copy, "--out", out, check=False, timeout=600)
    if outcome == "passes":
        assert proc.returncode == 0, proc.stderr[-2000:]
        meta = json.loads((out / "meta.json").read_text())
        assert meta["complete"] and meta["wall_displacement_m"] == pytest.approx(0.004)
        return
    assert proc.returncode == 3, proc.stderr[-2000:]
    assert not (out / "meta.json").exists()
    if outcome == "blow-up":
        assert "blow-up at step" in proc.stderr and "kinetic energy" in proc.stderr
    else:
        assert f"reached max_steps = {max_steps} before equilibrium" in proc.stderr

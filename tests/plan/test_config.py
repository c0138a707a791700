import copy
from pathlib import Path

import pytest
import yaml

from narrowbackfill.plan.config import ConfigError, validate_config

ROOT = Path(__file__).resolve().parents[2]
SCHEMA = ROOT / "workflow/schemas/config.schema.yaml"
DEFAULT = yaml.safe_load((ROOT / "config/config.yaml").read_text())


def validated(change):
    config = copy.deepcopy(DEFAULT)
    change(config)
    return validate_config(config, SCHEMA)


def test_default_config_is_valid_and_defaults_are_filled():
    config = copy.deepcopy(DEFAULT)
    del config["analytic"]["profile_points"]
    del config["analytic"]["study"]["q"]
    validate_config(config, SCHEMA)
    assert config["analytic"]["profile_points"] == 201
    assert config["analytic"]["study"]["q"] == 0.0


@pytest.mark.parametrize(
    "change, message",
    [
        (lambda c: c["analytic"]["study"].update(phi=95), "analytic.study.phi = 95: allowed range (0, 90) deg"),
        (lambda c: c["analytic"]["study"].update(b=-1), "analytic.study.b = -1: allowed range (0, 1000] m"),
        (lambda c: c["analytic"]["study"].update(phii=30), "analytic.study.phii: unknown key"),
        (lambda c: c.update(fidelty="smoke"), "fidelty: unknown key"),
        (lambda c: c["analytic"]["study"].update(H="high"), "analytic.study.H = 'high': must be of type number"),
        (
            lambda c: c["analytic"]["study"].update(H="8.5e0"),
            "analytic.study.H = '8.5e0': must be of type number (YAML reads an exponent without its sign",
        ),
        (lambda c: c["analytic"]["study"].update(delta=35), "analytic.study: delta = 35 is outside the allowed range"),
        (lambda c: c["analytic"]["sweeps"]["delta"].append(40), "analytic.sweeps.delta[4]: delta = 40"),
        (lambda c: c["analytic"]["location"]["phi"].update(to=10), "analytic.location.phi.to = 10: must exceed"),
        (lambda c: c["analytic"]["cases"]["case1"].pop("H"), "analytic.cases.case1: 'H' is a required property"),
        # beyond what discs without rolling resistance reach at any mu_s: refused before any job
        (lambda c: c["dem"]["scenes"]["b3_phi30"].update(phi=60.0), "dem.scenes.b3_phi30.phi = 60.0: above"),
        # a test that ends after its peak has no residual to calibrate on
        (
            lambda c: (
                c["calibration"].update(basis="residual"),
                c["dem"]["fidelities"]["default"]["biaxial"].update(peak_hold_strain=0.01),
            ),
            "dem.fidelities.default.biaxial.peak_hold_strain = 0.01 with calibration.basis = 'residual'",
        ),
        (
            lambda c: c["dem"]["fidelities"]["default"]["biaxial"].update(peak_hold_strain=0.7),
            "dem.fidelities.default.biaxial.peak_hold_strain = 0.7",
        ),
        # a sync point every few steps would spend the run saving and reloading its state
        (
            lambda c: c["dem"]["fidelities"]["smoke"].update(sync_every_particle_steps=10),
            "dem.fidelities.smoke.sync_every_particle_steps = 10: allowed range [1000, 10000000000000] particle-steps",
        ),
        # without friction the shear springs carry nothing; with it they carry the shear force
        (
            lambda c: (
                c["dem"]["material"].update(mu_deposit=0.3),
                c["dem"]["fidelities"]["default"].update(deposition_shear_stiffness="zero"),
            ),
            "fidelity 'default': deposition_shear_stiffness = 'zero' with dem.material.mu_deposit = 0.3",
        ),
        (
            lambda c: c["dem"]["fidelities"]["default"].update(deposition_shear_stiffness=False),
            "dem.fidelities.default.deposition_shear_stiffness = False",
        ),
        # re-created contacts would lose the shear forces a deposit with friction holds
        (
            lambda c: (
                c["dem"]["material"].update(mu_deposit=0.3),
                c["dem"]["fidelities"]["default"].update(deposition_shear_stiffness="configured"),
                c["dem"]["fidelities"]["default"].update(wall_run_body_order="strips"),
            ),
            "fidelity 'default': wall_run_body_order = 'strips' with dem.material.mu_deposit = 0.3",
        ),
        (
            lambda c: (
                c["dem"]["material"].update(mu_deposit=0.3),
                c["dem"]["fidelities"]["default"].update(
                    deposition_shear_stiffness="configured",
                    wall_run_body_order="as_deposited",
                    deposition_body_order="as_deposited",
                ),
                c["dem"]["fidelities"]["smoke"].update(deposition_body_order="strips"),
            ),
            "fidelity 'smoke': deposition_body_order = 'strips' with dem.material.mu_deposit = 0.3",
        ),
        # the default level's adopted frictionless-only keys: a frictional deposit alone is
        # refused, naming the first of them
        (
            lambda c: c["dem"]["material"].update(mu_deposit=0.3),
            "fidelity 'default': deposition_shear_stiffness = 'zero' with dem.material.mu_deposit = 0.3",
        ),
        (
            lambda c: c["dem"]["fidelities"]["default"].update(wall_run_body_order="morton"),
            "dem.fidelities.default.wall_run_body_order = 'morton'",
        ),
    ],
)
def test_bad_config_gives_one_line_naming_the_key(change, message):
    with pytest.raises(ConfigError) as error:
        validated(change)
    assert message in str(error.value)
    assert "\n" not in str(error.value)


@pytest.mark.parametrize("text", ["nan", "inf", "1e+1 m", "1_000"])
def test_text_that_is_not_an_unsigned_exponent_gets_no_yaml_hint(text):
    with pytest.raises(ConfigError) as error:
        validated(lambda c: c["analytic"]["study"].update(H=text))
    assert str(error.value).endswith(f"analytic.study.H = {text!r}: must be of type number")


def test_the_quasi_static_check_judges_a_wide_fill_by_its_wedge():
    """A fixed wall speed shears a wide fill's wedge, H cot(45 + phi/2) = 4.91 m at H = 8.5 m and
    phi = 30 deg, not its whole width: the refusal estimates I over that length."""
    import math

    from narrowbackfill.plan import config as config_module
    from narrowbackfill.plan import scenes

    level = {"wall_speed": 1e-3}
    deposit = scenes.deposit_spec(DEFAULT["dem"], DEFAULT["dem"]["fidelities"]["paper"], 8.0, 1)
    over_b = config_module.estimated_inertial_number(deposit, level, 15.2)
    over_wedge = config_module.estimated_inertial_number(deposit, level, 15.2, phi_deg=30.0)
    assert over_wedge == pytest.approx(over_b * 8.0 / (8.5 / math.tan(math.radians(60.0))), rel=1e-12)


def test_the_deposition_levers_change_the_deposit_spec_alone():
    from narrowbackfill.plan import scenes

    config = copy.deepcopy(DEFAULT)
    validate_config(config, SCHEMA)
    dem = config["dem"]
    assert dem["fidelities"]["default"]["deposition_shear_stiffness"] == "zero"  # adopted (docs/levers.md)
    level = {**dem["fidelities"]["default"], "deposition_shear_stiffness": "configured"}
    plain = scenes.deposit_spec(dem, level, 2.0, 1)
    assert "ks_while_frictionless_N_m" not in plain  # a lever that is off leaves the spec as it was
    assert scenes.deposit_spec(dem, dem["fidelities"]["default"], 2.0, 1)["ks_while_frictionless_N_m"] == 0.0
    levered = {**level, "deposition_shear_stiffness": "zero", "deposition_damping": 0.3, "deposition_tolerance": 1e-2}
    spec = scenes.deposit_spec(dem, levered, 2.0, 1)
    assert spec == {**plain, "ks_while_frictionless_N_m": 0.0, "damping": 0.3, "tolerance": 1e-2}
    scene = dem["scenes"]["b2_phi30"]
    assert scenes.translate_settings(dem, levered, scene, "paper") == scenes.translate_settings(
        dem, level, scene, "paper"
    )


@pytest.mark.parametrize(
    "seeds, level, message",
    [
        ({"min": 5, "max": 4}, {}, "dem.seeds: min = 5, max = 4; allowed 2 <= min <= max"),
        ({"min": 1, "max": 4}, {}, r"dem.seeds.min = 1: allowed range \[2, 100\]"),
        ({"min": 2, "max": 4, "rounds": 2}, {}, "dem.seeds.rounds: unknown key"),
        ({"min": 2}, {}, "dem.seeds: 'max' is a required property"),
        (
            {"min": 2, "max": 4, "decide_on": ["E_h"]},
            {},
            r"dem.seeds.decide_on.0 = 'E_h': allowed values \['slip_angle'",
        ),
        ({"min": 2, "max": 4}, {"deposit_cut": True}, "deposit_cut = true: seeds on demand deposit every width"),
    ],
)
def test_seeds_on_demand_that_cannot_run_are_refused_with_the_key(seeds, level, message):
    config = copy.deepcopy(DEFAULT)
    config["dem"]["seeds"] = seeds
    config["dem"]["fidelities"]["default"].update(level)
    with pytest.raises(ConfigError, match=message):
        validate_config(config, SCHEMA)


def test_each_body_order_key_changes_its_own_stage_spec_alone():
    from narrowbackfill.plan import scenes

    config = copy.deepcopy(DEFAULT)
    validate_config(config, SCHEMA)
    dem, level = config["dem"], config["dem"]["fidelities"]["default"]
    scene = dem["scenes"]["b8_phi30"]
    assert level["wall_run_body_order"] == "strips"  # adopted (docs/levers.md)
    as_deposited = {**level, "wall_run_body_order": "as_deposited"}
    plain = scenes.translate_settings(dem, as_deposited, scene, "plateau")
    assert "rebuild_strip_r_max" not in plain  # as_deposited: the spec is what it was before the key
    assert scenes.translate_settings(dem, level, scene, "plateau") == {**plain, "rebuild_strip_r_max": 4.0}
    assert scenes.deposit_spec(dem, as_deposited, 8.0, 1) == scenes.deposit_spec(dem, level, 8.0, 1)
    assert level["deposition_body_order"] == "strips"  # adopted (docs/levers.md)
    deposited_in_order = {**level, "deposition_body_order": "as_deposited"}
    plain = scenes.deposit_spec(dem, deposited_in_order, 8.0, 1)
    assert "rebuild_strip_r_max" not in plain
    assert scenes.deposit_spec(dem, level, 8.0, 1) == {**plain, "rebuild_strip_r_max": 4.0}
    assert scenes.translate_settings(dem, level, scene, "plateau") == scenes.translate_settings(
        dem, deposited_in_order, scene, "plateau"
    )

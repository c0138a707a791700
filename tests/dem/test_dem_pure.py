"""Pure helpers of the DEM stages (no YADE needed)."""

from __future__ import annotations

import json
import math
import os

import numpy as np
import pytest

from narrowbackfill.dem import analysis, runtime
from narrowbackfill.dem import spec as specmod

DEPOSIT_OK = {
    "b_m": 0.8,
    "H_m": 2.0,
    "cushion_m": 0.2,
    "radius_min_m": 0.03,
    "radius_max_m": 0.05,
    "seed": 1,
    "n_layers": 3,
    "gamma_target_kN_m3": 15.2,
    "mu_deposit": 0.5,
    "kn_particle_N_m": 75e6,
    "ks_particle_N_m": 62.5e6,
    "kn_wall_N_m": 2e9,
    "ks_wall_N_m": 2e9,
    "damping": 0.7,
    "dt_safety": 0.8,
    "tolerance": 1e-3,
    "sync_every_particle_steps": 2e8,
    "max_steps": 1000000,
}
TRANSLATE_OK = {
    "mu_s": 0.5,
    "mu_w": 0.5,
    "wall_speed_m_s": 0.01,
    "displacement_m": 0.004,
    "n_zones": 10,
    "history_every_m": 1e-4,
    "damping": 0.7,
    "dt_safety": 0.8,
    "tolerance": 1e-3,
    "sync_every_particle_steps": 2e8,
    "max_steps": 1000000,
}


# --- spec -----------------------------------------------------------------------------


def test_valid_specs_get_defaults_and_types():
    out = specmod.validate_deposit(DEPOSIT_OK)
    assert out["check_every_steps"] == 200 and isinstance(out["seed"], int)
    assert isinstance(out["b_m"], float)
    out = specmod.validate_translate(TRANSLATE_OK, b_m=0.8)
    assert out["plateau_window_fraction"] == 0.15


@pytest.mark.parametrize(
    "key, value, words",
    [
        ("radius_min_m", -0.01, ["radius_min_m", "-0.01", "(0, 1]"]),
        ("damping", 1.0, ["damping", "1.0", "[0, 1)"]),
        ("seed", 1.5, ["seed", "1.5", "integer"]),
        ("n_layers", True, ["n_layers", "True", "not a number"]),
        ("b_m", "wide", ["b_m", "'wide'"]),
        ("tolerance", float("nan"), ["tolerance", "nan"]),
        ("radius_min_m", 0.06, ["radius_min_m", "0.06", "radius_max_m"]),
        ("b_m", 0.1, ["b_m", "0.1", "4 radius_max_m"]),
        ("layer_tolerance", 1e-4, ["layer_tolerance", "0.0001", "below tolerance", "[tolerance, 1)"]),
    ],
)
def test_deposit_spec_errors_name_key_value_range(key, value, words):
    with pytest.raises(specmod.SpecError) as info:
        specmod.validate_deposit({**DEPOSIT_OK, key: value})
    message = str(info.value)
    assert "\n" not in message
    for word in words:
        assert word in message


def test_an_optional_lever_stays_out_of_a_spec_that_does_not_set_it():
    plain = specmod.validate_deposit(DEPOSIT_OK)
    assert "ks_while_frictionless_N_m" not in plain
    frictionless = {**DEPOSIT_OK, "mu_deposit": 0.0, "ks_while_frictionless_N_m": 0.0}
    assert specmod.validate_deposit(frictionless)["ks_while_frictionless_N_m"] == 0.0
    with pytest.raises(specmod.SpecError, match="'ks_while_frictionless_N_m' = 0.0 with mu_deposit = 0.5"):
        specmod.validate_deposit({**DEPOSIT_OK, "ks_while_frictionless_N_m": 0.0})


def test_unknown_and_missing_keys():
    with pytest.raises(specmod.SpecError, match="unknown key 'colour'"):
        specmod.validate_deposit({**DEPOSIT_OK, "colour": "red"})
    spec = dict(TRANSLATE_OK)
    del spec["mu_w"]
    with pytest.raises(specmod.SpecError, match="missing required key 'mu_w'"):
        specmod.validate_translate(spec)
    with pytest.raises(specmod.SpecError, match="history_every_m"):
        specmod.validate_translate({**TRANSLATE_OK, "history_every_m": 0.01})
    with pytest.raises(specmod.SpecError, match="b_m"):
        specmod.validate_translate({**TRANSLATE_OK, "displacement_m": 0.9}, b_m=0.8)


def test_load_json_and_hash(tmp_path):
    path = tmp_path / "bad.json"
    path.write_text("{not json")
    with pytest.raises(specmod.SpecError, match="invalid JSON"):
        specmod.load_json(path)
    assert specmod.spec_hash({"a": 1, "b": 2}) == specmod.spec_hash({"b": 2, "a": 1})


# --- analysis -------------------------------------------------------------------------


def test_disc_mass_inertia():
    m = analysis.disc_mass_kg(2000.0, 0.05)
    assert m == pytest.approx(2000.0 * math.pi * 0.0025)
    assert analysis.disc_inertia_kg_m2(m, 0.05) == pytest.approx(0.5 * m * 0.0025)


def test_disc_area_below_and_strip():
    r = 0.5
    assert analysis.disc_area_below(0.0, r, -1.0) == pytest.approx(0.0)
    assert analysis.disc_area_below(0.0, r, 1.0) == pytest.approx(math.pi * r * r)
    assert analysis.disc_area_below(0.0, r, 0.0) == pytest.approx(0.5 * math.pi * r * r)
    rng = np.random.default_rng(3)
    y = rng.uniform(0, 10, 50)
    radii = rng.uniform(0.1, 0.3, 50)
    total = analysis.disc_area_in_strip(y, radii, -1.0, 11.0)
    split = analysis.disc_area_in_strip(y, radii, -1.0, 4.2) + analysis.disc_area_in_strip(y, radii, 4.2, 11.0)
    assert total == pytest.approx(np.sum(np.pi * radii**2))
    assert split == pytest.approx(total)


def test_porosity_unit_weight_density_roundtrip():
    # one disc of radius 0.5 centred in a 1 x 1 strip
    n = analysis.porosity_in_strip([0.5], [0.5], 1.0, 0.0, 1.0)
    assert n == pytest.approx(1 - math.pi / 4)
    rho = analysis.density_for_unit_weight(15.2, 0.2)
    assert analysis.unit_weight_kN_m3(rho, 0.2) == pytest.approx(15.2)
    with pytest.raises(ValueError):
        analysis.porosity_in_strip([0.5], [0.5], 1.0, 1.0, 1.0)


def test_layer_particle_count():
    count = analysis.layer_particle_count(1.0, 1.0, 0.2, 0.03, 0.05)
    mean_area = math.pi * analysis.mean_square_radius_uniform(0.03, 0.05)
    assert count == round(0.8 / mean_area)
    assert analysis.mean_square_radius_uniform(1.0, 1.0) == pytest.approx(1.0)


def test_bin_wall_forces_sums_and_zones():
    base, H, n = 0.5, 2.0, 4  # fill from y = 0.5 to 2.5, zones 0.5 m
    y = [2.4, 2.6, 2.0, 1.9, 0.6, 0.4]  # 2.6 is above the top -> zone 0; 0.4 in the cushion
    fn = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]
    fs = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6]
    out = analysis.bin_wall_forces(y, fn, fs, base, H, n)
    assert list(out["contacts"]) == [2, 2, 0, 1]
    assert np.allclose(out["sigma_kPa"], np.array([3.0, 7.0, 0.0, 5.0]) / 0.5 / 1000)
    assert out["normal_N"] == pytest.approx(15.0)
    assert out["below_fill_normal_N"] == pytest.approx(6.0)
    assert out["below_fill_contacts"] == 1
    assert np.sum(out["sigma_kPa"]) * 0.5 * 1000 == pytest.approx(out["normal_N"])
    assert np.sum(out["tau_kPa"]) * 0.5 * 1000 == pytest.approx(out["shear_N"])
    assert list(analysis.zone_edges_depth_m(H, n)) == [0.0, 0.5, 1.0, 1.5, 2.0]


def test_resultant_height_and_K():
    assert analysis.resultant_height_m([1.0, 2.0], [1.0, 1.0], 0.0) == pytest.approx(1.5)
    assert analysis.resultant_height_m([0.2], [1.0], 0.5) != analysis.resultant_height_m(
        [0.2], [1.0], 0.5
    )  # nan: nothing above the base
    assert analysis.earth_pressure_coefficient(0.5 * 15.0 * 4.0, 15.0, 2.0) == pytest.approx(1.0)


def test_plateau_detection():
    d = np.linspace(0, 1e-2, 101)
    falling = 100.0 * np.exp(-d / 5e-3)
    out = analysis.detect_plateau(d, falling, 1e-2, 0.15, 0.05)
    assert not out["reached"] and out["onset_displacement_m"] is None
    levelled = 30.0 + 70.0 * np.exp(-d / 5e-4)
    out = analysis.detect_plateau(d, levelled, 1e-2, 0.15, 0.05)
    assert out["reached"]
    assert 2e-3 <= out["onset_displacement_m"] < 5e-3
    assert out["final_relative_change"] < 0.05
    assert "mean retaining-wall normal force" in out["criterion"]
    out = analysis.detect_plateau([0.0, 1e-3], [1.0, 1.0], 1e-3, 0.15, 0.05)
    assert not out["reached"]  # too few rows in the windows


def test_plateau_is_found_through_stick_slip_fluctuations():
    rng = np.random.default_rng(3)
    d = np.linspace(0, 4.25e-2, 101)
    force = 110.0 + 300.0 * np.exp(-d / 2e-3) + rng.normal(0.0, 10.0, d.size)
    out = analysis.detect_plateau(d, force, 4.25e-2, 0.15, 0.05)
    assert out["reached"]
    assert out["onset_displacement_m"] < 2.5e-2


def test_inertial_number_and_speed():
    i = analysis.inertial_number(1e-4, 1.0, 0.08, 1900.0, 64.6)
    assert i == pytest.approx(1e-4 * 0.08 * math.sqrt(1900.0 / 64600.0))
    v = analysis.speed_for_inertial_number(i, 1.0, 0.08, 1900.0, 64.6)
    assert v == pytest.approx(1e-4)


def test_motion_steps_exact_displacement():
    n, dt = analysis.motion_steps(8.5e-3, 1e-4, 1.7e-4)
    assert dt <= 1.7e-4 and n * 1e-4 * dt == pytest.approx(8.5e-3, rel=1e-12)
    assert n == math.ceil(8.5e-3 / (1e-4 * 1.7e-4))


# --- runtime --------------------------------------------------------------------------


def test_format_duration_and_eta():
    assert runtime.format_duration(12.34) == "12.3s"
    assert runtime.format_duration(245) == "4m05s"
    assert runtime.format_duration(3723) == "1h02m03s"
    assert runtime.format_duration(float("nan")) == "?"
    assert runtime.eta_seconds(0.25, 10.0) == pytest.approx(30.0)
    assert math.isnan(runtime.eta_seconds(0.0, 10.0))
    line = runtime.progress_line("deposit", 0.5, 10.0, "layer 3/9")
    assert line == "[deposit]  50.0% elapsed 10.0s ETA 10.0s layer 3/9"


def test_progress_emits_every_step_fraction():
    lines, now = [], [0.0]
    progress = runtime.Progress("p", lines.append, step_fraction=0.1, max_silence_s=100.0, clock=lambda: now[0])
    for k in range(1, 101):
        now[0] = k
        progress.update(k / 100)
    assert len(lines) == 10
    now[0] = 500.0
    assert progress.update(1.0)  # silence limit


def test_atomic_writes(tmp_path):
    runtime.atomic_write_json(
        tmp_path / "a.json", {"x": np.float64(1.5), "n": np.int64(2), "bad": float("nan"), "v": np.arange(2)}
    )
    assert json.loads((tmp_path / "a.json").read_text()) == {"bad": None, "n": 2, "v": [0, 1], "x": 1.5}
    runtime.atomic_save_npz(tmp_path / "f.npz", a=np.arange(3))
    first = (tmp_path / "f.npz").read_bytes()
    runtime.atomic_save_npz(tmp_path / "f.npz", a=np.arange(3))
    assert (tmp_path / "f.npz").read_bytes() == first  # deterministic bytes
    assert np.load(tmp_path / "f.npz")["a"].tolist() == [0, 1, 2]
    assert sorted(os.listdir(tmp_path)) == ["a.json", "f.npz"]  # no temporaries left

    class Boom(Exception):
        pass

    def failing(handle):
        handle.write(b"partial")
        raise Boom

    with pytest.raises(Boom):
        runtime._atomic(tmp_path / "c.txt", failing)
    assert sorted(os.listdir(tmp_path)) == ["a.json", "f.npz"]


def test_csv_text():
    text = runtime.csv_text(["a", "b", "c"], [[1, 0.1, "x"], [2, float("nan"), None]])
    assert text == "a,b,c\n1,0.1,x\n2,nan,nan\n"
    with pytest.raises(ValueError):
        runtime.csv_text(["a"], [[1, 2]])


def test_readme_documents_every_key_and_column():
    from pathlib import Path

    readme = (Path(__file__).resolve().parents[2] / "workflow" / "yade" / "README.md").read_text()
    for key in list(specmod.DEPOSIT) + list(specmod.TRANSLATE):
        assert key in readme, key
    for column in (
        *analysis.PROFILE_COLUMNS,
        *analysis.history_columns(1),
        "position0",
        "displacement",
        "radius",
        "fixed",
        "layer",
        "wall_displacement",
        "state_digest",
        "K0",
        "plateau",
    ):
        assert f"`{column}`" in readme, column


def test_a_deposit_rebuilt_in_strips_needs_a_frictionless_deposition():
    frictionless = {**DEPOSIT_OK, "mu_deposit": 0.0, "rebuild_strip_r_max": 4.0}
    assert specmod.validate_deposit(frictionless)["rebuild_strip_r_max"] == 4.0
    with pytest.raises(specmod.SpecError, match="'rebuild_strip_r_max' = 4.0 with mu_deposit"):
        specmod.validate_deposit({**DEPOSIT_OK, "mu_deposit": 0.3, "rebuild_strip_r_max": 4.0})
    with pytest.raises(specmod.SpecError, match="rebuild_strip_r_max"):
        specmod.validate_translate({**TRANSLATE_OK, "rebuild_strip_r_max": 0.5}, b_m=0.8)

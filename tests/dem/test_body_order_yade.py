"""A wall run that re-creates the discs in strips before friction is set (issue 27: faster steps,
the physics unchanged), run in YADE on a frictionless smoke deposit."""

from __future__ import annotations

import json

import numpy as np
import pytest
from dem_helpers import SMOKE_DEPOSIT, SMOKE_TRANSLATE, run_script, write_spec

pytestmark = pytest.mark.dem


@pytest.fixture(scope="module")
def frictionless_runs(frictionless_deposit, tmp_path_factory):
    """A frictionless deposit and two wall runs on it: as deposited, and re-created in strips."""
    folder = tmp_path_factory.mktemp("body_order")
    runs = {}
    for name, changes in (("as_deposited", {}), ("strips", {"rebuild_strip_r_max": 4.0})):
        translate = write_spec(folder / f"{name}.json", SMOKE_TRANSLATE, **changes)
        run_script("translate.py", "--spec", translate, "--deposit", frictionless_deposit, "--out", folder / name)
        runs[name] = folder / name
    return frictionless_deposit, runs


def test_the_rebuilt_run_reports_the_deposit_ids_layers_and_radii(frictionless_runs):
    deposit, runs = frictionless_runs
    layers = np.load(deposit / "layers.npz")
    field = np.load(runs["strips"] / "field.npz")
    by_id = np.argsort(field["id"])
    # every disc of the deposit once, under its own id, with its own radius and layer
    np.testing.assert_array_equal(field["id"][by_id], np.sort(layers["id"]))
    order = np.argsort(layers["id"])
    np.testing.assert_array_equal(field["radius"][by_id], layers["radius"][order])
    np.testing.assert_array_equal(field["layer"][by_id], layers["layer"][order])
    np.testing.assert_array_equal(field["fixed"][by_id], layers["fixed"][order])
    # and the discs were re-created: ids in the run's own order are not the deposit's
    assert not np.array_equal(field["id"], np.sort(field["id"]))


def test_the_rebuilt_run_holds_the_at_rest_state_of_the_deposit(frictionless_runs):
    _, runs = frictionless_runs
    meta = {name: json.loads((folder / "meta.json").read_text()) for name, folder in runs.items()}
    assert meta["strips"]["discs_rebuilt_in_strips_m"] == pytest.approx(4.0 * 0.05)
    assert "discs_rebuilt_in_strips_m" not in meta["as_deposited"]
    assert meta["strips"]["contacts_at_load"] == meta["as_deposited"]["contacts_at_load"]
    # the same packing with contacts found again: the at-rest force, not a trajectory, must agree
    e0 = {name: m["at_rest"]["retaining"]["normal_force_kN_per_m"] for name, m in meta.items()}
    assert e0["strips"] == pytest.approx(e0["as_deposited"], rel=0.03)
    assert meta["strips"]["dt_stepper_s"] == pytest.approx(meta["as_deposited"]["dt_stepper_s"], rel=0.02)


def test_a_rebuild_from_a_deposit_with_friction_is_refused(smoke_deposit, tmp_path):
    translate = write_spec(tmp_path / "strips.json", SMOKE_TRANSLATE, rebuild_strip_r_max=4.0)
    proc = run_script(
        "translate.py", "--spec", translate, "--deposit", smoke_deposit["dir"], "--out", tmp_path / "run", check=False
    )
    assert proc.returncode != 0
    assert "rebuild_strip_r_max" in proc.stderr and "mu_deposit = 0.5" in proc.stderr
    assert not (tmp_path / "run" / "meta.json").exists()


def test_a_deposition_rebuilt_between_phases_keeps_every_layer_and_compact_ids(frictionless_runs, tmp_path):
    deposit, _ = frictionless_runs
    spec = write_spec(tmp_path / "deposit.json", SMOKE_DEPOSIT, mu_deposit=0.0, rebuild_strip_r_max=4.0)
    run_script("deposit.py", "--spec", spec, "--out", tmp_path / "deposit")
    rebuilt = np.load(tmp_path / "deposit" / "layers.npz")
    plain = np.load(deposit / "layers.npz")
    # re-created after the trim, the discs take the ids after the three walls, without holes
    np.testing.assert_array_equal(rebuilt["id"], np.arange(3, 3 + len(rebuilt["id"])))
    assert not np.array_equal(plain["id"], np.arange(3, 3 + len(plain["id"])))
    assert set(rebuilt["layer"].tolist()) == set(plain["layer"].tolist()) == {0, 1, 2}
    sample = {
        name: json.loads((folder / "sample.json").read_text())
        for name, folder in (("rebuilt", tmp_path / "deposit"), ("plain", deposit))
    }
    # another trajectory of the same deposition: a packing of the same kind, not the same bits
    assert sample["rebuilt"]["porosity"] == pytest.approx(sample["plain"]["porosity"], abs=0.02)
    assert sample["rebuilt"]["layer_counts"][0] == sample["plain"]["layer_counts"][0]


def test_a_deposition_rebuild_with_friction_is_refused_before_yade_starts(tmp_path):
    spec = write_spec(tmp_path / "deposit.json", SMOKE_DEPOSIT, rebuild_strip_r_max=4.0)
    proc = run_script("deposit.py", "--spec", spec, "--out", tmp_path / "deposit", check=False)
    assert proc.returncode != 0
    assert "rebuild_strip_r_max" in proc.stderr and "mu_deposit = 0.5" in proc.stderr

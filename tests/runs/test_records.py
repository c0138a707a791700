"""The one reader of a wall run's records (narrowbackfill.runs.records)."""

import json
import math

import pytest
from run_records import deposit_sample, run_meta

from narrowbackfill.runs import records


def test_every_summary_column_is_a_quantity_the_reader_gives():
    row = records.summary_row(run_meta(), "b2", 1, "plateau")
    assert tuple(row) == records.SUMMARY_COLUMNS


def test_h0_over_H_divides_by_the_height_the_deposit_was_built_at():
    """meta.json carries the deposit's own H: a study point that scales the geometry has its own."""
    assert records.wall_run(run_meta(resultant_height_m=1.7, H_m=4.25))["h0_over_H_relaxed"] == pytest.approx(0.4)


def test_a_wall_that_no_contact_touches_has_no_h0_over_H():
    assert math.isnan(records.wall_run(run_meta(resultant_height_m=None))["h0_over_H_relaxed"])


def test_the_shear_length_of_a_run_recorded_before_the_wedge_rule_is_b():
    meta = run_meta(b_m=8.0)
    del meta["inertial_number_inputs"]
    assert records.wall_run(meta)["shear_length_m"] == 8.0


@pytest.mark.parametrize(
    "slip, theta, kind",
    [
        ({"found": True, "theta_deg": 61.0, "diffuse_band": None}, 61.0, "surface"),
        ({"found": False, "theta_deg": None, "diffuse_band": {"theta_deg": 64.0}}, 64.0, "band"),
        ({"found": False, "theta_deg": None, "diffuse_band": None}, math.nan, "none"),
        (None, math.nan, "none"),
    ],
)
def test_the_slip_angle_is_a_surface_or_a_band_and_the_surface_angle_only_a_surface(slip, theta, kind):
    angle = records.slip(slip)
    assert angle["theta_kind"] == kind
    assert angle["theta_deg"] == pytest.approx(theta, nan_ok=True)
    surface = theta if kind == "surface" else math.nan
    assert angle["theta_surface_deg"] == pytest.approx(surface, nan_ok=True)


def test_the_deposit_quantities_count_its_particle_steps():
    sample = deposit_sample(n_particles=1000, steps=5000)
    quantities = records.deposit(sample)
    assert quantities["deposit_steps"] == 5000 and quantities["deposit_particle_steps"] == 1000 * 5000
    assert quantities["diameter_mean_m"] == pytest.approx(0.08) and math.isnan(quantities["mu_deposit"])


def test_one_read_joins_the_three_files_and_a_missing_slip_reads_as_none_found(tmp_path):
    (tmp_path / "meta.json").write_text(json.dumps(run_meta()))
    (tmp_path / "sample.json").write_text(json.dumps(deposit_sample()))
    run = records.read_wall_run(tmp_path / "meta.json", tmp_path / "sample.json", tmp_path / "slip.json")
    assert run["theta_kind"] == "none" and run["deposit_steps"] == 5000 and run["E_relaxed_kN_per_m"] == 150.0

"""Calibration stage without YADE: q-p' fit, peak/residual extraction, the phi_of_mu table,
the monotone inverse and the biaxial spec."""

from __future__ import annotations

import json
import math
import subprocess
from pathlib import Path

import numpy as np
import pytest

from narrowbackfill.dem import biaxial
from narrowbackfill.dem.spec import SpecError
from narrowbackfill.runs import calibration as cal

REPO = Path(__file__).resolve().parents[2]

# The smoke biaxial test of tests/dem (by inertial number), and the same by strain rate.
SMOKE = json.loads((REPO / "workflow/yade/smoke_biaxial.json").read_text())
BY_RATE = {**{key: value for key, value in SMOKE.items() if key != "inertial_number"}, "strain_rate_1_s": 0.05}


# --- q-p' fit --------------------------------------------------------------------------


def test_fit_exact_line_gives_phi_and_zero_error():
    p = np.array([10.0, 20.0, 40.0])
    fit = cal.fit_friction_angle(p, math.sin(math.radians(36.0)) * p)
    assert fit["phi_deg"] == pytest.approx(36.0, abs=1e-12)
    assert fit["sin_phi"] == pytest.approx(0.5878, abs=1e-4)  # the paper's 0.588
    assert fit["phi_se_deg"] == pytest.approx(0.0, abs=1e-9)
    assert fit["n"] == 3


def test_fit_is_least_squares_through_origin_with_standard_error():
    p = np.array([10.0, 20.0, 40.0])
    q = np.array([7.0, 11.0, 24.0])
    slope = (10 * 7.0 + 20 * 11 + 40 * 24) / (100 + 400 + 1600)
    resid = q - slope * p
    se = math.sqrt(np.sum(resid**2) / 2 / 2100)
    fit = cal.fit_friction_angle(p, q)
    assert fit["sin_phi"] == pytest.approx(slope, rel=1e-12)
    assert fit["sin_phi_se"] == pytest.approx(se, rel=1e-12)
    assert fit["phi_deg"] == pytest.approx(math.degrees(math.asin(slope)), rel=1e-12)
    assert fit["phi_se_deg"] == pytest.approx(math.degrees(se / math.sqrt(1 - slope**2)), rel=1e-12)
    # no intercept: an ordinary regression with intercept would give another slope
    assert abs(fit["sin_phi"] - np.polyfit(p, q, 1)[0]) > 1e-3


def test_fit_single_point_and_refusals():
    fit = cal.fit_friction_angle([20.0], [10.0])
    assert fit["phi_deg"] == pytest.approx(30.0)
    assert math.isnan(fit["phi_se_deg"])
    with pytest.raises(ValueError, match="slope"):
        cal.fit_friction_angle([10.0, 20.0], [11.0, 22.0])  # q > p: no angle
    with pytest.raises(ValueError):
        cal.fit_friction_angle([10.0, 20.0], [1.0])
    with pytest.raises(ValueError):
        cal.fit_friction_angle([], [])


# --- peak and residual of one curve ----------------------------------------------------


def synthetic_curve():
    eps = np.linspace(0.0, 0.10, 101)
    ratio = np.where(eps <= 0.02, 0.6 * eps / 0.02, 0.35 + 0.25 * np.exp(-(eps - 0.02) / 0.01))
    p = 20.0 / (1.0 - ratio)  # constant sigma_3 = 20 kPa: p = s3 / (1 - q/p)
    return {"axial_strain": eps, "q_kPa": ratio * p, "p_kPa": p}, ratio


def test_peak_state_of_synthetic_curve():
    curve, ratio = synthetic_curve()
    peak = biaxial.peak_state(curve, window_strain=0.0)  # one row: the largest
    assert peak["window_rows"] == 1 and peak["raw_row"] == peak["row"] == 20
    assert peak["axial_strain"] == pytest.approx(0.02)
    assert peak["q_over_p"] == pytest.approx(0.6)
    assert peak["phi_deg"] == pytest.approx(math.degrees(math.asin(0.6)))
    assert peak["p_kPa"] == pytest.approx(50.0)
    assert peak["q_kPa"] == pytest.approx(30.0)


def test_peak_is_a_window_mean_not_one_noisy_row():
    eps = np.linspace(0.0, 0.10, 201)  # rows every 0.05 % strain
    smooth = 0.40 - 4.0 * (eps - 0.01) ** 2 - 0.4 * np.exp(-eps / 0.001)
    # stick-slip: every row off by about 0.005 in q/p (0.3 deg)
    ratio = smooth + np.random.default_rng(1).normal(0.0, 0.005, eps.size)
    p = 20.0 / (1.0 - ratio)
    curve = {"axial_strain": eps, "q_kPa": ratio * p, "p_kPa": p}
    peak = biaxial.peak_state(curve)
    assert peak["window_rows"] == 11  # 0.5 % strain over 0.05 % rows
    # the largest row rides on its noise; the window mean lies at the smooth curve's plateau
    assert peak["raw_q_over_p"] - 0.40 > 0.006
    assert peak["q_over_p"] == pytest.approx(0.40, abs=0.003)
    assert abs(peak["axial_strain"] - 0.01) < 0.008  # somewhere on the flat top
    assert peak["phi_deg"] == pytest.approx(math.degrees(math.asin(peak["q_over_p"])))
    assert peak["q_kPa"] / peak["p_kPa"] == pytest.approx(peak["q_over_p"])


def test_peak_window_rows_is_odd_and_at_least_one():
    assert biaxial.peak_window_rows([0.0, 0.001, 0.002, 0.003]) == 5
    assert biaxial.peak_window_rows([0.0, 0.0025, 0.005]) == 3  # 2 rows, made odd
    assert biaxial.peak_window_rows([0.0, 0.01, 0.02]) == 1
    assert biaxial.peak_window_rows([0.0, 0.001], window_strain=0.0) == 1


def test_residual_state_window():
    curve, ratio = synthetic_curve()
    res = biaxial.residual_state(curve, 0.10, 0.8)
    window = curve["axial_strain"] >= 0.08 - 1e-12
    assert res["n_rows"] == 21
    assert res["window_axial_strain"] == pytest.approx([0.08, 0.10])
    assert res["q_over_p"] == pytest.approx(np.mean(ratio[window]))
    assert res["p_kPa"] == pytest.approx(np.mean(curve["p_kPa"][window]))
    assert res["phi_deg"] == pytest.approx(math.degrees(math.asin(np.mean(ratio[window]))))
    with pytest.raises(ValueError, match="no curve row"):
        biaxial.residual_state({k: v[:50] for k, v in curve.items()}, 0.10, 0.8)


def test_peak_passed_waits_for_the_hold_strain_beyond_the_peak():
    curve, _ = synthetic_curve()  # peak at 2 % strain, rows every 0.1 %, a window of 5 rows
    upto = lambda strain: {k: v[curve["axial_strain"] <= strain + 1e-12] for k, v in curve.items()}  # noqa: E731
    assert biaxial.peak_state(upto(0.03))["row"] == 20
    assert not biaxial.peak_passed(upto(0.031), 0.01)  # 0.9 % beyond the window's end (2.2 %)
    assert biaxial.peak_passed(upto(0.032), 0.01)
    assert not biaxial.peak_passed(upto(0.10), 0.0)  # 0: the loading always runs to axial_strain_max
    # a rising curve has its peak at its newest rows: never passed
    assert not biaxial.peak_passed(upto(0.015), 0.001)


def test_peak_drop_keeps_a_curve_that_only_levels_off_running():
    curve, ratio = synthetic_curve()  # falls from 0.6 at 2 % to 0.35 at large strain
    upto = lambda strain: {k: v[curve["axial_strain"] <= strain + 1e-12] for k, v in curve.items()}  # noqa: E731
    assert biaxial.peak_passed(upto(0.032), 0.01, drop=0.05)  # q/p at 0.5 there: 17 % below
    assert not biaxial.peak_passed(upto(0.032), 0.01, drop=0.25)
    eps = np.linspace(0.0, 0.05, 51)
    level = 0.4 * (1.0 - np.exp(-eps / 0.004))  # rises and levels off: never 5 % below its largest window
    p = 20.0 / (1.0 - level)
    plateau = {"axial_strain": eps, "q_kPa": level * p, "p_kPa": p}
    assert not any(
        biaxial.peak_passed({k: v[: n + 1] for k, v in plateau.items()}, 0.005, drop=0.05) for n in range(2, eps.size)
    )


def test_a_curve_that_ended_after_its_peak_has_no_residual():
    curve, _ = synthetic_curve()
    short = {k: v[:31] for k, v in curve.items()}  # ended at 3 %, the residual window is 8-10 %
    summary = biaxial.curve_summary(short, 0.10, 0.8, ended_after_peak=True)
    assert summary["peak"] == biaxial.peak_state(short)
    assert summary["residual"]["measured"] is False and summary["residual"]["phi_deg"] is None
    with pytest.raises(ValueError, match="no curve row"):  # a test that should have run to the end
        biaxial.curve_summary(short, 0.10, 0.8)
    record = cal.record_of_test({"spec": {**SMOKE, "axial_strain_max": 0.10}, **summary})
    assert math.isnan(record["residual_p_kPa"]) and math.isnan(record["residual_q_kPa"])
    assert record["peak_q_kPa"] / record["peak_p_kPa"] == pytest.approx(summary["peak"]["q_over_p"])


def test_a_table_without_residuals_keeps_its_peaks_and_refuses_the_residual_basis():
    records = synthetic_records({0.1: 15.0, 0.5: 22.0, 1.5: 26.0})
    for record in records:
        record["residual_p_kPa"] = record["residual_q_kPa"] = float("nan")
    table = cal.phi_of_mu_table(records)
    assert table["phi_peak_deg"].tolist() == pytest.approx([15.0, 22.0, 26.0])
    assert table["phi_residual_deg"].isna().all()
    assert cal.mu_for_phi(table, 22.0) == pytest.approx(0.5)
    with pytest.raises(ValueError, match="peak_hold_strain"):
        cal.mu_for_phi(table, 12.0, basis="residual")
    assert cal.phi_by_pressure(records)["phi_residual_deg"].isna().all()


def test_peak_needs_a_loaded_row():
    with pytest.raises(ValueError, match="loaded"):
        biaxial.peak_state({"axial_strain": [0.0], "q_kPa": [0.0], "p_kPa": [20.0]})
    with pytest.raises(ValueError, match="q_kPa"):
        biaxial.peak_state({"axial_strain": [0.0], "p_kPa": [20.0]})


def test_record_of_test_from_meta_and_from_curve():
    curve, _ = synthetic_curve()
    spec = {**SMOKE, "axial_strain_max": 0.10}
    meta = {"spec": spec, **biaxial.curve_summary(curve, 0.10)}
    a = cal.record_of_test(meta)
    b = cal.record_of_test({"spec": spec}, curve=curve)
    assert a == pytest.approx(b, nan_ok=True)
    assert math.isnan(a["sigma_3_max_abs_rel_deviation"])  # a meta without sigma_3_held
    held = {"mean_abs_rel_deviation": 0.001, "max_abs_rel_deviation": 0.004}
    assert cal.record_of_test({**meta, "sigma_3_held": held})["sigma_3_max_abs_rel_deviation"] == 0.004
    assert a["mu_s"] == 1.5 and a["seed"] == 1 and a["confining_kPa"] == 20.0
    assert a["peak_q_kPa"] / a["peak_p_kPa"] == pytest.approx(biaxial.peak_state(curve)["q_over_p"])


# --- table -----------------------------------------------------------------------------


def synthetic_records(phi_of_mu, seeds=(1, 2, 3), pressures=(10.0, 20.0, 40.0), spread=1.0):
    records = []
    for mu, phi in phi_of_mu.items():
        for k, seed in enumerate(seeds):
            peak = math.sin(math.radians(phi + spread * (k - 1)))
            res = math.sin(math.radians(0.6 * phi))
            for p in pressures:
                records.append(
                    {
                        "mu_s": mu,
                        "seed": seed,
                        "confining_kPa": p,
                        "peak_p_kPa": 1.8 * p,
                        "peak_q_kPa": peak * 1.8 * p,
                        "peak_axial_strain": 0.02,
                        "residual_p_kPa": 1.4 * p,
                        "residual_q_kPa": res * 1.4 * p,
                    }
                )
    return records


def test_phi_of_mu_table_has_seed_means_and_standard_errors():
    phis = {0.1: 15.0, 0.5: 22.0, 1.5: 26.0}
    records = synthetic_records(phis)
    for k, record in enumerate(records):
        record["sigma_3_mean_abs_rel_deviation"] = 0.001 * (k % 3)
        record["sigma_3_max_abs_rel_deviation"] = 0.002 * (k % 5)
    table = cal.phi_of_mu_table(records)
    assert list(table.columns) == cal.TABLE_COLUMNS
    assert table["mu_s"].tolist() == [0.1, 0.5, 1.5]
    for _, row in table.iterrows():
        phi = phis[row["mu_s"]]
        seeds = [phi - 1.0, phi, phi + 1.0]  # each seed's fit through the origin, exact
        assert row["phi_peak_deg"] == pytest.approx(phi, abs=1e-9)
        assert row["phi_peak_std_deg"] == pytest.approx(np.std(seeds, ddof=1), abs=1e-9)
        assert row["phi_peak_se_deg"] == pytest.approx(np.std(seeds, ddof=1) / math.sqrt(3), abs=1e-9)
        sines = [math.sin(math.radians(s)) for s in seeds]
        assert row["sin_phi_peak"] == pytest.approx(np.mean(sines))
        assert row["sin_phi_peak_se"] == pytest.approx(np.std(sines, ddof=1) / math.sqrt(3))
        assert row["phi_residual_deg"] == pytest.approx(0.6 * phi, abs=1e-9)
        assert row["phi_residual_std_deg"] == pytest.approx(0.0, abs=1e-9)
        assert row["n_seeds"] == 3 and row["n_tests"] == 9
        assert row["pressures_kPa"] == "10;20;40"
    assert table["sigma_3_max_abs_rel_deviation"].max() == pytest.approx(0.008)
    assert 0 < table["sigma_3_mean_abs_rel_deviation"].iloc[0] < 0.002


def test_table_with_one_seed_has_nan_scatter():
    table = cal.phi_of_mu_table(synthetic_records({0.5: 22.0}, seeds=(7,), spread=0.0))
    assert math.isnan(table["phi_peak_std_deg"].iloc[0]) and math.isnan(table["phi_peak_se_deg"].iloc[0])
    assert table["phi_peak_deg"].iloc[0] == pytest.approx(22.0)
    assert math.isnan(table["sigma_3_max_abs_rel_deviation"].iloc[0])  # not recorded: nan, not 0


def test_phi_by_pressure_shows_a_stress_dependence():
    records = synthetic_records({0.5: 22.0}, spread=0.0)
    for record in records:  # a friction angle that falls by 1 deg per doubling of the pressure
        phi = 22.0 - math.log2(record["confining_kPa"] / 10.0)
        record["peak_q_kPa"] = math.sin(math.radians(phi)) * record["peak_p_kPa"]
    table = cal.phi_by_pressure(records)
    assert list(table.columns) == cal.PRESSURE_COLUMNS
    assert table["confining_kPa"].tolist() == [10.0, 20.0, 40.0]
    assert table["phi_peak_deg"].tolist() == pytest.approx([22.0, 21.0, 20.0])
    assert table["n_seeds"].tolist() == [3, 3, 3]
    assert table["phi_peak_se_deg"].tolist() == pytest.approx([0.0, 0.0, 0.0], abs=1e-9)


# --- monotone inverse ------------------------------------------------------------------

LINEAR = {
    "mu_s": [0.1, 0.2, 0.3, 0.5, 0.8, 1.5],
    "phi_peak_deg": [15 + 10 * m for m in (0.1, 0.2, 0.3, 0.5, 0.8, 1.5)],
    "phi_residual_deg": [10 + 4 * m for m in (0.1, 0.2, 0.3, 0.5, 0.8, 1.5)],
    "n_seeds": [1] * 6,
}


def test_mu_for_phi_reproduces_nodes_and_linear_data():
    assert cal.mu_for_phi(LINEAR, 20.0) == pytest.approx(0.5)
    assert cal.mu_for_phi(LINEAR, 21.5) == pytest.approx(0.65)
    assert cal.mu_for_phi(LINEAR, 30.0) == pytest.approx(1.5)
    assert cal.mu_for_phi(LINEAR, 12.0, basis="residual") == pytest.approx(0.5)
    assert cal.phi_for_mu(LINEAR, 0.65) == pytest.approx(21.5)


def test_mu_for_phi_is_monotone_between_nodes():
    table = {
        "mu_s": [0.1, 0.2, 0.3, 0.5, 0.8, 1.5],
        "phi_peak_deg": [14.0, 18.0, 20.5, 23.0, 24.5, 26.0],
        "n_seeds": [3] * 6,
    }
    targets = np.linspace(14.0, 26.0, 200)
    mus = [cal.mu_for_phi(table, t) for t in targets]
    assert np.all(np.diff(mus) > 0)
    assert mus[0] == pytest.approx(0.1) and mus[-1] == pytest.approx(1.5)


def test_target_outside_range_names_target_and_range():
    with pytest.raises(ValueError) as info:
        cal.mu_for_phi(LINEAR, 12.0)
    text = str(info.value)
    assert "12.0" in text and "[16.000, 30.000]" in text and "smaller mu_s" in text
    with pytest.raises(ValueError) as info:
        cal.mu_for_phi(LINEAR, 39.0)
    assert "39.0" in str(info.value) and "rolling resistance" in str(info.value)
    with pytest.raises(ValueError) as info:
        cal.mu_for_phi(LINEAR, 31.0)
    assert "larger mu_s" in str(info.value) and "not implemented" not in str(info.value)
    with pytest.raises(ValueError, match="basis"):
        cal.mu_for_phi(LINEAR, 20.0, basis="mean")


def test_non_monotone_table_is_made_monotone_by_the_documented_rule():
    table = {"mu_s": [0.1, 0.2, 0.3, 0.5], "phi_peak_deg": [15.0, 20.0, 19.0, 25.0], "n_seeds": [1, 1, 1, 1]}
    curve = cal.monotone_curve(table["mu_s"], table["phi_peak_deg"], table["n_seeds"])
    assert curve["adjusted"] is True
    assert curve["mu_s"].tolist() == pytest.approx([0.1, 0.25, 0.5])
    assert curve["phi_deg"].tolist() == pytest.approx([15.0, 19.5, 25.0])
    assert cal.mu_for_phi(table, 19.5) == pytest.approx(0.25)
    assert "isotonic" in curve["rule"]
    # weights pull the pooled value towards the better-sampled point
    weighted = cal.monotone_curve([0.1, 0.2, 0.3], [15.0, 20.0, 19.0], [1, 3, 1])
    assert weighted["phi_deg"][1] == pytest.approx((3 * 20 + 19) / 4)


def test_monotone_curve_refusals_and_order():
    unsorted = cal.monotone_curve([0.5, 0.1, 0.3], [25.0, 15.0, 20.0])
    assert unsorted["mu_s"].tolist() == [0.1, 0.3, 0.5] and unsorted["adjusted"] is False
    with pytest.raises(ValueError, match="repeat"):
        cal.monotone_curve([0.1, 0.1], [15.0, 16.0])
    with pytest.raises(ValueError, match="does not increase"):
        cal.monotone_curve([0.1, 0.2], [20.0, 18.0])


def test_isotonic_regression():
    y = cal.isotonic_increasing([1.0, 3.0, 2.0, 4.0, 0.0])
    assert y.tolist() == pytest.approx([1.0, 2.25, 2.25, 2.25, 2.25])
    assert np.all(np.diff(y) >= 0)


def test_table_to_inverse_end_to_end():
    table = cal.phi_of_mu_table(synthetic_records({0.1: 15.0, 0.5: 22.0, 1.5: 26.0}, spread=0.0))
    assert cal.mu_for_phi(table, 22.0) == pytest.approx(0.5)
    assert 0.1 < cal.mu_for_phi(table, 20.0) < 0.5


# --- biaxial spec ----------------------------------------------------------------------


def test_spec_defaults_and_rate():
    spec = biaxial.validate_biaxial(BY_RATE)
    assert spec["rolling_resistance"] == 0.0 and spec["check_every_steps"] == 200
    assert spec["inertial_number"] is None
    assert biaxial.strain_rate_of(spec) == 0.05
    rate = biaxial.strain_rate_of(biaxial.validate_biaxial(SMOKE))
    assert biaxial.inertial_number(rate, 0.08, 1900.0, 20.0) == pytest.approx(1e-3)
    assert biaxial.particle_count(spec) == round(1.0 * 2.0 * 0.82 / (math.pi * (0.03**2 + 0.03 * 0.05 + 0.05**2) / 3))


@pytest.mark.parametrize(
    "change, key",
    [
        ({"colour": 1}, "colour"),
        ({"mu_s": -1.0}, "mu_s"),
        ({"confining_kPa": 0}, "confining_kPa"),
        ({"axial_strain_max": 0.7}, "axial_strain_max"),
        ({"rolling_resistance": 0.3}, "rolling_resistance"),
        ({"radius_min_m": 0.06}, "radius_min_m"),
        ({"width_m": 0.2}, "width_m"),
        ({"seed": 1.5}, "seed"),
        ({"strain_rate_1_s": 0.05}, "inertial_number"),
        ({"output_points": 3}, "output_points"),
    ],
)
def test_spec_refusals_name_the_key(change, key):
    with pytest.raises(SpecError) as info:
        biaxial.validate_biaxial({**SMOKE, **change})
    assert f"'{key}'" in str(info.value)


def test_spec_needs_a_rate():
    spec = {k: v for k, v in SMOKE.items() if k != "inertial_number"}
    with pytest.raises(SpecError, match="neither"):
        biaxial.validate_biaxial(spec)
    with pytest.raises(SpecError, match="missing required key 'mu_s'"):
        biaxial.validate_biaxial({k: v for k, v in SMOKE.items() if k != "mu_s"})


@pytest.mark.skipif(not Path("/usr/bin/python3").exists(), reason="no Debian python")
def test_biaxial_spec_imports_in_debian_python_without_scipy():
    code = (
        f"import sys; sys.path.insert(0, {str(REPO / 'src')!r}); import narrowbackfill.dem.biaxial as b; "
        f"print(b.validate_biaxial({json.dumps(SMOKE)})['mu_s'])"
    )
    out = subprocess.run(["/usr/bin/python3", "-c", code], capture_output=True, text=True, timeout=60)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "1.5"


# --- the scenes' friction, and refusing what the table cannot reach ---------------------


def built_table(tmp_path):
    table = cal.phi_of_mu_table(synthetic_records({0.0: 14.0, 0.5: 25.0, 1.5: 33.0}))
    path = tmp_path / "phi_of_mu.csv"
    table.to_csv(path, index=False)
    return table, path


def test_scene_angles_give_the_calibrated_phi_of_mu_s_with_its_standard_error(tmp_path):
    table, _ = built_table(tmp_path)
    rows = cal.scene_angle_rows(
        {"a": {"b": 2.0, "phi": 30.0}, "c": {"b": 3.0, "mu_s": 0.5}, "far": {"b": 3.0, "mu_s": 4.0}}, table, "peak"
    )
    assert [row["scene"] for row in rows] == ["a", "c", "far"] and set(rows[0]) == set(cal.SCENE_ANGLE_COLUMNS)
    a, c, far = rows
    assert a["declared"] == "phi = 30 deg" and a["phi_declared_deg"] == 30.0
    assert 0.5 < a["mu_s"] < 1.5 and a["phi_deg"] == pytest.approx(30.0, abs=1e-6)
    assert a["phi_se_deg"] == pytest.approx(1.0 / math.sqrt(3), abs=1e-6)  # seeds -1, 0, +1 deg
    assert c["declared"] == "mu_s = 0.5" and math.isnan(c["phi_declared_deg"])
    assert c["phi_deg"] == pytest.approx(25.0) and c["phi_source"] == "calibration (peak)"
    assert math.isnan(far["phi_deg"]) and far["phi_source"].startswith("not calibrated")
    with pytest.raises(ValueError, match=r"dem.scenes.x.phi = 40.0.*reachable range \[14.000, 33.000\]"):
        cal.scene_angle_rows({"x": {"b": 2.0, "phi": 40.0}}, table, "peak")


def test_a_wall_scene_reads_its_mu_s_from_the_scene_angle_table_as_written(tmp_path):
    import pandas as pd

    from narrowbackfill.io import write_csv

    table, _ = built_table(tmp_path)
    rows = cal.scene_angle_rows({"a": {"b": 2.0, "phi": 30.0}, "c": {"b": 3.0, "mu_s": 0.5}}, table, "peak")
    path = tmp_path / "scene_angles.csv"
    write_csv(pd.DataFrame(rows, columns=cal.SCENE_ANGLE_COLUMNS), path)
    # the value the CSV holds (15 significant digits), so that the wall run's spec and the report agree
    assert cal.scene_mu_s(path, "a") == float(f"{rows[0]['mu_s']:.15g}")
    assert cal.scene_mu_s(path, "c") == 0.5
    with pytest.raises(KeyError, match="'b' is not in"):
        cal.scene_mu_s(path, "b")


def test_a_built_table_refuses_unreachable_scenes_of_its_own_grid_only(tmp_path):
    _, path = built_table(tmp_path)
    table = cal.read_table(path)
    assert table["mu_s"].tolist() == [0.0, 0.5, 1.5] and table["pressures_kPa"] == ["10;20;40"] * 3
    grid = {"mu_s": [1.5, 0.0, 0.5], "pressures": [40, 10, 20], "seeds": [1, 2, 3]}
    assert cal.table_matches_calibration(table, grid)
    for other in ({"mu_s": [0.0, 0.5, 1.5, 3.0]}, {"pressures": [10, 20]}, {"seeds": [1]}):
        assert not cal.table_matches_calibration(table, {**grid, **other})
    scenes = {"ok": {"b": 2.0, "phi": 30.0}, "steep": {"b": 2.0, "phi": 60.0}, "given": {"b": 2.0, "mu_s": 9.0}}
    problems = cal.unreachable_scenes(scenes, table, "peak")
    assert len(problems) == 1
    assert "dem.scenes.steep.phi = 60.0" in problems[0] and "[14.00, 33.00]" in problems[0]

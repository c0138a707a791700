"""Seed ensembles of DEM results: statistics, the per-scene and per-zone tables, interval checks."""

import math

import numpy as np
import pandas as pd
import pytest

from narrowbackfill.reporting import checks
from narrowbackfill.runs import ensemble


def test_seed_statistics_give_mean_scatter_standard_error_and_t_interval():
    stats = ensemble.seed_statistics([140.0, 150.0, 145.0])
    assert stats["n"] == 3 and stats["mean"] == pytest.approx(145.0)
    assert stats["std"] == pytest.approx(5.0) and stats["se"] == pytest.approx(5.0 / math.sqrt(3))
    half = 4.302653 * 5.0 / math.sqrt(3)  # t(0.975, 2)
    assert stats["low"] == pytest.approx(145.0 - half, rel=1e-6) and stats["high"] == pytest.approx(
        145.0 + half, rel=1e-6
    )


def test_one_seed_or_none_has_no_scatter_and_no_interval():
    one = ensemble.seed_statistics([3.0, float("nan"), None])
    assert one["n"] == 1 and one["mean"] == 3.0 and math.isnan(one["se"]) and math.isnan(one["low"])
    none = ensemble.seed_statistics([float("nan")])
    assert none["n"] == 0 and math.isnan(none["mean"])


def test_the_interval_covers_the_true_mean_about_95_percent_of_the_time():
    rng = np.random.default_rng(7)
    hits = 0
    for _ in range(2000):
        stats = ensemble.seed_statistics(rng.normal(10.0, 2.0, 3))
        hits += stats["low"] <= 10.0 <= stats["high"]
    assert 0.93 < hits / 2000 < 0.97


def summary(seeds=(1, 2, 3)):
    rows = []
    for scene, b in (("b2", 2.0), ("b4", 4.0)):
        for seed in seeds:
            for stop in ("paper", "plateau"):
                rows.append(
                    {
                        "scene": scene,
                        "seed": seed,
                        "stop": stop,
                        "b_m": b,
                        "H_m": 8.5,
                        "mu_s": 0.7,
                        "E_relaxed_kN_per_m": 100.0 + 10 * seed + b,
                        "h0_over_H_relaxed": 0.40 + 0.01 * seed,
                        "mobilised_friction_retaining": math.tan(math.radians(20.0 + seed)),
                        "plateau_onset_m": 0.01 * seed if stop == "plateau" else float("nan"),
                        "plateau_reached": stop == "plateau",
                        "E_end_of_motion_kN_per_m": 90.0,
                        "gamma_kN_m3": 15.2,
                        "K0": 0.9,
                        "wall_speed_m_s": 0.002,
                        "porosity": 0.16,
                    }
                )
    return pd.DataFrame(rows)


def slips():
    out = {}
    for scene in ("b2", "b4"):
        for seed in (1, 2, 3):
            for stop in ("paper", "plateau"):
                if seed == 1:
                    slip = {"found": True, "theta_deg": 60.0, "diffuse_band": None}
                elif seed == 2:
                    slip = {"found": False, "theta_deg": None, "diffuse_band": {"theta_deg": 64.0}}
                else:
                    slip = {"found": False, "theta_deg": None, "diffuse_band": None}
                out[(scene, seed, stop)] = slip
    return out


def test_scene_ensemble_averages_each_scene_and_stop_and_counts_surfaces_and_bands():
    table = ensemble.scene_ensemble(summary(), slips()).set_index(["scene", "stop"])
    row = table.loc[("b2", "plateau")]
    assert row["n_seeds"] == 3 and row["seeds"] == "1;2;3"
    assert row["E_relaxed_kN_per_m_mean"] == pytest.approx(122.0) and row["E_relaxed_kN_per_m_std"] == pytest.approx(
        10.0
    )
    assert row["delta_mobilised_deg_mean"] == pytest.approx(22.0)
    assert row["plateau_onset_over_H_mean"] == pytest.approx(0.02 / 8.5)
    assert (row["n_surface"], row["n_band"], row["n_none"]) == (1, 1, 1)
    assert row["theta_deg_n"] == 2 and row["theta_deg_mean"] == pytest.approx(62.0)  # the surface and the band
    assert row["plateau_reached"] == 3 and table.loc[("b2", "paper"), "plateau_reached"] == 0


def test_profile_ensemble_averages_each_zone_over_the_seeds():
    rows = []
    for seed in (1, 2):
        for zone in range(3):
            rows.append(
                {
                    "scene": "b2",
                    "seed": seed,
                    "stop": "plateau",
                    "wall": "retaining",
                    "zone": zone,
                    "z_top_m": zone,
                    "z_bottom_m": zone + 1,
                    "z_centre_m": zone + 0.5,
                    "sigma_x_kPa": 10.0 * (zone + 1) + seed,
                    "tau_kPa": 1.0,
                }
            )
    table = ensemble.profile_ensemble(pd.DataFrame(rows))
    assert len(table) == 3 and table["sigma_x_kPa_n"].tolist() == [2, 2, 2]
    assert table["sigma_x_kPa_mean"].tolist() == pytest.approx([11.5, 21.5, 31.5])
    assert table["sigma_x_kPa_se"].tolist() == pytest.approx([0.5, 0.5, 0.5])


def test_an_ensemble_check_decides_on_the_interval():
    near = checks.ensemble_check("near", {"mean": 61.0, "low": 59.0, "high": 63.0, "n": 3}, 60.0, 3.0, "s")
    assert near["passed"] and near["verdict"] == "consistent"
    off = checks.ensemble_check("off", {"mean": 70.0, "low": 68.0, "high": 72.0, "n": 3}, 60.0, 3.0, "s")
    assert not off["passed"] and off["verdict"] == "excludes"
    # biased beyond the claim but within the tolerance: passes, and says the interval excludes the claim
    close = checks.ensemble_check("close", {"mean": 62.0, "low": 61.0, "high": 63.0, "n": 3}, 60.0, 3.0, "s")
    assert close["passed"] and close["verdict"] == "excludes"
    one = checks.ensemble_check("one", {"mean": 61.0, "low": math.nan, "high": math.nan, "n": 1}, 60.0, 3.0, "s")
    assert one["passed"] and one["verdict"] == "undecided"
    missing = checks.ensemble_check(
        "none", {"mean": math.nan, "low": math.nan, "high": math.nan, "n": 0}, 60.0, 3.0, "s"
    )
    assert not missing["passed"] and missing["verdict"] == "no value"
    assert set(near) == set(checks.COLUMNS)


def test_slip_checks_on_the_ensemble_and_the_slope_against_the_width():
    table = ensemble.scene_ensemble(summary(), slips())
    rows = checks.slip_checks(table, {"b2": 30.0, "b4": 30.0}, ["b2", "b4"], 3.0)
    names = [row["check"] for row in rows]
    assert any(
        "b2 at the plateau stop" in name and "1 surface(s), 1 diffuse band(s), 1 neither, of 3 seeds" in name
        for name in names
    )
    theta = next(row for row in rows if row["scene"] == "b2" and row["stop"] == "plateau")
    assert theta["published"] == 60.0 and theta["reproduced"] == pytest.approx(62.0) and theta["n"] == 2
    assert theta["claim"] == "slip_angle"
    # two widths are too few for a slope: none is reported
    assert not any(row["claim"] == "slip_angle_width" for row in rows)


def test_the_width_slope_of_theta_is_found_with_its_interval():
    rows = []
    for b, theta in ((2.0, 60.0), (4.0, 62.0), (6.0, 64.0), (8.0, 66.0)):
        rows.append(
            {
                "scene": f"b{b:g}",
                "stop": "plateau",
                "b_m": b,
                "n_seeds": 3,
                "n_surface": 3,
                "n_band": 0,
                "theta_deg_mean": theta,
                "theta_deg_se": 0.5,
                "theta_deg_n": 3,
                "theta_deg_low": theta - 2,
                "theta_deg_high": theta + 2,
            }
        )
    table = pd.DataFrame(rows)
    result = checks.slip_checks(table, {row["scene"]: 30.0 for row in rows}, table["scene"], 3.0)
    slope = next(row for row in result if row["claim"] == "slip_angle_width")
    assert slope["reproduced"] == pytest.approx(6.0)  # 1 deg/m over 6 m
    assert slope["verdict"] == "excludes" and not slope["passed"]

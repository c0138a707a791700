"""Seed ensembles of DEM results: statistics, the per-scene and per-zone tables, interval checks."""

import math

import numpy as np
import pandas as pd
import pytest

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
                        "mobilised_friction_stable": math.tan(math.radians(2.0 * seed)),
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


def profile_rows(contacts=20, zones=3, seeds=(1, 2)):
    rows = []
    for seed in seeds:
        for zone in range(zones):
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
                    "contacts": contacts,
                }
            )
    return pd.DataFrame(rows)


def test_profile_ensemble_averages_each_zone_over_the_seeds():
    table = ensemble.profile_ensemble(profile_rows())
    assert len(table) == 3 and table["sigma_x_kPa_n"].tolist() == [2, 2, 2]
    assert table["sigma_x_kPa_mean"].tolist() == pytest.approx([11.5, 21.5, 31.5])
    assert table["sigma_x_kPa_se"].tolist() == pytest.approx([0.5, 0.5, 0.5])
    assert set(table["zones_merged"]) == {1}


def test_zones_with_few_contacts_are_merged_until_each_holds_enough():
    # 6 zones of 3 contacts: merged in pairs gives 6 (< 10), in threes 9, in sixes 18
    table = ensemble.profile_ensemble(profile_rows(contacts=3, zones=6))
    assert len(table) == 1 and table["zones_merged"].iloc[0] == 6
    assert table["z_top_m"].iloc[0] == 0 and table["z_bottom_m"].iloc[0] == 6 and table["z_centre_m"].iloc[0] == 3
    assert table["contacts_mean"].iloc[0] == 18
    # the merged zone's stress is the mean of its equally high zones: (10 + ... + 60) / 6 + seed
    assert table["sigma_x_kPa_mean"].iloc[0] == pytest.approx(35.0 + 1.5)
    table = ensemble.profile_ensemble(profile_rows(contacts=4, zones=6))
    assert table["zones_merged"].tolist() == [3, 3] and table["sigma_x_kPa_mean"].tolist() == pytest.approx(
        [21.5, 51.5]
    )


def test_the_run_table_gives_each_run_its_slip_angle_and_both_walls_friction():
    runs = ensemble.run_table(summary(), slips())
    assert list(runs.columns) == list(ensemble.RUN_TABLE_COLUMNS) and len(runs) == 12
    first = runs[(runs["scene"] == "b2") & (runs["stop"] == "plateau")].set_index("seed")
    assert first["theta_kind"].tolist() == ["surface", "band", "none"]
    assert first.loc[2, "theta_deg"] == 64.0 and math.isnan(first.loc[3, "theta_deg"])
    assert first["delta_stable_deg"].tolist() == pytest.approx([2.0, 4.0, 6.0])

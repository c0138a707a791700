"""The fidelity study's pure functions (narrowbackfill.study: design, statistics, tables) on synthetic data."""

import copy
import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml
from run_records import deposit_sample, run_meta

from narrowbackfill.runs import records
from narrowbackfill.study import design, statistics, tables

ROOT = Path(__file__).resolve().parents[2]
DEFAULT = yaml.safe_load((ROOT / "config/config.yaml").read_text())


def test_study_fidelities_apply_overrides_and_swap_the_speed_choice():
    dem, study = copy.deepcopy(DEFAULT["dem"]), copy.deepcopy(DEFAULT["fidelity_study"])
    study["points"] = {
        "a": {"base": "paper", "overrides": {"inertial_number": 5e-6, "radius_scale": 1.2}},
        "b": {"base": "default", "overrides": {}},
        "c": {"base": "default", "overrides": {"wall_speed": 1e-3}},
    }
    levels = design.study_fidelities(dem, study)
    assert set(levels) == {"study-a", "study-b", "study-c"}
    assert levels["study-a"]["inertial_number"] == 5e-6 and "wall_speed" not in levels["study-a"]
    assert (
        levels["study-a"]["radius_scale"] == 1.2
        and levels["study-a"]["n_layers"] == dem["fidelities"]["paper"]["n_layers"]
    )
    assert levels["study-b"] == dem["fidelities"]["default"]
    assert levels["study-c"]["wall_speed"] == 1e-3 and "inertial_number" not in levels["study-c"]
    assert dem["fidelities"]["paper"]["wall_speed"] == 1e-4  # the base is not modified
    assert design.named_levels(levels, {**dem["fidelities"], **levels}) == {"b": "default"}


def test_study_scenes_and_runs_cover_every_point_and_seed():
    study = {
        "reference_scene": {"b": 2.0, "mu_s": 1.5},
        "seeds": [1, 2],
        "stops": ["plateau"],
        "points": {"x": {"base": "default"}, "y": {"base": "default", "seeds": [3]}},
    }
    assert design.study_scenes(study) == {f"study-seed{n}": {"b": 2.0, "mu_s": 1.5, "seed": n} for n in (1, 2, 3)}
    assert design.study_runs(study) == [
        ("x", "study-x", "study-seed1", "plateau", 1),
        ("x", "study-x", "study-seed2", "plateau", 2),
        ("y", "study-y", "study-seed3", "plateau", 3),
    ]


def test_pareto_front_against_brute_force():
    rng = np.random.default_rng(0)
    for _ in range(50):
        n = int(rng.integers(1, 12))
        cost = rng.integers(1, 6, n).astype(float)  # ties on purpose
        error = rng.integers(1, 6, n).astype(float)
        error[rng.random(n) < 0.1] = np.nan
        front = statistics.pareto_front(cost, error)
        for i in range(n):
            dominated = any(
                np.isfinite(error[j])
                and cost[j] <= cost[i]
                and error[j] <= error[i]
                and (cost[j] < cost[i] or error[j] < error[i])
                for j in range(n)
            )
            assert front[i] == (np.isfinite(error[i]) and not dominated)


def test_pareto_front_simple_case():
    front = statistics.pareto_front([1, 2, 3, 4, 2], [5, 3, 4, 1, 3])
    assert front.tolist() == [True, True, False, True, True]  # equal points do not dominate each other


def test_noise_floor_is_the_scatter_of_a_difference_of_means():
    assert statistics.noise_floor(2.0, 3, 3) == pytest.approx(2.0 * np.sqrt(2 / 3))
    # Monte Carlo: the difference of two 3-seed means of N(0, 1) has that standard deviation.
    rng = np.random.default_rng(1)
    samples = rng.normal(size=(200_000, 3)).mean(axis=1) - rng.normal(size=(200_000, 3)).mean(axis=1)
    assert samples.std() == pytest.approx(statistics.noise_floor(1.0, 3, 3), rel=0.01)


def test_noise_floor_takes_the_point_scatter_where_it_was_measured():
    # Welch: a 3-seed point scattering 3 times the reference widens the floor.
    assert statistics.noise_floor(1.0, 3, 3, 3.0) == pytest.approx(np.sqrt(9 / 3 + 1 / 3))
    rng = np.random.default_rng(2)
    samples = (3.0 * rng.normal(size=(200_000, 3))).mean(axis=1) - rng.normal(size=(200_000, 2)).mean(axis=1)
    assert samples.std() == pytest.approx(statistics.noise_floor(1.0, 3, 2, 3.0), rel=0.01)
    # One seed (no scatter of its own, NaN) or no measurement: the reference's scatter stands in.
    assert statistics.noise_floor(1.0, [1, 3], 3, [np.nan, np.nan]).tolist() == pytest.approx(
        [np.sqrt(1 + 1 / 3), np.sqrt(2 / 3)]
    )


def test_rankine_profile():
    assert statistics.rankine_sigma_x_kPa([0.0, 2.0], 15.0, 30.0) == pytest.approx([0.0, 10.0])


def study_row(point, seed, E_h, particle_steps, n_particles=1000, **changes):
    """One run of the study's runs table, as study.tables writes it (the columns point_summary reads)."""
    return {
        "point": point,
        "seed": seed,
        "E_relaxed_kN_per_m": E_h,
        "h0_over_H_relaxed": 0.4,
        "theta_surface_deg": 60.0,
        "delta_retaining_deg": 20.0,
        "delta_stable_deg": 3.0,
        "particle_steps": particle_steps,
        "wall_s": 1.0,
        "engine_wall_s": 1.0,
        "contacts_per_zone_mean": 3.0,
        "inertial_number": 1e-5,
        "n_particles": n_particles,
        "plateau_reached": True,
        **changes,
    }


def _synthetic(reference_scatter=1.0, offset=0.0, n_zones=10, seed=2):
    """Three points x three seeds: the reference, a copy with the same scatter, and a biased one."""
    rng = np.random.default_rng(seed)
    z = np.linspace(0.25, 8.25, n_zones)
    truth = 0.4 * 15.0 * z
    rows, profiles = [], []
    for point, bias in (("ref", 0.0), ("same", 0.0), ("biased", offset)):
        for s in (1, 2, 3):
            noise = rng.normal(scale=reference_scatter)
            rows.append(
                study_row(
                    point,
                    s,
                    200.0 + bias * 10 + noise,
                    {"ref": 9e8, "same": 3e8, "biased": 1e8}[point] * (1 + 0.01 * s),
                    h0_over_H_relaxed=0.4 + 0.01 * noise,
                    theta_surface_deg=60.0 + noise,
                    wall_s=10.0,
                    engine_wall_s=8.0,
                )
            )
            profiles.append(truth + bias + rng.normal(scale=reference_scatter, size=n_zones))
    return pd.DataFrame(rows), np.stack(profiles), statistics.rankine_sigma_x_kPa(z, 15.0, 30.0)


def test_run_errors_exact_values():
    table = pd.DataFrame(
        {
            "point": ["ref", "ref", "p"],
            "seed": [1, 2, 1],
            "E_relaxed_kN_per_m": [100.0, 110.0, 120.0],
            "h0_over_H_relaxed": [0.4, 0.5, 0.3],
            "theta_surface_deg": [60.0, np.nan, 50.0],
            "delta_retaining_deg": [20.0, 22.0, 25.0],
            "delta_stable_deg": [3.0, 1.0, 2.0],
        }
    )
    profiles = np.array([[1.0, 3.0], [3.0, 5.0], [5.0, 4.0]])
    rankine = np.array([3.0, 4.0])
    errors = statistics.run_errors(table, profiles, "ref", rankine)
    # Reference runs against the other reference seed (leave one out), p against the mean.
    assert errors["error_E_relaxed_kN_per_m"].tolist() == pytest.approx([-10.0, 10.0, 15.0])
    assert errors["error_E_relaxed_frac"].tolist() == pytest.approx([-10 / 110, 10 / 100, 15 / 105])
    assert errors["error_h0_over_H_relaxed"].tolist() == pytest.approx([-0.1, 0.1, -0.15])
    assert errors["error_delta_retaining_deg"].tolist() == pytest.approx([-2.0, 2.0, 4.0])
    assert errors["error_delta_stable_deg"].tolist() == pytest.approx([2.0, -2.0, 0.0])
    theta = errors["error_theta_surface_deg"].to_numpy()
    assert np.isnan(theta[0]) and np.isnan(theta[1]) and theta[2] == pytest.approx(-10.0)
    # p: mean reference profile (2, 4): difference (3, 0) -> RMS sqrt(4.5)
    assert errors["sigma_x_rms_kPa"].iloc[2] == pytest.approx(np.sqrt(4.5))
    assert errors["sigma_x_rms_kPa"].iloc[0] == pytest.approx(2.0)
    assert errors["sigma_x_rms_frac_rankine"].iloc[2] == pytest.approx(np.sqrt(4.5) / np.sqrt(12.5))
    assert errors["sigma_x_rms_frac_reference"].iloc[2] == pytest.approx(np.sqrt(4.5) / np.sqrt(10.0))


def test_point_summary_scores_a_biased_point_and_accepts_an_unbiased_one():
    table, profiles, rankine = _synthetic(offset=20.0)
    points = statistics.point_summary(table, profiles, "ref", rankine).set_index("point")
    assert points.loc["ref", "score"] == 0.0 and points.loc["ref", "within_noise"]
    assert points.loc["same", "within_noise"]
    assert not points.loc["biased", "within_noise"] and points.loc["biased", "score"] > 10
    assert points.loc["biased", "error_E_relaxed_kN_per_m"] == pytest.approx(200.0, abs=5)
    assert (points["n_seeds"] == 3).all()
    ref_std = table.loc[table["point"] == "ref", "E_relaxed_kN_per_m"].std(ddof=1)
    same_std = table.loc[table["point"] == "same", "E_relaxed_kN_per_m"].std(ddof=1)
    assert points.loc["same", "scatter_E_relaxed_kN_per_m"] == pytest.approx(same_std)
    assert points.loc["same", "noise_E_relaxed_kN_per_m"] == pytest.approx(np.sqrt(same_std**2 / 3 + ref_std**2 / 3))
    # Pareto on particle-steps against score: the cheap biased point and the unbiased ones.
    assert points["pareto"].to_dict() == {"ref": True, "same": True, "biased": True}
    recommendation = statistics.recommend(points.reset_index(), "ref")
    assert recommendation["figures"]["point"] == "same"
    assert recommendation["publication"]["point"] == "ref"


def test_recommendation_picks_the_cheapest_agreeing_point():
    table, profiles, rankine = _synthetic(offset=0.0)
    points = statistics.point_summary(table, profiles, "ref", rankine)
    recommendation = statistics.recommend(points, "ref")
    agreeing = points[points["within_noise"]].sort_values("particle_steps")
    assert recommendation["figures"]["point"] == agreeing["point"].iloc[0]


def test_study_tables_from_files(tmp_path):
    """study_tables reads the workflow's files (meta.json, sample.json, slip.json, profile.csv,
    benchmark TSVs) of a synthetic study."""
    rng = np.random.default_rng(3)
    study = {
        "reference_scene": {"b": 2.0, "mu_s": 1.5},
        "seeds": [1, 2],
        "stops": ["plateau"],
        "rankine_phi": 16.2,
        "reference_point": "ref",
        "points": {
            "ref": {"base": "paper", "overrides": {"inertial_number": 5e-6}},
            "cheap": {"base": "default", "overrides": {}},
        },
    }
    levels = {**DEFAULT["dem"]["fidelities"], **design.study_fidelities(DEFAULT["dem"], study)}
    run_files = []
    for point, force in (("ref", 200.0), ("cheap", 205.0)):
        for seed in (1, 2):
            folder = tmp_path / point / str(seed)
            folder.mkdir(parents=True)
            meta = run_meta(1000, 10_000, force + rng.normal(), force, 3.4, wall_clock_s=20.0, reached=True)
            sample = deposit_sample(1000, 100, 5000, wall_clock_s=10.0)
            (folder / "meta.json").write_text(json.dumps(meta))
            (folder / "sample.json").write_text(json.dumps(sample))
            (folder / "slip.json").write_text(
                json.dumps({"found": seed == 1, "theta_deg": 60.0 + seed, "diffuse_band": None})
            )
            zones = np.arange(4)
            pd.DataFrame(
                {
                    "wall": "retaining",
                    "zone": zones,
                    "z_centre_m": 1.0 + 2 * zones,
                    "sigma_x_kPa": 5.0 * (1 + zones) + rng.normal(size=4),
                    "contacts": 3,
                }
            ).to_csv(folder / "profile.csv", index=False)
            for name in ("deposit", "translate"):
                (folder / f"{name}.tsv").write_text("s\th:m:s\tcpu_time\n12.5\t0:00:12\t11.0\n")
            run_files.append(
                {
                    "point": point,
                    "seed": seed,
                    "stop": "plateau",
                    "meta": folder / "meta.json",
                    "sample": folder / "sample.json",
                    "slip": folder / "slip.json",
                    "profile": folder / "profile.csv",
                    "deposit_benchmark": folder / "deposit.tsv",
                    "translate_benchmark": folder / "translate.tsv",
                }
            )
    table, points, recommendation = tables.study_tables(run_files, study, levels, 15.2)
    assert len(table) == 4 and table["wall_s"].tolist() == [25.0] * 4
    # the engine's own clock, not the benchmark's polled cpu_time, is the runs' CPU time
    assert table["engine_wall_s"].tolist() == [30.0] * 4
    assert not [column for column in table.columns if "cpu" in column]
    assert table["particle_steps"].tolist() == [1000 * 10_000 + 1000 * 5000] * 4
    assert table["h0_over_H_relaxed"].tolist() == pytest.approx([3.4 / 8.5] * 4)
    assert table["theta_surface_deg"].isna().tolist() == [False, True, False, True]
    assert points.set_index("point").loc["cheap", "named_level"] == "default"
    assert set(recommendation) >= {"quick_look", "figures", "publication"}
    assert recommendation["rankine_phi_deg"] == 16.2
    # without rankine_phi the calibrated angle normalises the profile error; one of them is needed
    calibrated = {**study, "rankine_phi": None}
    _, points_30, recommendation_30 = tables.study_tables(run_files, calibrated, levels, 15.2, rankine_phi_deg=30.0)
    assert recommendation_30["rankine_phi_deg"] == 30.0
    fraction = {
        name: frame.set_index("point").loc["cheap", "sigma_x_rms_frac_rankine"]
        for name, frame in (("16.2", points), ("30", points_30))
    }
    ratio = fraction["30"] / fraction["16.2"]
    assert ratio == pytest.approx(
        statistics.rankine_sigma_x_kPa(9.0, 1.0, 16.2) / statistics.rankine_sigma_x_kPa(9.0, 1.0, 30.0)
    )
    with pytest.raises(ValueError, match="rankine_phi"):
        tables.study_tables(run_files, calibrated, levels, 15.2)


def test_recommendation_ignores_points_with_fewer_seeds_than_the_reference():
    table, profiles, rankine = _synthetic(offset=0.0)
    keep = ~((table["point"] == "same") & (table["seed"] > 1)).to_numpy()
    points = statistics.point_summary(table[keep].reset_index(drop=True), profiles[keep], "ref", rankine)
    assert points.set_index("point").loc["same", "n_seeds"] == 1
    assert statistics.recommend(points, "ref")["figures"]["point"] != "same"


def test_a_noisy_point_is_judged_by_its_own_scatter_and_a_quiet_biased_one_is_not_excused():
    """The reference is quiet (scatter 0.5); 'coarse' scatters 5 with a bias of 2 (inside its own
    floor, about 10 times the reference's alone); 'quiet_biased' scatters 0.5 with the same bias."""
    offsets = np.array([-1.0, 0.0, 1.0])
    rows, profiles = [], []
    for point, scatter, bias in (("ref", 0.5, 0.0), ("coarse", 5.0, 2.0), ("quiet_biased", 0.5, 2.0)):
        for seed, offset in zip((1, 2, 3), offsets):
            value = bias + scatter * offset
            rows.append(
                study_row(point, seed, 100.0 + value, {"ref": 9e8, "coarse": 1e8, "quiet_biased": 2e8}[point], 100)
            )
            profiles.append(np.full(4, 10.0) + 0.1 * offset)
    table = pd.DataFrame(rows)
    points = statistics.point_summary(table, np.stack(profiles), "ref", np.full(4, 10.0)).set_index("point")
    # Sample standard deviation of (-1, 0, 1) times the scatter is the scatter itself.
    assert points.loc["coarse", "scatter_E_relaxed_kN_per_m"] == pytest.approx(5.0)
    assert points.loc["coarse", "noise_E_relaxed_kN_per_m"] == pytest.approx(np.sqrt(25 / 3 + 0.25 / 3))
    assert points.loc["coarse", "score"] == pytest.approx(2.0 / np.sqrt(25 / 3 + 0.25 / 3))
    assert points.loc["coarse", "within_noise"]
    assert points.loc["quiet_biased", "score"] == pytest.approx(2.0 / np.sqrt(0.5 / 3))
    assert not points.loc["quiet_biased", "within_noise"]
    assert statistics.recommend(points.reset_index(), "ref")["figures"]["point"] == "coarse"


def test_a_one_seed_point_borrows_the_scatter_of_multi_seed_points_of_its_packing_size():
    scatter, source = statistics.stand_in_scatter(
        [5.0, 3.0, np.nan, np.nan, 0.5],
        [3, 3, 1, 1, 3],
        [1294, 1300, 1290, 457, 2925],
        ["a", "b", "one", "coarse", "ref"],
    )
    assert scatter[:2].tolist() == [5.0, 3.0] and scatter[4] == 0.5
    assert scatter[2] == pytest.approx(np.sqrt((25 + 9) / 2))  # pooled variance of a and b
    assert source[2] == "pooled: a, b" and source[0] == "own"
    assert np.isnan(scatter[3]) and source[3] == "reference"  # no multi-seed point of 457 discs


def test_point_summary_judges_a_one_seed_point_by_the_scatter_of_its_packing_size():
    offsets = np.array([-1.0, 0.0, 1.0])
    rows, profiles = [], []
    runs = [("ref", 0.5, 0.0, 3000, (1, 2, 3)), ("coarse", 5.0, 0.0, 1000, (1, 2, 3)), ("one", 0.0, 6.0, 1010, (1,))]
    for point, scatter, bias, discs, seeds in runs:
        for seed, offset in zip(seeds, offsets):
            rows.append(study_row(point, seed, 100.0 + bias + scatter * offset, 1e8, discs))
            profiles.append(np.full(4, 10.0) + 0.1 * offset)
    points = statistics.point_summary(pd.DataFrame(rows), np.stack(profiles), "ref", np.full(4, 10.0)).set_index(
        "point"
    )
    # One seed scattering like 'coarse' (5 kN/m) against the reference's mean: sqrt(25 + 0.25 / 3).
    assert points.loc["one", "noise_E_relaxed_kN_per_m"] == pytest.approx(np.sqrt(25 + 0.25 / 3))
    assert points.loc["one", "scatter_source"] == "pooled: coarse"
    assert points.loc["one", "within_noise"]  # 6 kN/m is 1.2 floors, not 8.5 (the reference's alone)
    assert not points.loc["one", "pareto"]  # one seed: never on the front, whatever its score


def test_the_figures_need_small_errors_not_only_a_wide_noise_floor():
    """'noisy' scatters 6 kN/m with a 6 % bias: within 2 floors (1.7), but its E_h error is beyond
    the figures' 5 %, so the figures fall back to the reference."""
    offsets = np.array([-1.0, 0.0, 1.0])
    rows, profiles = [], []
    for point, scatter, bias, cost in (("ref", 0.5, 0.0, 9e8), ("noisy", 6.0, 6.0, 1e8)):
        for seed, offset in zip((1, 2, 3), offsets):
            rows.append(study_row(point, seed, 100.0 + bias + scatter * offset, cost))
            profiles.append(np.full(4, 10.0) + 0.1 * offset)
    points = statistics.point_summary(pd.DataFrame(rows), np.stack(profiles), "ref", np.full(4, 10.0))
    noisy = points.set_index("point").loc["noisy"]
    assert noisy["within_noise"] and noisy["score"] == pytest.approx(6.0 / np.sqrt(36 / 3 + 0.25 / 3))
    assert statistics.recommend(points, "ref")["figures"]["point"] == "ref"


def test_a_study_row_takes_the_records_quantities_and_the_profiles_contacts():
    meta, sample = run_meta(resultant_height_m=1.7, H_m=4.25), {**deposit_sample(), "spec": {"mu_deposit": 0.0}}
    run = {**records.wall_run(meta), **records.deposit(sample), **records.slip(None)}
    profile = pd.DataFrame({"wall": ["retaining", "retaining", "stable"], "contacts": [4, 2, 9]})
    row = tables.run_row(run, profile)
    assert row["h0_over_H_relaxed"] == pytest.approx(0.4)  # over the scaled point's own H
    assert np.isnan(row["theta_surface_deg"]) and not row["resumed"]
    assert (row["contacts_per_zone_mean"], row["contacts_per_zone_min"]) == (3.0, 2)
    assert set(tables.RUN_QUANTITIES) <= set(row)


def test_a_point_biased_only_in_the_wall_friction_is_not_within_noise():
    table, profiles, rankine = _synthetic()
    biased = table["point"] == "biased"
    table.loc[biased, "delta_retaining_deg"] += 3.0 + 0.1 * table.loc[biased, "seed"]
    points = statistics.point_summary(table, profiles, "ref", rankine).set_index("point")
    assert not points.loc["biased", "within_noise"] and points.loc["same", "within_noise"]
    assert points.loc["biased", "error_delta_retaining_deg"] == pytest.approx(3.2)

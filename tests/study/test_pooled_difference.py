"""A lever's bias pooled over scenes with the seed (the packing) as the unit: narrowbackfill.study.statistics."""

import numpy as np
import pandas as pd
import pytest

from narrowbackfill.study.statistics import covariate_adjusted_difference, paired_difference, pooled_difference


def runs(values_by_scene: dict) -> pd.DataFrame:
    """One row per run from {scene: [value of seed 1, seed 2, ...]}."""
    return pd.DataFrame(
        [
            {"scene": scene, "seed": seed, "E": value}
            for scene, values in values_by_scene.items()
            for seed, value in enumerate(values, start=1)
        ]
    )


def test_a_uniform_relative_bias_is_recovered_whatever_the_scene_size():
    reference = runs({"b2": [100.0, 110.0, 90.0], "b8": [200.0, 220.0, 180.0]})
    other = runs({"b2": [105.0, 115.5, 94.5], "b8": [210.0, 231.0, 189.0]})
    result = pooled_difference(reference, other, "E", relative=True)
    assert result["difference"] == pytest.approx(0.05)
    assert result["low"] < 0.05 < result["high"]
    assert (result["scenes"], result["n_reference"], result["n_other"]) == (2, 3, 3)


def test_the_seed_not_the_run_is_the_unit():
    # Two scenes whose runs of one seed move together (one deposit): the pooled standard error is
    # that of three seed averages, not of six independent runs.
    reference = runs({"a": [1.0, 2.0, 3.0], "b": [1.0, 2.0, 3.0]})
    other = runs({"a": [1.0, 2.0, 3.0], "b": [1.0, 2.0, 3.0]})
    result = pooled_difference(reference, other, "E", relative=False)
    assert result["difference"] == pytest.approx(0.0)
    assert result["se"] == pytest.approx(np.sqrt(2 * 1.0 / 3))


def test_scenes_only_one_side_has_are_left_out_and_missing_values_skipped():
    reference = runs({"a": [10.0, 12.0, 14.0], "only_reference": [0.0, 0.0, 0.0]})
    other = runs({"a": [11.0, np.nan, 15.0, 13.0]})
    result = pooled_difference(reference, other, "E", relative=False)
    assert result["scenes"] == 1
    assert result["n_other"] == 3
    assert result["difference"] == pytest.approx(1.0)


def test_one_seed_a_side_gives_no_interval():
    result = pooled_difference(runs({"a": [1.0, 2.0]}), runs({"a": [1.5]}), "E", relative=False)
    assert np.isnan(result["low"]) and np.isnan(result["high"])


def test_a_shared_packing_cancels_in_the_paired_difference_and_matches_scipy():
    # Each seed's packing moves both runs alike (seed effect 10 units); the lever adds 0.5 and a
    # little chaos. Welch's interval carries the packing's scatter, the paired one does not.
    from scipy import stats

    packing = np.array([0.0, 10.0, -10.0, 5.0, -5.0, 8.0])
    chaos = np.array([0.1, -0.2, 0.15, -0.05, 0.0, 0.1])
    reference = runs({"a": list(100.0 + packing)})
    other = runs({"a": list(100.0 + packing + 0.5 + chaos)})
    paired = paired_difference(reference, other, "E", relative=False)
    welch = pooled_difference(reference, other, "E", relative=False)
    test = stats.ttest_rel(100.0 + packing + 0.5 + chaos, 100.0 + packing)
    assert paired["difference"] == pytest.approx(welch["difference"]) == pytest.approx(0.5 + chaos.mean())
    assert paired["se"] == pytest.approx(paired["difference"] / test.statistic)
    assert paired["dof"] == 5 and (paired["n_reference"], paired["n_other"]) == (6, 6)
    assert paired["se"] < welch["se"] / 20
    assert paired["low"] < 0.5 + chaos.mean() < paired["high"]


def test_a_seed_without_its_pair_is_left_out_of_the_paired_difference():
    reference = runs({"a": [10.0, 12.0, 14.0, np.nan]})
    other = runs({"a": [11.0, np.nan, 15.0, 20.0, 30.0]})
    result = paired_difference(reference, other, "E", relative=False)
    assert result["n_reference"] == result["n_other"] == 2
    assert result["difference"] == pytest.approx(1.0)
    assert result["se"] == pytest.approx(0.0)


def test_one_pair_gives_no_paired_interval():
    result = paired_difference(runs({"a": [1.0, 2.0]}), runs({"a": [1.5]}), "E", relative=False)
    assert np.isnan(result["low"]) and np.isnan(result["se"])


def seed_runs(values, covariate) -> pd.DataFrame:
    """One scene, one row per seed: the quantity E and the covariate K0."""
    return pd.DataFrame(
        [{"scene": "b2", "seed": seed, "E": e, "K0": k} for seed, (e, k) in enumerate(zip(values, covariate), start=1)]
    )


def test_a_covariate_that_carries_the_scatter_narrows_the_interval_and_keeps_the_bias():
    rng = np.random.default_rng(3)
    k_ref, k_other = rng.normal(1.0, 0.05, 30), rng.normal(1.0, 0.05, 30)
    noise_ref, noise_other = rng.normal(0.0, 0.5, 30), rng.normal(0.0, 0.5, 30)
    reference = seed_runs(100.0 + 200.0 * (k_ref - 1.0) + noise_ref, k_ref)
    other = seed_runs(102.0 + 200.0 * (k_other - 1.0) + noise_other, k_other)
    adjusted = covariate_adjusted_difference(reference, other, "E", "K0", relative=False)
    plain = pooled_difference(reference, other, "E", relative=False)
    assert adjusted["difference"] == pytest.approx(2.0, abs=0.5)
    assert adjusted["slope"] == pytest.approx(200.0, rel=0.1)
    assert adjusted["se"] < plain["se"] / 5
    assert adjusted["r2_reference"] > 0.9 and adjusted["r2_other"] > 0.9
    assert adjusted["dof"] == 57


def test_an_unrelated_covariate_explains_nothing_and_changes_the_interval_little():
    rng = np.random.default_rng(5)
    reference = seed_runs(rng.normal(100.0, 5.0, 40), rng.normal(1.0, 0.05, 40))
    other = seed_runs(rng.normal(100.0, 5.0, 40), rng.normal(1.0, 0.05, 40))
    adjusted = covariate_adjusted_difference(reference, other, "E", "K0", relative=False)
    plain = pooled_difference(reference, other, "E", relative=False)
    assert adjusted["r2_reference"] < 0.2 and adjusted["r2_other"] < 0.2
    assert adjusted["se"] == pytest.approx(plain["se"], rel=0.15)


def test_a_covariate_adjusted_difference_matches_an_ordinary_least_squares_fit():
    reference = seed_runs([10.0, 12.0, 11.0, 13.0], [0.9, 1.1, 1.0, 1.2])
    other = seed_runs([12.5, 11.0, 13.5, 12.0], [1.05, 0.95, 1.15, 1.0])
    adjusted = covariate_adjusted_difference(reference, other, "E", "K0", relative=False)
    # the same fit by hand: deviations from the reference's mean of E (11.5) and of K0 (1.05)
    y = np.array([10.0, 12.0, 11.0, 13.0, 12.5, 11.0, 13.5, 12.0]) - 11.5
    x = np.array([0.9, 1.1, 1.0, 1.2, 1.05, 0.95, 1.15, 1.0]) - 1.05
    design = np.column_stack([np.ones(8), [0, 0, 0, 0, 1, 1, 1, 1], x])
    beta = np.linalg.solve(design.T @ design, design.T @ y)
    residual = y - design @ beta
    se = np.sqrt(residual @ residual / 5 * np.linalg.inv(design.T @ design)[1, 1])
    assert adjusted["difference"] == pytest.approx(beta[1])
    assert adjusted["slope"] == pytest.approx(beta[2])
    assert adjusted["se"] == pytest.approx(se)


def test_too_few_seeds_for_a_covariate_fit_give_no_interval():
    adjusted = covariate_adjusted_difference(
        seed_runs([1.0, 2.0], [0.9, 1.0]), seed_runs([1.0, 2.0, 3.0], [0.9, 1.0, 1.1]), "E", "K0", relative=False
    )
    assert np.isnan(adjusted["difference"]) and np.isnan(adjusted["r2_reference"])

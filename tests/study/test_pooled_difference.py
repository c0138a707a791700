"""A lever's bias pooled over scenes with the seed (the packing) as the unit: narrowbackfill.study.statistics."""

import numpy as np
import pandas as pd
import pytest

from narrowbackfill.study.statistics import paired_difference, pooled_difference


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

"""A lever's bias pooled over scenes with the seed (the packing) as the unit: narrowbackfill.study.statistics."""

import numpy as np
import pandas as pd
import pytest

from narrowbackfill.study.statistics import pooled_difference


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

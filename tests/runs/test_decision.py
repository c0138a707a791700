import math

import numpy as np
import pandas as pd
import pytest
from scipy import stats

from narrowbackfill.runs import decision
from narrowbackfill.study.statistics import pooled_difference


def test_an_interval_inside_the_margin_agrees():
    # se 0.5, 10 dof: the 90 % half-width is 1.812 * 0.5 = 0.906, inside 60 +- 3 around 60.5
    result = decision.decide(60.5, 0.5, 10, 60.0, 3.0, seeds=11)
    assert result["verdict"] == "agrees" and result["seeds_needed"] == 11
    assert result["interval90_high"] == pytest.approx(60.5 + stats.t.ppf(0.95, 10) * 0.5)


def test_a_wide_interval_that_contains_the_claim_is_undecided_not_agreement():
    # three seeds, std 4 deg: the 95 % interval 60 +- 9.9 contains the claim and the margin
    se = 4.0 / math.sqrt(3)
    result = decision.decide(60.0, se, 2, 60.0, 3.0, seeds=3)
    assert result["verdict"] == "undecided" and not result["excludes_claim"]
    # at the same scatter it would take this many seeds to show agreement
    n = result["seeds_needed"]
    assert decision.decide(60.0, 4.0 / math.sqrt(n), n - 1, 60.0, 3.0)["verdict"] == "agrees"
    assert decision.decide(60.0, 4.0 / math.sqrt(n - 1), n - 2, 60.0, 3.0)["verdict"] == "undecided"


def test_an_interval_beyond_the_margin_differs_and_one_that_straddles_it_is_undecided():
    assert decision.decide(70.0, 1.0, 4, 60.0, 3.0)["verdict"] == "differs"
    assert decision.decide(50.0, 1.0, 4, 60.0, 3.0)["verdict"] == "differs"
    straddles = decision.decide(63.5, 1.0, 4, 60.0, 3.0)
    assert straddles["verdict"] == "undecided" and straddles["excludes_claim"]


def test_a_look_of_a_sequential_design_is_judged_at_its_stricter_intervals_and_needs_more_seeds():
    # se 0.9, 11 dof around 1.2 with margin 3: the fixed rule's 90 % interval (1.2 +- 1.62) lies
    # inside, the first of two Bonferroni looks' 95 % interval (1.2 +- 1.98) does not
    fixed = decision.decide(1.2, 0.9, 11, 0.0, 3.0, seeds=12)
    look = decision.decide(1.2, 0.9, 11, 0.0, 3.0, seeds=12, agree_confidence=0.95, differ_confidence=0.975)
    assert fixed["verdict"] == "agrees" and look["verdict"] == "undecided"
    assert look["interval90_high"] == pytest.approx(1.2 + stats.t.ppf(0.975, 11) * 0.9)
    assert look["interval_high"] == pytest.approx(1.2 + stats.t.ppf(0.9875, 11) * 0.9)
    assert look["seeds_needed"] > fixed["seeds_needed"] == 12


def test_one_seed_or_no_value_decides_nothing():
    for estimate, se, dof in ((61.0, math.nan, 0), (math.nan, math.nan, 0)):
        result = decision.decide(estimate, se, dof, 60.0, 3.0, seeds=1)
        assert result["verdict"] == "undecided" and math.isnan(result["seeds_needed"])


def test_a_directional_claim_agrees_only_above_its_bound():
    assert decision.decide(0.40, 0.01, 5, 1 / 3, 0.0, direction="greater")["verdict"] == "agrees"
    assert decision.decide(0.34, 0.01, 5, 1 / 3, 0.0, direction="greater")["verdict"] == "undecided"
    assert decision.decide(0.30, 0.01, 5, 1 / 3, 0.0, direction="greater")["verdict"] == "differs"
    with pytest.raises(ValueError, match="direction = 'less'"):
        decision.decide(0.3, 0.01, 5, 1 / 3, 0.0, direction="less")


def test_the_agreement_p_value_is_below_5_percent_exactly_when_the_90_percent_interval_is_inside():
    rng = np.random.default_rng(3)
    for _ in range(200):
        estimate, se, dof = rng.normal(0, 2), rng.uniform(0.1, 2), int(rng.integers(1, 30))
        result = decision.decide(estimate, se, dof, 0.0, 2.0)
        assert (result["p_agrees"] <= 0.05) == (result["verdict"] == "agrees")


def test_false_agreement_at_the_margin_stays_at_the_nominal_level():
    # true difference exactly at the margin: "agrees" is a false claim; TOST keeps it <= 5 %
    rng = np.random.default_rng(7)
    n, trials, margin = 3, 4000, 1.0
    samples = rng.normal(margin, 0.4, size=(trials, n))
    agreed = 0
    for row in samples:
        mean, se, dof, _ = decision.mean_and_se(row)
        agreed += decision.decide(mean, se, dof, 0.0, margin)["verdict"] == "agrees"
    rate = agreed / trials
    # binomial standard error at 5 %: 0.0034; 3.5 of them above the nominal level fails
    assert rate <= 0.05 + 3.5 * math.sqrt(0.05 * 0.95 / trials)
    assert rate > 0.02  # the test is not trivially conservative


def test_the_welch_arithmetic_of_the_pooled_difference_matches_scipy():
    rng = np.random.default_rng(11)
    reference = pd.DataFrame({"scene": ["a"] * 4 + ["b"] * 4, "seed": [1, 2, 3, 4] * 2, "E": rng.normal(100, 5, 8)})
    other = pd.DataFrame({"scene": ["a"] * 6 + ["b"] * 6, "seed": [5, 6, 7, 8, 9, 10] * 2, "E": rng.normal(97, 9, 12)})
    result = pooled_difference(reference, other, "E", relative=False)
    means = reference.groupby("scene")["E"].mean()

    def seed_averages(frame):
        deviation = frame["E"] - frame["scene"].map(means)
        return deviation.groupby(frame["seed"]).mean().to_numpy()

    test = stats.ttest_ind(seed_averages(other), seed_averages(reference), equal_var=False)
    assert result["difference"] / result["se"] == pytest.approx(test.statistic, rel=1e-12)
    assert result["dof"] == pytest.approx(test.df, rel=1e-12)
    low, high = test.confidence_interval(0.95)
    assert (result["low"], result["high"]) == pytest.approx((low, high), rel=1e-12)


def test_the_scene_model_pools_the_variance_over_the_scenes():
    values = [1.0, 2.0, 3.0, 10.0, 12.0]
    scenes = ["a", "a", "a", "b", "b"]
    model = decision.scene_model(values, scenes)
    pooled = math.sqrt(((1 + 0 + 1) + (1 + 1)) / 3)
    assert model["dof"] == 3 and model["groups"] == 2 and model["seeds_per_scene"] == 2
    assert model["scenes"]["a"] == pytest.approx((2.0, pooled / math.sqrt(3), 3))
    assert model["mean"] == pytest.approx(6.5)
    assert model["se"] == pytest.approx(pooled * math.sqrt(1 / 3 + 1 / 2) / 2)
    one = decision.scene_model([1.0, 2.0, 4.0, math.nan], ["a"] * 4)
    assert (one["mean"], one["se"], one["dof"]) == pytest.approx(decision.mean_and_se([1.0, 2.0, 4.0])[:3])


def test_the_slope_over_the_runs_matches_scipy():
    rng = np.random.default_rng(5)
    x = np.repeat([2.0, 3.0, 4.0, 5.0], 3)
    y = 10 * x + rng.normal(0, 3, x.size)
    value, se, dof, n = decision.slope(x, y)
    fit = stats.linregress(x, y)
    assert (value, se, dof, n) == pytest.approx((fit.slope, fit.stderr, 10, 12), rel=1e-12)


def test_holm_adjusts_by_rank_and_keeps_the_order():
    adjusted = decision.holm([0.01, 0.04, math.nan, 0.03, 0.005])
    assert adjusted[[4, 0, 3, 1]] == pytest.approx([0.02, 0.03, 0.06, 0.06])
    assert math.isnan(adjusted[2])

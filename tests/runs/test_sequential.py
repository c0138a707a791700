"""The sequential decision of seeds on demand (runs.sequential), on synthetic seed values."""

import math

import numpy as np
import pytest

from narrowbackfill.runs import decision, sequential

DESIGN = sequential.Design(min_seeds=3, max_seeds=10)


def test_the_design_looks_after_every_round_and_spends_alpha_over_the_looks():
    assert DESIGN.looks == [3, 4, 5, 6, 7, 8, 9, 10]
    assert sequential.Design(2, 9, round_seeds=3).looks == [2, 5, 8, 9]
    agree, differ = DESIGN.confidences
    assert agree == pytest.approx(1 - 2 * 0.05 / 8) and differ == pytest.approx(1 - 0.05 / 8)


@pytest.mark.parametrize(
    "arguments, message",
    [((1, 4), "min = 1"), ((5, 4), "allowed 2 <= min <= max"), ((3, 6, 0), "round = 0"), ((3, 6, 1, 0.7), "alpha")],
)
def test_a_design_that_cannot_decide_is_refused_with_its_values(arguments, message):
    with pytest.raises(ValueError, match=message):
        sequential.Design(*arguments)


def test_one_look_is_the_fixed_rule_exactly():
    values = [60.3, 61.1, 59.8, 60.9]
    once = sequential.Design(4, 4)
    estimate, se, dof, _ = decision.mean_and_se(values)
    fixed = decision.decide(estimate, se, dof, 60.0, 3.0)
    look = sequential.judge(values, 60.0, 3.0, once)
    assert look["verdict"] == fixed["verdict"] == "agrees"
    assert look["agree_interval"] == pytest.approx((fixed["interval90_low"], fixed["interval90_high"]))
    assert look["stop"] and look["reason"] == "decided"


def test_an_undecided_scene_asks_for_the_next_round_and_stops_at_the_maximum():
    noisy = [57.0, 64.0, 59.0]
    look = sequential.judge(noisy, 60.0, 3.0, DESIGN)
    assert look["verdict"] == "undecided" and not look["stop"] and look["next_seeds"] == 4
    last = sequential.judge([57.0, 64.0, 59.0, 66.0, 55.0, 62.0, 58.0, 65.0, 54.0, 63.0], 60.0, 3.0, DESIGN)
    assert last["stop"] and last["reason"] == "maximum" and last["next_seeds"] is None
    with pytest.raises(ValueError, match="not a look of the design"):
        sequential.judge(noisy[:2], 60.0, 3.0, DESIGN)


def test_the_same_values_give_the_same_seeds():
    values = np.random.default_rng(7).normal(60.5, 2.0, size=10)
    first = sequential.run_sequence(values, 60.0, 3.0, DESIGN)
    assert sequential.run_sequence(values.copy(), 60.0, 3.0, DESIGN) == first
    # a seed that measured nothing counts as run: the look judges the finite values
    with_gap = np.r_[values[:2], math.nan, values[3:]]
    assert sequential.judge(with_gap[:3], 60.0, 3.0, DESIGN)["seeds"] == 3


@pytest.mark.parametrize("direction", ["equal", "greater"])
def test_the_false_agreement_rate_stays_at_the_nominal_level_when_the_truth_sits_at_the_margin(direction):
    # 2,000 sequences: a rate of 5 % has a Monte Carlo standard error of 0.5 %
    rates = sequential.verdict_rates(1.0, 1.0, 1.0, DESIGN, simulations=2000, seed=11, direction=direction)
    assert rates["agrees"] <= 0.05
    assert rates["mean_seeds"] > DESIGN.min_seeds


def test_deciding_at_every_look_with_the_fixed_rule_would_not():
    # what the spending corrects: the fixed 90 % / 95 % rule after every round agrees falsely
    # about three times as often as its nominal 5 %
    naive = sequential.Design(DESIGN.min_seeds, DESIGN.max_seeds, spend_alpha=False)
    assert naive.confidences == pytest.approx((decision.AGREE_CONFIDENCE, decision.DIFFER_CONFIDENCE))
    assert sequential.verdict_rates(1.0, 1.0, 1.0, naive, simulations=2000, seed=11)["agrees"] > 0.08


def test_a_clear_case_stops_early_in_both_directions():
    quiet = sequential.verdict_rates(0.0, 0.5, 1.0, DESIGN, simulations=400, seed=3)
    assert quiet["agrees"] > 0.9 and quiet["mean_seeds"] < 7
    far = sequential.verdict_rates(3.0, 1.0, 1.0, DESIGN, simulations=400, seed=3)
    assert far["differs"] > 0.9 and far["mean_seeds"] < 7

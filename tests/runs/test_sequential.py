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


def _row(claim, stop, estimate, se, dof=1, published=0.0, margin=1.0, direction="equal"):
    return {
        "claim": claim,
        "stop": stop,
        "reproduced": estimate,
        "se": se,
        "dof": dof,
        "published": published,
        "margin": margin,
        "direction": direction,
    }


ROUND = sequential.Design(min_seeds=2, max_seeds=4)
WIDTHS = {"quiet": "b2", "noisy": "b2", "wide": "b8"}
DEPOSITS = {"b2": 100.0, "b8": 400.0}
RUNS = {"quiet": 10.0, "noisy": 10.0, "wide": 40.0}


def test_a_row_is_rejudged_at_the_design_level_not_the_fixed_rule():
    # decided by the fixed rule (90 % interval inside +-1) but not at 1 - 2 alpha / 3
    row = _row("E_h", "plateau", 0.0, 0.3, dof=4)
    fixed = decision.judged(0.0, 0.3, 4, 0.0, 1.0)[0]
    assert fixed == "agrees"
    assert sequential.rejudge(row, sequential.Design(5, 5)) == "agrees"
    assert sequential.rejudge(row, sequential.Design(3, 12)) == "undecided"


def test_a_round_adds_seeds_only_to_scenes_with_an_undecided_claim():
    rows = {
        "quiet": [_row("E_h", "plateau", 0.0, 0.01), _row("E_h", "paper", 0.0, 0.01)],
        # undecided at two seeds, within reach of four (a 1 - 2 alpha / 3 interval of +-0.85 then)
        "noisy": [_row("E_h", "plateau", 0.0, 0.01), _row("E_h", "paper", 0.0, 0.3)],
        "wide": [],
    }
    plans = sequential.plan_round(rows, {"quiet": 2, "noisy": 2, "wide": 2}, ROUND, WIDTHS, DEPOSITS, RUNS)
    assert plans["quiet"]["stop"] and plans["quiet"]["reason"] == "decided"
    assert plans["wide"]["stop"] and plans["wide"]["reason"] == "no claim"
    noisy = plans["noisy"]
    assert not noisy["stop"] and noisy["next_seeds"] == 3 and noisy["undecided"] == 1
    assert noisy["verdicts"] == {"E_h/plateau": "agrees", "E_h/paper": "undecided"}
    assert 2 < noisy["seeds_needed"] <= 4
    # seed 3 of b2 is a new deposit: its cost and the wall runs of one seed
    assert noisy["cost"] == 110.0 and plans["_total"]["granted"] == 110.0
    at_max = sequential.plan_round({"noisy": rows["noisy"]}, {"noisy": 4}, ROUND, WIDTHS, DEPOSITS, RUNS)
    assert at_max["noisy"]["stop"] and at_max["noisy"]["reason"] == "maximum"


def test_a_deposit_shared_by_two_scenes_is_counted_once_and_the_ceiling_stops_in_scene_order():
    undecided = [_row("E_h", "plateau", 0.0, 0.3)]
    rows = {"quiet": undecided, "noisy": undecided, "wide": undecided}
    seeds = {"quiet": 2, "noisy": 2, "wide": 2}
    plans = sequential.plan_round(rows, seeds, ROUND, WIDTHS, DEPOSITS, RUNS)
    # quiet and noisy share b2's seed 3: only the first pays for it
    assert [plans[scene]["cost"] for scene in seeds] == [110.0, 10.0, 440.0]
    capped = sequential.plan_round(rows, seeds, ROUND, WIDTHS, DEPOSITS, RUNS, spent=1000.0, ceiling=1200.0)
    assert [capped[scene]["reason"] for scene in seeds] == [None, None, "cost ceiling"]
    assert capped["_total"] == {"spent": 1000.0, "granted": 120.0, "ceiling": 1200.0}
    with pytest.raises(ValueError, match="quiet: 5 seeds is not a look"):
        sequential.plan_round(rows, {"quiet": 5}, ROUND, WIDTHS, DEPOSITS, RUNS)


def test_a_scene_whose_undecided_claims_are_out_of_reach_stops_before_the_maximum():
    # at its margin's edge: no number of seeds up to the maximum would decide it
    edge = {"edge": [_row("E_h", "plateau", 1.0, 0.3)], "far": [_row("E_h", "plateau", 0.0, 30.0)]}
    plans = sequential.plan_round(edge, {"edge": 2, "far": 2}, ROUND, {"edge": "b2", "far": "b2"}, DEPOSITS, RUNS)
    assert [plans[scene]["reason"] for scene in edge] == ["out of reach", "out of reach"]
    assert plans["far"]["seeds_needed"] > ROUND.max_seeds and plans["_total"]["granted"] == 0.0
    # one seed with a value has no scatter: only more seeds can tell, so the scene goes on
    unknown = {"edge": [{**_row("E_h", "plateau", 0.0, math.nan), "dof": 0}]}
    going = sequential.plan_round(unknown, {"edge": 2}, ROUND, {"edge": "b2"}, DEPOSITS, {"edge": 10.0})
    assert not going["edge"]["stop"] and going["edge"]["next_seeds"] == 3


def test_stopping_for_futility_saves_the_seeds_a_claim_at_its_margin_would_waste():
    # without it, a claim whose truth sits at the margin runs to the maximum nearly every time
    without = sequential.Design(3, 10, futility=None)
    at_margin = sequential.verdict_rates(1.0, 1.0, 1.0, without, simulations=1000, seed=3)
    with_futility = sequential.verdict_rates(1.0, 1.0, 1.0, DESIGN, simulations=1000, seed=3)
    assert at_margin["mean_seeds"] > 9 and with_futility["mean_seeds"] < 5
    assert with_futility["agrees"] <= 0.05
    # and costs little power where the claim holds
    assert sequential.verdict_rates(0.0, 0.5, 1.0, DESIGN, simulations=1000, seed=3)["agrees"] > 0.95


def test_looks_share_the_error_rate_by_bonferroni():
    assert sequential.look_confidences(0.05, 1) == pytest.approx((0.90, 0.95))
    assert sequential.look_confidences(0.05, 2) == pytest.approx((0.95, 0.975))
    design = sequential.Design(min_seeds=3, max_seeds=6)
    assert design.confidences == pytest.approx(sequential.look_confidences(0.05, len(design.looks)))
    with pytest.raises(ValueError, match="looks = 0"):
        sequential.look_confidences(0.05, 0)

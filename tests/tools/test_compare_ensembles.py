"""tools/compare_ensembles.py: the pooled verdicts of a lever, at one look and at a look of a
sequential design, on synthetic runs whose differences are known."""

import importlib.util
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from scipy import stats

TOOL = Path(__file__).resolve().parents[2] / "tools" / "compare_ensembles.py"


@pytest.fixture(scope="module")
def tool():
    spec = importlib.util.spec_from_file_location("compare_ensembles", TOOL)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def runs(h0_by_seed: np.ndarray) -> pd.DataFrame:
    """One scene, one stop; h0/H per seed, every other quantity the same on both sides."""
    rows = []
    for seed, h0 in enumerate(h0_by_seed, start=1):
        rows.append(
            {
                "scene": "b2",
                "seed": seed,
                "stop": "plateau",
                "E_relaxed_kN_per_m": 100.0 + seed,
                "h0_over_H_relaxed": h0,
                "theta_deg": 60.0 + 0.1 * seed,
                "delta_mobilised_deg": 20.0,
                "delta_stable_deg": 15.0,
                "porosity": 0.17,
                "K0": 0.95,
            }
        )
    return pd.DataFrame(rows)


def h0_row(rows):
    return next(row for row in rows if row["label"] == "h0/H")


def test_a_look_of_two_judges_at_the_bonferroni_share_and_asks_for_more_seeds(tool):
    # twelve paired seeds whose h0/H differs by 0.008 +- a known scatter: the 90 % interval of
    # one look lies inside the 0.012 margin, the 95 % interval of the first of two looks does not
    packing = np.linspace(0.36, 0.44, 12)
    chaos = np.array([8, -8, 6, -6, 4, -4, 8, -8, 6, -6, 4, -4]) * 1e-3
    reference, other = runs(packing), runs(packing + 0.008 + chaos)
    one = h0_row(tool.pooled(reference, other, ["plateau"], paired=True, looks=1))
    two = h0_row(tool.pooled(reference, other, ["plateau"], paired=True, looks=2))
    se = np.std(chaos, ddof=1) / np.sqrt(12)
    assert one["difference"] == pytest.approx(0.008)
    assert one["agree_high"] == pytest.approx(0.008 + stats.t.ppf(0.95, 11) * se)
    assert two["agree_high"] == pytest.approx(0.008 + stats.t.ppf(0.975, 11) * se)
    assert (one["verdict"], two["verdict"]) == ("agrees", "undecided")
    assert two["seeds_for_a_verdict"] > one["seeds_for_a_verdict"] == 12


def test_identical_sides_agree_on_every_quantity_with_the_seeds_they_have(tool):
    reference = runs(np.linspace(0.36, 0.44, 6))
    other = reference.copy()
    other["h0_over_H_relaxed"] += np.array([1e-4, -1e-4, 2e-4, -2e-4, 0.0, 1e-4])
    other["E_relaxed_kN_per_m"] *= 1.0 + np.array([1e-3, -1e-3, 0.0, 2e-3, -2e-3, 0.0])
    rows = tool.pooled(reference, other, ["plateau"], paired=True)
    judged = {row["label"]: row["verdict"] for row in rows}
    assert judged["E_h (kN/m)"] == judged["h0/H"] == "agrees"
    assert {row["label"] for row in rows} == {label for label, _ in tool.QUANTITIES.values()}


def test_the_covariate_table_of_a_study_whose_scenes_are_its_seeds_keeps_the_reference_scatter(tool):
    # the fidelity study names a scene per seed (one run each): against each scene's own mean the
    # reference would have no scatter, so the covariate fit centres on the mean over all of them
    rng = np.random.default_rng(11)
    sides = []
    for shift in (0.0, 0.02):
        k0 = rng.normal(0.96, 0.03, 20)
        side = runs(np.full(20, 0.4))
        side["scene"] = [f"study-seed{seed}" for seed in side["seed"]]
        side["K0"] = k0
        side["E_relaxed_kN_per_m"] = 230.0 * (1.0 + shift + (k0 - 0.96)) + rng.normal(0.0, 0.2, 20)
        sides.append(side)
    rows = {row["label"]: row for row in tool.adjusted(*sides, ["plateau"], "K0")}
    assert "K0" not in rows and "porosity" not in rows
    energy = rows["E_h (kN/m)"]
    assert energy["r2_reference"] > 0.9 and energy["r2_other"] > 0.9
    assert energy["difference"] == pytest.approx(0.02, abs=0.005)
    assert energy["se"] < energy["se_plain"] / 3


def test_a_build_whose_one_scene_has_a_single_seed_keeps_its_scenes_in_the_covariate_table(tool):
    # two widths, the narrow one at eight seeds, the wide one at one: the wide scene's E_h is far
    # from the narrow one's, and centring on the mean over both would count that as scatter
    from narrowbackfill.study.statistics import covariate_adjusted_difference

    rng = np.random.default_rng(5)
    sides = []
    for shift in (0.0, 0.02):
        narrow = runs(np.full(8, 0.4))
        narrow["K0"] = rng.normal(0.96, 0.03, 8)
        narrow["E_relaxed_kN_per_m"] = 100.0 * (1.0 + shift) + rng.normal(0.0, 1.0, 8)
        wide = runs(np.full(1, 0.4)).assign(scene="b8", K0=0.9, E_relaxed_kN_per_m=300.0 * (1.0 + shift))
        sides.append(pd.concat([narrow, wide], ignore_index=True))
    energy = {row["label"]: row for row in tool.adjusted(*sides, ["plateau"], "K0")}["E_h (kN/m)"]
    by_scene = covariate_adjusted_difference(*sides, "E_relaxed_kN_per_m", "K0", True, True)
    pooled_over_scenes = covariate_adjusted_difference(*sides, "E_relaxed_kN_per_m", "K0", True, False)
    assert energy["se"] == pytest.approx(by_scene["se"])
    assert energy["se"] < pooled_over_scenes["se"] / 2

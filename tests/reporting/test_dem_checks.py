"""The DEM checks decide by the margins of config/paper.yaml: agrees, differs or undecided."""

import math

import numpy as np
import pandas as pd
import pytest
import yaml

from narrowbackfill.reporting import paper_checks
from narrowbackfill.theory import analytic

ROOT = __import__("pathlib").Path(__file__).resolve().parents[2]
MARGINS = yaml.safe_load((ROOT / "config/paper.yaml").read_text())["dem_checks"]["margins"]


def runs(widths=(2.0, 3.0, 4.0, 6.0), seeds=(1, 2, 3), stable_deg=3.0, noise=0.005, theta_offset=0.0, kind="surface"):
    """A runs.csv table whose DEM E_h is the two-wall method's at each run's frictions, times 1 +- noise."""
    rng = np.random.default_rng(1)
    rows = []
    for b in widths:
        for seed in seeds:
            for stop in ("paper", "plateau"):
                delta = 15.0 + rng.normal(0, 0.5)
                stable = stable_deg + rng.normal(0, 0.5)
                exact = analytic.solve_two_walls(8.5, b, 15.0, 30.0, delta, stable)
                rows.append(
                    {
                        "scene": f"b{b:g}",
                        "seed": seed,
                        "stop": stop,
                        "b_m": b,
                        "H_m": 8.5,
                        "gamma_kN_m3": 15.0,
                        "E_relaxed_kN_per_m": float(exact.E_h) * (1 + rng.normal(0, noise)),
                        "h0_over_H_relaxed": float(exact.h0_over_H) + rng.normal(0, 0.002),
                        "delta_mobilised_deg": delta,
                        "delta_stable_deg": stable,
                        "theta_deg": 60.0 + theta_offset + rng.normal(0, 0.5),
                        "theta_kind": kind,
                    }
                )
    return pd.DataFrame(rows)


def phi_of(table, value=30.0):
    return {scene: value for scene in table["scene"].unique()}


def test_a_seed_check_passes_only_when_it_agrees():
    tight = paper_checks.seed_check("tight", [60.2, 60.5, 59.9, 60.1], 60.0, 3.0, "s", "slip_angle")
    wide = paper_checks.seed_check("wide", [55.0, 60.0, 65.0], 60.0, 3.0, "s", "slip_angle")
    far = paper_checks.seed_check("far", [70.0, 70.5, 69.5], 60.0, 3.0, "s", "slip_angle")
    one = paper_checks.seed_check("one", [61.0], 60.0, 3.0, "s", "slip_angle")
    assert (tight["verdict"], tight["passed"]) == ("agrees", True)
    # the wide interval contains the claim: undecided, not passed, and it says how many seeds would decide
    assert (wide["verdict"], wide["passed"], wide["excludes_claim"]) == ("undecided", False, False)
    assert wide["seeds_needed"] > 3
    assert (far["verdict"], far["passed"]) == ("differs", False)
    assert one["verdict"] == "undecided" and math.isnan(one["seeds_needed"])
    assert set(tight) == set(paper_checks.COLUMNS)


def test_the_method_with_each_walls_friction_agrees_where_the_published_one_differs():
    table = runs()
    rows = paper_checks.method_checks(table, phi_of(table), {}, table["scene"].unique(), "plateau", MARGINS)
    every = {row["claim"]: row for row in rows if row["scene"] == "every width"}
    assert every["method_two_walls_E_h"]["verdict"] == "agrees"
    assert every["method_two_walls_h0"]["verdict"] == "agrees"
    # the published method puts the retaining wall's 15 deg on the stable wall too: too much arching
    # at the narrow widths, so its E_h is below the DEM's there
    assert every["method_E_h"]["verdict"] == "differs" and every["method_E_h"]["reproduced"] > 1.0
    per_scene = [row for row in rows if row["claim"] == "method_two_walls_E_h" and row["scene"] != "every width"]
    assert len(per_scene) == 4 and all(row["verdict"] == "agrees" for row in per_scene)
    assert all(set(row) == set(paper_checks.COLUMNS) for row in rows)


def test_the_calibration_error_of_phi_widens_the_methods_interval():
    table = runs(widths=(3.0,))
    without = paper_checks.method_checks(table, phi_of(table), {}, ["b3"], "plateau", MARGINS)
    with_se = paper_checks.method_checks(table, phi_of(table), {"b3": 1.0}, ["b3"], "plateau", MARGINS)
    a = next(row for row in without if row["claim"] == "method_two_walls_E_h")
    c = next(row for row in with_se if row["claim"] == "method_two_walls_E_h")
    assert c["se"] > 2 * a["se"] and c["reproduced"] == a["reproduced"]
    # one degree of phi moves K_a by about 3 %: the interval no longer fits inside +-5 %
    assert a["verdict"] == "agrees" and c["verdict"] == "undecided"


def test_slip_checks_decide_per_scene_over_the_surfaces_and_over_the_widths():
    table = runs(theta_offset=0.3)
    rows = paper_checks.slip_checks(table, phi_of(table), table["scene"].unique(), 3.0, 3.0)
    per_scene = [row for row in rows if row["claim"] == "slip_angle"]
    assert len(per_scene) == 8 and all(row["verdict"] == "agrees" for row in per_scene)
    assert "3 surface(s), 0 diffuse band(s), 0 neither, of 3 seeds" in per_scene[0]["check"]
    pooled = [row for row in rows if row["claim"] == "slip_angle_surfaces"]
    assert [row["n"] for row in pooled] == [12, 9] and "without b = 2 m" in pooled[1]["check"]
    assert pooled[0]["reproduced"] == pytest.approx(0.3, abs=0.3) and pooled[0]["verdict"] == "agrees"
    slope = [row for row in rows if row["claim"] == "slip_angle_width"]
    assert len(slope) == 2 and all(row["verdict"] == "agrees" for row in slope)


def test_bands_are_left_out_of_the_surface_claim_and_a_trend_in_theta_differs():
    table = runs(kind="band")
    table["theta_deg"] += 2.0 * table["b_m"]  # 8 deg over b = 2-6 m
    rows = paper_checks.slip_checks(table, phi_of(table), table["scene"].unique(), 3.0, 3.0)
    pooled = next(row for row in rows if row["claim"] == "slip_angle_surfaces")
    assert pooled["n"] == 0 and pooled["verdict"] == "undecided" and "12 bands" in pooled["check"]
    slope = next(row for row in rows if row["claim"] == "slip_angle_width")
    # the slope over 12 runs scattering by 0.5 deg has a standard error of about 0.4 deg over the range
    assert slope["reproduced"] == pytest.approx(8.0, abs=1.2) and slope["verdict"] == "differs"


def test_the_papers_conclusions_are_decided_on_the_runs():
    table = runs(widths=(2.0, 3.0, 4.0, 6.0))
    rows = paper_checks.conclusion_checks(table, phi_of(table), table["scene"].unique(), ["plateau"])
    trend = next(row for row in rows if row["claim"] == "width_trend")
    # 6 m is wider than the full wedge (4.9 m at phi = 30): left out of the trend
    assert "b = 2-4 m" in trend["check"] and trend["verdict"] == "agrees" and trend["reproduced"] > 0
    above = next(row for row in rows if row["claim"] == "h0_above_third")
    assert above["direction"] == "greater" and above["verdict"] == "agrees"
    flat = table.assign(h0_over_H_relaxed=1 / 3 + 0.01 * (table["seed"] - 2))
    flat_rows = paper_checks.conclusion_checks(flat, phi_of(flat), flat["scene"].unique(), ["plateau"])
    assert next(row for row in flat_rows if row["claim"] == "h0_above_third")["verdict"] == "undecided"


def test_the_calibration_check_decides_on_the_seed_mean():
    table = pd.DataFrame([{"mu_s": 1.5, "sin_phi_peak": 0.572, "n_seeds": 3, "sin_phi_peak_se": 0.003}])
    spec = {"mu_s": 1.5, "published": 0.588, "source": "s"}
    row = paper_checks.calibration_check(table, spec, 0.02)
    # 90 %: 0.572 +- 2.92 x 0.003 = 0.563-0.581, not inside 0.568-0.608; 95 %: 0.559-0.585 excludes 0.588
    assert row["verdict"] == "undecided" and row["excludes_claim"] and not row["passed"]
    assert paper_checks.calibration_check(table.assign(sin_phi_peak_se=0.001), spec, 0.02)["verdict"] == "agrees"


def test_holms_correction_is_applied_to_the_dem_rows_only():
    analytic_rows = paper_checks.run_checks(yaml.safe_load((ROOT / "config/paper.yaml").read_text())["checks"][:2])
    dem = [
        paper_checks.seed_check("a", [60.0, 60.1, 59.9, 60.05], 60.0, 3.0, "s", "slip_angle"),
        paper_checks.seed_check("b", [61.0, 63.0, 62.2], 60.0, 3.0, "s", "slip_angle"),
    ]
    rows = paper_checks.decide_family(analytic_rows + dem)
    assert all(math.isnan(row["p_agrees_holm"]) for row in rows[:2])
    assert rows[2]["p_agrees_holm"] == pytest.approx(min(1.0, 2 * min(dem[0]["p_agrees"], dem[1]["p_agrees"])))
    assert rows[2]["agrees_in_family"]


def test_the_report_counts_the_verdicts_and_names_each_claims_decision():
    from narrowbackfill.reporting import report_parts

    table = runs()
    rows = paper_checks.method_checks(table, phi_of(table), {}, table["scene"].unique(), "plateau", MARGINS)
    rows += paper_checks.conclusion_checks(table, phi_of(table), table["scene"].unique(), ["plateau"])
    frame = pd.DataFrame(paper_checks.decide_family(paper_checks.run_checks([]) + rows), columns=paper_checks.COLUMNS)
    counts = report_parts.verdict_counts(frame)
    assert counts["total"] == len(rows) == counts["agrees"] + counts["differs"] + counts["undecided"]
    assert counts["agrees_in_family"] <= counts["agrees"]
    sentences = {item["claim"]: item["sentence"] for item in report_parts.claim_sentences(frame)}
    two_walls = sentences[paper_checks.CLAIMS["method_two_walls_E_h"]]
    assert two_walls.startswith("At the plateau stop, 4 agree, 0 differ, 0 undecided of 4")
    assert "at every width at once agrees" in two_walls
    assert "at every width at once differs" in sentences[paper_checks.CLAIMS["method_E_h"]]
    assert sentences[paper_checks.CLAIMS["h0_above_third"]].startswith("At the plateau stop, agrees:")


def test_a_round_of_seeds_decides_on_the_rows_of_one_scene_each():
    table = runs(widths=(2.0, 3.0))
    grouped = paper_checks.scene_check_rows(table, phi_of(table), {}, ["b2", "b3"], ["plateau"], MARGINS)
    assert set(grouped) == {"b2", "b3"}
    # per scene: the slip angle at both stops, both methods' E_h and h0/H and h0/H > 1/3 at the
    # method's stop
    assert sorted(f"{row['claim']}/{row['stop']}" for row in grouped["b2"]) == [
        "h0_above_third/plateau",
        "method_E_h/plateau",
        "method_h0/plateau",
        "method_two_walls_E_h/plateau",
        "method_two_walls_h0/plateau",
        "slip_angle/paper",
        "slip_angle/plateau",
    ]
    assert all(row["scene"] == "b3" for row in grouped["b3"])


def test_a_scene_decides_h0_above_a_third_on_its_own_seeds():
    table = runs(widths=(2.0,))
    (row,) = paper_checks.scene_h0_rows(table, ["plateau"])
    values = table.loc[table["stop"] == "plateau", "h0_over_H_relaxed"]
    assert row["scene"] == "b2" and row["n"] == 3 and row["direction"] == "greater"
    assert row["reproduced"] == pytest.approx(values.mean()) and row["published"] == pytest.approx(1 / 3)
    assert row["verdict"] == "agrees"  # h0/H about 0.4 with a scatter of 0.002
    # a scene whose resultant sits at H/3 decides nothing
    table.loc[table["stop"] == "plateau", "h0_over_H_relaxed"] = 1 / 3 + np.array([-0.01, 0.0, 0.01])
    assert paper_checks.scene_h0_rows(table, ["plateau"])[0]["verdict"] == "undecided"


def test_a_round_can_be_told_which_claims_decide_it():
    table = runs(widths=(2.0,))
    only = paper_checks.scene_check_rows(
        table, phi_of(table), {}, ["b2"], ["plateau"], MARGINS, claims=["method_two_walls_E_h"]
    )
    assert [f"{row['claim']}/{row['stop']}" for row in only["b2"]] == ["method_two_walls_E_h/plateau"]
    # the config's allowed tags are these
    schema = yaml.safe_load((ROOT / "workflow/schemas/config.schema.yaml").read_text())
    allowed = schema["$defs"]["wall_seeds"]["properties"]["decide_on"]["items"]["enum"]
    assert tuple(allowed) == paper_checks.SCENE_CLAIMS

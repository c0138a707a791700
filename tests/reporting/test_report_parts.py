"""Pieces of the HTML report that are computed: the methods section's tables and list."""

import copy
from pathlib import Path

import pandas as pd
import yaml

from narrowbackfill.reporting import report_parts

ROOT = Path(__file__).resolve().parents[2]
CONFIG = yaml.safe_load((ROOT / "config/config.yaml").read_text())
PUBLISHED = yaml.safe_load((ROOT / "config/paper.yaml").read_text())["dem_model"]
ANGLES = pd.DataFrame(
    {
        "scene": ["fig4_b1", "b3_phi20"],
        "b_m": [1.0, 3.0],
        "declared": ["phi = 36 deg", "phi = 20 deg"],
        "phi_declared_deg": [36.0, 20.0],
        "mu_s": [1.2, 0.1],
        "phi_deg": [36.0, 20.0],
        "phi_se_deg": [0.2, 0.1],
        "phi_source": ["calibration (peak)"] * 2,
    }
)
TABLE = pd.DataFrame({"mu_s": [0.1, 1.2], "sigma_3_max_abs_rel_deviation": [0.0011, 0.0023]})
RUNS = pd.DataFrame({"stop": ["paper", "plateau", "paper"], "plateau_reached": [False, True, True]})


def items(rows):
    return {row["item"]: row for row in rows}


def test_differences_follow_the_configured_fidelity():
    default = items(report_parts.differences_from_paper(CONFIG, PUBLISHED, ANGLES, RUNS))
    assert "radius scale 1.5" in default["disc radii"]["here"]
    assert "geometry" not in default
    smoke = copy.deepcopy(CONFIG)
    smoke["fidelity"] = "smoke"
    assert (
        "scaled by 0.25"
        in items(report_parts.differences_from_paper(smoke, PUBLISHED, ANGLES, RUNS))["geometry"]["here"]
    )
    paper = copy.deepcopy(CONFIG)
    paper["fidelity"] = "paper"
    assert "disc radii" not in items(report_parts.differences_from_paper(paper, PUBLISHED, ANGLES, RUNS))


def test_differences_state_the_measured_friction_angles_and_plateaus():
    rows = items(report_parts.differences_from_paper(CONFIG, PUBLISHED, ANGLES, RUNS, TABLE))
    fill = rows["friction angle of the fill"]
    assert "declare phi = 20.0-36.0 deg" in fill["here"] and "mu_s = 0.1-1.2" in fill["here"]
    assert "standard error up to 0.20 deg" in fill["here"]
    assert "in 1 of 2 runs" in rows["wall stop"]["why"]
    # The configured rate against the one measured converged (bench_biaxial_rate.py), and the servo.
    rate = CONFIG["dem"]["fidelities"]["default"]["biaxial"]["inertial_number"]
    assert f"inertial number {rate:g} is at or below" in fill["why"]
    assert "held sigma_3 within 0.23%" in fill["why"]
    fast = copy.deepcopy(CONFIG)
    fast["dem"]["fidelities"]["default"]["biaxial"]["inertial_number"] = 1e-3
    assert (
        "is above"
        in items(report_parts.differences_from_paper(fast, PUBLISHED, ANGLES, RUNS))["friction angle of the fill"][
            "why"
        ]
    )
    assert "not stated" in rows["preparation"]["paper"] and "reading" in rows["preparation"]["why"]


def test_the_default_build_has_the_paper_widths_and_friction_angles():
    rows = items(report_parts.differences_from_paper(CONFIG, PUBLISHED, ANGLES, RUNS))
    assert "Figure 5 widths" not in rows and "Figure 6 friction angles" not in rows


def test_differences_name_the_paper_widths_left_out_of_figure_5():
    fewer = copy.deepcopy(CONFIG)
    fewer["dem"]["figures"]["width_scenes"] = ["b2_phi30", "b3_phi30", "b4_phi30", "b6_phi30", "b8_phi30"]
    rows = items(report_parts.differences_from_paper(fewer, PUBLISHED, ANGLES, RUNS))
    assert (
        rows["Figure 5 widths"]["here"] == "2, 3, 4, 6, 8 m" and "b = 5, 7 m left out" in rows["Figure 5 widths"]["why"]
    )


def test_scene_rows_name_the_figures_that_show_each_scene():
    """From the figure registry: the figures that draw a scene by name, and Table 2."""
    rows = report_parts.scene_rows(CONFIG, ANGLES).set_index("scene")
    assert rows.loc["fig4_b1", "shown_in"] == "Figure 2, Figure 4"
    assert rows.loc["b3_phi20", "declared"] == "phi = 20 deg"
    assert rows.loc["b3_phi20", "seeds"] == ", ".join(str(seed) for seed in CONFIG["dem"]["seeds"])
    assert rows.loc["b3_phi20", "phi_se_deg"] == 0.1
    assert rows.loc["b3_phi20", "shown_in"] == "Figure 6, Figure 6b"


def test_captions_count_the_seeds_each_scene_ran():
    assert report_parts.seed_count(pd.DataFrame({"n_seeds": [3, 3, 3]})) == "3"
    assert report_parts.seed_count(pd.DataFrame({"n_seeds": [2, 4, 3]})) == "2-4"


def test_the_rounds_of_seeds_on_demand_say_why_each_scene_stopped():
    assert report_parts.seed_round_tables([]) is None
    design = {"min_seeds": 2, "max_seeds": 3, "round_seeds": 1, "alpha": 0.05}
    first = {
        "round": 0,
        "design": design,
        "ceiling_particle_steps": None,
        "spent_particle_steps": 100.0,
        "granted_particle_steps": 20.0,
        "scenes": {
            "quiet": {
                "seeds": 2,
                "verdicts": {"E_h/paper": "agrees"},
                "stop": True,
                "reason": "decided",
                "seeds_needed": float("nan"),
            },
            "noisy": {
                "seeds": 2,
                "verdicts": {"E_h/paper": "undecided"},
                "stop": False,
                "reason": None,
                "seeds_needed": 9.0,
            },
        },
    }
    last = {
        **first,
        "round": 1,
        "spent_particle_steps": 120.0,
        "granted_particle_steps": 0.0,
        "scenes": {
            **first["scenes"],
            "noisy": {**first["scenes"]["noisy"], "seeds": 3, "stop": True, "reason": "maximum"},
        },
    }
    tables = report_parts.seed_round_tables([first, last])
    assert [row["continued"] for row in tables["rounds"]] == [["noisy"], []]
    noisy = next(row for row in tables["scenes"] if row["scene"] == "noisy")
    assert (noisy["seeds"], noisy["reason"], noisy["undecided_claims"], noisy["seeds_needed"]) == (
        3,
        "maximum",
        ["E_h/paper"],
        9.0,
    )


def test_undecided_rows_without_scatter_are_counted_in_singular_and_plural():
    def rows(needed):
        return pd.DataFrame({"verdict": ["undecided"] * len(needed), "seeds_needed": needed})

    one = report_parts._needed(rows([float("nan"), 5.0]))
    two = report_parts._needed(rows([float("nan"), float("nan")]))
    assert "1 has fewer than two values" in one and "need 5 seeds per scene" in one
    assert "2 have fewer than two values" in two

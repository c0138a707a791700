import math
from pathlib import Path

import pytest
import yaml

from narrowbackfill.reporting.paper_checks import failed_strict, reproduce, run_checks, scene_angles

ROOT = Path(__file__).resolve().parents[2]
PAPER = yaml.safe_load((ROOT / "config/paper.yaml").read_text())


def test_every_strict_published_value_is_reproduced():
    rows = run_checks(PAPER["checks"])
    assert failed_strict(rows) == []
    assert len(rows) == len(PAPER["checks"])


def test_table2_average_and_figure14_end_points():
    by_name = {check["name"]: check for check in PAPER["checks"]}
    assert reproduce(by_name["Table 2: h0/H, average over b = 2.0-4.0 m"]) == pytest.approx(0.381, abs=1e-3)
    assert reproduce(by_name["Figure 14: h0/H at phi = 22 deg"]) == pytest.approx(0.408, abs=1e-3)
    assert reproduce(by_name["Figure 14: h0/H at phi = 38 deg"]) == pytest.approx(0.368, abs=1e-3)
    assert reproduce(by_name["Figure 14: h0/H at delta = 6 deg"]) == pytest.approx(0.344, abs=1e-3)
    assert reproduce(by_name["Figure 14: h0/H at delta = 20 deg"]) == pytest.approx(0.380, abs=1e-3)


def test_table2_per_width_values_within_their_tolerance():
    widths = PAPER["table2"]["widths"]
    for width, published in zip(widths, PAPER["table2"]["rows"]["presented_approach"]):
        check = {
            "name": "w",
            "quantity": "h0_over_H",
            "method": "paper",
            "published": published,
            "parameters": {"H": 8.5, "b": width, "gamma": 18.0, "phi": 30.0, "delta": 20.0},
        }
        assert reproduce(check) == pytest.approx(published, abs=0.012)


def test_a_failed_strict_check_is_listed_readably():
    check = {
        "name": "made to fail",
        "quantity": "h0_over_H",
        "method": "rankine",
        "published": 0.5,
        "tolerance": 0.01,
        "strict": True,
        "parameters": {"H": 8.5, "b": 3.0, "gamma": 18.0, "phi": 30.0, "delta": 20.0},
    }
    lines = failed_strict(run_checks([check]))
    assert lines == ["made to fail: reproduced 0.333333, published 0.5, deviation -0.167 exceeds +-0.01"]


def test_minimum_widths_of_section_3():
    by_name = {check["name"]: check for check in PAPER["checks"]}
    assert reproduce(by_name["Section 3: minimum width for a full Rankine wedge (m)"]) == pytest.approx(
        4.9075, abs=1e-4
    )
    # Coulomb with delta = 20 deg gives 5.737 m; the paper's 5.889 m needs delta near 24 deg.
    assert reproduce(by_name["Section 3: minimum width for a full Coulomb wedge (m)"]) == pytest.approx(
        5.7368, abs=1e-4
    )


def test_the_scene_angle_table_gives_each_scene_its_phi_or_none_and_its_standard_error(tmp_path):
    path = tmp_path / "scene_angles.csv"
    path.write_text("scene,mu_s,phi_deg,phi_se_deg,phi_source\nb2_phi30,0.73,30.0,0.21,declared\nfig4_b1,0.5,,,mu_s\n")
    phi, phi_se = scene_angles(path)
    assert phi == {"b2_phi30": 30.0, "fig4_b1": None}
    assert phi_se["b2_phi30"] == pytest.approx(0.21) and math.isnan(phi_se["fig4_b1"])

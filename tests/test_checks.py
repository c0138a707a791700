from pathlib import Path

import pytest
import yaml

from narrowbackfill.checks import failed_strict, reproduce, run_checks

ROOT = Path(__file__).resolve().parents[1]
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
        check = {"name": "w", "quantity": "h0_over_H", "method": "paper", "published": published,
                 "parameters": {"H": 8.5, "b": width, "gamma": 18.0, "phi": 30.0, "delta": 20.0}}
        assert reproduce(check) == pytest.approx(published, abs=0.012)


def test_a_failed_strict_check_is_listed_readably():
    check = {"name": "made to fail", "quantity": "h0_over_H", "method": "rankine", "published": 0.5,
             "tolerance": 0.01, "strict": True,
             "parameters": {"H": 8.5, "b": 3.0, "gamma": 18.0, "phi": 30.0, "delta": 20.0}}
    lines = failed_strict(run_checks([check]))
    assert lines == ["made to fail: reproduced 0.333333, published 0.5, deviation -0.167 exceeds +-0.01"]


def test_minimum_widths_of_section_3():
    by_name = {check["name"]: check for check in PAPER["checks"]}
    assert reproduce(by_name["Section 3: minimum width for a full Rankine wedge (m)"]) == pytest.approx(4.9075, abs=1e-4)
    # Coulomb with delta = 20 deg gives 5.737 m; the paper's 5.889 m needs delta near 24 deg.
    assert reproduce(by_name["Section 3: minimum width for a full Coulomb wedge (m)"]) == pytest.approx(5.7368, abs=1e-4)


def test_slip_checks_report_surfaces_bands_and_absences_without_inventing_numbers():
    from narrowbackfill.checks import slip_checks

    band = {"theta_deg": 58.0, "band_width_m": 1.4, "contrast": 0.3}
    slips = {("b2", "plateau"): {"found": True, "theta_deg": 54.0, "diffuse_band": None},
             ("b4", "plateau"): {"found": False, "theta_deg": None, "reason": "contrast", "diffuse_band": band},
             ("b6", "plateau"): {"found": False, "theta_deg": None, "reason": "nothing moving", "diffuse_band": None},
             ("b8", "plateau"): {"found": True, "theta_deg": 51.0, "diffuse_band": None}}
    rows = {row["check"].split(" (deg)")[0]: row for row in
            slip_checks(slips, {"b2": 16.0, "b4": 16.0, "b6": 16.0, "b8": 16.0}, ["b2", "b4", "b6", "b8"], 3.0)}
    surface = rows["DEM slip angle, b2 at the plateau stop"]
    assert surface["reproduced"] == 54.0 and surface["deviation"] == pytest.approx(1.0) and surface["passed"]
    banded = next(row for name, row in rows.items() if name.startswith("DEM slip angle, b4"))
    assert "diffuse band 1.40 m wide, not a surface" in banded["check"] and banded["deviation"] == pytest.approx(5.0)
    assert not banded["passed"] and not banded["strict"]
    absent = next(row for name, row in rows.items() if name.startswith("DEM slip angle, b6"))
    assert "no clear surface (nothing moving)" in absent["check"] and absent["reproduced"] != absent["reproduced"]
    # the spread over the widths counts surfaces only
    assert rows["DEM slip angle spread over the widths of Figure 5, plateau stop"]["reproduced"] == pytest.approx(3.0)

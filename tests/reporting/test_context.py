"""narrowbackfill.reporting.context: what the report is given, without Snakemake."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from narrowbackfill.plan.figures import Figure  # noqa: E402
from narrowbackfill.reporting import context  # noqa: E402


def test_a_figure_without_user_points_says_none_are_invented(tmp_path):
    assert context.measured_note(None, tmp_path) == ""
    note = context.measured_note("fig12", tmp_path)
    assert "no " in note and "fig12.csv" in note and "none are invented" in note
    (tmp_path / "fig12.csv").write_text("x,y\n1,2\n")
    assert context.measured_note("fig12", tmp_path) == f"Measured points: {tmp_path / 'fig12.csv'} (user supplied)."


def test_a_figure_entry_renders_its_caption_with_its_case_and_carries_its_data(tmp_path):
    png, csv = tmp_path / "fig07.png", tmp_path / "fig07.csv"
    figure, axes = plt.subplots()
    axes.plot([0, 1], [0, 1])
    figure.savefig(png)
    plt.close(figure)
    csv.write_text("z_m,sigma_kPa\n0,0\n")
    config = {"analytic": {"cases": {"case1": {"phi": 30.0}}, "study": {}}}
    caption = """
        phi = {{ case.phi }} deg,
        seeds {{ seeds | length }}
    """
    registry = {"fig07": Figure("fig_x", title="Figure 7", caption=caption, parameters={"case": "case1"})}
    [entry] = context.figure_entries([str(png)], [str(csv)], config, registry, seeds=[1, 2, 3])
    assert entry["name"] == "fig07" and entry["title"] == "Figure 7"
    assert entry["caption"] == "phi = 30.0 deg, seeds 3"
    assert entry["image"].startswith("data:image/png;base64,") and entry["csv"].startswith("data:text/csv;base64,")
    assert entry["csv_name"] == "fig07.csv" and entry["layout_warning"] == ""


def test_the_study_section_is_left_out_without_its_inputs():
    assert context.study_section({"checks": "results/checks.csv"}, {}) is None


def test_render_escapes_what_the_context_holds(tmp_path):
    template = tmp_path / "page.html.j2"
    template.write_text("<p>{{ text }}</p>")
    assert context.render(template, {"text": "a < b"}) == "<p>a &lt; b</p>"

"""The figures' layout check (narrowbackfill.reporting.plotting.layout_problems): every notebook's
save_figure refuses a figure whose labels cannot be read at the size the report shows it."""

import matplotlib.pyplot as plt
import pytest

from narrowbackfill.reporting import plotting


def test_a_clean_figure_has_no_layout_problem():
    fig, ax = plt.subplots(figsize=(3, 3))
    ax.plot([0, 1], [0, 1], label="line")
    ax.text(0.5, 0.5, "inside")
    ax.legend(loc="lower right")
    assert plotting.layout_problems(fig) == []
    plt.close(fig)


def test_a_label_cut_by_the_frame_and_a_legend_over_the_ticks_are_found():
    fig, ax = plt.subplots(figsize=(3, 3))
    ax.plot([0, 1], [0, 1], label="a long legend entry that reaches the tick labels")
    ax.text(-0.1, 0.5, "half out of the axes", ha="center")
    ax.legend(loc="center left", bbox_to_anchor=(-0.25, 0.2))
    problems = plotting.layout_problems(fig)
    assert any("'half out of the axes' is cut by the axes' frame" in line for line in problems)
    assert any("the legend lies over the tick label" in line for line in problems)
    plt.close(fig)


def test_a_label_over_another_arrow_is_found_and_save_figure_refuses_it(tmp_path):
    fig, ax = plt.subplots(figsize=(3, 3))
    ax.set_xlim(0, 1)
    ax.set_ylim(0, 1)
    plotting.force_arrow(ax, (0.5, 0.1), (0.5, 0.9))
    ax.text(0.3, 0.5, "across the shaft")
    problems = plotting.layout_problems(fig)
    assert problems == ["axes 0: the label 'across the shaft' lies over an arrow"]
    with pytest.raises(ValueError, match="1 layout problem"):
        plotting.save_figure(fig, tmp_path / "bad.png", tmp_path / "bad.pdf")
    assert not (tmp_path / "bad.png").exists()
    plt.close(fig)


def test_titles_and_tick_labels_of_neighbouring_panels_that_run_into_each_other_are_found():
    fig, axes = plt.subplots(1, 2, figsize=(2.5, 2), gridspec_kw={"wspace": 0.05})
    axes[0].set_title("a title far too long for its narrow panel")
    axes[1].set_title("the next one")
    axes[1].set_ylim(0, 1000)
    problems = plotting.layout_problems(fig)
    assert any("axes 0: 'a title far too long" in line and "of axes 1" in line for line in problems)
    assert any("lies over the frame of axes 0" in line for line in problems)  # axes 1's y tick labels
    plt.close(fig)


def test_ticks_outside_the_view_limits_and_hidden_panels_are_not_drawn_text():
    """get_yticklabels() lists ticks beyond the limits too; a hidden spare panel draws nothing."""
    fig, axes = plt.subplots(1, 3, figsize=(9, 2))
    axes[0].plot([0, 5], [0, 120])
    axes[2].set_visible(False)
    axes[1].set_title("a title that runs on over the hidden panel beside it and beyond")
    assert plotting.layout_problems(fig) == []
    plt.close(fig)


@pytest.mark.parametrize("kind", ["marker", "scatter"])
def test_a_legend_over_a_data_point_is_found_but_not_over_a_bare_line(kind):
    fig, ax = plt.subplots(figsize=(3, 3))
    ax.plot([0, 1], [0, 1], label="line")
    if kind == "marker":
        ax.plot([0.1, 0.9], [0.9, 0.1], "ko", mfc="none", label="points")
    else:
        ax.scatter([0.1, 0.9], [0.9, 0.1], label="points")
    ax.set_xlim(0, 1)
    ax.set_ylim(0, 1)
    ax.legend(loc="upper left")
    assert "axes 0: the legend hides a data point" in plotting.layout_problems(fig)
    ax.legend(loc="center")  # over the bare line only
    assert plotting.layout_problems(fig) == []
    plt.close(fig)


def _unreadable_figure():
    fig, ax = plt.subplots(figsize=(3, 3))
    ax.plot([0, 1], [0, 1])
    ax.text(-0.1, 0.5, "half out of the axes", ha="center")
    return fig


def test_a_build_saves_a_figure_with_a_layout_problem_and_the_report_can_read_the_warning(tmp_path, monkeypatch):
    monkeypatch.delenv(plotting.STRICT_LAYOUT_VARIABLE, raising=False)
    fig = _unreadable_figure()
    plotting.save_figure(fig, tmp_path / "f.png", tmp_path / "f.pdf")
    plt.close(fig)
    assert (tmp_path / "f.pdf").stat().st_size > 0
    assert "'half out of the axes' is cut by the axes' frame" in plotting.layout_warning(tmp_path / "f.png")
    clean, ax = plt.subplots(figsize=(3, 3))
    ax.plot([0, 1], [0, 1])
    plotting.save_figure(clean, tmp_path / "g.png", tmp_path / "g.pdf")
    plt.close(clean)
    assert plotting.layout_warning(tmp_path / "g.png") == ""


def test_the_tests_refuse_a_figure_with_a_layout_problem(tmp_path):
    # tests/conftest.py sets NARROWBACKFILL_STRICT_LAYOUT=1 for every test and the builds they run
    fig = _unreadable_figure()
    with pytest.raises(ValueError, match="layout problem"):
        plotting.save_figure(fig, tmp_path / "f.png", tmp_path / "f.pdf")
    plt.close(fig)
    assert not (tmp_path / "f.png").exists()

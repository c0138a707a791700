"""Journal-style figures: one style for every notebook, deterministic PNG and PDF output."""

from __future__ import annotations

import os
import sys

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402

from narrowbackfill.io import atomic_path  # noqa: E402

MM = 1.0 / 25.4  # inches per millimetre
SINGLE_COLUMN = 85 * MM
DOUBLE_COLUMN = 175 * MM

STYLE = {
    "font.size": 8,
    "axes.labelsize": 8,
    "axes.titlesize": 8,
    "legend.fontsize": 7,
    "xtick.labelsize": 7,
    "ytick.labelsize": 7,
    "axes.linewidth": 0.6,
    "lines.linewidth": 1.1,
    "xtick.direction": "in",
    "ytick.direction": "in",
    "xtick.top": True,
    "ytick.right": True,
    "legend.frameon": False,
    "savefig.dpi": 300,
    "savefig.bbox": "tight",
    "pdf.fonttype": 42,
    "svg.hashsalt": "narrowbackfill",
}

LINESTYLES = {"paper": "-", "rankine": "--", "coulomb": "-.", "arching": ":", "full_width": (0, (5, 1, 1, 1))}


def use_style() -> None:
    plt.rcParams.update(STYLE)


def depth_axis(ax, H: float) -> None:
    """Depth below the top of the wall, downwards, as earth-pressure profiles are drawn."""
    ax.set_ylim(H, 0.0)
    ax.set_ylabel("Depth below the top of the wall, $z$ (m)")


def layout_problems(fig) -> list[str]:
    """What makes a figure hard to read at the size the report shows it, found from the drawn
    extents (matplotlib's tight bounding boxes): a label of an axes (its texts and annotations)
    that straddles the axes' frame (half inside, half out: cut by the spine), a legend over the
    axes' tick labels or over a plotted point (a marker, a scatter point: a hidden measurement), a
    label over an arrow that is not its own, and a text of one panel (tick label, title, axis
    label) over a text or the frame of another. One line per problem."""
    from matplotlib.patches import FancyArrowPatch

    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    problems = []

    def extent(artist):
        box = artist.get_window_extent(renderer)
        return box if box.width > 0 and box.height > 0 else None

    for index, ax in enumerate(fig.axes):
        frame = ax.get_window_extent(renderer)
        labels = [text for text in ax.texts if text.get_visible() and text.get_text().strip()]
        arrows = [text.arrow_patch for text in ax.texts if getattr(text, "arrow_patch", None) is not None]
        arrows += [patch for patch in ax.patches if isinstance(patch, FancyArrowPatch)]
        for text in labels:
            box = extent(text)
            if box is None:
                continue
            inside = frame.x0 <= box.x0 and box.x1 <= frame.x1 and frame.y0 <= box.y0 and box.y1 <= frame.y1
            if ax.axison and box.overlaps(frame) and not inside:
                problems.append(f"axes {index}: the label {text.get_text()!r} is cut by the axes' frame")
            for arrow in arrows:
                own = getattr(text, "arrow_patch", None) is arrow
                arrow_box = extent(arrow)
                if not own and arrow_box is not None and _boxes_cross(box, arrow_box):
                    problems.append(f"axes {index}: the label {text.get_text()!r} lies over an arrow")
        legend = ax.get_legend()
        if legend is not None and legend.get_visible():
            box = extent(legend)
            for label in _drawn_tick_labels(ax):
                tick_box = extent(label)
                if box is not None and tick_box is not None and box.overlaps(tick_box):
                    problems.append(f"axes {index}: the legend lies over the tick label {label.get_text()!r}")
                    break
            if box is not None and _points_under(ax, box):
                problems.append(f"axes {index}: the legend hides a data point")
    problems += _panels_overlap(fig.axes, extent)
    return sorted(set(problems))


def _points_under(ax, box) -> bool:
    """Whether a plotted point (a line's marker, a scatter's point) of the axes lies inside a
    box in display coordinates: a legend over it hides a measurement. Lines without markers and
    filled bands may pass under a legend."""
    import numpy as np
    from matplotlib.collections import PathCollection

    shown = []
    for line in ax.get_lines():
        if line.get_visible() and line.get_marker() not in (None, "None", "", " "):
            data = np.column_stack([line.get_xdata(orig=False), line.get_ydata(orig=False)]).astype(float)
            shown.append(line.get_transform().transform(data))
    for collection in ax.collections:
        offsets = np.asarray(collection.get_offsets(), dtype=float)
        if isinstance(collection, PathCollection) and collection.get_visible() and offsets.ndim == 2 and len(offsets):
            shown.append(collection.get_offset_transform().transform(offsets))
    for points in shown:
        points = points[np.all(np.isfinite(points), axis=1)]
        inside = (points[:, 0] > box.x0) & (points[:, 0] < box.x1) & (points[:, 1] > box.y0) & (points[:, 1] < box.y1)
        if inside.any():
            return True
    return False


def _drawn_tick_labels(ax) -> list:
    """The tick labels an axes draws: get_xticklabels() also lists those of ticks outside the view
    limits, which are never drawn but still have a box."""
    labels = []
    for axis in (ax.xaxis, ax.yaxis):
        for tick in axis._update_ticks():
            labels += [label for label in (tick.label1, tick.label2) if label.get_visible() and label.get_text()]
    return labels


def _panel_texts(ax) -> list:
    """The visible, non-empty texts in an axes' margins: tick labels, titles, axis labels."""
    texts = _drawn_tick_labels(ax) + [ax.title, ax._left_title, ax._right_title, ax.xaxis.label, ax.yaxis.label]
    return [text for text in texts if text.get_visible() and text.get_text().strip()]


def _panels_overlap(axes, extent) -> list[str]:
    """A text of one panel over a text of another, or over another panel's frame."""
    panels = [
        (index, ax, [(text, extent(text)) for text in _panel_texts(ax)])
        for index, ax in enumerate(axes)
        if ax.axison and ax.get_visible()
    ]
    problems = []
    for index, _, texts in panels:
        for other_index, other, other_texts in panels:
            if other_index == index:
                continue
            frame = other.get_window_extent()
            for text, box in texts:
                if box is None:
                    continue
                if _boxes_cross(box, frame):
                    problems.append(f"axes {index}: {text.get_text()!r} lies over the frame of axes {other_index}")
                    continue
                for other_text, other_box in other_texts:
                    if other_index > index and other_box is not None and _boxes_cross(box, other_box):
                        over = f"{other_text.get_text()!r} of axes {other_index}"
                        problems.append(f"axes {index}: {text.get_text()!r} lies over {over}")
    return problems


def _boxes_cross(text_box, arrow_box, margin_px: float = 1.0) -> bool:
    """Whether a text's box and an arrow's box overlap by more than a pixel in both directions."""
    dx = min(text_box.x1, arrow_box.x1) - max(text_box.x0, arrow_box.x0)
    dy = min(text_box.y1, arrow_box.y1) - max(text_box.y0, arrow_box.y0)
    return dx > margin_px and dy > margin_px


#: Set to 1 (the test suite does) to refuse a figure with layout problems instead of saving it.
STRICT_LAYOUT_VARIABLE = "NARROWBACKFILL_STRICT_LAYOUT"
#: The PNG text field that carries a saved figure's layout problems to the report.
LAYOUT_FIELD = "Layout problems"


def save_figure(fig, png_path, pdf_path) -> None:
    """Save PNG and PDF atomically, without time stamps, so a rerun gives identical bytes. A
    figure with layout problems (layout_problems) is refused where NARROWBACKFILL_STRICT_LAYOUT
    is 1 (the tests); in a build it is saved with the problems in the PNG's text field, and the
    report shows them as a warning: one unreadable legend should not cost a multi-hour build."""
    problems = layout_problems(fig)
    message = f"figure {png_path} has {len(problems)} layout problem(s): " + "; ".join(problems)
    if problems and os.environ.get(STRICT_LAYOUT_VARIABLE) == "1":
        raise ValueError(message)
    if problems:
        print(f"warning: {message}", file=sys.stderr)
    metadata = {"Software": None, **({LAYOUT_FIELD: "; ".join(problems)} if problems else {})}
    with atomic_path(png_path) as temporary:
        fig.savefig(temporary, format="png", metadata=metadata)
    with atomic_path(pdf_path) as temporary:
        fig.savefig(
            temporary, format="pdf", metadata={"CreationDate": None, "ModDate": None, "Producer": None, "Creator": None}
        )


def layout_warning(png_path) -> str:
    """The layout problems a saved figure was written with ('' for none): save_figure's PNG field."""
    from PIL import Image

    with Image.open(png_path) as image:
        return image.text.get(LAYOUT_FIELD, "")


def force_arrow(ax, tail, head, label="", label_offset=(0.0, 0.0), color="k", **text) -> None:
    """An arrow from tail to head (data coordinates) with its label near the head, for the
    free-body diagrams of Figures 7 and 8."""
    ax.annotate(
        "",
        xy=head,
        xytext=tail,
        arrowprops={"arrowstyle": "-|>", "color": color, "lw": 0.9, "shrinkA": 0, "shrinkB": 0},
    )
    if label:
        text.setdefault("bbox", {"facecolor": "white", "edgecolor": "none", "pad": 0.4, "alpha": 0.85})
        ax.text(head[0] + label_offset[0], head[1] + label_offset[1], label, color=color, fontsize=7, **text)

"""Journal-style figures: one style for every notebook, deterministic PNG and PDF output."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402

from .io import atomic_path  # noqa: E402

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


def save_figure(fig, png_path, pdf_path) -> None:
    """Save PNG and PDF atomically, without time stamps, so a rerun gives identical bytes."""
    with atomic_path(png_path) as temporary:
        fig.savefig(temporary, format="png", metadata={"Software": None})
    with atomic_path(pdf_path) as temporary:
        fig.savefig(temporary, format="pdf", metadata={"CreationDate": None, "ModDate": None,
                                                       "Producer": None, "Creator": None})


def force_arrow(ax, tail, head, label="", label_offset=(0.0, 0.0), color="k", **text) -> None:
    """An arrow from tail to head (data coordinates) with its label near the head, for the
    free-body diagrams of Figures 7 and 8."""
    ax.annotate("", xy=head, xytext=tail, arrowprops={"arrowstyle": "-|>", "color": color, "lw": 0.9,
                                                      "shrinkA": 0, "shrinkB": 0})
    if label:
        text.setdefault("bbox", {"facecolor": "white", "edgecolor": "none", "pad": 0.4, "alpha": 0.85})
        ax.text(head[0] + label_offset[0], head[1] + label_offset[1], label, color=color, fontsize=7, **text)

"""The fidelity study's section of the report, written from the numbers of its tables."""

from __future__ import annotations

import numpy as np
import pandas as pd

from narrowbackfill.study.statistics import COST

TABLE_COLUMNS = {  # column of the point summary -> (heading, format)
    "point": ("Point", "{}"),
    "label": ("Fidelity", "{}"),
    "named_level": ("Named level", "{}"),
    "n_seeds": ("Seeds", "{:.0f}"),
    "n_particles": ("Discs", "{:.0f}"),
    "contacts_per_zone_mean": ("Contacts per zone", "{:.1f}"),
    "inertial_number": ("I", "{:.2g}"),
    "particle_steps": ("Particle-steps", "{:.3g}"),
    "wall_s": ("Wall-clock (s)", "{:.0f}"),
    "E_relaxed_kN_per_m": ("E_h (kN/m)", "{:.1f}"),
    "error_E_relaxed_frac": ("E_h error", "{:+.1%}"),
    "noise_E_relaxed_frac": ("noise", "{:.1%}"),
    "scatter_E_relaxed_frac": ("E_h seed scatter", "{:.1%}"),
    "sigma_x_rms_frac_rankine": ("sigma_x RMS / Rankine", "{:.2f}"),
    "error_h0_over_H_relaxed": ("h0/H error", "{:+.3f}"),
    "noise_h0_over_H_relaxed": ("noise", "{:.3f}"),
    "error_theta_surface_deg": ("theta error (deg)", "{:+.1f}"),
    "error_delta_retaining_deg": ("wall friction error, retaining (deg)", "{:+.1f}"),
    "noise_delta_retaining_deg": ("noise", "{:.1f}"),
    "error_delta_stable_deg": ("stable (deg)", "{:+.1f}"),
    "noise_delta_stable_deg": ("noise", "{:.1f}"),
    "score": ("Score", "{:.2f}"),
    "within_noise": ("Within noise", "{}"),
    "pareto": ("Pareto", "{}"),
}


def report_rows(points: pd.DataFrame) -> tuple[list[str], list[list[str]]]:
    """Headings and formatted cells of the study table of the report, cheapest point first."""
    columns = [c for c in TABLE_COLUMNS if c in points.columns]

    def cell(value, fmt):
        if isinstance(value, float) and not np.isfinite(value):
            return "–"
        if isinstance(value, (bool, np.bool_)):
            return "yes" if value else "no"
        return fmt.format(value)

    rows = [[cell(row[c], TABLE_COLUMNS[c][1]) for c in columns] for _, row in points.sort_values(COST).iterrows()]
    return [TABLE_COLUMNS[c][0] for c in columns], rows


def recommendation_text(points: pd.DataFrame, recommendation: dict) -> list[str]:
    """One sentence per use (quick look, figures, publication), every number from the table."""
    by_point = points.set_index("point")
    reference = recommendation["publication"]["point"]
    ref_cost = by_point.loc[reference, COST]
    named = by_point[by_point["named_level"] == "default"] if "named_level" in by_point else by_point.iloc[:0]
    default_cost = float(named[COST].iloc[0]) if len(named) else None
    lines = []
    for use, title in (
        ("quick_look", "A quick look"),
        ("figures", "The figures (the workflow default)"),
        ("publication", "A publication"),
    ):
        entry = recommendation.get(use)
        if entry is None:
            why = f"within {recommendation['noise_k']:g} noise floors" if use == "figures" else "criterion not met"
            lines.append(f"{title}: no study point qualifies ({why}).")
            continue
        row = by_point.loc[entry["point"]]
        level = f", equal to the level '{row['named_level']}'" if row.get("named_level") else ""
        lines.append(
            f"{title}: point '{entry['point']}' ({row['label']}{level}); {entry['why']}. "
            f"Cost {row[COST]:.3g} particle-steps ({row[COST] / ref_cost:.2g} x the reference"
            + (f", {row[COST] / default_cost:.2g} x the default level" if default_cost else "")
            + ", "
            f"{row['wall_s']:.0f} s wall-clock per seed), E_h error {row['error_E_relaxed_frac']:+.1%} "
            f"(noise floor {row['noise_E_relaxed_frac']:.1%}), sigma_x RMS error {row['sigma_x_rms_frac_rankine']:.2f} "
            f"of the Rankine profile, h0/H error {row['error_h0_over_H_relaxed']:+.3f}, score {row['score']:.2f}."
        )
    return lines

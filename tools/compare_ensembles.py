"""Benchmark (prints, not a test): two DEM seed ensembles of the same scenes, scene by scene, with
the fidelity study's noise floors: is a lever (another deposition route, wall speed, ...) within
the seed scatter of the route it would replace?

    .venv/bin/python tools/compare_ensembles.py REFERENCE OTHER
        [--stops plateau paper] [--scenes b2_phi30 b5_phi30 ...] [--paired] [--looks K]
        [--covariate K0]

REFERENCE and OTHER are results/dem/{fidelity}/ensemble.csv files (per scene and stop: means,
standard deviations, n), or results/dem/{fidelity} folders whose ensembles are computed here from
the wall runs found under scenes/ (with narrowbackfill.runs.ensemble, as the dem_ensemble rule does),
so that a lever can be measured on a few scenes without building the whole default target.
For relaxed E_h, h0/H, theta, the mobilised wall friction and the porosity it
prints the difference of the means, the noise floor (Welch's standard error of that difference,
narrowbackfill.study.statistics.noise_floor) and the difference in floors; a scene agrees when every
difference is within NOISE_K floors and below what the figures resolve (FIGURES_FRAC of E_h,
FIGURES_H0 of h0/H, FIGURES_THETA_DEG of theta), the study's rule for the figures.
"""

from __future__ import annotations

import argparse
import functools
import math
from pathlib import Path

import pandas as pd

from narrowbackfill.runs import decision, records, sequential
from narrowbackfill.runs.ensemble import run_quantities, scene_ensemble
from narrowbackfill.runs.records import SUMMARY_COLUMNS, read_json, summary_row
from narrowbackfill.study.statistics import (
    FIGURES_FRAC,
    FIGURES_H0,
    FIGURES_THETA_DEG,
    NOISE_K,
    covariate_adjusted_difference,
    noise_floor,
    paired_difference,
    pooled_difference,
)

QUANTITIES = {  # ensemble column -> (label, what the figures resolve: absolute, or a fraction of the reference)
    "E_relaxed_kN_per_m": ("E_h (kN/m)", ("fraction", FIGURES_FRAC)),
    "h0_over_H_relaxed": ("h0/H", ("absolute", FIGURES_H0)),
    "theta_deg": ("theta (deg)", ("absolute", FIGURES_THETA_DEG)),
    # what decides a lever beyond the figures (docs/levers.md, "Deposition levers"): the wall
    # friction 2 deg, the deposit's porosity 0.005 and K0 0.05 (about 5 % of the at-rest force)
    "delta_mobilised_deg": ("delta (deg)", ("absolute", 2.0)),
    "delta_stable_deg": ("delta, stable wall (deg)", ("absolute", 2.0)),
    "porosity": ("porosity", ("absolute", 0.005)),
    "K0": ("K0", ("absolute", 0.05)),
}
#: The error rate a comparison spends over all its looks (shared by Bonferroni when there are several).
ALPHA = 0.05
#: The deposit's own quantities (the same for both stops of a seed): the covariates --covariate takes.
DEPOSIT_QUANTITIES = ("porosity", "K0")
# Labels printed with more digits: dimensionless quantities of order 0.1-1.
FINE = ("h0/H", "porosity", "K0")


def compare(reference: pd.DataFrame, other: pd.DataFrame, scenes, stops) -> list[dict]:
    rows = []
    for (scene, stop), ref in reference.set_index(["scene", "stop"]).iterrows():
        if (
            stop not in stops
            or (scenes and scene not in scenes)
            or (scene, stop) not in other.set_index(["scene", "stop"]).index
        ):
            continue
        oth = other.set_index(["scene", "stop"]).loc[(scene, stop)]
        row = {"scene": scene, "stop": stop, "b_m": ref["b_m"], "agrees": True}
        for column, (label, resolution) in QUANTITIES.items():
            if f"{column}_mean" not in ref or f"{column}_mean" not in oth:
                continue
            a, b = float(ref[f"{column}_mean"]), float(oth[f"{column}_mean"])
            floor = float(
                noise_floor(
                    float(ref[f"{column}_std"]),
                    int(oth[f"{column}_n"]),
                    int(ref[f"{column}_n"]),
                    float(oth[f"{column}_std"]),
                )
            )
            difference = b - a
            score = abs(difference) / floor if floor > 0 else math.inf
            row[label] = (a, b, difference, floor, score)
            if not math.isfinite(difference):
                continue
            limit = (
                None
                if resolution is None
                else (resolution[1] * abs(a) if resolution[0] == "fraction" else resolution[1])
            )
            if score > NOISE_K or (limit is not None and abs(difference) > limit):
                if resolution is not None:
                    row["agrees"] = False
        rows.append(row)
    return rows


def runs_of(folder: Path, scenes) -> tuple[pd.DataFrame, dict]:
    """The complete wall runs (slip.json written) of the scenes (all when None) under a
    results/dem/{fidelity} folder: one summary row per run, and (scene, seed, stop) -> slip.json."""
    rows, slips = [], {}
    for slip_path in sorted(folder.glob("scenes/*/seed*/*/slip.json")):
        run = slip_path.parent
        scene, seed, stop = run.parent.parent.name, int(run.parent.name.removeprefix("seed")), run.name
        if scenes and scene not in scenes:
            continue
        rows.append(summary_row(read_json(run / "meta.json"), scene, seed, stop))
        slips[(scene, seed, stop)] = read_json(slip_path)
    if not rows:
        raise SystemExit(f"no complete wall runs under {folder}/scenes")
    return pd.DataFrame(rows, columns=SUMMARY_COLUMNS), slips


def ensemble_of(source: str, scenes) -> tuple[pd.DataFrame, pd.DataFrame | None]:
    """The ensemble table of an ensemble.csv (and no runs), or of the complete wall runs of a
    results/dem/{fidelity} folder (and those runs, with their derived quantities and theta)."""
    path = Path(source)
    if path.is_file():
        return pd.read_csv(path), None
    summary, slips = runs_of(path, scenes)
    table = run_quantities(summary)
    table["theta_deg"] = [
        records.slip(slips[(row.scene, int(row.seed), row.stop)])["theta_deg"] for row in table.itertuples()
    ]
    return scene_ensemble(summary, slips), table


def pooled(
    reference_runs: pd.DataFrame, other_runs: pd.DataFrame, stops, paired: bool = False, looks: int = 1
) -> list[dict]:
    """Per stop and quantity with a figure resolution: the bias pooled over the scenes both sides
    have, seed averages compared (narrowbackfill.study.statistics.pooled_difference, or
    paired_difference when the sides share each seed's deposit), and the project's verdict on it
    (runs.decision: agrees when the agreement interval lies within what the figures resolve,
    differs when the difference interval lies beyond it; 90 % and 95 % for one look, the
    Bonferroni share of a sequential design's ``looks`` otherwise, runs.sequential.look_confidences)
    with the seeds a side a verdict would need at that level."""
    difference_of = paired_difference if paired else pooled_difference
    confidences = sequential.look_confidences(ALPHA, looks)
    rows = []
    for stop in stops:
        reference = reference_runs[reference_runs["stop"] == stop]
        other = other_runs[other_runs["stop"] == stop]
        for column, (label, resolution) in QUANTITIES.items():
            kind, limit = resolution
            relative = kind == "fraction"
            result = difference_of(reference, other, column, relative)
            seeds = min(result["n_reference"], result["n_other"])
            decided = decision.decide(
                result["difference"],
                result["se"],
                result["dof"],
                0.0,
                limit,
                seeds=seeds,
                groups=1 if paired else 2,
                agree_confidence=confidences[0],
                differ_confidence=confidences[1],
            )
            rows.append(
                {
                    "stop": stop,
                    "label": label,
                    "relative": relative,
                    "limit": limit,
                    "verdict": decided["verdict"],
                    "agree_low": decided["interval90_low"],
                    "agree_high": decided["interval90_high"],
                    "seeds_for_a_verdict": decided["seeds_needed"],
                    **result,
                }
            )
    return rows


def adjusted(reference_runs: pd.DataFrame, other_runs: pd.DataFrame, stops, covariate: str) -> list[dict]:
    """Per stop and wall-run quantity: the bias at equal ``covariate`` (a deposit's quantity,
    study.statistics.covariate_adjusted_difference) beside the unadjusted one, and the share of the
    seed-to-seed scatter the covariate explains; the squared ratio of the two standard errors is
    the share of seeds a design adjusting for it would need. Prints, does not decide."""
    rows = []
    for stop in stops:
        reference = reference_runs[reference_runs["stop"] == stop]
        other = other_runs[other_runs["stop"] == stop]
        # the fidelity study's scenes are its seeds (every scene one run): then every run is taken
        # against the reference's mean over them all, or the reference would have no scatter left;
        # a build whose one scene has a single seed keeps its scenes
        by_scene = bool(reference.groupby("scene").size().max() > 1)
        for column, (label, (kind, _)) in QUANTITIES.items():
            if column in DEPOSIT_QUANTITIES:
                continue
            relative = kind == "fraction"
            fit = covariate_adjusted_difference(reference, other, column, covariate, relative, by_scene)
            plain = pooled_difference(reference, other, column, relative, by_scene)
            rows.append({"stop": stop, "label": label, "relative": relative, "se_plain": plain["se"], **fit})
    return rows


def pooled_cell(row: dict, value: float) -> str:
    """A pooled bias or interval end: in percent when relative, else in the quantity's unit."""
    if row["relative"]:
        return f"{100 * value:+.1f} %"
    return f"{value:+.4f}" if row["label"] in FINE else f"{value:+.2f}"


def print_adjusted(reference_runs: pd.DataFrame, other_runs: pd.DataFrame, stops, covariate: str) -> None:
    print(
        f"\nAt equal {covariate} (analysis of covariance over both sides' seed averages, unpaired; "
        f"does not decide): r2 is the share of a side's seed-to-seed scatter that {covariate} explains; "
        "seeds share = (adjusted / Welch standard error)^2"
    )
    print(
        "| Stop | Quantity | seeds | r2 reference, other | slope | bias at equal covariate | 95 % interval "
        "| seeds share |"
    )
    print("| --- | --- | --- | --- | --- | --- | --- | --- |")
    for row in adjusted(reference_runs, other_runs, stops, covariate):
        unit = functools.partial(pooled_cell, row)
        share = (row["se"] / row["se_plain"]) ** 2 if row["se_plain"] else math.nan
        print(
            f"| {row['stop']} | {row['label']} | {row['n_reference']}, {row['n_other']} | "
            f"{row['r2_reference']:.2f}, {row['r2_other']:.2f} | {row['slope']:+.4g} | {unit(row['difference'])} | "
            f"{unit(row['low'])} to {unit(row['high'])} | {share:.2f} |"
        )


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("reference")
    parser.add_argument("other")
    parser.add_argument("--stops", nargs="+", default=["plateau", "paper"])
    parser.add_argument("--scenes", nargs="*")
    parser.add_argument(
        "--paired",
        action="store_true",
        help="the sides share each seed's deposit (a wall-run lever): judge the per-seed differences",
    )
    parser.add_argument(
        "--looks",
        type=int,
        default=1,
        help=f"looks of the sequential design this comparison is one of (alpha {100 * ALPHA:g} %% shared, Bonferroni)",
    )
    parser.add_argument(
        "--covariate",
        choices=DEPOSIT_QUANTITIES,
        help="also print each wall-run quantity's bias at equal value of this deposit quantity (K0, porosity), "
        "unpaired, and the seeds such a design would save (does not decide)",
    )
    args = parser.parse_args()
    (reference, reference_runs), (other, other_runs) = (
        ensemble_of(args.reference, args.scenes),
        ensemble_of(args.other, args.scenes),
    )
    rows = compare(reference, other, args.scenes, args.stops)
    labels = [label for label, _ in QUANTITIES.values()]
    print(f"reference {args.reference}; other {args.other}; cells: reference -> other (difference, in noise floors)")
    print("| Scene | Stop | " + " | ".join(labels) + " | within 2 floors and the figures' resolution |")
    print("| --- | --- | " + " | ".join("---" for _ in labels) + " | --- |")
    for row in rows:
        cells = []
        for label in labels:
            if label not in row:
                cells.append("")
                continue
            a, b, difference, floor, score = row[label]
            digits = 3 if label in FINE else 1
            cells.append(f"{a:.{digits}f} -> {b:.{digits}f} ({score:.1f})" if math.isfinite(difference) else "n/a")
        print(f"| {row['scene']} | {row['stop']} | " + " | ".join(cells) + f" | {'yes' if row['agrees'] else 'no'} |")
    agreeing = sum(row["agrees"] for row in rows)
    print(
        f"\n{agreeing} of {len(rows)} scene-stops agree (NOISE_K = {NOISE_K:g}; figures: E_h {FIGURES_FRAC:.0%}, "
        f"h0/H {FIGURES_H0:g}, theta {FIGURES_THETA_DEG:g} deg)"
    )
    if reference_runs is None or other_runs is None:
        print("\n(no pooled bias: it needs the runs of both sides, results/dem/{fidelity} folders)")
        return
    agree_confidence, differ_confidence = sequential.look_confidences(ALPHA, args.looks)
    print(
        "\nPooled over the scenes both sides have, with the seed (the packing) as the unit: each run against "
        "its scene's reference mean, averaged per seed; other - reference, "
        + ("the mean of the per-seed differences (paired)" if args.paired else "Welch's difference of the means")
        + f"; 'agrees' when the {agree_confidence:.1%} interval lies inside what the figures resolve, 'differs' when "
        f"the {differ_confidence:.1%} one lies beyond it (runs.decision; one of {args.looks} look(s), "
        f"alpha {100 * ALPHA:g} % shared)"
    )
    print(
        "| Stop | Quantity | scenes | seeds (reference, other) | bias | 95 % interval "
        f"| {agree_confidence:.1%} interval | figures resolve | verdict | seeds a side for a verdict |"
    )
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    for row in pooled(reference_runs, other_runs, args.stops, args.paired, args.looks):
        unit = functools.partial(pooled_cell, row)
        limit = (
            ""
            if not math.isfinite(row["limit"])
            else ("+-" + (f"{100 * row['limit']:.0f} %" if row["relative"] else f"{row['limit']:g}"))
        )
        print(
            f"| {row['stop']} | {row['label']} | {row['scenes']} | {row['n_reference']}, {row['n_other']} | "
            f"{unit(row['difference'])} | {unit(row['low'])} to {unit(row['high'])} | "
            f"{unit(row['agree_low'])} to {unit(row['agree_high'])} | {limit} | {row['verdict']} | "
            f"{'' if not math.isfinite(row['seeds_for_a_verdict']) else int(row['seeds_for_a_verdict'])} |"
        )
    if args.covariate:
        print_adjusted(reference_runs, other_runs, args.stops, args.covariate)


if __name__ == "__main__":
    main()

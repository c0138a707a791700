"""Benchmark (prints, not a test): what a cheaper calibration design would change and save,
measured on a calibration whose tests ran to axial_strain_max: ending each test after its peak
(the biaxial key peak_hold_strain) and dropping confining pressures.

    .venv/bin/python benchmarks/bench_calibration_economy.py [--results results]
        [--fidelity default] [--hold 0 0.005 0.01 0.015] [--drop 0 0.1] [--pressures 20,40,80 40,80]

A test that ends after its peak records the rows of the full test up to there, byte for byte
(tests/dem/test_biaxial_yade.py), so its outcome can be read off the full curve: for each hold
and drop, the row where peak_passed first holds and the peak of the curve up to it. A design
with fewer pressures keeps their tests and samples. For every design: how many tests' peaks change and by
how much, how far the phi(mu_s) table's peak phi moves (in degrees and in its standard errors),
its standard error, the mu_s it gives the declared friction angles of the scenes, and its
particle-steps against the full design (the steps to a row follow from the constant true strain
rate, -ln(1 - e)).
"""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

import numpy as np
import pandas as pd
import yaml

from narrowbackfill.dem import biaxial
from narrowbackfill.runs import calibration as cal
from narrowbackfill.runs.dem_cost import run_particle_steps, sample_particle_steps

REPO = Path(__file__).resolve().parents[1]


def read_tests(folder: Path) -> list[dict]:
    tests = []
    for meta_path in sorted(folder.glob("*/meta.json")):
        meta = json.loads(meta_path.read_text())
        if meta["phases"]["loading"].get("ended_after_peak"):
            raise SystemExit(f"{meta_path.parent}: ended after its peak; the benchmark needs full-length tests")
        curve = pd.read_csv(meta_path.parent / "curve.csv")
        tests.append({"name": meta_path.parent.name, "meta": meta, "curve": curve})
    if not tests:
        raise SystemExit(f"no biaxial test under {folder}")
    return tests


def end_row(curve: pd.DataFrame, hold: float, drop: float = 0.0) -> int:
    """Index of the last row a test with this hold and drop records (the last row when it never
    ends early)."""
    for k in range(2, len(curve)):
        if biaxial.peak_passed(curve.iloc[: k + 1], hold, drop):
            return k
    return len(curve) - 1


def loading_fraction(strain_end: float, strain_max: float) -> float:
    return math.log(1.0 - strain_end) / math.log(1.0 - strain_max)


def scene_mu_s(table, phis) -> list[float]:
    """mu_s of each declared phi by the table (nan where the table does not reach it)."""
    out = []
    for phi in phis:
        try:
            out.append(round(cal.mu_for_phi(table, phi), 4))
        except ValueError:
            out.append(float("nan"))
    return out


def scene_phis(config: dict) -> list[float]:
    return sorted({scene["phi"] for scene in config["dem"]["scenes"].values() if "phi" in scene})


def design(tests, full_records, samples, hold, pressures, drop=0.0):
    """Records and particle-steps of the calibration with this hold, drop and these pressures."""
    records, cost, changed, worst, ends = [], 0.0, 0, 0.0, []
    for test, full in zip(tests, full_records):
        meta, curve = test["meta"], test["curve"]
        if float(meta["spec"]["confining_kPa"]) not in pressures:
            continue
        k = end_row(curve, hold, drop) if hold > 0 else len(curve) - 1
        short = curve.iloc[: k + 1]
        ended = k < len(curve) - 1
        loading = {**meta["phases"]["loading"], "ended_after_peak": ended}
        record = cal.record_of_test({**meta, "phases": {**meta["phases"], "loading": loading}}, curve=short)
        records.append(record)
        delta = math.degrees(math.asin(record["peak_q_kPa"] / record["peak_p_kPa"])) - math.degrees(
            math.asin(full["peak_q_kPa"] / full["peak_p_kPa"])
        )
        changed += abs(delta) > 1e-12
        worst = min(worst, delta)
        strain_end = float(short["axial_strain"].iloc[-1])
        ends.append(strain_end)
        saved = meta["steps"]["loading"] * (1.0 - loading_fraction(strain_end, meta["spec"]["axial_strain_max"]))
        cost += run_particle_steps(meta) - meta["n_particles"] * saved
    cost += sum(sample_particle_steps(s) for s in samples if float(s["confining_kPa"]) in pressures)
    return records, cost, {"changed": changed, "worst": worst, "ends": ends}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--results", type=Path, default=REPO / "results")
    parser.add_argument("--fidelity", default="default")
    parser.add_argument("--hold", type=float, nargs="+", default=[0.0, 0.005, 0.01, 0.015])
    parser.add_argument("--drop", type=float, nargs="+", default=[0.0, 0.1], help="peak_drop values with each hold")
    parser.add_argument(
        "--pressures",
        nargs="+",
        default=None,
        help="comma-separated pressure sets, kPa (default: all, and all but the lowest)",
    )
    args = parser.parse_args()
    config = yaml.safe_load((REPO / "config" / "config.yaml").read_text())
    tests = read_tests(args.results / "calibration" / "biaxial" / args.fidelity)
    samples = [
        json.loads(path.read_text())
        for path in sorted((args.results / "calibration" / "samples" / args.fidelity).glob("*/sample.json"))
    ]
    full_records = [cal.record_of_test(t["meta"], curve=t["curve"]) for t in tests]
    full_table = cal.phi_of_mu_table(full_records)
    every_pressure = sorted({r["confining_kPa"] for r in full_records})
    pressure_sets = (
        [[float(v) for v in text.split(",")] for text in args.pressures]
        if args.pressures
        else [every_pressure, every_pressure[1:]]
    )
    phis = scene_phis(config)
    peak_strains = [record["peak_axial_strain"] for record in full_records]
    _, full_cost, _ = design(tests, full_records, samples, 0.0, every_pressure)
    print(
        f"{len(tests)} full-length tests ({args.fidelity}) at {every_pressure} kPa, peaks at axial strain "
        f"{min(peak_strains):.4f}-{max(peak_strains):.4f}; calibration {full_cost:.3e} particle-steps"
    )
    print(
        f"full design: peak phi {np.round(full_table['phi_peak_deg'].to_numpy(), 2).tolist()} deg, "
        f"standard error {np.round(full_table['phi_peak_se_deg'].to_numpy(), 2).tolist()}"
    )
    print(f"mu_s of the scenes' phi {phis}: {scene_mu_s(full_table, phis)}")
    for pressures in pressure_sets:
        for hold, drop in [(h, d) for h in args.hold for d in (args.drop if h > 0 else [0.0])]:
            records, cost, info = design(tests, full_records, samples, hold, pressures, drop)
            table = cal.phi_of_mu_table(records)
            delta_phi = table["phi_peak_deg"].to_numpy() - full_table["phi_peak_deg"].to_numpy()
            in_se = np.abs(delta_phi) / full_table["phi_peak_se_deg"].to_numpy()
            se_ratio = np.nanmedian(table["phi_peak_se_deg"].to_numpy() / full_table["phi_peak_se_deg"].to_numpy())
            ends = info["ends"]
            print(
                f"pressures {[f'{p:g}' for p in pressures]} hold {hold:g} drop {drop:g}: tests end at axial strain "
                f"{min(ends):.4f}-{max(ends):.4f} (median {np.median(ends):.4f}); peak changed in "
                f"{info['changed']} of {len(records)} tests (largest drop {info['worst']:.3f} deg); table peak phi "
                f"moves by at most {np.max(np.abs(delta_phi)):.3f} deg ({np.max(in_se):.2f} standard errors), its "
                f"standard error x {se_ratio:.2f} (median); mu_s {scene_mu_s(table, phis)}; "
                f"{cost:.3e} particle-steps, {cost / full_cost:.2f} x the full design"
            )


if __name__ == "__main__":
    main()

"""Benchmark (prints, not a test): what ending each biaxial test after its peak (the biaxial key
peak_hold_strain) would change and save, measured on a calibration whose tests ran to
axial_strain_max.

    .venv/bin/python tests/benchmarks/bench_peak_hold.py [--results results] [--fidelity default]
        [--hold 0.005 0.01 0.015 0.02]

A test that ends after its peak records the rows of the full test up to there, byte for byte
(tests/dem/test_biaxial_yade.py), so its outcome can be read off the full curve: for each hold,
the row where peak_passed first holds, the peak of the curve up to it against the full curve's
(per test, and in the phi(mu_s) table against its standard error), the mu_s that the table gives
the declared friction angles of the scenes, and the loading steps and particle-steps saved (the
steps to a row follow from the constant true strain rate, -ln(1 - e)).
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

REPO = Path(__file__).resolve().parents[2]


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


def end_row(curve: pd.DataFrame, hold: float) -> int:
    """Index of the last row a test with this hold records (the last row when it never ends early)."""
    for k in range(2, len(curve)):
        if biaxial.peak_passed(curve.iloc[: k + 1], hold):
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


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--results", type=Path, default=REPO / "results")
    parser.add_argument("--fidelity", default="default")
    parser.add_argument("--hold", type=float, nargs="+", default=[0.005, 0.01, 0.015, 0.02])
    args = parser.parse_args()
    config = yaml.safe_load((REPO / "config" / "config.yaml").read_text())
    tests = read_tests(args.results / "calibration" / "biaxial" / args.fidelity)
    samples = [
        json.loads(path.read_text())
        for path in sorted((args.results / "calibration" / "samples" / args.fidelity).glob("*/sample.json"))
    ]
    full_records = [cal.record_of_test(t["meta"], curve=t["curve"]) for t in tests]
    full_table = cal.phi_of_mu_table(full_records)
    phis = scene_phis(config)
    peak_strains = [record["peak_axial_strain"] for record in full_records]
    sample_cost = sum(sample_particle_steps(s) for s in samples)
    test_cost = sum(run_particle_steps(t["meta"]) for t in tests)
    print(
        f"{len(tests)} full-length tests ({args.fidelity}), peaks at axial strain "
        f"{min(peak_strains):.4f}-{max(peak_strains):.4f}; "
        f"calibration {sample_cost + test_cost:.3e} particle-steps (samples {sample_cost:.3e}, tests {test_cost:.3e})"
    )
    print(f"mu_s of the scenes' phi {phis} (full tests): {scene_mu_s(full_table, phis)}")
    for hold in args.hold:
        records, saved, changed, worst, ends = [], 0.0, 0, 0.0, []
        for test, full in zip(tests, full_records):
            meta, curve = test["meta"], test["curve"]
            k = end_row(curve, hold)
            short = curve.iloc[: k + 1]
            ended = k < len(curve) - 1
            record = cal.record_of_test(
                {
                    **meta,
                    "phases": {**meta["phases"], "loading": {**meta["phases"]["loading"], "ended_after_peak": ended}},
                },
                curve=short,
            )
            records.append(record)
            delta = math.degrees(math.asin(record["peak_q_kPa"] / record["peak_p_kPa"])) - math.degrees(
                math.asin(full["peak_q_kPa"] / full["peak_p_kPa"])
            )
            changed += abs(delta) > 1e-12
            worst = min(worst, delta)
            strain_end = float(short["axial_strain"].iloc[-1])
            ends.append(strain_end)
            fraction = loading_fraction(strain_end, meta["spec"]["axial_strain_max"])
            saved += meta["n_particles"] * meta["steps"]["loading"] * (1.0 - fraction)
        table = cal.phi_of_mu_table(records)
        delta_phi = table["phi_peak_deg"].to_numpy() - full_table["phi_peak_deg"].to_numpy()
        in_se = np.abs(delta_phi) / full_table["phi_peak_se_deg"].to_numpy()
        mus = scene_mu_s(table, phis)
        print(
            f"hold {hold:g}: tests end at axial strain {min(ends):.4f}-{max(ends):.4f} (median {np.median(ends):.4f}); "
            f"peak changed in {changed} of {len(tests)} tests (largest drop {worst:.3f} deg); "
            f"table peak phi moves by at most {np.max(np.abs(delta_phi)):.3f} deg "
            f"({np.max(in_se):.2f} standard errors); "
            f"mu_s {mus}; saves {saved:.3e} particle-steps = {saved / test_cost:.1%} of the tests, "
            f"{saved / (sample_cost + test_cost):.1%} of the calibration"
        )


if __name__ == "__main__":
    main()

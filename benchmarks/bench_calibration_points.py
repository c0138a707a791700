"""Benchmark (prints, not a test): what dropping grain-friction points from a built calibration
would change and save: the scenes' mu_s, their friction angle by the full table at that mu_s (in
degrees and in the table's standard errors there) and the calibration's particle-steps.

    .venv/bin/python benchmarks/bench_calibration_points.py [--results results]
        [--fidelity default] [--without 0 0,0.1 ...]

Each --without is a comma-separated set of mu_s left out (default: the smallest, then the
largest). The tests kept are read as built, so any calibration will do (tests that ended after
their peak included); the compressed samples are shared by every mu_s and cost the same.
"""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

import yaml
from bench_calibration_economy import scene_mu_s, scene_phis

from narrowbackfill.runs import calibration as cal
from narrowbackfill.runs.dem_cost import run_particle_steps, sample_particle_steps

REPO = Path(__file__).resolve().parents[1]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--results", type=Path, default=REPO / "results")
    parser.add_argument("--fidelity", default="default")
    parser.add_argument("--without", nargs="+", help="comma-separated mu_s sets to leave out")
    args = parser.parse_args()
    config = yaml.safe_load((REPO / "config" / "config.yaml").read_text())
    tests = []
    for meta_path in sorted((args.results / "calibration" / "biaxial" / args.fidelity).glob("*/meta.json")):
        meta = json.loads(meta_path.read_text())
        record = cal.record_of_test(meta, curve=None)
        tests.append({"record": record, "cost": run_particle_steps(meta), "mu_s": float(meta["spec"]["mu_s"])})
    if not tests:
        raise SystemExit(f"no biaxial test under {args.results}/calibration/biaxial/{args.fidelity}")
    samples = sorted((args.results / "calibration" / "samples" / args.fidelity).glob("*/sample.json"))
    sample_cost = sum(sample_particle_steps(json.loads(path.read_text())) for path in samples)
    grid = sorted({test["mu_s"] for test in tests})
    leave_out = (
        [{float(v) for v in text.split(",")} for text in args.without] if args.without else [{grid[0]}, {grid[-1]}]
    )
    full_table = cal.phi_of_mu_table([test["record"] for test in tests])
    full_cost = sample_cost + sum(test["cost"] for test in tests)
    phis = scene_phis(config)
    full_mu = scene_mu_s(full_table, phis)
    print(f"{len(tests)} tests at mu_s {grid}, {len(samples)} compressed samples: {full_cost:.3e} particle-steps")
    print(f"full grid: mu_s of the scenes' phi {phis}: {full_mu}")
    for dropped in leave_out:
        kept = [test for test in tests if test["mu_s"] not in dropped]
        table = cal.phi_of_mu_table([test["record"] for test in kept])
        mu = scene_mu_s(table, phis)
        cells = []
        for phi, m in zip(phis, mu):
            if math.isnan(m):  # the smaller grid does not reach this phi
                cells.append(f"{phi:g} deg: out of reach")
                continue
            moved = cal.phi_for_mu(full_table, m) - phi
            se = cal.phi_se_for_mu(full_table, m)
            cells.append(f"{phi:g} deg: mu_s {m:.4f}, {moved:+.2f} deg ({abs(moved) / se:.2f} se)")
        cost = sample_cost + sum(test["cost"] for test in kept)
        print(
            f"without mu_s {sorted(dropped)}: {len(kept)} tests, {cost:.3e} particle-steps, {cost / full_cost:.2f} x; "
            f"reach {cal.phi_for_mu(table, min(t['mu_s'] for t in kept)):.1f}-"
            f"{cal.phi_for_mu(table, max(t['mu_s'] for t in kept)):.1f} deg; " + "; ".join(cells)
        )


if __name__ == "__main__":
    main()

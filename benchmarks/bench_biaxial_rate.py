"""Benchmark (prints, not a test): the calibration's friction angle against the strain rate and
the confining pressure, over seeds, with what the lateral servo held.

    .venv/bin/python benchmarks/bench_biaxial_rate.py [--fidelity default]
        [--mu-s 0.3 1.0] [--inertial-number 2.5e-4 1.25e-4 6.25e-5 3.125e-5]
        [--pressure 20] [--seeds 1 2 3] [--set KEY=VALUE ...] [--jobs 2] [--out DIR]

Every test is the workflow's own (the spec of narrowbackfill.plan.scenes.biaxial_spec at the
fidelity of config/config.yaml) but for the inertial number, the pressure and the --set
overrides (JSON values, e.g. --set lateral_servo_update_steps=5 lateral_servo_damping=0.25
for the servo before issue 14). One compressed sample per pressure and seed is built in
DIR/samples, the tests in DIR/tests (both reused by a later run with the same DIR and spec); DIR/runs.csv
has one row per test. Printed: per mu_s, pressure and I the peak phi of each seed, their mean
and standard error, the residual phi, the largest deviation of sigma_3 from the confining
stress, and the loading steps; then, per mu_s and pressure, the fastest rate whose seed-mean
peak lies within --converged-deg (0.5) of the slowest rate's, and, with several pressures, phi
against the pressure. Runs --jobs tests at a time (one core each), the slowest first.
"""

from __future__ import annotations

import argparse
import json
import math
import statistics
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import yaml

from narrowbackfill.dem import biaxial
from narrowbackfill.plan import contracts, scenes
from narrowbackfill.plan.dem_jobs import yade_environment

REPO = Path(__file__).resolve().parents[1]
ENGINE = REPO / "workflow" / "yade" / "biaxial.py"


def run_engine(arguments: list[str], log_path: Path, yade_python: str) -> int:
    with open(log_path, "w") as log:
        return subprocess.run(
            [yade_python, str(ENGINE), *arguments],
            stdout=log,
            stderr=subprocess.STDOUT,
            cwd=REPO,
            env=yade_environment(),
        ).returncode


def ensure_sample(spec: dict, folder: Path, yade_python: str) -> Path:
    """A compressed sample of this spec in folder (built unless one with the same spec is there)."""
    sample_json = folder / "sample.json"
    if sample_json.exists() and json.loads(sample_json.read_text())["spec"] == biaxial.validate_biaxial_sample(spec):
        return folder
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "spec.json").write_text(json.dumps(spec, indent=2, sort_keys=True))
    if run_engine(
        ["--spec", str(folder / "spec.json"), "--out", str(folder), "--compress-only"], folder / "log.txt", yade_python
    ):
        raise SystemExit(f"compression failed, see {folder / 'log.txt'}")
    return folder


def run_test(spec: dict, sample: Path, out: Path, yade_python: str) -> dict:
    """Run one test, or read it back when out holds a finished test of the same spec and sample."""
    meta_path = out / "meta.json"
    sample_hash = json.loads((sample / "sample.json").read_text())["spec_hash"]
    if (
        meta_path.exists()
        and json.loads(meta_path.read_text())["spec"] == biaxial.validate_biaxial(spec)
        and json.loads(meta_path.read_text())["sample"]["spec_hash"] == sample_hash
    ):
        meta = json.loads(meta_path.read_text())
        wall = meta["timing"]["total_wall_clock_s_this_run"]
    else:
        out.mkdir(parents=True, exist_ok=True)
        (out / "spec.json").write_text(json.dumps(spec, indent=2, sort_keys=True))
        start = time.perf_counter()
        code = run_engine(
            ["--spec", str(out / "spec.json"), "--sample", str(sample), "--out", str(out)], out / "log.txt", yade_python
        )
        wall = time.perf_counter() - start
        if code:
            last = (out / "log.txt").read_text().strip().splitlines()[-1:]
            return {"failed": f"exit {code}: {' '.join(last)}", "wall_s": wall}
        meta = json.loads(meta_path.read_text())
    held = meta["sigma_3_held"]
    return {
        "peak_phi_deg": meta["peak"]["phi_deg"],
        "raw_peak_phi_deg": meta["peak"]["raw_phi_deg"],
        "peak_strain": meta["peak"]["axial_strain"],
        "residual_phi_deg": meta["residual"]["phi_deg"],
        "sigma_3_mean_rel": held["mean_rel_deviation"],
        "sigma_3_max_rel": held["max_abs_rel_deviation"],
        "at_rate_cap": held["fraction_at_rate_cap"],
        "loading_steps": meta["steps"]["loading"],
        "dt_s": meta["dt_s"],
        "wall_s": wall,
    }


def mean_se(values):
    if not values:
        return float("nan"), float("nan")
    mean = statistics.fmean(values)
    se = statistics.stdev(values) / math.sqrt(len(values)) if len(values) > 1 else float("nan")
    return mean, se


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--fidelity", default="default")
    parser.add_argument("--mu-s", type=float, nargs="+", default=[0.3, 1.0])
    parser.add_argument("--inertial-number", type=float, nargs="+", default=[2.5e-4, 1.25e-4, 6.25e-5, 3.125e-5])
    parser.add_argument("--pressure", type=float, nargs="+", default=[20.0], help="confining pressures, kPa")
    parser.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3])
    parser.add_argument("--set", nargs="*", default=[], metavar="KEY=VALUE", help="test spec overrides (JSON values)")
    parser.add_argument("--converged-deg", type=float, default=0.5)
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--out", type=Path, help="output directory (default: a temporary one)")
    parser.add_argument("--yade-python", default="/usr/bin/python3")
    args = parser.parse_args()
    config = yaml.safe_load((REPO / "config" / "config.yaml").read_text())
    dem = config["dem"]
    fidelity = dem["fidelities"][args.fidelity]
    overrides = {key: json.loads(value) for key, value in (item.split("=", 1) for item in args.set)}
    out = args.out or Path(tempfile.mkdtemp(prefix="bench_biaxial_rate_"))

    samples = {}
    sample_jobs = [(p, seed) for p in args.pressure for seed in args.seeds]

    def sample_of(key):
        p, seed = key
        spec = scenes.biaxial_sample_spec(dem, fidelity, p, seed)
        return key, ensure_sample(spec, out / "samples" / contracts.biaxial_sample_name(p, seed), args.yade_python)

    with ThreadPoolExecutor(max_workers=args.jobs) as pool:
        samples = dict(pool.map(sample_of, sample_jobs))

    cases = [
        (mu, p, inertial, seed)
        for mu in args.mu_s
        for p in args.pressure
        for inertial in args.inertial_number
        for seed in args.seeds
    ]
    cases.sort(key=lambda case: case[2] / math.sqrt(case[1]))  # the most steps first

    def one(case):
        mu, p, inertial, seed = case
        spec = {**scenes.biaxial_spec(dem, fidelity, mu, p, seed), "inertial_number": inertial, **overrides}
        name = f"{contracts.biaxial_name(mu, p, seed)}_I{inertial:g}"
        row = run_test(spec, samples[(p, seed)], out / "tests" / name, args.yade_python)
        print(
            f"  done {name}: {row.get('peak_phi_deg', row.get('failed'))} ({row['wall_s']:.0f} s)",
            file=sys.stderr,
            flush=True,
        )
        return case, row

    started = time.perf_counter()
    with ThreadPoolExecutor(max_workers=args.jobs) as pool:
        results = dict(pool.map(one, cases))
    columns = [
        "mu_s",
        "pressure_kPa",
        "inertial_number",
        "seed",
        "peak_phi_deg",
        "raw_peak_phi_deg",
        "peak_strain",
        "residual_phi_deg",
        "sigma_3_mean_rel",
        "sigma_3_max_rel",
        "at_rate_cap",
        "loading_steps",
        "dt_s",
        "wall_s",
        "failed",
    ]
    lines = [",".join(columns)]
    for (mu, p, inertial, seed), row in sorted(results.items()):
        values = {"mu_s": mu, "pressure_kPa": p, "inertial_number": inertial, "seed": seed, **row}
        lines.append(",".join(str(values.get(column, "")) for column in columns))
    (out / "runs.csv").write_text("\n".join(lines) + "\n")

    print(
        f"fidelity {args.fidelity}, overrides {overrides or 'none'}; {len(cases)} tests in "
        f"{time.perf_counter() - started:.0f} s on {args.jobs} jobs; outputs in {out}"
    )
    print(
        f"{'mu_s':>5} {'p kPa':>6} {'I':>9} {'peak phi per seed':>24} {'mean':>6} {'se':>5} {'residual':>8} "
        f"{'s3 max dev':>10} {'steps':>8}"
    )
    means = {}
    for mu in args.mu_s:
        for p in args.pressure:
            for inertial in sorted(args.inertial_number, reverse=True):
                rows = [results[(mu, p, inertial, seed)] for seed in args.seeds]
                good = [row for row in rows if "failed" not in row]
                peaks = [row["peak_phi_deg"] for row in good]
                mean, se = mean_se(peaks)
                means[(mu, p, inertial)] = (mean, se)
                residual, _ = mean_se([row["residual_phi_deg"] for row in good])
                worst = max((row["sigma_3_max_rel"] for row in good), default=float("nan"))
                steps = statistics.fmean([row["loading_steps"] for row in good]) if good else float("nan")
                per_seed = " ".join(f"{row['peak_phi_deg']:.2f}" if "failed" not in row else "fail" for row in rows)
                print(
                    f"{mu:5.2f} {p:6g} {inertial:9.3g} {per_seed:>24} {mean:6.2f} {se:5.2f} {residual:8.2f} "
                    f"{worst:10.2%} {steps:8.0f}"
                )
                for row in rows:
                    if "failed" in row:
                        print(f"      failed: {row['failed']}")
    slowest = min(args.inertial_number)
    if len(args.inertial_number) > 1:
        print(
            f"\nconvergence: the fastest I whose seed-mean peak is within {args.converged_deg:g} deg of I = {slowest:g}"
        )
        for mu in args.mu_s:
            for p in args.pressure:
                reference = means[(mu, p, slowest)][0]
                within = [
                    inertial
                    for inertial in args.inertial_number
                    if abs(means[(mu, p, inertial)][0] - reference) <= args.converged_deg
                ]
                print(
                    f"  mu_s {mu:g}, {p:g} kPa: I = {max(within):g} (peak {means[(mu, p, max(within))][0]:.2f} against "
                    f"{reference:.2f} deg)"
                )
    if len(args.pressure) > 1:
        print("\npeak phi (seed mean +- se) against the confining pressure")
        for mu in args.mu_s:
            for inertial in sorted(args.inertial_number, reverse=True):
                cells = "  ".join(
                    f"{p:g} kPa {means[(mu, p, inertial)][0]:.2f}+-{means[(mu, p, inertial)][1]:.2f}"
                    for p in args.pressure
                )
                print(f"  mu_s {mu:g}, I {inertial:g}: {cells}")


if __name__ == "__main__":
    main()

"""Benchmark (prints, not a test): the calibration's peak friction angle against the strain rate.

    .venv/bin/python tests/benchmarks/bench_biaxial_rate.py [--sample DIR] [--mu-s 0.3 1.0]
        [--inertial-number 2.5e-4 1.25e-4 6.25e-5 3.125e-5] [--jobs 2] [--out DIR]

Runs workflow/yade/biaxial.py from one compressed sample of the workflow (default: the default
build's 20 kPa sample, results/calibration/samples/default/p20_seed1) at every mu_s and
inertial number, the rest of the test spec as the workflow's own test of that sample and
mu_s (its spec.json next to it in results/calibration/biaxial/), and prints peak and
residual phi, the strain at the peak, steps and wall-clock per test. The question it answers:
at which inertial number does the peak stop moving (issue 7; workflow/yade/BIAXIAL.md). The
tests run --jobs at a time (one core each); outputs stay in --out (default: a temporary
directory) for a look at the curves.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

from narrowbackfill.dem_jobs import yade_environment
from narrowbackfill.scenes import biaxial_name

REPO = Path(__file__).resolve().parents[2]


def workflow_spec(sample: Path, mu_s: float) -> dict:
    """The spec of the workflow's own test of this sample at mu_s (its pressure and seed)."""
    sample_spec = json.loads((sample / "spec.json").read_text())
    fidelity = sample.parent.name
    name = biaxial_name(mu_s, sample_spec["confining_kPa"], sample_spec["seed"])
    path = REPO / "results" / "calibration" / "biaxial" / fidelity / name / "spec.json"
    if not path.exists():
        raise SystemExit(f"no workflow test {path} to take the spec from: build the calibration first "
                         f"(make report) or pick a mu_s of calibration.mu_s")
    return json.loads(path.read_text())


def run_test(spec: dict, sample: Path, out: Path, yade_python: str) -> dict:
    out.mkdir(parents=True, exist_ok=True)
    spec_path = out / "spec.json"
    spec_path.write_text(json.dumps(spec, indent=2, sort_keys=True))
    start = time.perf_counter()
    with open(out / "log.txt", "w") as log:
        result = subprocess.run([yade_python, str(REPO / "workflow" / "yade" / "biaxial.py"), "--spec", str(spec_path),
                                 "--sample", str(sample), "--out", str(out)], stdout=log, stderr=subprocess.STDOUT,
                                cwd=REPO, env=yade_environment())
    wall = time.perf_counter() - start
    if result.returncode != 0:
        return {"failed": f"exit {result.returncode}, see {out / 'log.txt'}", "wall_s": wall}
    meta = json.loads((out / "meta.json").read_text())
    return {"peak_phi_deg": meta["peak"]["phi_deg"], "peak_strain": meta["peak"]["axial_strain"],
            "residual_phi_deg": meta["residual"]["phi_deg"], "steps": meta["steps"], "wall_s": wall}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sample", type=Path, default=REPO / "results/calibration/samples/default/p20_seed1")
    parser.add_argument("--mu-s", type=float, nargs="+", default=[0.3, 1.0])
    parser.add_argument("--inertial-number", type=float, nargs="+", default=[2.5e-4, 1.25e-4, 6.25e-5, 3.125e-5])
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--out", type=Path, help="output directory (default: a temporary one)")
    parser.add_argument("--yade-python", default="/usr/bin/python3")
    args = parser.parse_args()
    if not (args.sample / "sample.json").exists():
        raise SystemExit(f"{args.sample}: no compressed sample (sample.json); build the calibration first")
    out = args.out or Path(tempfile.mkdtemp(prefix="bench_biaxial_rate_"))
    cases = [(mu_s, inertial) for mu_s in args.mu_s for inertial in args.inertial_number]
    # The slowest tests first, so that the two cores finish together.
    cases.sort(key=lambda case: case[1])

    def one(case):
        mu_s, inertial = case
        spec = dict(workflow_spec(args.sample, mu_s), inertial_number=inertial)
        spec.pop("strain_rate_1_s", None)
        row = run_test(spec, args.sample, out / f"mu{mu_s:g}_I{inertial:g}", args.yade_python)
        print(f"  done mu_s {mu_s:g}, I {inertial:g}: {row.get('peak_phi_deg', row.get('failed'))} "
              f"({row['wall_s']:.0f} s)", file=sys.stderr, flush=True)
        return case, row

    with ThreadPoolExecutor(max_workers=args.jobs) as pool:
        results = dict(pool.map(one, cases))
    print(f"sample {args.sample} ({json.loads((args.sample / 'spec.json').read_text())['confining_kPa']:g} kPa); "
          f"outputs in {out}")
    print(f"{'mu_s':>5} {'I':>9} {'peak phi':>9} {'at strain':>9} {'residual':>9} {'steps':>9} {'wall s':>7}")
    for mu_s in args.mu_s:
        for inertial in sorted(args.inertial_number, reverse=True):
            row = results[(mu_s, inertial)]
            if "failed" in row:
                print(f"{mu_s:5.2f} {inertial:9.3g} {row['failed']}")
                continue
            steps = row["steps"]["this_job"]  # the loading (and friction) steps: the compression is the sample's
            print(f"{mu_s:5.2f} {inertial:9.3g} {row['peak_phi_deg']:9.2f} {row['peak_strain']:9.4f} "
                  f"{row['residual_phi_deg']:9.2f} {steps!s:>9} {row['wall_s']:7.0f}")


if __name__ == "__main__":
    main()

"""Benchmark (prints, not a test): what the DEM runs' sync points cost.

    /usr/bin/python3 benchmarks/bench_sync_points.py [--deposit DIR] [--every PS]
        [--displacement M] [--speed M_S]

Runs workflow/yade/translate.py twice on one deposit (default: a fresh smoke deposit in a
temporary directory) on the same host, back to back: with a sync point every --every
particle-steps (default: about ten in the run) and with none (an interval of 1e13). Prints each
run's particle-steps per second, the sync points passed, their mean cost in seconds (the save,
the fsync, the reload and two state digests, timed inside the run) and what that cost is as a
share of the YADE time at the workflow's interval (narrowbackfill.plan.scenes
.SYNC_EVERY_PARTICLE_STEPS) and this host's rate.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
YADE_DIR = REPO / "workflow" / "yade"
sys.path.insert(0, str(REPO / "src"))

from narrowbackfill.plan.scenes import SYNC_EVERY_PARTICLE_STEPS  # noqa: E402


def run_translate(deposit: Path, out: Path, spec: dict) -> dict:
    spec_path = out.with_suffix(".json")
    spec_path.write_text(json.dumps(spec))
    subprocess.run(
        [
            sys.executable,
            str(YADE_DIR / "translate.py"),
            "--spec",
            str(spec_path),
            "--deposit",
            str(deposit),
            "--out",
            str(out),
        ],
        check=True,
        capture_output=True,
    )
    return json.loads((out / "meta.json").read_text())


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--deposit", help="deposit directory (default: fresh smoke deposit)")
    parser.add_argument("--every", type=float, help="particle-steps between sync points (default: ~10 in the run)")
    parser.add_argument("--displacement", type=float, default=0.004, help="wall displacement, m")
    parser.add_argument("--speed", type=float, default=0.001, help="wall speed, m/s")
    args = parser.parse_args()
    work = Path(tempfile.mkdtemp(prefix="bench_sync_"))
    deposit = Path(args.deposit) if args.deposit else work / "deposit"
    if not args.deposit:
        subprocess.run(
            [
                sys.executable,
                str(YADE_DIR / "deposit.py"),
                "--spec",
                str(YADE_DIR / "smoke_deposit.json"),
                "--out",
                str(deposit),
            ],
            check=True,
            capture_output=True,
        )
    spec = json.loads((YADE_DIR / "smoke_translate.json").read_text())
    spec.update(wall_speed_m_s=args.speed, displacement_m=args.displacement, history_every_m=args.displacement / 20)
    without = run_translate(deposit, work / "without", {**spec, "sync_every_particle_steps": 1e13})
    n = without["n_particles"]
    every = args.every or n * without["steps"]["total"] / 10
    synced = run_translate(deposit, work / "synced", {**spec, "sync_every_particle_steps": every})
    print(f"deposit {deposit}: {n} discs; host YADE, one process, runs back to back")
    print(f"{'run':<28}{'steps':>8}{'particle-steps/s':>18}{'sync points':>13}{'s per sync':>12}")
    for label, meta in (("no sync point", without), (f"sync every {every:.3g} ps", synced)):
        timing = meta["timing"]
        rate = n * meta["steps"]["total"] / timing["wall_clock_s"]
        syncs = timing["sync_points_this_run"]
        per_sync = timing["sync_wall_clock_s_this_run"] / syncs if syncs else float("nan")
        print(f"{label:<28}{meta['steps']['total']:>8}{rate:>18.3e}{syncs:>13}{per_sync:>12.3f}")
    timing = synced["timing"]
    syncs = max(timing["sync_points_this_run"], 1)
    per_sync = timing["sync_wall_clock_s_this_run"] / syncs
    rate = n * without["steps"]["total"] / without["timing"]["wall_clock_s"]
    # the whole cost of a sync point, the collider's re-sort after the reload included: the synced
    # run's extra time over what its steps take at the unsynced run's rate
    extra = (timing["wall_clock_s"] - n * synced["steps"]["total"] / rate) / syncs
    between = SYNC_EVERY_PARTICLE_STEPS / rate
    print(
        f"at the workflow's interval, {SYNC_EVERY_PARTICLE_STEPS:.3g} particle-steps ({between:.0f} s of YADE at "
        f"{rate:.3g}/s), a sync point costs {100 * per_sync / between:.2f} % of the YADE time timed inside the "
        f"run, {100 * extra / between:.2f} % from the two runs' rates ({extra:.3f} s per sync point)"
    )


if __name__ == "__main__":
    main()

"""Benchmark (prints, not a test): cost of the translate stage's recording and checks.

    /usr/bin/python3 benchmarks/bench_dem.py [--deposit DIR] [--speed M_S]
        [--displacement M] [--history-every M] [--repeat N] [--json PATH]

Runs workflow/yade/translate.py on a deposit (default: a fresh smoke deposit in a temporary
directory), reads the particle-steps per second of its moving phase from meta.json, then
loads the same deposit, sets the same friction, frozen time step and wall speed, and times
the same number of steps as a bare YADE loop: once with O.run(n, True) (no Python in the
loop) and once with O.step() in a Python loop (what the scripts use). Goal: recording
costs < 10 %. --repeat N runs each of the three N times and keeps the fastest (the machine is
shared: the best of a few runs is the least disturbed). The bare O.run rate is "the host's
rate" that docs/performance.md and the report scale by; --json PATH writes the three rates and
what they were measured on (the workflow's host_rate rule records it before and after the DEM).
"""

from __future__ import annotations

import argparse
import datetime
import json
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
YADE_DIR = REPO / "workflow" / "yade"
sys.path.insert(0, str(YADE_DIR))

import _scene  # noqa: E402  (pins one OpenMP thread, puts src/ on sys.path)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--deposit", help="deposit directory (default: fresh smoke deposit)")
    parser.add_argument("--speed", type=float, default=0.002, help="wall speed, m/s")
    parser.add_argument("--displacement", type=float, default=0.004, help="m")
    parser.add_argument("--history-every", type=float, default=1e-4, help="m")
    parser.add_argument("--repeat", type=int, default=1, help="runs of each loop; the fastest is kept")
    parser.add_argument("--json", help="also write the rates to this JSON file")
    args = parser.parse_args()
    work = Path(tempfile.mkdtemp(prefix="bench_dem_"))
    try:
        measure(args, work)
    finally:
        shutil.rmtree(work, ignore_errors=True)


def measure(args, work: Path) -> None:
    started_utc = datetime.datetime.now(datetime.UTC)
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
    spec.update(
        wall_speed_m_s=args.speed,
        displacement_m=args.displacement,
        history_every_m=args.history_every,
        sync_every_particle_steps=1e13,
        max_steps=10**9,
    )
    spec_path = work / "translate.json"
    spec_path.write_text(json.dumps(spec))
    recorded = 0.0
    for index in range(args.repeat):
        run = work / f"translate{index}"
        subprocess.run(
            [
                sys.executable,
                str(YADE_DIR / "translate.py"),
                "--spec",
                str(spec_path),
                "--deposit",
                str(deposit),
                "--out",
                str(run),
            ],
            check=True,
            capture_output=True,
        )
        meta = json.loads((run / "meta.json").read_text())
        recorded = max(recorded, meta["timing"]["phases"]["moving"]["particle_steps_per_s"])
    n_steps = meta["steps"]["moving"]

    yade, O, W = _scene.import_yade()
    results = {}
    for mode in [mode for mode in ("O.run", "O.step loop") for _ in range(args.repeat)]:
        O.load(str(deposit / "state.yade.gz"))
        pmat, wmat = _scene.material_ids()
        _scene.set_friction(pmat, wmat, spec["mu_s"], spec["mu_w"])
        _scene.engine(W.NewtonIntegrator).damping = spec["damping"]
        _scene.engine(W.GlobalStiffnessTimeStepper).dead = True
        O.dt = meta["dt_s"]
        O.bodies[_scene.RETAINING].state.vel = (-spec["wall_speed_m_s"], 0.0, 0.0)
        n = len(_scene.discs())
        start = time.perf_counter()
        if mode == "O.run":
            O.run(n_steps, True)
        else:
            _scene.run_steps(n_steps)
        seconds = time.perf_counter() - start
        results[mode] = max(results.get(mode, 0.0), n * n_steps / seconds)
    print(
        f"deposit {deposit}: {meta['n_particles']} discs, {n_steps} moving steps, "
        f"{meta['steps_per_history_row']} steps per history row"
    )
    print(f"{'loop':<32}{'particle-steps/s':>18}")
    print(f"{'bare O.run(n, True)':<32}{results['O.run']:>18.4g}")
    print(f"{'bare O.step() loop':<32}{results['O.step loop']:>18.4g}")
    print(f"{'translate.py moving (recorded)':<32}{recorded:>18.4g}")
    print(
        f"recording + checks cost: {100 * (1 - recorded / results['O.run']):.1f} % of the bare "
        f"O.run loop ({100 * (1 - results['O.step loop'] / results['O.run']):.1f} % of it "
        f"is the O.step loop)"
    )
    if args.json:
        record = {
            "particle_steps_per_s": results["O.run"],
            "o_step_loop_particle_steps_per_s": results["O.step loop"],
            "translate_moving_particle_steps_per_s": recorded,
            "discs": meta["n_particles"],
            "moving_steps": n_steps,
            "repeat": args.repeat,
            "started_utc": started_utc.strftime("%Y-%m-%d %H:%M:%S UTC"),
            "seconds": (datetime.datetime.now(datetime.UTC) - started_utc).total_seconds(),
        }
        Path(args.json).write_text(json.dumps(record, indent=1) + "\n")


if __name__ == "__main__":
    main()

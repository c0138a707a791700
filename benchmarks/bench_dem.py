"""Benchmark (prints, not a test): cost of the translate stage's recording and checks.

    /usr/bin/python3 benchmarks/bench_dem.py [--deposit DIR] [--speed M_S]
        [--displacement M] [--history-every M] [--repeat N] [--json PATH] [--wide COPIES]

Runs workflow/yade/translate.py on a deposit (default: a fresh smoke deposit in a temporary
directory), reads the particle-steps per second of its moving phase from meta.json, then
loads the same deposit, sets the same friction, frozen time step and wall speed, and times
the same number of steps as a bare YADE loop: once with O.run(n, True) (no Python in the
loop) and once with O.step() in a Python loop (what the scripts use). Goal: recording
costs < 10 %. --repeat N runs each of the three N times and keeps the fastest (the machine is
shared: the best of a few runs is the least disturbed). The bare O.run rate is "the host's
rate" that docs/performance.md and the report scale by; --json PATH writes the three rates and
what they were measured on (the workflow's host_rate rule records it before and after the DEM).

--wide COPIES also times the bare O.run loop on COPIES copies of the packing side by side (20:
5,240 discs, the default build's b = 8 m deposit), the discs created band by band in height and
in random order inside a band, as a layered deposit leaves them in memory. A few hundred discs fit
in the cache; thousands do not, and what that costs differs between hosts of one kind (a quarter
of the small packing's rate on one, two thirds on another: docs/performance.md, "A host's rate
and a wide fill's"). The default build's cost is in such packings; on the host of that record
the wide rate read 1.2-1.4 x a real b = 8 m deposit's, the small one 4-6 x.
"""

from __future__ import annotations

import argparse
import datetime
import json
import random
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
    parser.add_argument(
        "--wide", type=int, default=0, metavar="COPIES", help="also time COPIES copies side by side (20: 5,240 discs)"
    )
    parser.add_argument("--wide-steps", type=int, default=3000, help="steps of the wide packing's loop")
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
    wide = None
    if args.wide:
        wide = time_wide_packing(deposit, spec, meta["dt_s"], args.wide, args.wide_steps)
        print(
            f"{'wide: ' + str(wide['discs']) + ' discs, bare O.run':<32}{wide['particle_steps_per_s']:>18.4g}"
            f"   ({wide['particle_steps_per_s'] / results['O.run']:.2f} x the small packing's)"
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
        if wide:
            record.update(wide_particle_steps_per_s=wide["particle_steps_per_s"], wide_discs=wide["discs"])
        Path(args.json).write_text(json.dumps(record, indent=1) + "\n")


#: Height bands of the wide packing's memory order: the default deposit's layers.
WIDE_BANDS = 9


def time_wide_packing(deposit: Path, spec: dict, dt_s: float, copies: int, n_steps: int, seed: int = 1) -> dict:
    """The bare O.run rate (particle-steps/s) of `copies` copies of the deposit side by side
    between two walls, with the wall run's friction, damping, time step and wall speed: a packing
    of thousands of discs in a layered deposit's memory order (by height band, random inside a
    band), built in half a minute, not deposited for a quarter of an hour. The seams between
    copies are where each copy touched a wall, so no disc starts deep inside another."""
    yade, O, W = _scene.import_yade()
    O.load(str(deposit / "state.yade.gz"))
    pmat, wmat = _scene.material_ids()
    b_m = O.bodies[_scene.STABLE].state.pos[0] - O.bodies[_scene.RETAINING].state.pos[0]
    originals = [
        (tuple(body.state.pos), body.shape.radius, body.state.mass, body.state.inertia, body.dynamic)
        for body in _scene.discs()
    ]
    top_m = max(pos[1] + radius for pos, radius, *_ in originals)
    shuffle = random.Random(seed)
    copied = [
        (int(WIDE_BANDS * pos[1] / top_m), shuffle.random(), (pos[0] + copy * b_m, pos[1], 0.0), *rest)
        for copy in range(copies)
        for pos, *rest in originals
    ]
    O.interactions.clear()
    O.bodies.clear()
    _scene.add_walls(copies * b_m, wmat)
    _scene.set_friction(pmat, wmat, spec["mu_s"], spec["mu_w"])
    _scene.engine(W.NewtonIntegrator).damping = spec["damping"]
    _scene.engine(W.GlobalStiffnessTimeStepper).dead = True
    # One step after each disc, at a time step too short to move anything: the contact list then
    # grows disc by disc, scattered over the packing as a deposit's does while its layers land.
    # Created all at once, the collider's sweep would list the contacts in space order, a cache
    # friendliness no deposit has (1.3 x the rate, docs/performance.md).
    O.dt = 1e-12
    for _, _, pos, radius, mass, inertia, dynamic in sorted(copied):
        body = _scene.U.sphere(pos, radius, material=pmat)
        body.dynamic = dynamic  # the fixed cushion stays fixed; before blockedDOFs: setting it resets them
        body.state.mass, body.state.inertia = mass, inertia
        body.state.blockedDOFs = "zXY"
        O.bodies.append(body)
        O.step()
    O.dt = dt_s
    O.bodies[_scene.RETAINING].state.vel = (-spec["wall_speed_m_s"], 0.0, 0.0)
    O.run(100, True)  # the collider's first sort and the contacts' creation are not the rate
    n = len(_scene.discs())
    start = time.perf_counter()
    O.run(n_steps, True)
    return {"particle_steps_per_s": n * n_steps / (time.perf_counter() - start), "discs": n}


if __name__ == "__main__":
    main()

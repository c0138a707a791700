"""Benchmark (prints, not a test): the cost of a step against the order of contacts and bodies.

    /usr/bin/python3 benchmarks/bench_contact_order.py [--deposit DIR] [--width M]
        [--chunks N] [--chunk-steps N] [--repeat N]

Loads a deposit (default: a fresh deposit of the smoke geometry at --width, 6.4 m: about 2,300
discs, a few minutes), sets the friction as translate.py does, freezes the time step and moves
the retaining wall, then times --chunks chunks of --chunk-steps steps in each arrangement:

- as loaded: the saved state's contact list, in the order the deposition created its contacts;
- contacts re-detected: the contact list emptied, so that the collider finds every contact again
  in its sweep order (lossless in a frictionless state: a ViscElPhys contact without viscosity
  has no memory but its shear force, which friction 0 keeps at 0);
- bodies in strips: the discs re-created in strips of the given width across x, sorted by
  height in a strip, and their contacts re-detected.

The arrangements run alternately, --repeat times, and the fastest chunk of each kind is kept;
rates are CPU particle-steps per second of this process. Chunk k of an arrangement shows
whether the gain lasts while the wall run creates and erases contacts.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
YADE_DIR = REPO / "workflow" / "yade"
sys.path.insert(0, str(YADE_DIR))

import _scene  # noqa: E402  (pins one OpenMP thread, puts src/ on sys.path)


def fresh_deposit(width_m: float, work: Path) -> Path:
    spec = json.loads((YADE_DIR / "smoke_deposit.json").read_text())
    spec.update(b_m=width_m, mu_deposit=0.0, n_layers=max(3, int(round(width_m / 2.0))), layer_tolerance=1e-2)
    spec.update(sync_every_particle_steps=1e13, max_steps=10**8)
    spec_path, out = work / "deposit.json", work / "deposit"
    spec_path.write_text(json.dumps(spec))
    print(f"depositing b = {width_m} m (smoke geometry) in {out} ...", flush=True)
    subprocess.run(
        [sys.executable, str(YADE_DIR / "deposit.py"), "--spec", str(spec_path), "--out", str(out)],
        check=True,
        capture_output=True,
    )
    return out


def load(deposit: Path, sample: dict, arrangement: str, strip_m: float, wall_speed_m_s: float) -> None:
    O, W = _scene.O, _scene.W
    O.load(str(deposit / "state.yade.gz"))
    pmat, wmat = _scene.material_ids()
    if arrangement == "strips":
        _scene.rebuild_discs_in_strips(strip_m)
    elif arrangement == "re-detected":
        O.interactions.clear()
    _scene.set_friction(pmat, wmat, 0.5, 0.5)
    _scene.engine(W.GlobalStiffnessTimeStepper).dead = True
    O.dt = sample["dt_s"]
    O.bodies[_scene.RETAINING].state.vel = (-wall_speed_m_s, 0.0, 0.0)
    _scene.run_steps(50)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--deposit", help="deposit directory (default: a fresh one at --width)")
    parser.add_argument("--width", type=float, default=6.4, help="fill width b of the fresh deposit, m")
    parser.add_argument("--chunks", type=int, default=3)
    parser.add_argument("--chunk-steps", type=int, default=3000)
    parser.add_argument("--repeat", type=int, default=2)
    parser.add_argument("--strip", type=float, nargs="+", default=[4.0, 8.0, 16.0], help="strip widths, in r_max")
    parser.add_argument("--wall-speed", type=float, default=0.002, help="m/s")
    args = parser.parse_args()
    work = Path(tempfile.mkdtemp(prefix="bench_contact_order_"))
    deposit = Path(args.deposit) if args.deposit else fresh_deposit(args.width, work)
    sample = json.loads((deposit / "sample.json").read_text())
    _scene.import_yade()
    O = _scene.O
    arrangements = [("as loaded", "loaded", 0.0), ("contacts re-detected", "re-detected", 0.0)] + [
        (f"bodies in strips of {k:g} r_max", "strips", k * sample["radius_max_m"]) for k in args.strip
    ]
    best: dict[str, list[float]] = {}
    contacts: dict[str, int] = {}
    for _ in range(args.repeat):
        for name, arrangement, strip in arrangements:
            load(deposit, sample, arrangement, strip, args.wall_speed)
            n = len(_scene.discs())
            rates = []
            for _chunk in range(args.chunks):
                start = time.process_time()
                _scene.run_steps(args.chunk_steps)
                rates.append(n * args.chunk_steps / (time.process_time() - start))
            best[name] = [max(a, b) for a, b in zip(best.get(name, rates), rates)]
            contacts[name] = O.interactions.countReal()
            print(f"  {name:<30}" + "".join(f"{r:>11.3e}" for r in rates), flush=True)
    print(
        f"\n{sample['n_particles']} discs, b = {sample['b_m']:g} m, r_max {sample['radius_max_m']:g} m; "
        f"{args.chunks} chunks of {args.chunk_steps} steps, wall at {args.wall_speed:g} m/s; fastest of {args.repeat}"
    )
    reference = best["as loaded"]
    header = "".join(f"{f'chunk {k + 1}':>11}" for k in range(args.chunks))
    print(f"{'arrangement':<30}{header}{'x as loaded':>13}{'contacts':>10}")
    for name, *_ in arrangements:
        ratio = sum(1 / r for r in reference) / sum(1 / r for r in best[name])  # of the CPU time
        print(f"{name:<30}" + "".join(f"{r:>11.3e}" for r in best[name]) + f"{ratio:>13.3f}{contacts[name]:>10d}")


if __name__ == "__main__":
    main()

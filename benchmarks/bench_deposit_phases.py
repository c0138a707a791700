"""Benchmark (prints, not a test): where a build's deposits spend their steps, phase by phase.

    .venv/bin/python benchmarks/bench_deposit_phases.py [--project .] [--fidelity default]

Reads every deposit's sample.json (its phase_steps) and layers.npz (the layer of each disc) under
results/dem/{fidelity}/deposits and prints, per deposit and over all of them, the share of the
steps and of the particle-steps (the discs present in the phase x its steps) taken by the layers
before the last two (settled to layer_tolerance), the last two layers (settled to tolerance), the
trim and the rescale. Issue 27: which settle a deposition lever should shorten.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from narrowbackfill.plan import contracts

GROUPS = ("earlier layers", "last two layers", "trim", "rescale")


def phase_group(phase: str, n_layers: int) -> tuple[str, int | None]:
    """The group of a phase label ('layer 3/9', 'trim', 'rescale') and its layer index (0-based)."""
    if not phase.startswith("layer"):
        return phase, None
    layer = int(phase.split()[1].split("/")[0]) - 1
    return ("last two layers" if layer >= n_layers - 2 else "earlier layers"), layer


def shares(deposit: Path) -> tuple[int, dict]:
    sample = json.loads((deposit / "sample.json").read_text())
    layers = np.load(deposit / "layers.npz")["layer"]
    n_layers = sample["spec"]["n_layers"]
    steps = dict.fromkeys(GROUPS, 0.0)
    particle_steps = dict.fromkeys(GROUPS, 0.0)
    for phase in sample["phase_steps"]:
        group, layer = phase_group(phase["phase"], n_layers)
        discs = int(np.count_nonzero(layers <= layer)) if layer is not None else layers.size
        steps[group] += phase["steps"]
        particle_steps[group] += phase["steps"] * discs
    total_steps, total_particle_steps = sum(steps.values()), sum(particle_steps.values())
    return layers.size, {
        group: (steps[group] / total_steps, particle_steps[group] / total_particle_steps) for group in GROUPS
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--project", default=".")
    parser.add_argument("--fidelity", default="default")
    arguments = parser.parse_args()
    folder = Path(arguments.project) / contracts.DEPOSIT.format(fidelity=arguments.fidelity, deposit="")
    deposits = sorted(path.parent for path in folder.glob("*/sample.json"))
    if not deposits:
        raise SystemExit(f"no complete deposits under {folder}")
    print("| deposit | discs | " + " | ".join(f"{group}: steps, particle-steps" for group in GROUPS) + " |")
    print("| --- | --- |" + " --- |" * len(GROUPS))
    table = {}
    for deposit in deposits:
        discs, result = shares(deposit)
        table[deposit.name] = result
        cells = " | ".join(f"{100 * a:.1f} %, {100 * b:.1f} %" for a, b in result.values())
        print(f"| {deposit.name} | {discs} | {cells} |")
    print()
    for group in GROUPS:
        a = [result[group][0] for result in table.values()]
        b = [result[group][1] for result in table.values()]
        print(
            f"{group}: {100 * min(a):.1f}-{100 * max(a):.1f} % of the steps, "
            f"{100 * min(b):.1f}-{100 * max(b):.1f} % of the particle-steps ({len(a)} deposits)"
        )


if __name__ == "__main__":
    main()

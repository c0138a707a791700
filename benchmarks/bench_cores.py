"""Benchmark (prints, not a test): the DEM stage with --cores 2 against --cores 1.

    .venv/bin/python benchmarks/bench_cores.py [--fidelity smoke] [--scenes fig4_b1 b2_phi30 ...]
        [--stop plateau] [--keep]

Default scenes: every wall scene of config/config.yaml (eleven, eight deposits); with fewer,
short jobs the fixed cost of Snakemake's start-up weighs more (four scenes: 1.6x measured).

Copies the project (without results, logs, .snakemake) into a temporary directory and builds
the wall runs of the scenes there (deposit and translation of each, and the calibration whose
table turns the scenes' declared phi into mu_s: the DEM stage of DESIGN.md) twice from
scratch: with --cores 1, then with --cores 2. Prints the wall-clock of each build, the
speed-up (goal: at least 1.8x) and the load average before each, because the machine's other
work takes cores from the second lane. Each DEM job is single-threaded, so the ideal speed-up
is 2 when the jobs pair up evenly.
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import yaml

REPO = Path(__file__).resolve().parents[1]
SNAKEMAKE = REPO / ".venv" / "bin" / "snakemake"
IGNORED = {"results", "logs", ".snakemake", ".venv", ".git", "test-artifacts", "__pycache__", ".pytest_cache"}


def copy_project(target: Path) -> None:
    shutil.copytree(REPO, target, ignore=lambda folder, names: [n for n in names if n in IGNORED])


def build(copy: Path, cores: int, targets: list[str], fidelity: str) -> float:
    for folder in ("results", "logs", ".snakemake"):
        shutil.rmtree(copy / folder, ignore_errors=True)
    command = [
        str(SNAKEMAKE),
        "--workflow-profile",
        "workflow/profiles/default",
        "--cores",
        str(cores),
        *targets,
        "--config",
        f"fidelity={fidelity}",
    ]
    start = time.perf_counter()
    proc = subprocess.run(command, cwd=copy, capture_output=True, text=True, env={**os.environ, "OMP_NUM_THREADS": "1"})
    seconds = time.perf_counter() - start
    if proc.returncode != 0:
        sys.exit(f"snakemake --cores {cores} failed:\n{proc.stderr[-3000:]}")
    return seconds


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--fidelity", default="smoke")
    parser.add_argument("--scenes", nargs="+", help="wall scenes (default: every scene of config/config.yaml)")
    parser.add_argument("--stop", default="plateau")
    parser.add_argument("--keep", action="store_true", help="keep the temporary copy")
    args = parser.parse_args()
    # From the config, not a list of names here: scenes get renamed (a stale list made this fail).
    scenes = args.scenes or list(yaml.safe_load((REPO / "config" / "config.yaml").read_text())["dem"]["scenes"])
    work = Path(tempfile.mkdtemp(prefix="bench_cores_"))
    copy = work / "project"
    copy_project(copy)
    config = yaml.safe_load((REPO / "config" / "config.yaml").read_text())
    level = config["dem"]["fidelities"][args.fidelity]
    seeds = level.get("seeds") or config["dem"]["seeds"]
    targets = [
        f"results/dem/{args.fidelity}/scenes/{scene}/seed{seed}/{args.stop}/meta.json"
        for scene in scenes
        for seed in seeds
    ]
    times = {}
    for cores in (1, 2):
        load = os.getloadavg()[0]
        times[cores] = build(copy, cores, targets, args.fidelity)
        print(
            f"--cores {cores}: {times[cores]:7.1f} s wall-clock for {len(targets)} wall runs, their deposits "
            f"and the calibration their friction angles need, at fidelity {args.fidelity} "
            f"(load average before: {load:.2f})",
            flush=True,
        )
    print(
        f"speed-up --cores 2 / --cores 1: {times[1] / times[2]:.2f}x (goal >= 1.8x; the machine has "
        f"{os.cpu_count()} cores)"
    )
    if not args.keep:
        shutil.rmtree(work, ignore_errors=True)
    else:
        print(f"kept {copy}")


if __name__ == "__main__":
    main()

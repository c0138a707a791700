"""Benchmark (prints, not a test): the CPU of Snakemake's own process per job, by scheduler.

    .venv/bin/python benchmarks/bench_orchestrator.py [--schedulers ilp greedy] [--repeats 1]

Issue 27 asks what the orchestrator costs: Snakemake's main process selects jobs, updates
input sizes and polls each job's memory for its benchmark file, beside the jobs themselves. This
builds the analytical slice of the workflow (every case, sweep, location study, Table 2, the
schematic and the figures drawn from them: many short jobs, no YADE, so the orchestrator's
share is as large as it gets) from scratch in a copy of the project, once per scheduler
(`--scheduler`), and samples the main process's user + system CPU from /proc every 0.2 s until
it exits (its children, the jobs' scripts, are not counted). Prints per scheduler the jobs, the
wall-clock, the main process's CPU-seconds and CPU-seconds per job, and each scheduler's ratio
to the first. The DEM jobs of a real build last minutes, so there the same per-job cost is a
far smaller share (see docs/performance.md).
"""

from __future__ import annotations

import argparse
import os
import re
import shutil
import subprocess
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
SNAKEMAKE = REPO / ".venv" / "bin" / "snakemake"
IGNORED = {"results", "logs", ".snakemake", ".venv", ".git", "test-artifacts", "__pycache__", ".pytest_cache"}
TARGETS = [
    "results/analytic/table2.csv",
    "results/analytic/schematic.json",
    *[f"results/analytic/cases/{case}_resultants.csv" for case in ("case1", "case2")],
    *[f"results/analytic/sweeps/{sweep}.csv" for sweep in ("width", "phi", "delta")],
    *[f"results/analytic/location/{parameter}.csv" for parameter in ("phi", "delta")],
    *[
        f"results/figures/{figure}.png"
        for figure in ("fig07", "fig08", "fig09", "fig10", "fig11", "fig12", "fig13", "fig14")
    ],
]
TICKS = os.sysconf("SC_CLK_TCK")


def process_cpu_s(pid: int) -> float | None:
    """User + system CPU seconds of one process (not its children), or None once it has gone."""
    try:
        fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    except (FileNotFoundError, ProcessLookupError):
        return None
    return (int(fields[11]) + int(fields[12])) / TICKS


def build(copy: Path, scheduler: str) -> dict:
    for folder in ("results", "logs", ".snakemake"):
        shutil.rmtree(copy / folder, ignore_errors=True)
    command = [str(SNAKEMAKE), "--workflow-profile", "workflow/profiles/default", "--cores", "2"]
    command += ["--scheduler", scheduler, *TARGETS]
    start = time.monotonic()
    process = subprocess.Popen(command, cwd=copy, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    cpu = 0.0
    while process.poll() is None:
        cpu = process_cpu_s(process.pid) or cpu
        time.sleep(0.2)
    seconds = time.monotonic() - start
    log = process.stdout.read()
    if process.returncode != 0:
        raise SystemExit(f"the build with --scheduler {scheduler} failed:\n{log[-3000:]}")
    match = re.findall(r"(\d+) of (\d+) steps \(100%\) done", log)
    jobs = int(match[-1][1]) if match else 0
    return {"scheduler": scheduler, "jobs": jobs, "wall_clock_s": seconds, "main_cpu_s": cpu}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--schedulers", nargs="+", default=["ilp", "greedy"])
    parser.add_argument("--repeats", type=int, default=1)
    arguments = parser.parse_args()
    with tempfile.TemporaryDirectory(prefix="bench-orchestrator-") as folder:
        copy = Path(folder) / "project"
        shutil.copytree(REPO, copy, ignore=lambda _, names: [name for name in names if name in IGNORED])
        rows = [build(copy, scheduler) for _ in range(arguments.repeats) for scheduler in arguments.schedulers]
    print(f"load average before the last build: {os.getloadavg()[0]:.2f}")
    print(f"{'scheduler':>10} {'jobs':>5} {'wall-clock s':>13} {'main CPU s':>11} {'CPU s per job':>14} {'ratio':>6}")
    first = rows[0]["main_cpu_s"] / max(rows[0]["jobs"], 1)
    for row in rows:
        per_job = row["main_cpu_s"] / max(row["jobs"], 1)
        print(
            f"{row['scheduler']:>10} {row['jobs']:>5} {row['wall_clock_s']:>13.1f} {row['main_cpu_s']:>11.2f} "
            f"{per_job:>14.3f} {per_job / first:>6.2f}"
        )


if __name__ == "__main__":
    main()

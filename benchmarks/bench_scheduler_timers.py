"""Benchmark (prints, not a test): Snakemake's main process while jobs wait for cores.

    .venv/bin/python benchmarks/bench_scheduler_timers.py [--jobs 40] [--seconds 8]
        [--timespans 100/1s 10000/1h]

Issue 27 put Snakemake's own process at about 20 % of a core during the wall runs. In Snakemake
9, whenever a pass of the scheduler ends with jobs still waiting, it starts a timer that re-runs
the scheduler after the job-rate limiter's timespan (`--max-jobs-per-timespan`, default 100/1s:
every second). Each finished job also wakes the scheduler, whose pass starts one more timer, so
the chains add up: after n finished jobs about n passes run every second, each selecting among
the waiting jobs. This builds a workflow of ``--jobs`` independent jobs that only sleep
``--seconds`` on 2 cores (the jobs cost nothing, so what is measured is the orchestrator), once
per timespan, and samples the main process's CPU and its number of threads from /proc every
0.2 s. Prints per timespan the wall-clock, the main process's CPU-seconds, its share of a core
over the last quarter of the build, and the most threads it had.
"""

from __future__ import annotations

import argparse
import subprocess
import tempfile
import time
from pathlib import Path

from bench_orchestrator import SNAKEMAKE, process_cpu_s

SNAKEFILE = """
rule all:
    input:
        expand("done/{{job}}.txt", job=range({jobs})),


rule wait:
    output:
        "done/{{job}}.txt",
    shell:
        "sleep {seconds} && touch {{output}}"
"""


def threads(pid: int) -> int:
    try:
        return len(list(Path(f"/proc/{pid}/task").iterdir()))
    except FileNotFoundError:
        return 0


def build(folder: Path, timespan: str) -> dict:
    command = [str(SNAKEMAKE), "--cores", "2", "--quiet", "all", "--max-jobs-per-timespan", timespan]
    start = time.monotonic()
    process = subprocess.Popen(command, cwd=folder, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    samples = []
    while process.poll() is None:
        cpu = process_cpu_s(process.pid)
        if cpu is not None:
            samples.append((time.monotonic() - start, cpu, threads(process.pid)))
        time.sleep(0.2)
    log = process.stdout.read()
    if process.returncode != 0:
        raise SystemExit(f"the build with --max-jobs-per-timespan {timespan} failed:\n{log[-3000:]}")
    seconds = time.monotonic() - start
    last = [sample for sample in samples if sample[0] >= 0.75 * samples[-1][0]]
    share = (last[-1][1] - last[0][1]) / max(last[-1][0] - last[0][0], 1e-9)
    return {
        "timespan": timespan,
        "wall_clock_s": seconds,
        "main_cpu_s": samples[-1][1],
        "last_quarter_share": share,
        "most_threads": max(sample[2] for sample in samples),
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--jobs", type=int, default=40)
    parser.add_argument("--seconds", type=float, default=8.0)
    parser.add_argument("--timespans", nargs="+", default=["100/1s", "10000/1h"])
    arguments = parser.parse_args()
    rows = []
    for timespan in arguments.timespans:
        with tempfile.TemporaryDirectory(prefix="bench-scheduler-") as folder:
            Path(folder, "Snakefile").write_text(SNAKEFILE.format(jobs=arguments.jobs, seconds=arguments.seconds))
            rows.append(build(Path(folder), timespan))
    print(f"{arguments.jobs} jobs of {arguments.seconds:g} s sleep on 2 cores")
    print(f"{'timespan':>10} {'wall-clock s':>13} {'main CPU s':>11} {'last quarter, % core':>21} {'threads':>8}")
    for row in rows:
        print(
            f"{row['timespan']:>10} {row['wall_clock_s']:>13.1f} {row['main_cpu_s']:>11.2f} "
            f"{100 * row['last_quarter_share']:>21.1f} {row['most_threads']:>8d}"
        )


if __name__ == "__main__":
    main()

"""Benchmark (prints, not a test): where a build's time went, per rule, from Snakemake's benchmark
files, against the build's measured wall-clock.

    .venv/bin/python tests/benchmarks/bench_build_time.py [--results results]
        [--log .snakemake/log/NEWEST.snakemake.log | --wall-clock SECONDS] [--cores 2]
        [--throughput R --scale-to R2]

Prints, per rule, the jobs, their summed and longest run time (s) and the share of the whole; the
job-seconds of the rules that run YADE apart; and, given the build's wall-clock (read
from the first and last timestamps of a Snakemake log, or stated), how well the cores were kept
busy: job-seconds / (cores x wall-clock). With --throughput (this host's `bench_dem.py` rate,
particle-steps per second on one core) and --scale-to (another host's), the DEM rules' share of
the wall-clock scaled to that host, the rest kept.

A build that was stopped and continued has more than one log: pass the wall-clock summed over
its runs with --wall-clock. Job-seconds of jobs that ran before a restart and were rerun are
counted once (a benchmark file holds the last run).
"""

from __future__ import annotations

import argparse
import datetime
import re
from pathlib import Path

from narrowbackfill.reporting.report import runtime_rows

REPO = Path(__file__).resolve().parents[2]
#: The rules whose jobs run YADE (the aggregating calibration_table, dem_summary, dem_ensemble do not).
YADE_RULES = ("calibration_sample", "calibration_biaxial", "dem_deposit", "dem_translate")
LOG_TIMESTAMP = re.compile(r"^\[(\w{3} \w{3} +\d+ \d\d:\d\d:\d\d \d{4})\]$")


def log_wall_clock_s(log_path: Path) -> float:
    """Seconds between the first and the last timestamp Snakemake wrote to its log."""
    stamps = [
        datetime.datetime.strptime(match.group(1), "%a %b %d %H:%M:%S %Y")
        for line in log_path.read_text().splitlines()
        if (match := LOG_TIMESTAMP.match(line.strip()))
    ]
    if len(stamps) < 2:
        raise SystemExit(f"{log_path}: fewer than two timestamps; is it a Snakemake log?")
    return (stamps[-1] - stamps[0]).total_seconds()


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--results", type=Path, default=REPO / "results")
    clock = parser.add_mutually_exclusive_group()
    clock.add_argument("--log", type=Path, help="the build's Snakemake log")
    clock.add_argument("--wall-clock", type=float, help="the build's wall-clock, s")
    parser.add_argument("--cores", type=int, default=2)
    parser.add_argument("--throughput", type=float, help="this host's bench_dem.py rate, particle-steps/s")
    parser.add_argument("--scale-to", type=float, help="another host's bench_dem.py rate, particle-steps/s")
    args = parser.parse_args()
    if (args.throughput is None) != (args.scale_to is None):
        parser.error("--throughput and --scale-to go together")

    paths = sorted((args.results / "benchmarks").rglob("*.tsv"))
    if not paths:
        raise SystemExit(f"no benchmark files under {args.results / 'benchmarks'}")
    jobs = runtime_rows(paths)
    per_rule = (
        jobs.groupby("rule")["seconds"].agg(jobs="count", total_s="sum", longest_s="max").sort_values("total_s")[::-1]
    )
    total_s = float(jobs["seconds"].sum())
    per_rule["share"] = per_rule["total_s"] / total_s
    print(f"{'rule':28s} {'jobs':>5s} {'job-s':>9s} {'longest s':>10s} {'share':>6s}")
    for rule, row in per_rule.iterrows():
        print(f"{rule:28s} {int(row.jobs):5d} {row.total_s:9.0f} {row.longest_s:10.0f} {row.share:6.1%}")
    dem_s = float(jobs.loc[jobs["rule"].isin(YADE_RULES), "seconds"].sum())
    print(f"\nall jobs: {len(jobs)}, {total_s:.0f} job-s; DEM rules {dem_s:.0f} job-s ({dem_s / total_s:.1%})")
    print(f"on {args.cores} cores kept busy: at least {total_s / args.cores:.0f} s of wall-clock")

    wall_clock_s = log_wall_clock_s(args.log) if args.log else args.wall_clock
    if wall_clock_s is None:
        return
    busy = total_s / (args.cores * wall_clock_s)
    print(f"measured wall-clock {wall_clock_s:.0f} s ({wall_clock_s / 3600:.2f} h): cores busy {busy:.0%}")
    if args.throughput:
        # Only the DEM rules run at YADE's pace; the rest (set-up, notebooks, the report) is kept.
        dem_share_of_clock = dem_s / total_s
        scaled = wall_clock_s * (dem_share_of_clock * args.throughput / args.scale_to + 1 - dem_share_of_clock)
        print(
            f"at {args.scale_to:.3g} particle-steps/s instead of {args.throughput:.3g}: "
            f"about {scaled:.0f} s ({scaled / 3600:.2f} h)"
        )


if __name__ == "__main__":
    main()

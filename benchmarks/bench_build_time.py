"""Benchmark (prints, not a test): where a build's time went, per rule, and the build's wall-clock,
both from Snakemake's benchmark files.

    .venv/bin/python benchmarks/bench_build_time.py [--results results] [--cores 2]
        [--speed-up F]

Prints, per rule, the jobs, their summed and longest run time (s) and the share of the whole; the
job-seconds of the rules that run YADE apart; and the build's wall-clock as its jobs' records give
it (narrowbackfill.reporting.build_clock: each job ran for its run time up to its benchmark file's
modification time; idle stretches of five minutes or more, a build stopped and continued, are left
out), the jobs running at once on average and at most, and how busy the cores were:
job-seconds / (cores x wall-clock). With --speed-up F (the ratio of another host's `bench_dem.py`
rate to this one's), the wall-clock on that host, the YADE share scaled by 1/F and the rest kept.
The report's provenance renders the same figures for the jobs behind it. Set-up before Snakemake
is not in the records. Jobs that ran before a restart and were rerun count once (a benchmark file
holds the last run).
"""

from __future__ import annotations

import argparse
from pathlib import Path

from narrowbackfill.plan.contracts import YADE_RULES
from narrowbackfill.reporting.build_clock import build_clock, scaled_wall_clock_s
from narrowbackfill.reporting.report_parts import runtime_rows

REPO = Path(__file__).resolve().parents[1]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--results", type=Path, default=REPO / "results")
    parser.add_argument("--cores", type=int, default=2, help="the build's --cores")
    parser.add_argument("--speed-up", type=float, help="another host's bench_dem.py rate / this host's")
    args = parser.parse_args()

    paths = sorted((args.results / "benchmarks").rglob("*.tsv"))
    if not paths:
        raise SystemExit(f"no benchmark files under {args.results / 'benchmarks'}")
    jobs = runtime_rows(paths)
    per_rule = (
        jobs.groupby("rule")["seconds"].agg(jobs="count", total_s="sum", longest_s="max").sort_values("total_s")[::-1]
    )
    clock = build_clock(jobs, YADE_RULES)
    total_s = clock["job_s"]
    per_rule["share"] = per_rule["total_s"] / total_s
    print(f"{'rule':28s} {'jobs':>5s} {'job-s':>9s} {'longest s':>10s} {'share':>6s}")
    for rule, row in per_rule.iterrows():
        print(f"{rule:28s} {int(row.jobs):5d} {row.total_s:9.0f} {row.longest_s:10.0f} {row.share:6.1%}")
    print(
        f"\nall jobs: {clock['jobs']}, {total_s:.0f} job-s; rules that run YADE "
        f"{clock['yade_share'] * total_s:.0f} job-s ({clock['yade_share']:.1%})"
    )
    print(f"on {args.cores} cores kept busy: at least {total_s / args.cores:.0f} s of wall-clock")

    print(
        f"jobs ran from {clock['first_start_utc']} to {clock['last_end_utc']}: wall-clock "
        f"{clock['wall_clock_s']:.0f} s ({clock['wall_clock_s'] / 3600:.2f} h) with a job running"
        + (
            f", {clock['interruptions']} idle stretch(es) of {clock['interrupted_s'] / 3600:.2f} h left out"
            if clock["interruptions"]
            else ""
        )
    )
    busy = total_s / (args.cores * clock["wall_clock_s"])
    print(
        f"jobs at once: {clock['mean_jobs_at_once']:.2f} on average, at most {clock['most_jobs_at_once']}; "
        f"{args.cores} cores busy {busy:.0%}"
    )
    if args.speed_up:
        scaled = scaled_wall_clock_s(clock["wall_clock_s"], clock["yade_share"], args.speed_up)
        print(f"on a host whose YADE runs {args.speed_up:.3g} x as fast: about {scaled:.0f} s ({scaled / 3600:.2f} h)")


if __name__ == "__main__":
    main()

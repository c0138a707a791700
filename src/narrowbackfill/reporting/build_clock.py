"""When a build's jobs ran, from their own benchmark records: the build's wall-clock.

A job inside the build cannot time the build it belongs to, but every job before it left a
benchmark file, written by Snakemake as the job ended (its modification time) with the job's run
time (column s). So a job's interval is [end - s, end], and the build's wall-clock is what the
intervals cover. Stretches with no job running for longer than a few minutes are left out and
counted apart: they are a build that was stopped and continued, not work. Set-up before Snakemake
(the virtual environment, YADE's package) is outside the records.
"""

from __future__ import annotations

import datetime

import numpy as np
import pandas as pd

#: Idle stretches at least this long (s) are an interruption, not scheduling.
INTERRUPTION_S = 300.0
#: The host rate (benchmarks/bench_dem.py's bare O.run loop, particle-steps/s) at which the
#: build records of docs/performance.md and the build-time target of docs/levers.md are stated.
REFERENCE_HOST_RATE = 2.2e6


def busy_periods(starts_s, ends_s) -> np.ndarray:
    """The union of the intervals [start, end] (s) as disjoint, sorted [start, end] rows."""
    starts_s = np.asarray(starts_s, dtype=float)
    ends_s = np.asarray(ends_s, dtype=float)
    if starts_s.size == 0:
        return np.empty((0, 2))
    order = np.argsort(starts_s, kind="stable")
    starts_s, ends_s = starts_s[order], ends_s[order]
    reach = np.maximum.accumulate(ends_s)
    # A new period starts where an interval begins after everything before it has ended.
    new_period = np.r_[True, starts_s[1:] > reach[:-1]]
    first = np.flatnonzero(new_period)
    last = np.r_[first[1:] - 1, starts_s.size - 1]
    return np.column_stack([starts_s[first], reach[last]])


def most_at_once(starts_s, ends_s) -> int:
    """The largest number of intervals open at one instant (ends before starts at a tie)."""
    events = np.r_[np.asarray(starts_s, dtype=float), np.asarray(ends_s, dtype=float)]
    steps = np.r_[np.ones(len(starts_s)), -np.ones(len(ends_s))]
    order = np.lexsort((steps, events))
    return int(np.cumsum(steps[order]).max(initial=0))


def build_clock(jobs: pd.DataFrame, yade_rules, interruption_s: float = INTERRUPTION_S) -> dict | None:
    """The wall-clock of the jobs in `jobs` (columns rule, seconds, ended_s: epoch s), or None.

    Returns the first start and last end (UTC), the span between them, the wall-clock with at
    least one job running once idle stretches of at least `interruption_s` are taken out (and
    those stretches), the job-seconds, the YADE rules' share of them, the mean number of jobs
    running at once over the wall-clock and the most at one instant (what the scheduler held,
    whatever --cores said)."""
    jobs = jobs.dropna(subset=["seconds", "ended_s"])
    if jobs.empty:
        return None
    ends_s = jobs["ended_s"].to_numpy(dtype=float)
    starts_s = ends_s - jobs["seconds"].to_numpy(dtype=float)
    periods = busy_periods(starts_s, ends_s)
    idle_s = periods[1:, 0] - periods[:-1, 1]
    interruptions_s = idle_s[idle_s >= interruption_s]
    span_s = float(periods[-1, 1] - periods[0, 0])
    wall_clock_s = span_s - float(interruptions_s.sum())
    job_s = float(jobs["seconds"].sum())
    yade_s = float(jobs.loc[jobs["rule"].isin(yade_rules), "seconds"].sum())
    return {
        "first_start_utc": _utc(periods[0, 0]),
        "last_end_utc": _utc(periods[-1, 1]),
        "span_s": span_s,
        "wall_clock_s": wall_clock_s,
        "interruptions": int(interruptions_s.size),
        "interrupted_s": span_s - wall_clock_s,
        "jobs": len(jobs),
        "job_s": job_s,
        "yade_share": yade_s / job_s if job_s > 0 else 0.0,
        "mean_jobs_at_once": job_s / wall_clock_s if wall_clock_s > 0 else float("nan"),
        "most_jobs_at_once": most_at_once(starts_s, ends_s),
    }


def scaled_wall_clock_s(wall_clock_s: float, yade_share: float, speed_up: float) -> float:
    """The wall-clock on a host where YADE runs `speed_up` times as fast (the ratio of the two
    hosts' bench_dem.py rates): the YADE share of the job time scales by 1 / speed_up, the rest
    is kept. Approximate: it takes the YADE share of the job time for its share of the clock."""
    if speed_up <= 0:
        raise ValueError(f"speed_up must be positive, got {speed_up}")
    return wall_clock_s * (yade_share / speed_up + 1.0 - yade_share)


def host_rate_summary(
    before: dict,
    after: dict | None = None,
    build: dict | None = None,
    in_build_rate: float | None = None,
    reference_rate: float = REFERENCE_HOST_RATE,
) -> dict:
    """The host's YADE rate as the build measured it (bench_dem.py's --json records before and
    after the DEM), how it changed, the share of it one YADE process had inside the build
    (`in_build_rate`, particle-steps/s), and the build's wall-clock (`build`, a build_clock) scaled
    to a host reading `reference_rate` by the rate before."""
    rate = before["particle_steps_per_s"]
    if not rate > 0:
        raise ValueError(f"the host rate before the DEM must be positive, got {rate}")
    summary = {"before": rate, "before_utc": before["started_utc"], "discs": before["discs"]}
    if after is not None:
        summary.update(
            after=after["particle_steps_per_s"],
            after_utc=after["started_utc"],
            change=after["particle_steps_per_s"] / rate - 1.0,
        )
    if in_build_rate:
        summary["in_build_share"] = in_build_rate / rate
    if build is not None:
        summary["reference_rate"] = reference_rate
        summary["at_reference_s"] = scaled_wall_clock_s(
            build["wall_clock_s"], build["yade_share"], reference_rate / rate
        )
    return summary


def _utc(epoch_s: float) -> str:
    return datetime.datetime.fromtimestamp(epoch_s, datetime.UTC).strftime("%Y-%m-%d %H:%M UTC")

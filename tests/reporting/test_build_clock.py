import os

import numpy as np
import pandas as pd
import pytest

from narrowbackfill.plan.contracts import YADE_RULES
from narrowbackfill.reporting.build_clock import (
    build_clock,
    busy_periods,
    host_rate_summary,
    most_at_once,
    scaled_wall_clock_s,
)
from narrowbackfill.reporting.report_parts import runtime_rows


def jobs_frame(intervals, rules=None):
    starts, ends = np.array(intervals, dtype=float).T
    rules = rules or ["dem_translate"] * len(starts)
    return pd.DataFrame({"rule": rules, "seconds": ends - starts, "ended_s": ends})


def test_busy_periods_merge_overlapping_and_touching_intervals_in_any_order():
    periods = busy_periods([50.0, 0.0, 10.0, 30.0], [60.0, 10.0, 20.0, 45.0])
    np.testing.assert_array_equal(periods, [[0.0, 20.0], [30.0, 45.0], [50.0, 60.0]])


def test_an_interval_inside_a_longer_one_does_not_end_its_period():
    np.testing.assert_array_equal(busy_periods([0.0, 5.0, 20.0], [100.0, 10.0, 30.0]), [[0.0, 100.0]])


def test_most_at_once_counts_a_job_that_starts_as_another_ends_once():
    assert most_at_once([0.0, 10.0, 10.0], [10.0, 20.0, 15.0]) == 2
    assert most_at_once([], []) == 0


def test_an_idle_stretch_of_five_minutes_is_an_interruption_and_is_left_out():
    # two jobs side by side for 100 s, nothing for 1000 s, one job for 50 s, a 60 s pause, one for 40 s
    jobs = jobs_frame([(0, 100), (0, 100), (1100, 1150), (1210, 1250)])
    clock = build_clock(jobs, YADE_RULES)
    assert clock["span_s"] == pytest.approx(1250.0)
    assert clock["interruptions"] == 1
    assert clock["interrupted_s"] == pytest.approx(1000.0)
    assert clock["wall_clock_s"] == pytest.approx(250.0)  # the 60 s pause is scheduling, kept
    assert clock["job_s"] == pytest.approx(290.0)
    assert clock["mean_jobs_at_once"] == pytest.approx(290.0 / 250.0)
    assert clock["most_jobs_at_once"] == 2


def test_the_yade_share_counts_only_the_rules_that_run_yade():
    jobs = jobs_frame([(0, 30), (30, 40)], rules=["dem_deposit", "dem_summary"])
    assert build_clock(jobs, YADE_RULES)["yade_share"] == pytest.approx(0.75)


def test_no_job_records_give_no_clock():
    assert build_clock(pd.DataFrame(columns=["rule", "seconds", "ended_s"]), YADE_RULES) is None


def test_a_faster_host_shortens_only_the_yade_share():
    assert scaled_wall_clock_s(1000.0, 0.8, 2.0) == pytest.approx(600.0)
    assert scaled_wall_clock_s(1000.0, 0.8, 1.0) == pytest.approx(1000.0)
    with pytest.raises(ValueError, match="speed_up"):
        scaled_wall_clock_s(1000.0, 0.8, 0.0)


def test_runtime_rows_date_each_job_by_its_benchmark_file(tmp_path):
    path = tmp_path / "benchmarks" / "dem_deposit" / "default_b1_seed1.tsv"
    path.parent.mkdir(parents=True)
    path.write_text("s\th:m:s\tmax_rss\n12.5\t0:00:12\t100.0\n")
    os.utime(path, (1_800_000_000.0, 1_800_000_000.0))
    row = runtime_rows([path]).iloc[0]
    assert (row["rule"], row["job"], row["seconds"]) == ("dem_deposit", "default_b1_seed1", 12.5)
    assert row["ended_s"] == pytest.approx(1_800_000_000.0)
    assert build_clock(runtime_rows([path]), YADE_RULES)["first_start_utc"] == "2027-01-15 07:59 UTC"


def host_record(rate, utc="2026-12-24 01:10:00 UTC"):
    return {"particle_steps_per_s": rate, "started_utc": utc, "discs": 262}


def test_the_host_rate_summary_scales_the_build_to_the_reference_host_by_the_rate_before():
    build = {"wall_clock_s": 3600.0, "yade_share": 0.9}
    summary = host_rate_summary(host_record(4.4e6), host_record(3.3e6), build, in_build_rate=2.2e6)
    assert summary["before"] == 4.4e6 and summary["after"] == 3.3e6
    assert summary["change"] == pytest.approx(-0.25)
    assert summary["in_build_share"] == pytest.approx(0.5)
    # the reference host (2.2e6) is half as fast: the YADE share takes twice as long
    assert summary["at_reference_s"] == pytest.approx(3600.0 * (0.9 * 2.0 + 0.1))


def test_the_host_rate_summary_without_after_or_build_gives_only_the_rate_before():
    summary = host_rate_summary(host_record(2.0e6))
    assert summary == {"before": 2.0e6, "before_utc": "2026-12-24 01:10:00 UTC", "discs": 262}
    with pytest.raises(ValueError, match="positive"):
        host_rate_summary(host_record(0.0))

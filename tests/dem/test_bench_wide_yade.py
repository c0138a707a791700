"""benchmarks/bench_dem.py --wide: the rate of a packing of thousands of discs, built from copies of
a deposit side by side (docs/performance.md, "A host's rate and a wide fill's"), run in YADE."""

from __future__ import annotations

import json

import pytest
from dem_helpers import REPO, run_yade_python

pytestmark = pytest.mark.dem


def bench(deposit, tmp_path, *extra):
    """bench_dem.py's --json record on the session's smoke deposit (conftest's fixture)."""
    record = tmp_path / "rate.json"
    run_yade_python(REPO / "benchmarks" / "bench_dem.py", "--deposit", deposit["dir"], "--json", record, *extra)
    return json.loads(record.read_text())


def test_the_wide_packing_holds_every_copy_and_reports_its_rate(smoke_deposit, tmp_path):
    record = bench(smoke_deposit, tmp_path, "--wide", "3", "--wide-steps", "50")
    assert record["wide_discs"] == 3 * record["discs"]
    assert record["wide_particle_steps_per_s"] > 0
    # the small packing's rate, which host_rate records and the report scales by, is still there
    assert record["particle_steps_per_s"] > 0


def test_without_wide_the_host_rate_record_is_as_before(smoke_deposit, tmp_path):
    record = bench(smoke_deposit, tmp_path)
    assert not [key for key in record if key.startswith("wide")]

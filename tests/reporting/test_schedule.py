"""A build replayed on N cores: narrowbackfill.reporting.schedule (list scheduling of the DAG)."""

import pytest

from narrowbackfill.reporting.schedule import critical_chain, critical_path_s, list_schedule, longest_path_to_end_s


def chain_and_fan():
    """A 10 s job feeding a 5 s one, beside four independent 3 s jobs; a report after all."""
    durations = {"deposit": 10.0, "wall_run": 5.0, "a": 3.0, "b": 3.0, "c": 3.0, "d": 3.0, "report": 1.0}
    parents = {
        "deposit": set(),
        "wall_run": {"deposit"},
        "a": set(),
        "b": set(),
        "c": set(),
        "d": set(),
        "report": {"wall_run", "a", "b", "c", "d"},
    }
    return durations, parents


def test_one_core_runs_the_job_seconds_end_to_end():
    durations, parents = chain_and_fan()
    result = list_schedule(durations, parents, cores=1)
    assert result["makespan_s"] == pytest.approx(sum(durations.values()))
    assert result["mean_busy_cores"] == pytest.approx(1.0)


def test_many_cores_reach_the_critical_path_and_no_further():
    durations, parents = chain_and_fan()
    assert critical_path_s(durations, parents) == pytest.approx(16.0)
    assert critical_chain(durations, parents) == ["deposit", "wall_run", "report"]
    for cores in (5, 6, 100):
        assert list_schedule(durations, parents, cores)["makespan_s"] == pytest.approx(16.0)


def test_the_priority_decides_which_ready_job_a_core_takes_first():
    # two cores: the short jobs first leave the chain for last (3 + 3 + 10 + 5 + 1 = 22 s); the
    # chain first overlaps it with them (10 + 5 + 1 = 16 s)
    durations, parents = chain_and_fan()
    order = {"a": 0, "b": 1, "c": 2, "d": 3, "deposit": 4, "wall_run": 5, "report": 6}
    short_first = dict(sorted(durations.items(), key=lambda item: order[item[0]]))
    assert list_schedule(short_first, parents, 2)["makespan_s"] == pytest.approx(22.0)
    levels = longest_path_to_end_s(durations, parents)
    assert levels["deposit"] == pytest.approx(16.0) and levels["a"] == pytest.approx(4.0)
    assert list_schedule(short_first, parents, 2, priority=levels)["makespan_s"] == pytest.approx(16.0)
    result = list_schedule(short_first, parents, 2, priority={"deposit": 10})
    assert result["starts_s"]["deposit"] == 0.0 and result["makespan_s"] == pytest.approx(16.0)


def test_every_job_starts_after_its_inputs_end_and_the_bound_holds():
    durations, parents = chain_and_fan()
    for cores in (1, 2, 3):
        result = list_schedule(durations, parents, cores)
        for node, inputs in parents.items():
            for parent in inputs:
                assert result["starts_s"][node] >= result["starts_s"][parent] + durations[parent] - 1e-12
        assert result["makespan_s"] >= result["lower_bound_s"] - 1e-12


def test_a_cycle_an_unknown_parent_or_no_core_is_refused_with_the_reason():
    with pytest.raises(ValueError, match="cycle"):
        list_schedule({"a": 1.0, "b": 1.0}, {"a": {"b"}, "b": {"a"}}, 1)
    with pytest.raises(ValueError, match="not nodes"):
        list_schedule({"a": 1.0}, {"a": {"ghost"}}, 1)
    with pytest.raises(ValueError, match="cores = 0"):
        list_schedule({"a": 1.0}, {"a": set()}, 0)
    with pytest.raises(ValueError, match=">= 0 s"):
        list_schedule({"a": -1.0}, {"a": set()}, 1)

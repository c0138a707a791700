"""A build's jobs replayed on more cores: list scheduling of the workflow's DAG with the run time
each job took in a real build.

What a build on N cores would take cannot be measured on a 2-core machine, but its two bounds
can be computed from a build's own records: the job-seconds over N, and the longest chain of
jobs (the critical path), below which no number of cores goes. Between them lies the order in
which the scheduler starts the ready jobs. ``list_schedule`` replays that: whenever a core is
free it starts the ready job of the highest priority (ties in the DAG's order), as Snakemake
does with rule priorities. It is a model, not a measurement: a job is taken to last what it
lasted in the recorded build, whatever else runs beside it (on a larger host the jobs share its
memory bandwidth differently), every job takes one core, and Snakemake's own start-up and
job-selection time (seconds per job) is left out.

Times in seconds; nodes are any hashable names.
"""

from __future__ import annotations

import heapq
import math
from collections.abc import Hashable, Mapping


def _children(parents: Mapping[Hashable, set]) -> dict:
    children: dict = {node: [] for node in parents}
    for node, inputs in parents.items():
        for parent in inputs:
            children.setdefault(parent, []).append(node)
    return children


def topological_order(parents: Mapping[Hashable, set]) -> list:
    """The nodes with every node after its parents (Kahn's order, stable in the mapping's order);
    ValueError on a cycle or on a parent that is not a node."""
    missing = {parent for inputs in parents.values() for parent in inputs} - set(parents)
    if missing:
        raise ValueError(f"parents that are not nodes: {sorted(map(str, missing))[:5]}")
    waiting = {node: len(inputs) for node, inputs in parents.items()}
    children = _children(parents)
    order = [node for node, count in waiting.items() if count == 0]
    for node in order:
        for child in children[node]:
            waiting[child] -= 1
            if waiting[child] == 0:
                order.append(child)
    if len(order) != len(parents):
        raise ValueError("the graph has a cycle")
    return order


def longest_path_to_end_s(durations_s: Mapping[Hashable, float], parents: Mapping[Hashable, set]) -> dict:
    """For each job: its run time plus the longest chain of jobs that depend on it (s). The
    largest value is the critical path; ordering ready jobs by it is the classic
    highest-level-first list schedule."""
    children = _children(parents)
    level: dict = {}
    for node in reversed(topological_order(parents)):
        level[node] = float(durations_s[node]) + max((level[child] for child in children[node]), default=0.0)
    return level


def critical_path_s(durations_s: Mapping[Hashable, float], parents: Mapping[Hashable, set]) -> float:
    """The longest chain of dependent jobs (s): the build's wall-clock on unlimited cores."""
    return max(longest_path_to_end_s(durations_s, parents).values(), default=0.0)


def critical_chain(durations_s: Mapping[Hashable, float], parents: Mapping[Hashable, set]) -> list:
    """The jobs of the critical path, first to last (empty for no jobs)."""
    levels = longest_path_to_end_s(durations_s, parents)
    children = _children(parents)
    chain = []
    node = max(levels, key=levels.get, default=None)
    while node is not None:
        chain.append(node)
        node = max(children[node], key=levels.get, default=None)
    return chain


def list_schedule(
    durations_s: Mapping[Hashable, float],
    parents: Mapping[Hashable, set],
    cores: int,
    priority: Mapping[Hashable, float] | None = None,
) -> dict:
    """Replay the jobs on ``cores`` cores: whenever a core is free, start the ready job of the
    highest ``priority`` (default: all equal), ties in the mapping's order of ``durations_s``.

    Returns the makespan (s), each job's start (s from the build's start), the job-seconds, the
    lower bound max(job-seconds / cores, critical path) and the mean number of busy cores."""
    if not (isinstance(cores, int) and cores >= 1):
        raise ValueError(f"cores = {cores!r}; allowed: an integer >= 1")
    nodes = list(durations_s)
    if set(nodes) != set(parents):
        raise ValueError("durations_s and parents must name the same jobs")
    negative = [node for node in nodes if not (durations_s[node] >= 0 and math.isfinite(durations_s[node]))]
    if negative:
        raise ValueError(f"run times must be finite and >= 0 s; not so for {sorted(map(str, negative))[:5]}")
    # also refuses a cycle or an unknown parent before anything is scheduled
    levels = longest_path_to_end_s(durations_s, parents)
    rank = {node: index for index, node in enumerate(nodes)}
    priority = priority or {}
    children = _children(parents)
    waiting = {node: len(parents[node]) for node in nodes}
    ready = [(-priority.get(node, 0.0), rank[node], node) for node in nodes if waiting[node] == 0]
    heapq.heapify(ready)
    running: list = []
    starts: dict = {}
    now = 0.0
    while ready or running:
        while ready and len(running) < cores:
            _, index, node = heapq.heappop(ready)
            starts[node] = now
            heapq.heappush(running, (now + float(durations_s[node]), index, node))
        now, _, finished = heapq.heappop(running)
        for child in children[finished]:
            waiting[child] -= 1
            if waiting[child] == 0:
                heapq.heappush(ready, (-priority.get(child, 0.0), rank[child], child))
    job_s = float(sum(durations_s.values()))
    bound_s = max(job_s / cores, max(levels.values(), default=0.0))
    return {
        "cores": cores,
        "makespan_s": now,
        "starts_s": starts,
        "job_s": job_s,
        "lower_bound_s": bound_s,
        "mean_busy_cores": job_s / now if now > 0 else math.nan,
    }

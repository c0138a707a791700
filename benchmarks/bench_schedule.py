"""Benchmark (prints, not a test): a finished build replayed on more cores than it ran on.

    .venv/bin/python benchmarks/bench_schedule.py [--project .] [--fidelity default]
        [--cores 1 2 4 8 16 32] [--speed-up F]

Reads the workflow's DAG (``snakemake --dag`` in --project, on its configuration; the build must
be complete there, so the DAG is that of a build from scratch: ``--forceall``) and each job's
run time from its Snakemake benchmark file (plan.contracts.BENCHMARKS), then replays the jobs by
list scheduling (narrowbackfill.reporting.schedule) at each core count with three orders of the
ready jobs: the workflow's priorities (the rules' ``priority:``, the deposits' from
Plan.deposit_priority, the costliest first; ties in the DAG's order, as Snakemake starts them),
every deposit at 10 (the workflow before the deposits were ordered by cost) and the longest chain
first (each job's run time plus the longest chain of jobs after it). Prints, per core count, the
three makespans, the lower bound max(job-seconds / cores, critical path) and the cores kept busy
in the workflow's order; and, at the build's own --build-cores, the replay against the build's
recorded wall-clock (reporting.build_clock, over the DAG's jobs), which says how far to trust
the rest. With --speed-up F (another host's `bench_dem.py` rate / the build host's), the YADE
rules' run times are divided by F first.

A model, not a measurement: each job lasts what it lasted in the recorded build (two jobs at once
on 2 cores); on a larger host the jobs share memory bandwidth differently, and Snakemake's own
job-selection time (about a second per job) is left out. Jobs with no benchmark file (the target
rule ``all``) take no time.
"""

from __future__ import annotations

import argparse
import re
import subprocess
import sys
from pathlib import Path

import pandas as pd
import yaml

from narrowbackfill.plan.config import validate_config
from narrowbackfill.plan.contracts import BENCHMARKS, YADE_RULES
from narrowbackfill.plan.jobs import DEPOSIT_PRIORITY, Plan
from narrowbackfill.reporting.build_clock import build_clock
from narrowbackfill.reporting.report_parts import runtime_rows
from narrowbackfill.reporting.schedule import critical_chain, list_schedule, longest_path_to_end_s, topological_order

REPO = Path(__file__).resolve().parents[1]
NODE = re.compile(r'^\s*(\d+)\[label = "([^"]*)"', re.MULTILINE)
EDGE = re.compile(r"^\s*(\d+) -> (\d+)", re.MULTILINE)
RULE = re.compile(r"^rule (\w+):", re.MULTILINE)
PRIORITY = re.compile(r"^\s+priority:\s*(\d+)", re.MULTILINE)


def dag(project: Path) -> tuple[dict, dict]:
    """(node -> (rule, wildcards), node -> parent nodes) of a build from scratch in ``project``."""
    snakemake = project / ".venv" / "bin" / "snakemake"
    if not snakemake.exists():
        snakemake = REPO / ".venv" / "bin" / "snakemake"
    proc = subprocess.run(
        [str(snakemake), "--dag", "--forceall", "--nolock", "--cores", "1"],
        cwd=project,
        capture_output=True,
        text=True,
    )
    if proc.returncode != 0:
        sys.exit(f"snakemake --dag failed in {project}:\n{proc.stderr[-2000:]}")
    jobs = {}
    for node, label in NODE.findall(proc.stdout):
        rule, *pairs = label.split("\\n")
        jobs[node] = (rule, dict(pair.split(": ", 1) for pair in pairs))
    parents = {node: set() for node in jobs}
    for parent, child in EDGE.findall(proc.stdout):
        parents[child].add(parent)
    return inherit_wildcards(jobs, parents), parents


def project_plan(project: Path) -> Plan:
    """The build plan of the project's default configuration, as the workflow builds it."""
    config = yaml.safe_load((project / "config" / "config.yaml").read_text())
    validate_config(config, project / "workflow" / "schemas" / "config.schema.yaml")
    return Plan(config, root=project)


def add_deposit_edges(jobs: dict, parents: dict, plan: Plan) -> int:
    """Before the scene_angles checkpoint has run, Snakemake's DAG shows a wall run waiting for the
    checkpoint only, not for its deposit (the input function cannot resolve yet); add the deposit
    each wall run starts from (plan.jobs.Plan.translate_inputs). Returns the edges added."""
    deposits = {
        (wildcards["fidelity"], wildcards["deposit"]): node
        for node, (rule, wildcards) in jobs.items()
        if rule == "dem_deposit"
    }
    added = 0
    for node, (rule, wildcards) in jobs.items():
        if rule != "dem_translate":
            continue
        fidelity, scene, seed = wildcards["fidelity"], wildcards["scene"], int(wildcards["seed"])
        key = (plan.deposit_fidelity(fidelity, scene, seed), plan.deposit_of(scene, seed))
        if key not in deposits:
            sys.exit(f"wall run {scene} seed {seed}: its deposit {key} is not a job of the DAG")
        if deposits[key] not in parents[node]:
            parents[node].add(deposits[key])
            added += 1
    return added


def inherit_wildcards(jobs: dict, parents: dict) -> dict:
    """Snakemake's DAG labels show only the wildcards a job adds to its inputs' (a slip job shows
    none: its wall run has them all); give each job too the wildcards on which all its inputs
    agree."""
    full = {}
    for node in topological_order(parents):
        values: dict = {}
        for parent in parents[node]:
            for key, value in full[parent][1].items():
                values.setdefault(key, set()).add(value)
        inherited = {key: next(iter(found)) for key, found in values.items() if len(found) == 1}
        rule, own = jobs[node]
        full[node] = (rule, {**inherited, **own})
    return {node: full[node] for node in jobs}  # in the DAG's order, the ties' order of the replay


def rule_priorities(project: Path) -> dict:
    """rule -> the number its Snakefile rule declares as ``priority:`` (rules without one, or with
    a function, such as the deposits' Plan.deposit_priority, are left out)."""
    priorities = {}
    for path in sorted((project / "workflow" / "rules").glob("*.smk")):
        text = path.read_text()
        rules = list(RULE.finditer(text))
        ends = [match.start() for match in rules[1:]] + [len(text)] * bool(rules)
        for match, end in zip(rules, ends, strict=True):
            found = PRIORITY.search(text, match.start(), end)
            if found:
                priorities[match.group(1)] = float(found.group(1))
    return priorities


def run_times(project: Path, jobs: dict, fidelity: str) -> tuple[dict, pd.DataFrame, list]:
    """node -> run time (s) from its benchmark file; those files' rows (report_parts.runtime_rows,
    for the build's clock); and the jobs (rule, file) with no file."""
    files, missing = {}, []
    for node, (rule, wildcards) in jobs.items():
        if rule not in BENCHMARKS:
            continue
        path = project / BENCHMARKS[rule].format(**{"fidelity": fidelity, **wildcards})
        if path.exists():
            files[node] = path
        else:
            missing.append((rule, path))
    rows = runtime_rows(list(files.values()))
    seconds = dict(zip(files, rows["seconds"].astype(float), strict=True))
    return {node: seconds.get(node, 0.0) for node in jobs}, rows, missing


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--project", type=Path, default=REPO, help="the folder the build ran in")
    parser.add_argument("--fidelity", default="default", help="the build's fidelity level")
    parser.add_argument("--cores", type=int, nargs="+", default=[1, 2, 4, 8, 16, 32])
    parser.add_argument("--build-cores", type=int, default=2, help="the --cores the recorded build ran with")
    parser.add_argument("--speed-up", type=float, default=1.0, help="another host's bench_dem.py rate / the build's")
    args = parser.parse_args()

    jobs, parents = dag(args.project)
    plan = project_plan(args.project)
    add_deposit_edges(jobs, parents, plan)
    durations, rows, missing = run_times(args.project, jobs, args.fidelity)
    if missing:
        listed = "\n".join(f"  {rule}: {path}" for rule, path in missing[:10])
        sys.exit(f"{len(missing)} job(s) of the DAG have no benchmark file (is the build complete?):\n{listed}")
    if args.speed_up <= 0:
        sys.exit(f"--speed-up = {args.speed_up}; allowed: a positive ratio of bench_dem.py rates")
    for node, (rule, _) in jobs.items():
        if rule in YADE_RULES:
            durations[node] /= args.speed_up
    by_rule = rule_priorities(args.project)
    priority = {node: by_rule.get(rule, 0.0) for node, (rule, _) in jobs.items()}
    flat = dict(priority)
    for node, (rule, wildcards) in jobs.items():
        if rule == "dem_deposit":
            priority[node] = plan.deposit_priority(wildcards["fidelity"], wildcards["deposit"])
            flat[node] = DEPOSIT_PRIORITY
    levels = longest_path_to_end_s(durations, parents)
    path_s = max(levels.values())
    job_s = sum(durations.values())
    print(
        f"{len(jobs)} jobs, {job_s:.0f} job-s ({job_s / 3600:.2f} h), critical path {path_s:.0f} s "
        f"({path_s / 60:.1f} min); rule priorities {by_rule or 'none'} and the deposits' Plan.deposit_priority"
        + (f"; YADE run times divided by {args.speed_up:g}" if args.speed_up != 1.0 else "")
    )
    names = [
        f"{jobs[node][0]}[{','.join(jobs[node][1].values())}] {durations[node]:.0f} s"
        for node in critical_chain(durations, parents)
    ]
    print("critical path: " + " -> ".join(names))
    print(
        f"\n{'cores':>5s} {'the workflow':>13s} {'deposits at 10':>15s} {'longest first':>14s} "
        f"{'lower bound':>12s} {'busy':>6s}"
    )
    for cores in args.cores:
        workflow = list_schedule(durations, parents, cores, priority)
        at_ten = list_schedule(durations, parents, cores, flat)
        longest = list_schedule(durations, parents, cores, levels)
        print(
            f"{cores:5d} {workflow['makespan_s'] / 60:9.1f} min {at_ten['makespan_s'] / 60:11.1f} min "
            f"{longest['makespan_s'] / 60:10.1f} min {workflow['lower_bound_s'] / 60:8.1f} min "
            f"{workflow['mean_busy_cores'] / cores:6.0%}"
        )
    recorded = build_clock(rows, YADE_RULES)
    if recorded and args.speed_up == 1.0:
        replay = list_schedule(durations, parents, args.build_cores, priority)["makespan_s"]
        print(
            f"\nthe recorded build on {args.build_cores} cores: {recorded['wall_clock_s'] / 60:.1f} min with a job "
            f"running; the replay at {args.build_cores} cores {replay / 60:.1f} min "
            f"({replay / recorded['wall_clock_s']:.3f} x)"
        )


if __name__ == "__main__":
    main()

"""The workflow on a real SLURM (issue 8). A one-node cluster on loopback (cluster.py: munged,
slurmctld and slurmd of Debian's slurm-wlm) runs a smoke build through
workflow/profiles/slurm, in a copy of the project; the same build runs locally in another
copy. Every job must go through the scheduler and ask for the resources estimated for it,
the results must equal the local run's, and stopping the cluster must end exactly the
daemons it started and leave no trace.

The build is the smoke fidelity's DAG cut to one job or a few of every kind of DEM and
analytical job: the analytical cases, sweeps, locations and Table 2, Figure 14 (papermill),
a calibration of 2 biaxial tests (mu_s 0 and 1.5 at 20 kPa, through a config file merged
over the embedded one), its table and the scene angles, and the deposit, both wall runs and
both slip surfaces of the b = 1 m scene. Each SLURM job starts two Snakemake processes
(about 8 s of CPU) on the 2 cores, so the whole smoke report (about 90 jobs) would take
more than 10 minutes here; this cut takes about 2.

The b = 1 m scene is the copies' only wall scene, with seeds on demand (2 to 3, no futility stop:
at two seeds nothing is decided at the sequence's level), so the ensemble's DAG grows through
two rounds of the seed_round checkpoint on the scheduler (issue 29).
"""

from __future__ import annotations

import json
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(ROOT / "tests"))
sys.path.insert(0, str(ROOT / "tests" / "dem"))
import cluster  # noqa: E402
from dem_helpers import yade_available  # noqa: E402
from project import copy_project  # noqa: E402

from narrowbackfill.plan import contracts, resources, scenes  # noqa: E402

REASON = cluster.unavailable_reason() or (None if yade_available() else "YADE (Debian package) not installed")
pytestmark = [
    pytest.mark.workflow,
    pytest.mark.dem,
    pytest.mark.skipif(REASON is not None, reason=f"SLURM test skipped: {REASON}"),
]

PARTITION = "nbfill"
SMOKE = ("--config", "fidelity=smoke")
# mu_s 0 to 3.0 span every scene's declared phi (20-36 deg) at the smoke fidelity (with the held
# servo of issue 14, mu_s = 1.5 peaks near 35 deg).
OVERRIDE = {"calibration": {"mu_s": [0.0, 1.5, 3.0], "pressures": [20]}}
SCENE = "fig4_b1"
ADAPTIVE_SEEDS = {"min": 2, "max": 3, "futility": None}
TARGETS = (
    "results/analytic/table2.csv",
    *[
        f"results/analytic/cases/{case}_{kind}.csv"
        for case in ("case1", "case2")
        for kind in ("profiles", "resultants")
    ],
    *[f"results/analytic/sweeps/{sweep}.csv" for sweep in ("width", "phi", "delta")],
    *[f"results/analytic/location/{parameter}.csv" for parameter in ("phi", "delta")],
    "results/figures/fig14.png",
    "results/dem/smoke/scene_angles.csv",
    "results/dem/smoke/ensemble.csv",
    *[
        f"results/dem/smoke/scenes/{SCENE}/seed1/{stop}/{name}.json"
        for stop in ("paper", "plateau")
        for name in ("meta", "slip")
    ],
)
# The plugin checks the job states every 2 s (default 40 s) after a job has finished, and
# keeps the SLURM log of every job (default: only of failed ones) as evidence.
SLURM_ARGUMENTS = (
    "--workflow-profile",
    "workflow/profiles/slurm",
    "--slurm-init-seconds-before-status-checks",
    "2",
    "--slurm-keep-successful-logs",
)
LOCAL_ARGUMENTS = ("--workflow-profile", "workflow/profiles/default", "--cores", "2")


def project(directory: Path) -> Path:
    directory.mkdir(parents=True)
    copy_project(directory)
    (directory / "slurm_test.yaml").write_text(yaml.safe_dump(OVERRIDE))
    # One wall scene with seeds on demand: a config merged over the embedded one cannot drop the
    # other scenes, so the copy's own config says it.
    path = directory / "config/config.yaml"
    config = yaml.safe_load(path.read_text())
    config["dem"]["scenes"] = {SCENE: config["dem"]["scenes"][SCENE]}
    config["dem"]["figures"].update(width_scenes=[SCENE], phi_scenes=[SCENE])
    config["dem"]["fidelities"]["smoke"].update(seeds=ADAPTIVE_SEEDS, deposit_cut=False)
    path.write_text(yaml.safe_dump(config, sort_keys=False))
    return directory


def snakemake_command(*arguments) -> list[str]:
    return [sys.executable, "-m", "snakemake", *arguments, "--configfile", "slurm_test.yaml", *SMOKE, "--", *TARGETS]


def job_stats(log: str) -> dict:
    """Rule -> jobs a Snakemake log shows run away from the main process: one 'rule NAME:' (or
    'checkpoint NAME:') block per job. Not the first 'Job stats' table: the jobs that follow a
    checkpoint (the wall runs' deposits wait for scene_angles) join the DAG only after it ran."""
    counts = {}
    for match in re.finditer(r"^(?:rule|checkpoint) (\w+):$", log, re.M):
        counts[match.group(1)] = counts.get(match.group(1), 0) + 1
    return counts


def failed_job_logs(directory: Path) -> str:
    """The end of the SLURM log of every job that failed (the job's own Snakemake output)."""
    parts = []
    for path in sorted((directory / ".snakemake/slurm_logs").rglob("*.log")):
        text = path.read_text(errors="replace")
        if "Error in rule" in text or "Traceback" in text:
            parts.append(f"--- {path.relative_to(directory)} ---\n{text[-4000:]}")
    return "\n".join(parts)


@pytest.fixture(scope="module")
def scratch():
    """Every file of the test (cluster, both copies, caches) lives here and goes at the end."""
    directory = Path(tempfile.mkdtemp(prefix="narrowbackfill-slurm-"))
    yield directory
    shutil.rmtree(directory, ignore_errors=True)


@pytest.fixture(scope="module")
def projects(scratch):
    """Both copies of the project, taken together so that both builds run the same sources."""
    return {"slurm": project(scratch / "on-slurm"), "local": project(scratch / "local")}


@pytest.fixture(scope="module")
def slurm(scratch, slurm_timings):
    etc_before = sorted((path.name, path.stat().st_mtime) for path in cluster.SLURM_ETC.iterdir())
    running = cluster.Cluster(scratch / "cluster", partition=PARTITION).start()
    slurm_timings["cluster start"] = running.started_s
    yield {"cluster": running, "etc_before": etc_before}
    running.stop()


@pytest.fixture(scope="module")
def slurm_build(projects, slurm, scratch, slurm_timings):
    directory = projects["slurm"]
    start = time.monotonic()
    completed = slurm["cluster"].run(
        snakemake_command(*SLURM_ARGUMENTS),
        cwd=directory,
        check=False,
        timeout=900,
        env={"NARROWBACKFILL_SLURM_PARTITION": PARTITION, "XDG_CACHE_HOME": str(scratch / "cache")},
    )
    seconds = slurm_timings["build on SLURM"] = time.monotonic() - start
    log = completed.stdout + completed.stderr
    assert completed.returncode == 0, (
        f"the SLURM build failed:\n{log[-6000:]}\n{failed_job_logs(directory)}\n{slurm['cluster'].logs()}"
    )
    queue = slurm["cluster"].run(["squeue", "--noheader", "--states=all", "--format=%i|%T|%P|%j|%k|%l|%m|%C"]).stdout
    jobs = {}
    for line in queue.splitlines():
        job_id, state, partition, name, comment, limit, memory, cpus = line.strip().split("|")
        jobs[job_id] = {
            "state": state,
            "partition": partition,
            "name": name,
            "comment": comment,
            "limit": limit,
            "memory": memory,
            "cpus": cpus,
        }
    return {"dir": directory, "log": log, "seconds": seconds, "queue": jobs}


@pytest.fixture(scope="module")
def local_build(scratch, projects, slurm_build, slurm_timings):
    directory = projects["local"]
    start = time.monotonic()
    completed = subprocess.run(
        snakemake_command(*LOCAL_ARGUMENTS),
        cwd=directory,
        capture_output=True,
        text=True,
        timeout=900,
        env=cluster.clean_env({"XDG_CACHE_HOME": str(scratch / "cache")}),
    )
    assert completed.returncode == 0, f"the local build failed:\n{completed.stdout}\n{completed.stderr}"
    seconds = slurm_timings["local build"] = time.monotonic() - start
    return {"dir": directory, "log": completed.stdout + completed.stderr, "seconds": seconds}


def test_cluster_starts_in_seconds(slurm):
    assert slurm["cluster"].started_s < 30


def test_every_job_went_through_the_scheduler(slurm_build):
    log, queue = slurm_build["log"], slurm_build["queue"]
    planned = job_stats(log)
    total = sum(planned.values())
    assert {
        "dem_deposit",
        "dem_translate",
        "calibration_sample",
        "calibration_biaxial",
        "slip",
        "figure",
        "analytic_case",
    } <= set(planned)
    submitted = re.findall(r"Job (\d+) has been submitted with SLURM jobid (\d+)", log)
    assert len(submitted) == total and len({job for job, _ in submitted}) == total
    slurm_ids = {slurm_id for _, slurm_id in submitted}
    assert len(slurm_ids) == total
    run_ids = set(re.findall(r"SLURM run ID: (\S+)", log))
    assert len(run_ids) == 1
    for slurm_id in slurm_ids:  # the controller saw each one, in the partition, under the run's name
        assert queue[slurm_id]["state"] == "COMPLETED", queue[slurm_id]
        assert queue[slurm_id]["partition"] == PARTITION and queue[slurm_id]["name"] in run_ids
    # One SLURM log per job, under the rule's folder, each written by the job's own Snakemake on the node.
    logs = slurm_build["dir"] / ".snakemake/slurm_logs"
    for rule, count in planned.items():
        files = sorted((logs / f"rule_{rule}").rglob("*.log"))
        assert len(files) == count, (rule, files)
        for path in files:
            assert path.stem in slurm_ids
            assert "--executor slurm-jobstep" in path.read_text()


def parse_limit_minutes(text: str) -> float:
    days, _, clock = text.rpartition("-")
    parts = [int(part) for part in clock.split(":")]
    while len(parts) < 3:
        parts.insert(0, 0)
    hours, minutes, seconds = parts
    return (int(days or 0) * 24 + hours) * 60 + minutes + seconds / 60


def parse_memory_mb(text: str) -> float:
    number, unit = float(text[:-1]), text[-1].upper()
    return number * {"M": 1, "G": 1024, "T": 1024**2}[unit]


def test_dem_jobs_asked_for_their_estimated_resources(slurm_build):
    config = yaml.safe_load((ROOT / "config/config.yaml").read_text())
    dem, fidelity = config["dem"], config["dem"]["fidelities"]["smoke"]
    deposit = scenes.deposit_spec(dem, fidelity, dem["scenes"][SCENE]["b"], scenes.wall_seeds(dem, fidelity)[0])
    expected = {
        "rule_dem_deposit": resources.deposit_resources(deposit),
        "rule_dem_translate": resources.translate_resources(
            deposit, scenes.translate_settings(dem, fidelity, dem["scenes"][SCENE], "plateau")
        ),
        "rule_calibration_biaxial": resources.biaxial_resources(scenes.biaxial_spec(dem, fidelity, 3.0, 20, 1)),
        "rule_calibration_sample": resources.biaxial_sample_resources(scenes.biaxial_sample_spec(dem, fidelity, 20, 1)),
    }
    seen = set()
    for job in slurm_build["queue"].values():
        assert job["cpus"] == "1"
        rule = next((name for name in expected if job["comment"].startswith(name + "_")), None)
        if rule is None:
            assert parse_limit_minutes(job["limit"]) == 15  # the profile's default
            continue
        if rule == "rule_dem_translate" and "plateau" not in job["comment"]:
            continue
        if rule == "rule_calibration_biaxial" and "mu3_" not in job["comment"]:
            continue
        if rule == "rule_calibration_sample" and "p20" not in job["comment"]:
            continue
        seen.add(rule)
        assert parse_limit_minutes(job["limit"]) == expected[rule]["runtime"], job
        assert parse_memory_mb(job["memory"]) == expected[rule]["mem_mb"], job
    assert seen == set(expected)


def read_json(path: Path):
    return json.loads(path.read_text())


def stable(value):
    """A meta.json or slip.json without what differs between two identical runs: the
    wall-clock timings and the absolute folder of the deposit."""
    if isinstance(value, dict):
        return {k: stable(v) for k, v in value.items() if k not in ("timing", "dir")}
    if isinstance(value, list):
        return [stable(item) for item in value]
    return value


def npz_equal(first: Path, second: Path) -> None:
    with np.load(first) as a, np.load(second) as b:
        assert sorted(a.files) == sorted(b.files), first
        for name in a.files:
            np.testing.assert_array_equal(a[name], b[name], err_msg=f"{first}: {name}")


def test_results_equal_a_local_run(slurm_build, local_build):
    on_slurm, local = slurm_build["dir"] / "results", local_build["dir"] / "results"
    exact = sorted(
        path.relative_to(local)
        for pattern in (
            "analytic/**/*.csv",
            "calibration/smoke/*.csv",
            "calibration/biaxial/smoke/*/curve.csv",
            "dem/smoke/*.csv",
            "dem/smoke/rounds/*.json",
            "dem/smoke/scenes/*/*/*/*.csv",
            "figures/fig14.csv",
        )
        for path in local.glob(pattern)
    )
    # summary.csv is compared without its timing columns below
    exact = [relative for relative in exact if relative.name != "summary.csv"]
    assert len(exact) >= 10 + 1 + 2 + 1 + 4 + 1
    for relative in exact:
        assert (on_slurm / relative).read_bytes() == (local / relative).read_bytes(), relative
    timing = ["translate_wall_clock_s", "particle_steps_per_s_moving"]
    summaries = [pd.read_csv(folder / "dem/smoke/summary.csv").drop(columns=timing) for folder in (on_slurm, local)]
    pd.testing.assert_frame_equal(*summaries)
    deposit = Path("dem/smoke/deposits") / contracts.deposit_name(1.0, 1)
    assert (
        read_json(on_slurm / deposit / "sample.json")["state_digest"]
        == read_json(local / deposit / "sample.json")["state_digest"]
    )
    npz_equal(on_slurm / deposit / "layers.npz", local / deposit / "layers.npz")
    for stop in ("paper", "plateau"):
        run = Path("dem/smoke/scenes") / SCENE / "seed1" / stop
        npz_equal(on_slurm / run / "field.npz", local / run / "field.npz")
        for name in ("meta.json", "slip.json", "spec.json"):
            assert stable(read_json(on_slurm / run / name)) == stable(read_json(local / run / name)), run / name
    for meta in sorted(local.glob("calibration/biaxial/smoke/*/meta.json")):
        relative = meta.relative_to(local)
        assert stable(read_json(on_slurm / relative)) == stable(read_json(meta)), relative


def test_seeds_on_demand_grow_the_dag_through_the_scheduler(slurm_build):
    planned = job_stats(slurm_build["log"])
    rounds = [read_json(path) for path in sorted((slurm_build["dir"] / "results/dem/smoke/rounds").glob("*.json"))]
    # round 0 at two seeds sent the scene on, round 1 at three ended it: both on SLURM
    assert planned["seed_round"] == len(rounds) == 2
    assert rounds[0]["next_seed_counts"] == {SCENE: 3} and not rounds[0]["done"]
    assert rounds[1]["done"] and rounds[1]["scenes"][SCENE]["reason"] in {"decided", "maximum"}
    assert planned["dem_deposit"] == 3 and planned["dem_translate"] == planned["slip"] == 6
    runs = pd.read_csv(slurm_build["dir"] / "results/dem/smoke/runs.csv")
    assert sorted(set(runs["seed"])) == [1, 2, 3]


def test_stopping_ends_the_daemons_it_started_and_leaves_no_trace(slurm, slurm_build, local_build, slurm_timings):
    running = slurm["cluster"]
    pids = [process.pid for process in running.daemons.values()] + [running.holder.pid]
    namespace = running._mount_namespace(running.holder.pid)
    start = time.monotonic()
    running.stop()
    slurm_timings["cluster stop"] = time.monotonic() - start
    assert not [pid for pid in pids if cluster.alive(pid)]
    assert not [
        entry
        for entry in Path("/proc").iterdir()
        if entry.name.isdigit() and running._mount_namespace(int(entry.name)) == namespace
    ]
    # The test's slurm.conf was only ever visible inside the namespace.
    assert sorted((path.name, path.stat().st_mtime) for path in cluster.SLURM_ETC.iterdir()) == slurm["etc_before"]

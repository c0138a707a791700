"""A build killed with SIGKILL during the DEM stage, unlocked and run again, gives the bytes of an
uninterrupted build (the sync points of workflow/yade/_scene.Checkpointer, seen from Snakemake)."""

import json
import os
import random
import signal
import subprocess
import time
from pathlib import Path

import pytest
import yaml
from project import SNAKEMAKE, copy_project, snakemake

pytestmark = pytest.mark.workflow

#: One seed of a scene as wide as the widest smoke scene (its deposit is not cut from another) at
#: both stops: a deposit and two wall runs. The scene names its grain friction, so that no
#: calibration runs: the test is about the DEM stage.
SCENE, SEED, STOPS = "killed_b8", 1, ("paper", "plateau")
DEPOSIT = f"results/dem/smoke/deposits/b8_seed{SEED}"
RUNS = [f"results/dem/smoke/scenes/{SCENE}/seed{SEED}/{stop}" for stop in STOPS]
TARGETS = [f"{DEPOSIT}/sample.json", *(f"{run}/meta.json" for run in RUNS)]

#: Sync points every 2,000 steps of a smoke packing of a few hundred discs, so that a kill at a
#: random moment falls between two of them and the rerun resumes from one.
OVERLAY = {
    "dem": {
        "scenes": {SCENE: {"b": 8.0, "mu_s": 0.5}},
        "fidelities": {"smoke": {"sync_every_particle_steps": 300 * 2000}},
    }
}

#: What a run folder holds that timing does not enter: the binary outputs and the JSON markers.
#: state.yade.gz holds YADE's iterations per wall-clock second; the markers' state_digest stands
#: for it (workflow/yade/_scene.save_state_atomic).
BINARY = ("layers.npz", "profile.csv", "history.csv", "field.npz")
MARKERS = ("sample.json", "meta.json", "spec.json")


def arguments(directory):
    (directory / "overlay.yaml").write_text(yaml.safe_dump(OVERLAY))
    return [*TARGETS, "--configfile", "config/config.yaml", "overlay.yaml", "--config", "fidelity=smoke"]


def without_timing(value):
    if isinstance(value, dict):
        return {key: without_timing(item) for key, item in value.items() if key not in ("timing", "dir")}
    if isinstance(value, list):
        return [without_timing(item) for item in value]
    return value


def contents(directory):
    """Every binary output byte for byte and every marker without its timing, by path."""
    found = {}
    for folder in (DEPOSIT, *RUNS):
        for path in sorted((directory / folder).iterdir()):
            if path.name in BINARY:
                found[f"{folder}/{path.name}"] = path.read_bytes()
            elif path.name in MARKERS:
                found[f"{folder}/{path.name}"] = without_timing(json.loads(path.read_text()))
    return found


def start_build(directory):
    """The build on one core, in its own process group; its stderr is kept for a failure's message."""
    return subprocess.Popen(
        [*SNAKEMAKE, "--workflow-profile", "workflow/profiles/default", "--cores", "1", *arguments(directory)],
        cwd=directory,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,
    )


def kill_during_a_run_after_a_sync_point(directory, delay_s):
    """Start the build, wait for the first sync point of any DEM job, then SIGKILL the whole
    process group (Snakemake and YADE) delay_s later. The checkpoint's folder."""
    build = start_build(directory)
    deadline = time.monotonic() + 600
    try:
        while not (found := sorted((directory / "results/dem/smoke").glob("**/checkpoint.json"))):
            assert build.poll() is None, f"the build ended before a sync point:\n{build.stderr.read()[-3000:]}"
            assert time.monotonic() < deadline, "no sync point within 600 s"
            time.sleep(0.05)
        time.sleep(delay_s)
        assert build.poll() is None, "the build ended before the kill: nothing was interrupted"
    finally:
        os.killpg(build.pid, signal.SIGKILL)
        build.communicate()
    return found[0].parent


def job_log(run_folder):
    """The log of the job that writes a deposit or wall-run folder (workflow/rules/dem.smk)."""
    if run_folder.startswith(DEPOSIT):
        return f"logs/dem/smoke/deposit_{Path(DEPOSIT).name}.log"
    stop = Path(run_folder).name
    return f"logs/dem/smoke/translate_{SCENE}_seed{SEED}_{stop}.log"


def test_a_build_killed_during_a_dem_run_resumes_to_the_uninterrupted_bytes(tmp_path):
    # The uninterrupted build runs beside the killed one, each on one of the two cores.
    reference = copy_project(tmp_path / "uninterrupted")
    uninterrupted = start_build(reference)
    try:
        directory = copy_project(tmp_path / "killed")
        interrupted = kill_during_a_run_after_a_sync_point(directory, delay_s=random.uniform(0.0, 1.0))
        relative = interrupted.relative_to(directory).as_posix()
        assert not (interrupted / ("sample.json" if "deposits" in relative else "meta.json")).exists()
        locked = snakemake(directory, *arguments(directory), check=False)
        assert locked.returncode != 0 and "cannot be locked" in locked.stderr + locked.stdout
        snakemake(directory, "--unlock", *arguments(directory))
        snakemake(directory, *arguments(directory))
    finally:
        _, errors = uninterrupted.communicate(timeout=1200)
    assert uninterrupted.returncode == 0, f"the uninterrupted build failed:\n{errors[-3000:]}"
    log = directory / job_log(relative)
    assert "[checkpoint] resumed from" in log.read_text(), f"{log} shows no resume: the test proved nothing"
    expected, got = contents(reference), contents(directory)
    assert sorted(got) == sorted(expected)
    differing = [path for path in expected if got[path] != expected[path]]
    assert not differing, f"differ after the kill of {relative} and the resume: {differing}"

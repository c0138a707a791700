"""Sync points: a DEM run killed at a random moment and resumed gives the bytes of an
uninterrupted one, for each stage at the smoke level (workflow/yade/_scene.Checkpointer)."""

from __future__ import annotations

import json
import random
import signal
import subprocess
import time
from pathlib import Path

import pytest
from dem_helpers import SMOKE_BIAXIAL, SMOKE_DEPOSIT, SMOKE_TRANSLATE, YADE_DIR, YADE_PYTHON, run_script, write_spec

pytestmark = pytest.mark.dem

#: Sync points every 2,000 steps of a scene of about 300 discs: a smoke run of a few seconds
#: passes several, so a kill at a random moment falls between two of them.
SYNC_OFTEN = 300 * 2000

#: What each stage writes besides its completion marker, compared byte for byte, and the marker
#: (JSON), compared without its timing fields.
STAGES = {
    "deposit": {"binary": ["layers.npz"], "marker": "sample.json"},
    "biaxial": {"binary": ["curve.csv"], "marker": "meta.json"},
    "translate": {"binary": ["profile.csv", "history.csv", "field.npz"], "marker": "meta.json"},
    # the default level's wall run: a frictionless deposit's discs re-created in strips first
    "translate_strips": {"binary": ["profile.csv", "history.csv", "field.npz"], "marker": "meta.json"},
}


def without_timing(record):
    record = {key: value for key, value in record.items() if key != "timing"}
    if isinstance(record.get("deposit"), dict):  # a wall run names its deposit's folder
        record["deposit"] = {key: value for key, value in record["deposit"].items() if key != "dir"}
    return record


def command(stage, tmp_path, deposit):
    """The stage's script and arguments but --out, with a spec that syncs often."""
    if stage == "deposit":
        return "deposit.py", [
            "--spec",
            write_spec(tmp_path / "spec.json", SMOKE_DEPOSIT, sync_every_particle_steps=SYNC_OFTEN),
        ]
    if stage == "biaxial":
        return "biaxial.py", [
            "--spec",
            write_spec(tmp_path / "spec.json", SMOKE_BIAXIAL, sync_every_particle_steps=SYNC_OFTEN),
        ]
    strips = {"rebuild_strip_r_max": 4.0} if stage == "translate_strips" else {}
    spec = write_spec(
        tmp_path / "spec.json",
        SMOKE_TRANSLATE,
        wall_speed_m_s=0.001,
        history_every_m=0.0002,
        sync_every_particle_steps=SYNC_OFTEN,
        **strips,
    )
    return "translate.py", ["--spec", spec, "--deposit", deposit]


def kill_at_random_after_a_sync_point(script, args, out, delay_s):
    """Start the run, wait for its first checkpoint, then SIGKILL it delay_s later; True if it was
    still running when killed (a run that finished first proves nothing)."""
    proc = subprocess.Popen(
        [YADE_PYTHON, str(YADE_DIR / script), *map(str, args), "--out", str(out)],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
    )
    deadline = time.monotonic() + 120
    try:
        while not (out / "checkpoint.json").exists():
            assert proc.poll() is None, f"finished before a sync point:\n{proc.stderr.read()[-3000:]}"
            assert time.monotonic() < deadline, "no sync point within 120 s"
            time.sleep(0.02)
        time.sleep(delay_s)
        killed = proc.poll() is None
    finally:
        proc.send_signal(signal.SIGKILL)
        proc.communicate()
    return killed


@pytest.mark.parametrize("stage", sorted(STAGES))
def test_a_run_killed_at_a_random_moment_resumes_to_the_uninterrupted_bytes(stage, request, tmp_path):
    deposit = request.getfixturevalue("frictionless_deposit" if stage == "translate_strips" else "deposit_copy")
    script, args = command(stage, tmp_path, deposit)
    reference, out = tmp_path / "reference", tmp_path / "interrupted"
    uninterrupted = run_script(script, *args, "--out", reference, timeout=180)
    syncs = uninterrupted.stderr.count("[checkpoint] sync point at step")
    assert syncs >= 3, f"the reference passed {syncs} sync points; the test needs several"
    delay_s = random.Random().uniform(0.0, 1.5)
    if not kill_at_random_after_a_sync_point(script, args, out, delay_s):
        pytest.skip(f"the run finished within {delay_s:.2f} s of its first sync point, before the kill")
    assert not (out / STAGES[stage]["marker"]).exists(), "a killed run leaves nothing that looks finished"
    resumed = run_script(script, *args, "--out", out, timeout=180)
    assert "resumed from checkpoint" in resumed.stderr, f"killed {delay_s:.2f} s after the first sync point"
    for name in STAGES[stage]["binary"]:
        assert (reference / name).read_bytes() == (out / name).read_bytes(), f"{name}, killed {delay_s:.2f} s in"
    first = json.loads((reference / STAGES[stage]["marker"]).read_text())
    second = json.loads((out / STAGES[stage]["marker"]).read_text())
    assert without_timing(first) == without_timing(second), f"killed {delay_s:.2f} s after the first sync point"
    assert second["timing"]["resumed"] == 1
    assert not list(out.glob("checkpoint*")), "checkpoints are removed once the run is complete"


def test_the_sync_interval_is_part_of_the_result(deposit_copy, tmp_path):
    """A reload reorders the contacts, so the sync points change the trajectory in its last bits:
    the interval is a spec key like any other, not a setting without effect."""
    runs = {}
    for every in (SYNC_OFTEN, 1e13):
        spec = write_spec(
            tmp_path / f"spec_{every:g}.json",
            SMOKE_TRANSLATE,
            wall_speed_m_s=0.001,
            history_every_m=0.0002,
            sync_every_particle_steps=every,
        )
        out = tmp_path / f"every_{every:g}"
        run_script("translate.py", "--spec", spec, "--deposit", deposit_copy, "--out", out)
        runs[every] = (out / "history.csv").read_bytes()
    assert runs[SYNC_OFTEN] != runs[1e13]


def test_checkpoint_record_names_the_state_and_its_digest(deposit_copy, tmp_path):
    script, args = command("translate", tmp_path, deposit_copy)
    out = tmp_path / "run"
    kill_at_random_after_a_sync_point(script, args, out, 0.0)
    record = json.loads((out / "checkpoint.json").read_text())
    assert len(record["state_sha256"]) == 64 and len(record["state_digest"]) == 64
    assert (out / record["state"]).exists()
    assert record["progress"]["sync_iter"] == record["iter"]
    assert Path(record["state"]).name == f"checkpoint-{record['iter']:012d}.yade.gz"

"""End-to-end DEM smoke tests: they run workflow/yade/*.py with Debian's python and YADE."""

from __future__ import annotations

import csv
import json
import os
import signal
import subprocess
import time
from pathlib import Path

import numpy as np
import pytest
from dem_helpers import SMOKE_DEPOSIT, SMOKE_TRANSLATE, YADE_DIR, YADE_PYTHON, run_script, write_spec

pytestmark = pytest.mark.dem

PROFILE_COLUMNS = ["wall", "zone", "z_top_m", "z_bottom_m", "z_centre_m", "sigma_x_kPa", "tau_kPa", "contacts"]
HISTORY_COLUMNS = ["step", "time_s", "wall_displacement_m", "wall_force_kN_per_m", "resultant_height_m", "phase"]


def read_csv(path):
    with open(path, newline="") as handle:
        return list(csv.DictReader(handle))


def load_json(path):
    return json.loads(Path(path).read_text())


def strip_timing(obj):
    obj = dict(obj)
    obj.pop("timing", None)
    if "deposit" in obj:
        obj["deposit"] = {k: v for k, v in obj["deposit"].items() if k != "dir"}
    return obj


# --- outputs --------------------------------------------------------------------------


def test_deposit_outputs(smoke_deposit):
    out = smoke_deposit["dir"]
    assert sorted(p.name for p in out.iterdir()) == [
        "layers.npz",
        "sample.json",
        "state.yade.gz",
    ]  # no checkpoints left
    sample = load_json(out / "sample.json")
    spec = load_json(SMOKE_DEPOSIT)
    assert sample["complete"] is True
    for key, value in spec.items():
        assert sample["spec"][key] == value
    for key in (
        "n_particles",
        "gamma_kN_m3",
        "porosity",
        "seed",
        "density_kg_m3",
        "steps",
        "dt_s",
        "unbalanced_force",
        "timing",
    ):
        assert key in sample
    assert sample["gamma_kN_m3"] == pytest.approx(spec["gamma_target_kN_m3"], rel=0.02)
    assert 0.1 < sample["porosity"] < 0.35
    assert sample["unbalanced_force"] <= spec["tolerance"]
    assert sample["n_contacts"] > sample["n_particles"]  # the saved state keeps its contacts
    assert sample["n_cushion"] > 0 and sample["n_fill"] > 100
    layers = np.load(out / "layers.npz")
    assert layers["id"].size == sample["n_particles"]
    assert set(layers["layer"].tolist()) == set(range(spec["n_layers"]))
    # the suite's budget in host-independent units: about a minute of YADE at 1e6 particle-steps/s
    assert sample["steps"] * sample["n_particles"] < 6e7
    assert "[deposit]" in smoke_deposit["stderr"] and "ETA" in smoke_deposit["stderr"]


def test_translate_outputs(smoke_translate, smoke_deposit):
    out = smoke_translate["dir"]
    assert sorted(p.name for p in out.iterdir()) == ["field.npz", "history.csv", "meta.json", "profile.csv"]
    spec = load_json(SMOKE_TRANSLATE)
    meta = load_json(out / "meta.json")
    sample = load_json(smoke_deposit["dir"] / "sample.json")
    n_zones = spec["n_zones"]

    profile = read_csv(out / "profile.csv")
    assert list(profile[0].keys()) == PROFILE_COLUMNS
    assert len(profile) == 2 * n_zones
    assert [r["wall"] for r in profile] == ["retaining"] * n_zones + ["stable"] * n_zones
    assert [int(r["zone"]) for r in profile[:n_zones]] == list(range(n_zones))
    assert float(profile[0]["z_top_m"]) == 0.0
    assert float(profile[n_zones - 1]["z_bottom_m"]) == pytest.approx(sample["H_m"])
    assert all(float(r["sigma_x_kPa"]) >= 0 for r in profile)

    history = read_csv(out / "history.csv")
    columns = list(history[0].keys())
    assert columns[:6] == HISTORY_COLUMNS
    assert columns[-n_zones:] == [f"sigma_x_kPa_zone{z:02d}" for z in range(n_zones)]
    phases = [r["phase"] for r in history]
    assert phases[0] == "at_rest" and phases[-1] == "relaxing" and "moving" in phases
    assert phases == sorted(phases, key=["at_rest", "moving", "relaxing"].index)
    moving = [r for r in history if r["phase"] == "moving"]
    assert float(moving[-1]["wall_displacement_m"]) == pytest.approx(spec["displacement_m"])
    expected_rows = spec["displacement_m"] / spec["history_every_m"]
    assert abs(len(moving) - expected_rows) <= 2
    steps = [int(r["step"]) for r in history]
    assert steps == sorted(steps)

    field = np.load(out / "field.npz")
    n = meta["n_particles"]
    assert field["position0"].shape == (n, 2) and field["displacement"].shape == (n, 2)
    assert field["radius"].shape == (n,) and field["fixed"].dtype == bool
    assert field["layer"].shape == (n,) and field["layer"].min() >= 0
    assert float(field["wall_displacement"]) == pytest.approx(spec["displacement_m"])
    assert np.all(field["displacement"][field["fixed"]] == 0.0)

    assert meta["complete"] is True
    assert meta["contacts_at_load"] == sample["n_contacts"]
    for key, value in spec.items():
        assert meta["spec"][key] == value
    for key in (
        "seed",
        "yade_version",
        "n_particles",
        "gamma_kN_m3",
        "porosity",
        "dt_s",
        "steps",
        "unbalanced_force",
        "timing",
        "inertial_number",
        "plateau",
        "wall_force_end_of_motion_kN_per_m",
        "wall_force_relaxed_kN_per_m",
        "mobilised_wall_friction",
        "K0",
    ):
        assert key in meta, key
    assert meta["yade_version"] == "2023.02a"
    assert set(meta["steps"]) >= {"at_rest", "moving", "relaxing", "total"}
    for phase in ("at_rest", "moving", "relaxing"):
        assert meta["timing"]["phases"][phase]["particle_steps_per_s"] > 0
    assert meta["unbalanced_force"]["relaxed"] <= spec["tolerance"]
    assert isinstance(meta["plateau"]["reached"], bool)
    assert meta["steps"]["total"] * meta["n_particles"] < 1e7  # seconds of YADE at 1e6 particle-steps/s


def test_zone_forces_sum_to_wall_force(smoke_translate):
    out = smoke_translate["dir"]
    meta = load_json(out / "meta.json")
    profile = read_csv(out / "profile.csv")
    for wall in ("retaining", "stable"):
        rows = [r for r in profile if r["wall"] == wall]
        dz = float(rows[0]["z_bottom_m"]) - float(rows[0]["z_top_m"])
        zone_sum = sum(float(r["sigma_x_kPa"]) * dz for r in rows)  # kN/m
        relaxed = meta["relaxed"][wall]
        assert zone_sum == pytest.approx(relaxed["normal_force_kN_per_m"], rel=1e-9)
        # zones + cushion contacts = the force YADE applied to the wall body
        assert zone_sum + relaxed["below_fill_normal_force_kN_per_m"] == pytest.approx(
            relaxed["engine_normal_force_kN_per_m"], rel=1e-9
        )
        shear_sum = sum(float(r["tau_kPa"]) * dz for r in rows)
        assert shear_sum == pytest.approx(relaxed["shear_force_kN_per_m"], rel=1e-9, abs=1e-12)
    history = read_csv(out / "history.csv")
    last = history[-1]
    dz = meta["H_m"] / meta["spec"]["n_zones"]
    zones = [float(v) for k, v in last.items() if k.startswith("sigma_x_kPa_zone")]
    assert sum(zones) * dz == pytest.approx(float(last["wall_force_kN_per_m"]), rel=1e-9)
    assert float(last["wall_force_kN_per_m"]) == pytest.approx(meta["wall_force_relaxed_kN_per_m"], rel=1e-12)


def test_at_rest_pressure_grows_with_depth_below_overburden(smoke_translate):
    meta = load_json(smoke_translate["dir"] / "meta.json")
    gamma, H = meta["gamma_kN_m3"], meta["H_m"]
    for wall in ("retaining", "stable"):
        sigma = np.array(meta["at_rest"][wall]["sigma_x_kPa"])
        half = sigma.size // 2
        assert sigma[:half].mean() < sigma[half:].mean()
        # integrated from the top: at most the overburden gamma z (K <= 1) at mid and full depth
        dz = H / sigma.size
        for k in (half, sigma.size):
            depth = k * dz
            assert sigma[:k].sum() * dz < 0.5 * gamma * depth**2
    assert 0.2 < meta["K0"] < 1.0


def test_wall_force_falls_during_translation(smoke_translate):
    meta = load_json(smoke_translate["dir"] / "meta.json")
    history = read_csv(smoke_translate["dir"] / "history.csv")
    e0 = meta["at_rest"]["retaining"]["normal_force_kN_per_m"]
    moving = [float(r["wall_force_kN_per_m"]) for r in history if r["phase"] == "moving"]
    assert meta["wall_force_end_of_motion_kN_per_m"] < 0.8 * e0
    assert meta["wall_force_relaxed_kN_per_m"] < 0.9 * e0
    assert np.mean(moving[-5:]) < np.mean(moving[:2])
    # active state: the fill drags the retaining wall downwards
    assert meta["relaxed"]["retaining"]["mobilised_friction"] > 0


def test_contact_stiffness_is_series_rule():
    proc = run_script("contact_stiffness.py", "--spec", SMOKE_DEPOSIT)
    result = json.loads(proc.stdout)
    for pair in ("particle_particle", "particle_wall"):
        for k in ("kn", "ks"):
            assert result[pair][f"{k}_measured_N_m"] == pytest.approx(result[pair][f"{k}_series_rule_N_m"], rel=1e-6)
    assert result["particle_particle"]["kn_measured_N_m"] == pytest.approx(37.5e6, rel=1e-6)


# --- determinism ----------------------------------------------------------------------


def test_determinism_two_runs_identical(smoke_deposit, smoke_translate, tmp_path):
    deposit2, translate2 = tmp_path / "deposit", tmp_path / "translate"
    run_script("deposit.py", "--spec", SMOKE_DEPOSIT, "--out", deposit2)
    run_script("translate.py", "--spec", SMOKE_TRANSLATE, "--deposit", deposit2, "--out", translate2)
    first, second = smoke_deposit["dir"], deposit2
    # state.yade.gz holds YADE's wall-clock 'speed': compared through sample.json's
    # state_digest (positions, velocities, contact forces) instead of its bytes
    assert (first / "layers.npz").read_bytes() == (second / "layers.npz").read_bytes()
    assert strip_timing(load_json(first / "sample.json")) == strip_timing(load_json(second / "sample.json"))
    first = smoke_translate["dir"]
    for name in ("profile.csv", "history.csv", "field.npz"):
        assert (first / name).read_bytes() == (translate2 / name).read_bytes(), name
    assert strip_timing(load_json(first / "meta.json")) == strip_timing(load_json(translate2 / "meta.json"))


#: state_digest of the smoke deposit (workflow/yade/smoke_deposit.json) as YADE 2023.02a-1 of
#: Debian 12 on this project's x86-64 hosts computed it on 2026-12-19. The same binary on the same
#: host repeats it bit for bit (the test above); across hosts a different CPU or libm may change
#: the last bit of a force sum, and a chaotic packing grows it, so a difference is reported, not
#: failed.
SMOKE_DEPOSIT_DIGEST = "68c8a2e199c2c8c996af902465e4902b9abe9a0cdc3e67357ed63240d6cf5cbc"


def test_the_smoke_deposit_digest_against_this_projects_hosts(smoke_deposit):
    digest = load_json(Path(smoke_deposit["dir"]) / "sample.json")["state_digest"]
    if digest != SMOKE_DEPOSIT_DIGEST:
        import platform
        import warnings

        warnings.warn(
            f"the smoke deposit's state digest {digest[:16]}... differs from this project's hosts' "
            f"{SMOKE_DEPOSIT_DIGEST[:16]}... on {platform.processor() or platform.machine()}: results repeat on "
            "this host but not bit for bit across hosts",
            stacklevel=1,
        )
    assert len(digest) == 64


# --- reliability ----------------------------------------------------------------------


def listening_socket_inodes():
    inodes = set()
    for table in ("/proc/net/tcp", "/proc/net/tcp6"):
        try:
            lines = Path(table).read_text().splitlines()[1:]
        except OSError:
            continue
        for line in lines:
            fields = line.split()
            if fields[3] == "0A":  # TCP_LISTEN
                inodes.add(fields[9])
    return inodes


def process_socket_inodes(pid):
    inodes = set()
    fd_dir = Path(f"/proc/{pid}/fd")
    for fd in fd_dir.iterdir():
        try:
            target = os.readlink(fd)
        except OSError:
            continue
        if target.startswith("socket:["):
            inodes.add(target[len("socket:[") : -1])
    return inodes


#: Sync points every 2,000 steps of the 262-disc smoke scene: a run of a few seconds syncs often.
SYNC_OFTEN = 262 * 2000


def start_translate(spec_path, deposit, out):
    return subprocess.Popen(
        [
            YADE_PYTHON,
            str(YADE_DIR / "translate.py"),
            "--spec",
            str(spec_path),
            "--deposit",
            str(deposit),
            "--out",
            str(out),
        ],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )


def test_resume_after_kill_and_no_listening_socket(deposit_copy, tmp_path):
    spec = write_spec(
        tmp_path / "slow.json",
        SMOKE_TRANSLATE,
        wall_speed_m_s=0.001,
        history_every_m=0.0002,
        sync_every_particle_steps=SYNC_OFTEN,
    )
    out = tmp_path / "translate"
    proc = start_translate(spec, deposit_copy, out)
    checked = 0
    deadline = time.monotonic() + 120
    try:
        while not (out / "checkpoint.json").exists():
            assert proc.poll() is None, f"finished before a checkpoint:\n{proc.stderr.read()}"
            assert time.monotonic() < deadline, "no checkpoint within 120 s"
            mine = process_socket_inodes(proc.pid)
            assert not (mine & listening_socket_inodes()), "the job listens on a TCP port"
            checked += 1
            time.sleep(0.05)
        time.sleep(0.2)
        mine = process_socket_inodes(proc.pid)
        assert not (mine & listening_socket_inodes())
    finally:
        proc.send_signal(signal.SIGKILL)
        proc.communicate()
    assert checked > 0
    assert not (out / "meta.json").exists()  # a killed run leaves nothing that looks finished
    resumed = run_script("translate.py", "--spec", spec, "--deposit", deposit_copy, "--out", out)
    assert "resumed from checkpoint" in resumed.stderr
    meta = load_json(out / "meta.json")
    assert meta["complete"] and meta["timing"]["resumed"] == 1
    assert meta["wall_displacement_m"] == pytest.approx(0.004)
    assert not list(out.glob("checkpoint*"))


def kill_after_first_checkpoint(spec, deposit, out):
    proc = start_translate(spec, deposit, out)
    deadline = time.monotonic() + 120
    try:
        while not (out / "checkpoint.json").exists():
            assert proc.poll() is None, f"finished before a checkpoint:\n{proc.stderr.read()}"
            assert time.monotonic() < deadline, "no checkpoint within 120 s"
            time.sleep(0.05)
    finally:
        proc.send_signal(signal.SIGKILL)
        proc.communicate()


@pytest.mark.parametrize("damage", ["truncated", "emptied"])
def test_a_damaged_checkpoint_is_discarded_and_the_run_gives_the_same_bytes(deposit_copy, tmp_path, damage):
    spec = write_spec(
        tmp_path / "slow.json",
        SMOKE_TRANSLATE,
        wall_speed_m_s=0.001,
        history_every_m=0.0002,
        sync_every_particle_steps=SYNC_OFTEN,
    )
    reference, out = tmp_path / "reference", tmp_path / "translate"
    run_script("translate.py", "--spec", spec, "--deposit", deposit_copy, "--out", reference)
    kill_after_first_checkpoint(spec, deposit_copy, out)
    record = load_json(out / "checkpoint.json")
    assert len(record["state_sha256"]) == 64
    state = out / record["state"]
    # a power cut during the write: the state file is cut short, or its data never reached the disk
    state.write_bytes(state.read_bytes()[: state.stat().st_size // 2] if damage == "truncated" else b"")
    rerun = run_script("translate.py", "--spec", spec, "--deposit", deposit_copy, "--out", out)
    assert "discarding a damaged checkpoint" in rerun.stderr and "resumed from checkpoint" not in rerun.stderr
    # started again from the deposit, the run is the uninterrupted one, byte for byte
    for name in ("profile.csv", "history.csv", "field.npz"):
        assert (reference / name).read_bytes() == (out / name).read_bytes(), name
    assert strip_timing(load_json(reference / "meta.json")) == strip_timing(load_json(out / "meta.json"))
    assert load_json(out / "meta.json")["timing"]["resumed"] == 0


def test_layers_before_the_last_two_settle_to_layer_tolerance(smoke_deposit, tmp_path):
    strict = load_json(Path(smoke_deposit["dir"]) / "sample.json")
    spec = write_spec(tmp_path / "loose_layers.json", SMOKE_DEPOSIT, layer_tolerance=0.01)
    out = tmp_path / "deposit"
    run_script("deposit.py", "--spec", spec, "--out", out)
    loose = load_json(out / "sample.json")
    phases = {phase["phase"]: phase for phase in loose["phase_steps"]}
    tolerance = loose["spec"]["tolerance"]
    assert tolerance < phases["layer 1/3"]["unbalanced_force"] <= 0.01
    # the last layer is sized from a settled column, and brings the whole column to tolerance
    for name in ("layer 2/3", "layer 3/3", "trim", "rescale"):
        assert phases[name]["unbalanced_force"] <= tolerance
    # the same first layer, stopped at the looser criterion: never later than the strict one
    strict_layer_1 = next(phase for phase in strict["phase_steps"] if phase["phase"] == "layer 1/3")
    assert phases["layer 1/3"]["steps"] < strict_layer_1["steps"]
    assert loose["porosity"] == pytest.approx(strict["porosity"], abs=0.02)
    assert loose["highest_disc_top_m"] >= loose["fill_top_m"]


def test_blow_up_is_detected(deposit_copy, tmp_path):
    spec = write_spec(tmp_path / "absurd.json", SMOKE_TRANSLATE, dt_safety=50)
    out = tmp_path / "translate"
    proc = run_script("translate.py", "--spec", spec, "--deposit", deposit_copy, "--out", out, check=False, timeout=120)
    assert proc.returncode == 3, proc.stderr[-2000:]
    assert "blow-up at step" in proc.stderr
    assert not (out / "meta.json").exists()


@pytest.mark.parametrize(
    "script, changes, words",
    [
        ("deposit.py", {"radius_min_m": -0.03}, ["radius_min_m", "-0.03", "allowed"]),
        ("deposit.py", {"speed": 1}, ["unknown key 'speed'"]),
        ("translate.py", {"n_zones": 0}, ["n_zones", "0", "[1, 1000]"]),
    ],
)
def test_bad_spec_refused_before_simulation(script, changes, words, smoke_deposit, tmp_path):
    base = SMOKE_DEPOSIT if script == "deposit.py" else SMOKE_TRANSLATE
    spec = write_spec(tmp_path / "bad.json", base, **changes)
    out = tmp_path / "out"
    args = ["--spec", spec, "--out", out]
    if script == "translate.py":
        args += ["--deposit", smoke_deposit["dir"]]
    proc = run_script(script, *args, check=False, timeout=60)
    assert proc.returncode == 2
    for word in words:
        assert word in proc.stderr
    assert "Using python version" not in proc.stdout + proc.stderr  # YADE never imported
    assert not out.exists() or not any(out.iterdir())

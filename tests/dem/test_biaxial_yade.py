"""Smoke tests of workflow/yade/biaxial.py (periodic 2-D biaxial test) with Debian's python
and YADE: outputs, servo, determinism, refusals, blow-up guard. About 25 s in total."""

from __future__ import annotations

import csv
import json
import math
import time
from pathlib import Path

import pytest
from dem_helpers import SMOKE_BIAXIAL as SMOKE_BIAXIAL_PATH
from dem_helpers import run_script, yade_available

from narrowbackfill.dem import biaxial

pytestmark = pytest.mark.dem

# About 320 discs (paper radii), 3 % axial strain at inertial number 1e-3: ~5-10 s.
SMOKE_BIAXIAL = json.loads(SMOKE_BIAXIAL_PATH.read_text())
COLUMNS = ["axial_strain", "volumetric_strain", "sigma_1_kPa", "sigma_3_kPa", "q_kPa", "p_kPa"]


def write(path, spec):
    Path(path).write_text(json.dumps(spec))
    return path


def read_curve(path):
    with open(path, newline="") as handle:
        rows = list(csv.DictReader(handle))
    return {key: [float(r[key]) for r in rows] for key in rows[0]}


def without_timing(meta):
    return {k: v for k, v in meta.items() if k != "timing"}


@pytest.fixture(scope="module")
def smoke_runs(tmp_path_factory):
    if not yade_available():
        pytest.skip("YADE (Debian package) not installed")
    runs = []
    for name in ("a", "b"):
        out = tmp_path_factory.mktemp(f"biaxial_{name}")
        spec = write(out.parent / f"spec_{name}.json", SMOKE_BIAXIAL)
        start = time.monotonic()
        proc = run_script("biaxial.py", "--spec", spec, "--out", out, timeout=120)
        runs.append({"dir": out, "seconds": time.monotonic() - start, "stderr": proc.stderr})
    return runs


def test_outputs_complete_and_finite(smoke_runs):
    out = smoke_runs[0]["dir"]
    assert sorted(p.name for p in out.iterdir()) == ["curve.csv", "meta.json"]  # no checkpoints
    curve = read_curve(out / "curve.csv")
    for key in COLUMNS:
        assert key in curve
        assert all(math.isfinite(v) for v in curve[key]), key
    n = SMOKE_BIAXIAL["output_points"]
    assert len(curve["axial_strain"]) == n + 1
    assert curve["axial_strain"][0] == 0.0
    steps = [b - a for a, b in zip(curve["axial_strain"], curve["axial_strain"][1:])]
    de = SMOKE_BIAXIAL["axial_strain_max"] / n
    assert all(abs(s - de) < 0.02 * de for s in steps)  # regular strain intervals
    assert curve["axial_strain"][-1] == pytest.approx(SMOKE_BIAXIAL["axial_strain_max"], rel=1e-3)
    for s1, s3, q, p in zip(curve["sigma_1_kPa"], curve["sigma_3_kPa"], curve["q_kPa"], curve["p_kPa"]):
        assert q == pytest.approx(0.5 * (s1 - s3), rel=1e-9, abs=1e-9)
        assert p == pytest.approx(0.5 * (s1 + s3), rel=1e-9)


def test_loading_mobilises_shear_at_constant_lateral_stress(smoke_runs):
    curve = read_curve(smoke_runs[0]["dir"] / "curve.csv")
    p0 = SMOKE_BIAXIAL["confining_kPa"]
    assert curve["sigma_1_kPa"][0] == pytest.approx(p0, rel=0.02)  # isotropic start
    assert curve["sigma_3_kPa"][0] == pytest.approx(p0, rel=0.02)
    loaded = curve["q_kPa"][len(curve["q_kPa"]) // 3 :]
    assert min(loaded) > 0 and max(curve["q_kPa"]) > 0.1 * p0
    s3 = curve["sigma_3_kPa"][1:]
    assert sum(s3) / len(s3) == pytest.approx(p0, rel=0.005)
    assert max(abs(v / p0 - 1) for v in s3) < 0.01


def test_the_lateral_servo_holds_sigma_3_within_one_percent(smoke_runs):
    meta = json.loads((smoke_runs[0]["dir"] / "meta.json").read_text())
    held = meta["sigma_3_held"]
    assert held["samples"] == meta["steps"]["loading"] // 7 > 500  # every 7th loading step
    assert held["tolerance"] == 0.01
    assert held["max_abs_rel_deviation"] <= 0.01
    assert abs(held["mean_rel_deviation"]) < 0.005 and held["rms_rel_deviation"] < 0.005
    assert held["fraction_at_rate_cap"] < 0.01
    assert held["min_kPa"] <= held["mean_kPa"] <= held["max_kPa"]


def test_a_servo_that_does_not_hold_sigma_3_fails_the_test(tmp_path):
    """YADE's default growDamping with a stress update every 5 steps: sigma_3 swings by some 5 %
    on the smoke sample and the peak comes out 4 deg high; the test stops on the first sample
    beyond the tolerance instead of reporting the servo as a friction angle."""
    if not yade_available():
        pytest.skip("YADE (Debian package) not installed")
    spec = write(
        tmp_path / "spec.json", {**SMOKE_BIAXIAL, "lateral_servo_damping": 0.25, "lateral_servo_update_steps": 5}
    )
    proc = run_script("biaxial.py", "--spec", spec, "--out", tmp_path / "out", check=False, timeout=120)
    assert proc.returncode == 3
    assert "sigma_3_tolerance" in proc.stderr and "does not hold it" in proc.stderr
    assert not (tmp_path / "out" / "meta.json").exists()


def test_meta(smoke_runs):
    meta = json.loads((smoke_runs[0]["dir"] / "meta.json").read_text())
    assert meta["complete"] is True and meta["stage"] == "biaxial"
    for key, value in SMOKE_BIAXIAL.items():
        assert meta["spec"][key] == value
    assert 250 < meta["n_particles"] < 400
    assert 0.1 < meta["porosity_after_compression"] < 0.3
    assert meta["dt_s"] > 0 and meta["yade_version"]
    assert set(meta["steps"]) == {"compression", "friction", "loading", "total", "this_job"}
    assert meta["steps"]["this_job"] == meta["steps"]["total"] and meta["sample"] is None  # one process
    assert meta["contacts_updated_at_friction_change"] > 0
    # Table 1 in series at every contact, whatever the radii: 37.5 and 31.25 MN/m
    assert meta["contact_stiffness_N_m"]["kn"] == pytest.approx([37.5e6, 37.5e6])
    assert meta["contact_stiffness_N_m"]["ks"] == pytest.approx([31.25e6, 31.25e6])
    assert meta["inertial_number"] == pytest.approx(1e-3)
    peak, res = meta["peak"], meta["residual"]
    assert 0 < peak["q_over_p"] < 1 and peak["phi_deg"] == pytest.approx(math.degrees(math.asin(peak["q_over_p"])))
    assert res["window_axial_strain"] == pytest.approx([0.024, 0.03])
    assert res["n_rows"] == 7 and res["q_over_p"] <= peak["q_over_p"]
    assert meta["timing"]["particle_steps_per_s"] > 0
    assert "[loading]" in smoke_runs[0]["stderr"] and "ETA" in smoke_runs[0]["stderr"]


def test_deterministic_for_a_seed(smoke_runs):
    a, b = (run["dir"] for run in smoke_runs)
    assert (a / "curve.csv").read_bytes() == (b / "curve.csv").read_bytes()
    meta_a = json.loads((a / "meta.json").read_text())
    meta_b = json.loads((b / "meta.json").read_text())
    assert without_timing(meta_a) == without_timing(meta_b)


SAMPLE_KEYS = [key for key in SMOKE_BIAXIAL if key not in biaxial.LOADING_KEYS]


@pytest.fixture(scope="module")
def shared_sample(tmp_path_factory):
    """One compressed sample and two tests (mu_s 1.5 and 0.3) started from it."""
    if not yade_available():
        pytest.skip("YADE (Debian package) not installed")
    root = tmp_path_factory.mktemp("shared")
    sample = root / "sample"
    spec = write(root / "sample.json", {key: SMOKE_BIAXIAL[key] for key in SAMPLE_KEYS})
    run_script("biaxial.py", "--spec", spec, "--out", sample, "--compress-only", timeout=120)
    tests = {}
    for mu_s in (1.5, 0.3):
        out = root / f"mu{mu_s:g}"
        test_spec = write(root / f"test_{mu_s:g}.json", {**SMOKE_BIAXIAL, "mu_s": mu_s})
        run_script("biaxial.py", "--spec", test_spec, "--sample", sample, "--out", out, timeout=120)
        tests[mu_s] = json.loads((out / "meta.json").read_text())
    return {"dir": sample, "meta": json.loads((sample / "sample.json").read_text()), "tests": tests}


def test_a_shared_sample_is_compressed_once_for_every_mu_s(shared_sample, smoke_runs):
    sample, tests = shared_sample["meta"], shared_sample["tests"]
    assert sample["complete"] and sample["stage"] == "biaxial_sample"
    assert sorted(p.name for p in shared_sample["dir"].iterdir()) == ["sample.json", "state.yade.gz"]
    one_run = json.loads((smoke_runs[0]["dir"] / "meta.json").read_text())
    # the same compression as a test run in one process: same steps, same porosity
    assert sample["steps"] == one_run["steps"]["compression"]
    assert sample["porosity"] == pytest.approx(one_run["porosity_after_compression"], abs=1e-9)
    for mu_s, meta in tests.items():
        assert meta["mu_s"] == mu_s and meta["sample"]["steps"] == sample["steps"]
        assert meta["steps"]["this_job"] == meta["steps"]["friction"] + meta["steps"]["loading"]
        assert meta["steps"]["total"] == sample["steps"] + meta["steps"]["this_job"]
    # friction still orders the strength
    assert tests[1.5]["peak"]["q_over_p"] > tests[0.3]["peak"]["q_over_p"]


def test_a_test_refuses_a_sample_of_another_spec(shared_sample, tmp_path):
    spec = write(tmp_path / "spec.json", {**SMOKE_BIAXIAL, "confining_kPa": 40.0})
    proc = run_script(
        "biaxial.py",
        "--spec",
        spec,
        "--sample",
        shared_sample["dir"],
        "--out",
        tmp_path / "out",
        check=False,
        timeout=60,
    )
    assert proc.returncode == 2
    assert "'confining_kPa'" in proc.stderr and "compressed for another test" in proc.stderr
    assert not (tmp_path / "out" / "meta.json").exists()


@pytest.mark.parametrize(
    "change, key",
    [({"mu_s": -0.5}, "mu_s"), ({"shape": "disc"}, "shape"), ({"rolling_resistance": 0.2}, "rolling_resistance")],
)
def test_bad_spec_refused_fast(tmp_path, change, key):
    if not yade_available():
        pytest.skip("YADE (Debian package) not installed")
    spec = write(tmp_path / "spec.json", {**SMOKE_BIAXIAL, **change})
    proc = run_script("biaxial.py", "--spec", spec, "--out", tmp_path / "out", check=False)
    assert proc.returncode == 2
    assert f"'{key}'" in proc.stderr
    assert "Using python version" not in proc.stdout + proc.stderr  # refused before YADE is imported
    assert not (tmp_path / "out" / "meta.json").exists()


def test_blow_up_is_detected(tmp_path):
    if not yade_available():
        pytest.skip("YADE (Debian package) not installed")
    spec = write(tmp_path / "spec.json", {**SMOKE_BIAXIAL, "dt_safety": 5.0})
    proc = run_script("biaxial.py", "--spec", spec, "--out", tmp_path / "out", check=False, timeout=60)
    assert proc.returncode == 3
    assert "blow-up" in proc.stderr
    assert not (tmp_path / "out" / "meta.json").exists()


@pytest.mark.skipif(not yade_available(), reason="YADE (Debian package yade) not installed")
def test_contacts_across_the_periodic_boundary_shear_only_with_relative_motion():
    """The biaxial's contact law (ViscEl gets the shift velocity's sign wrong in 2023.02a)."""
    import os
    import subprocess

    from dem_helpers import YADE_PYTHON

    probe = Path(__file__).with_name("periodic_shear_probe.py")
    out = subprocess.run(
        [YADE_PYTHON, str(probe)],
        capture_output=True,
        text=True,
        timeout=120,
        env={**os.environ, "OMP_NUM_THREADS": "1"},
    )
    assert out.returncode == 0, out.stderr[-2000:]
    result = json.loads(out.stdout.strip().splitlines()[-1])
    expected = result["sliding"]["expected_sliding_N"]  # ks |shiftVel| dt steps = 312.5 N
    assert result["still"]["shear_N"] < 0.1 * expected
    assert result["sliding"]["shear_N"] == pytest.approx(expected, rel=0.1)
    # Table 1 in series at every contact: 37.5 and 31.25 MN/m
    assert result["still"]["kn"] == pytest.approx(37.5e6) and result["still"]["ks"] == pytest.approx(31.25e6)


def test_a_test_that_ends_after_its_peak_records_the_longer_tests_curve_up_to_there(smoke_runs, tmp_path):
    """peak_hold_strain ends the loading once the peak lies that far behind: the rows it records
    are the full test's, byte for byte, so its peak is the full test's peak of those rows, and it
    claims no residual."""
    full_dir = smoke_runs[0]["dir"]
    hold = 0.006
    spec = write(tmp_path / "spec.json", {**SMOKE_BIAXIAL, "peak_hold_strain": hold})
    run_script("biaxial.py", "--spec", spec, "--out", tmp_path / "out", timeout=120)
    full_lines = (full_dir / "curve.csv").read_text().splitlines()
    held_lines = (tmp_path / "out" / "curve.csv").read_text().splitlines()
    assert 3 < len(held_lines) < len(full_lines)
    assert held_lines == full_lines[: len(held_lines)]
    held = read_curve(tmp_path / "out" / "curve.csv")
    assert biaxial.peak_passed(held, hold)
    assert not biaxial.peak_passed({k: v[:-1] for k, v in held.items()}, hold)
    meta = json.loads((tmp_path / "out" / "meta.json").read_text())
    assert meta["phases"]["loading"]["ended_after_peak"] is True
    assert meta["phases"]["loading"]["axial_strain_end"] == pytest.approx(held["axial_strain"][-1])
    assert meta["peak"] == biaxial.peak_state(held)
    assert meta["residual"]["measured"] is False and meta["residual"]["phi_deg"] is None
    full_meta = json.loads((full_dir / "meta.json").read_text())
    assert meta["steps"]["loading"] < full_meta["steps"]["loading"]
    assert meta["steps"]["compression"] == full_meta["steps"]["compression"]

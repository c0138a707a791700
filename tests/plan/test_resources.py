"""Scheduler resources of the DEM jobs (narrowbackfill.plan.resources, issue 8): particle counts,
steps, run time and memory from the specs the workflow builds, and their wiring into the
rules."""

import math
import re
import subprocess
import sys
from pathlib import Path

import pytest
import yaml
from hypothesis import given
from hypothesis import strategies as st
from project import copy_project

from narrowbackfill.plan import resources, scenes

ROOT = Path(__file__).resolve().parents[2]
CONFIG = yaml.safe_load((ROOT / "config/config.yaml").read_text())
DEM = CONFIG["dem"]
FIDELITIES = ("smoke", "default", "paper")  # cheapest first


def fidelity(name):
    return DEM["fidelities"][name]


def deposit(name, b, seed=1):
    return scenes.deposit_spec(DEM, fidelity(name), b, seed)


def translate(name, b, stop="plateau", mu_s=1.5):
    return scenes.translate_settings(DEM, fidelity(name), {"b": b, "mu_s": mu_s}, stop)


def biaxial(name, mu_s=1.5, pressure=20.0):
    return scenes.biaxial_spec(DEM, fidelity(name), mu_s, pressure, 1)


# --- the spec shape -------------------------------------------------------------------------


@pytest.mark.parametrize("name", FIDELITIES)
def test_every_estimate_reads_the_specs_the_workflow_builds(name):
    for estimate in (
        resources.deposit_resources(deposit(name, 3.0)),
        resources.translate_resources(deposit(name, 3.0), translate(name, 3.0)),
        resources.biaxial_resources(biaxial(name)),
    ):
        assert set(estimate) == {"runtime", "mem_mb", "particles", "steps"}
        assert all(isinstance(value, int) and value > 0 for value in estimate.values()), estimate


def test_a_translation_with_a_fixed_wall_speed_uses_it():
    settings = translate("paper", 3.0)
    assert settings["wall_speed"] == 1.0e-4 and resources.wall_speed(deposit("paper", 3.0), settings) == 1.0e-4
    faster = dict(settings, wall_speed=1.0e-3)
    assert resources.translate_steps(deposit("paper", 3.0), faster) < resources.translate_steps(
        deposit("paper", 3.0), settings
    )


def test_the_speed_from_the_inertial_number_is_the_one_of_the_translate_spec():
    spec, settings = deposit("default", 2.0), translate("default", 2.0)
    # measured by the default build at I = 5e-5 (meta.json of b2_phi30, seed 1): 4.9116e-3 m/s with
    # the sample's density, which the estimate's fill density (resources.fill_density) misses by
    # about 10 % (speed 4.6 %); the speed is proportional to the inertial number
    assert settings["inertial_number"] == 5e-5
    assert resources.wall_speed(spec, settings) == pytest.approx(4.9116e-3, rel=0.05)
    slower = resources.wall_speed(spec, dict(settings, inertial_number=1.5e-5))
    assert slower == pytest.approx(0.3 * resources.wall_speed(spec, settings), rel=1e-12)


def test_the_spec_the_estimate_and_the_config_check_share_one_wall_speed():
    """scenes.wall_motion is the wall speed's one home: given the density the estimate assumes, the
    translate spec has the scheduler's speed and the config check's inertial number."""
    from narrowbackfill.plan import config

    spec, settings = deposit("default", 8.0), translate("default", 8.0)
    gamma = spec["gamma_target_kN_m3"]
    sample = {"density_kg_m3": resources.fill_density(gamma), "gamma_kN_m3": gamma}
    translate_spec, choice = scenes.translate_spec(dict(settings, phi=30.0), spec, sample, mu_s=0.5)
    assert translate_spec["wall_speed_m_s"] == resources.wall_speed(spec, dict(settings, phi=30.0))
    level = {"inertial_number": settings["inertial_number"]}
    assert config.estimated_inertial_number(spec, level, gamma, 30.0) == pytest.approx(choice["inertial_number"])
    assert choice["shear_length_from"].startswith("H cot theta")
    fixed = {"wall_speed": 1e-3}
    estimated = config.estimated_inertial_number(spec, fixed, gamma, 30.0)
    assert scenes.wall_motion(dict(settings, **fixed, phi=30.0), spec, sample["density_kg_m3"], gamma)[
        "inertial_number"
    ] == pytest.approx(estimated, rel=1e-12)


def test_bad_input_is_refused_with_its_value():
    with pytest.raises(ValueError, match="radii"):
        resources.mean_disc_area(0.05, 0.03)
    with pytest.raises(ValueError, match="solid fraction"):
        resources.particle_count(1.0, 1.5, 0.03, 0.05)
    with pytest.raises(ValueError, match="stage = 'slip'"):
        resources.runtime_minutes(1e9, "slip")


# --- particle counts ------------------------------------------------------------------------


def test_mean_disc_area_of_equal_radii_is_the_disc_area():
    assert resources.mean_disc_area(0.04, 0.04) == pytest.approx(math.pi * 0.04**2)


# (fidelity, width or None for the biaxial cell, discs counted by the runs)
MEASURED_COUNTS = [
    ("default", 1.0, 2381),  # 16 diameters across since issue 15 (seed 3)
    ("default", 2.0, 1296),
    ("default", 3.0, 1830),
    ("default", 8.0, 4891),
    ("smoke", 1.0, 212),
    ("smoke", 8.0, 1057),
    ("default", None, 1036),
    ("smoke", None, 499),
]


@pytest.mark.parametrize("name, b, measured", MEASURED_COUNTS)
def test_particle_counts_match_the_runs_within_ten_percent(name, b, measured):
    """The estimate assumes one solid fraction (DEPOSIT_SOLID_FRACTION) at every width: the dense
    fills of b = 1-2 m hold up to 9 % more discs than it says, b = 3-8 m 3 % more."""
    count = resources.biaxial_particles(biaxial(name)) if b is None else resources.deposit_particles(deposit(name, b))
    assert count == pytest.approx(measured, rel=0.10)


@given(st.floats(0.01, 100.0), st.floats(1.01, 10.0))
def test_particle_count_grows_with_the_area(area, factor):
    small = resources.particle_count(area, 0.76, 0.03, 0.05)
    assert resources.particle_count(area * factor, 0.76, 0.03, 0.05) >= small


# --- monotone in particle count, and in the fidelity -----------------------------------------


@given(st.floats(1e3, 1e12), st.floats(1.0, 100.0), st.sampled_from(sorted(resources.COST_S_PER_PARTICLE_STEP)))
def test_runtime_grows_with_particle_steps(particle_steps, factor, stage):
    assert resources.runtime_minutes(particle_steps * factor, stage) >= resources.runtime_minutes(particle_steps, stage)


@given(st.integers(1, 10**7), st.integers(0, 10**7))
def test_memory_grows_with_particles(particles, more):
    assert resources.memory_mb(particles + more) >= resources.memory_mb(particles)


@pytest.mark.parametrize("name", FIDELITIES)
def test_wider_scenes_ask_for_more(name):
    # from 2 m: at b = 1 m the default level shrinks its radii to keep 16 diameters across
    widths = (2.0, 3.0, 4.0, 6.0, 8.0)
    deposits = [resources.deposit_resources(deposit(name, b)) for b in widths]
    for narrow, wide in zip(deposits, deposits[1:]):
        assert wide["particles"] > narrow["particles"]
        assert wide["runtime"] >= narrow["runtime"] and wide["mem_mb"] >= narrow["mem_mb"]
    assert deposits[-1]["particles"] > 3 * deposits[0]["particles"]


def test_a_narrow_fill_at_finer_particles_asks_for_more_than_its_width_alone():
    """b = 1 m at the default level has 16 diameters across (0.78 x the paper's radii), b = 2 m 16.7
    at 1.5 x: the narrow deposit holds more discs than the wider one."""
    assert resources.deposit_particles(deposit("default", 1.0)) > resources.deposit_particles(deposit("default", 2.0))


def test_estimates_scale_with_the_fidelity():
    # (at b = 1 m the default's 16 diameters across make it finer than the paper level's radii)
    for b in (3.0, 8.0):
        jobs = {
            name: (
                resources.deposit_resources(deposit(name, b)),
                resources.translate_resources(deposit(name, b), translate(name, b)),
            )
            for name in FIDELITIES
        }
        for cheap, dear in zip(FIDELITIES, FIDELITIES[1:]):
            for kind in (0, 1):
                assert jobs[dear][kind]["particles"] > jobs[cheap][kind]["particles"]
                assert (
                    jobs[dear][kind]["particles"] * jobs[dear][kind]["steps"]
                    > jobs[cheap][kind]["particles"] * jobs[cheap][kind]["steps"]
                )
                assert jobs[dear][kind]["runtime"] >= jobs[cheap][kind]["runtime"]
        # the paper's wall speed (1e-4 m/s) makes its translation hours, not minutes
        assert jobs["paper"][1]["runtime"] > 10 * jobs["default"][1]["runtime"]
    calibration = [resources.biaxial_resources(biaxial(name)) for name in FIDELITIES]
    assert calibration[0]["particles"] < calibration[1]["particles"] < calibration[2]["particles"]
    assert calibration[0]["runtime"] <= calibration[1]["runtime"] < calibration[2]["runtime"]


def test_one_number_does_not_fit_all():
    runtimes = {resources.deposit_resources(deposit("default", b))["runtime"] for b in (1.0, 3.0, 8.0)}
    runtimes |= {
        resources.translate_resources(deposit("paper", b), translate("paper", b))["runtime"] for b in (1.0, 8.0)
    }
    assert len(runtimes) == 5


# --- floors ---------------------------------------------------------------------------------


def test_small_jobs_get_the_floors():
    assert resources.runtime_minutes(0, "deposit") == resources.RUNTIME_FLOOR_MIN
    assert resources.memory_mb(1) == resources.MEMORY_FLOOR_MB
    smoke = resources.deposit_resources(deposit("smoke", 1.0))
    assert smoke["runtime"] == resources.RUNTIME_FLOOR_MIN and smoke["mem_mb"] >= resources.MEMORY_FLOOR_MB


def test_memory_is_whole_blocks_of_64_mb():
    for particles in (1, 500, 5_000, 50_000, 5_000_000):
        assert resources.memory_mb(particles) % 64 == 0


def phi_scene(name, b, phi=30.0, stop="plateau"):
    return scenes.translate_settings(DEM, fidelity(name), {"b": b, "phi": phi}, stop)


def test_the_wall_speed_of_a_wide_fill_is_set_by_the_wedge_not_by_b():
    # H = 8.5 m, theta = 60 deg at phi = 30: the wedge is H cot theta = 4.91 m wide at the surface
    wedge = 8.5 / math.tan(math.radians(60.0))
    narrow, wide = phi_scene("default", 3.0), phi_scene("default", 8.0)
    assert scenes.translate_shear_length_m(narrow, deposit("default", 3.0))[0] == 3.0
    assert scenes.translate_shear_length_m(wide, deposit("default", 8.0))[0] == pytest.approx(wedge, rel=1e-12)
    # the estimate slows the b = 8 m wall by wedge / b against the b-based speed of a mu_s scene
    per_b = resources.wall_speed(deposit("default", 8.0), translate("default", 8.0))
    assert resources.wall_speed(deposit("default", 8.0), wide) == pytest.approx(per_b * wedge / 8.0, rel=1e-12)


def test_a_scene_that_declares_mu_s_keeps_b_as_its_shear_length():
    length, source = scenes.translate_shear_length_m(translate("default", 8.0), deposit("default", 8.0))
    assert length == 8.0 and "mu_s" in source


def test_the_translate_spec_records_the_shear_length_its_speed_holds():
    settings, deposit_8 = phi_scene("default", 8.0), deposit("default", 8.0)
    sample = {"density_kg_m3": 2700.0, "gamma_kN_m3": 15.2}
    spec, choice = scenes.translate_spec(settings, deposit_8, sample, mu_s=1.0)
    assert spec["shear_length_m"] == choice["shear_length_m"] < 8.0
    assert choice["inertial_number"] == pytest.approx(settings["inertial_number"], rel=1e-12)
    assert "H cot theta" in choice["shear_length_from"]
    # the run may not claim a shear length wider than its fill
    from narrowbackfill.dem.spec import SpecError, validate_translate

    validate_translate(spec, b_m=8.0)
    with pytest.raises(SpecError, match="shear_length_m"):
        validate_translate(dict(spec, shear_length_m=9.0), b_m=8.0)


# --- against the measured jobs -------------------------------------------------------------

# Wall-clock seconds measured by the default build on this machine (results/benchmarks/): the
# slowest jobs of each kind, at the widths that bracket the scenes.
MEASURED_SECONDS = [
    ("deposit", 1.0, None, 292.5),  # 16 diameters across (issue 15), measured under a load of 2-3
    ("deposit", 3.0, None, 105.9),
    ("deposit", 8.0, None, 403.1),
    ("translate", 1.0, "plateau", 64.8),
    ("translate", 3.0, "plateau", 111.0),
    ("translate", 8.0, "plateau", 111.9),
    ("translate", 8.0, "paper", 24.2),
    ("biaxial", 10.0, None, 205.3),
    ("biaxial", 20.0, None, 106.8),
    ("biaxial", 40.0, None, 82.6),
]


@pytest.mark.parametrize("kind, value, stop, seconds", MEASURED_SECONDS)
def test_the_runtime_covers_the_measured_jobs_with_margin(kind, value, stop, seconds):
    if kind == "deposit":
        estimate = resources.deposit_resources(deposit("default", value))
    elif kind == "translate":
        estimate = resources.translate_resources(deposit("default", value), translate("default", value, stop))
    else:
        estimate = resources.biaxial_resources(biaxial("default", pressure=value))
    assert estimate["runtime"] * 60 >= 2 * seconds
    assert estimate["runtime"] * 60 <= max(30 * seconds, 60 * resources.RUNTIME_FLOOR_MIN)
    assert estimate["mem_mb"] >= 1.5 * 310  # the largest resident memory measured for a DEM job


# --- wiring into the rules -----------------------------------------------------------------


@pytest.mark.workflow
def test_the_dem_rules_ask_for_the_estimates(tmp_path):
    """A dry run of the default build (in a copy of the project) lists each DEM job's
    runtime and mem_mb; the local profile sets no limit on them."""
    copy_project(tmp_path)
    completed = subprocess.run(
        [
            sys.executable,
            "-m",
            "snakemake",
            "--workflow-profile",
            "workflow/profiles/default",
            "--cores",
            "2",
            "-n",
            "--forceall",
            "--config",
            "fidelity=default",
        ],
        cwd=tmp_path,
        capture_output=True,
        text=True,
    )
    assert completed.returncode == 0, completed.stderr
    blocks = re.split(r"\n(?=rule \w+:)", completed.stdout)
    seen = set()
    for block in blocks:
        rule = re.match(r"rule (\w+):", block)
        if rule is None or rule.group(1) not in (
            "dem_deposit",
            "dem_translate",
            "calibration_biaxial",
            "calibration_sample",
        ):
            continue
        wildcards = dict(re.findall(r"(\w+)=([^,\s]+)", re.search(r"wildcards: (.*)", block).group(1)))
        runtime = int(re.search(r"\bruntime=(\d+)", block).group(1))
        mem_mb = int(re.search(r"\bmem_mb=(\d+)", block).group(1))
        name = rule.group(1)
        if name == "dem_deposit":
            width = float(wildcards["deposit"][1:].split("_seed")[0])
            expected = resources.deposit_resources(deposit("default", width))
        elif name == "dem_translate":
            scene = DEM["scenes"][wildcards["scene"]]
            expected = resources.translate_resources(
                deposit("default", scene["b"]),
                scenes.translate_settings(DEM, fidelity("default"), scene, wildcards["stop"]),
            )
        elif name == "calibration_sample":
            pressure = float(wildcards["sample"][1:].split("_seed")[0])
            expected = resources.biaxial_sample_resources(
                scenes.biaxial_sample_spec(DEM, fidelity("default"), pressure, 1)
            )
        else:
            mu, rest = wildcards["test"][2:].split("_p")
            expected = resources.biaxial_resources(biaxial("default", float(mu), float(rest.split("_seed")[0])))
        assert (runtime, mem_mb) == (expected["runtime"], expected["mem_mb"]), block
        seen.add(name)
    assert seen == {"dem_deposit", "dem_translate", "calibration_biaxial", "calibration_sample"}


def test_every_dem_spec_takes_its_fidelitys_sync_interval_or_the_workflows(monkeypatch):
    """The interval changes a trajectory in its last bits, so it is in every spec a run hashes."""
    specs = lambda level: (deposit(level, 2.0), translate(level, 2.0), biaxial(level))  # noqa: E731
    assert {spec["sync_every_particle_steps"] for spec in specs("default")} == {scenes.SYNC_EVERY_PARTICLE_STEPS}
    monkeypatch.setitem(DEM["fidelities"]["smoke"], "sync_every_particle_steps", 6e5)
    assert {spec["sync_every_particle_steps"] for spec in specs("smoke")} == {6e5}

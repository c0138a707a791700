"""Levers of the deposition that leave its physics as it is (issue 27), run in YADE: a frictionless
deposition without shear springs, and the wall run that gives them back."""

from __future__ import annotations

import json
import math
import subprocess
from pathlib import Path

import pytest
from dem_helpers import SMOKE_DEPOSIT, SMOKE_TRANSLATE, YADE_PYTHON, run_script, write_spec

pytestmark = pytest.mark.dem

PROBE = Path(__file__).with_name("shear_stiffness_probe.py")


def contact_dt_cap_s(spec: dict) -> float:
    """The workflow's cap on dt (_scene.contact_dt_cap_s) at the deposition's nominal density."""
    kp, kw = spec["kn_particle_N_m"], spec["kn_wall_N_m"]
    mass = spec.get("density_nominal_kg_m3", 1900.0) * math.pi * spec["radius_min_m"] ** 2
    return spec["dt_safety"] * math.sqrt(mass / max(kp / 2.0, kp * kw / (kp + kw)))


def layer_dts(sample: dict) -> list[float]:
    return [phase["dt_s"] for phase in sample["phase_steps"] if phase["phase"].startswith("layer")]


@pytest.fixture(scope="module")
def without_shear_springs(smoke_deposit, tmp_path_factory):
    folder = tmp_path_factory.mktemp("levers")
    spec = write_spec(folder / "spec.json", SMOKE_DEPOSIT, mu_deposit=0.0, ks_while_frictionless_N_m=0.0)
    run_script("deposit.py", "--spec", spec, "--out", folder / "deposit")
    return folder / "deposit"


def test_a_frictionless_deposition_without_shear_springs_steps_at_the_cap(smoke_deposit, without_shear_springs):
    sample = json.loads((without_shear_springs / "sample.json").read_text())
    configured = json.loads((smoke_deposit["dir"] / "sample.json").read_text())
    cap = contact_dt_cap_s(sample["spec"])
    # with ks the stepper's rotational bound sets dt well below the cap; without, the cap does
    assert max(layer_dts(configured)) < 0.85 * cap
    assert layer_dts(sample)[-1] == pytest.approx(cap, rel=1e-6)
    assert sample["spec"]["ks_while_frictionless_N_m"] == 0.0
    assert 0.1 < sample["porosity"] < 0.35


def test_the_wall_run_restores_the_shear_stiffness_ip2_would_give(without_shear_springs):
    probe = subprocess.run([YADE_PYTHON, str(PROBE), str(without_shear_springs)], capture_output=True, text=True)
    assert probe.returncode == 0, probe.stderr[-2000:]
    result = json.loads(probe.stdout.strip().splitlines()[-1])
    assert result["saved"] == [0.0]
    assert result["restored_contacts"] == result["real_contacts"] > 100
    stiffness = json.loads(run_script("contact_stiffness.py", "--spec", SMOKE_DEPOSIT).stdout)
    from_ip2 = {stiffness[pair]["ks_phys_N_m"] for pair in ("particle_particle", "particle_wall")}
    # the same bits as a contact YADE's Ip2 creates, for both kinds of contact
    assert set(result["restored"]) == from_ip2
    spec = json.loads(Path(SMOKE_DEPOSIT).read_text())
    assert result["materials_ks"] == [spec["ks_particle_N_m"], spec["ks_wall_N_m"]]


def test_a_wall_run_on_it_steps_as_with_shear_springs(without_shear_springs, smoke_translate, tmp_path):
    run_script("translate.py", "--spec", SMOKE_TRANSLATE, "--deposit", without_shear_springs, "--out", tmp_path)
    meta = json.loads((tmp_path / "meta.json").read_text())
    configured = json.loads((smoke_translate["dir"] / "meta.json").read_text())
    assert meta["shear_stiffness_restored_contacts"] == meta["contacts_at_load"]
    assert "shear_stiffness_restored_contacts" not in configured
    # the stepper took the restored springs at once: its dt is the configured run's, not the cap
    assert meta["dt_stepper_s"] == pytest.approx(configured["dt_stepper_s"], rel=0.1)

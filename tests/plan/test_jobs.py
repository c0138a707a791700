"""The DEM part of the build plan (narrowbackfill.plan.jobs.Plan), asked without Snakemake."""

import copy
from pathlib import Path

import yaml

from narrowbackfill.plan import contracts, scenes
from narrowbackfill.plan.config import validate_config
from narrowbackfill.plan.jobs import Plan, canonical

ROOT = Path(__file__).resolve().parents[2]
SCHEMA = ROOT / "workflow/schemas/config.schema.yaml"
DEFAULT = yaml.safe_load((ROOT / "config/config.yaml").read_text())


def plan(**changes):
    config = copy.deepcopy(DEFAULT)
    config.update(changes)
    validate_config(config, SCHEMA)
    return Plan(config)


def test_the_default_build_runs_every_scene_at_every_seed_and_stop():
    default = plan()
    runs = default.dem_runs()
    assert len(runs) == len(DEFAULT["dem"]["scenes"]) * len(DEFAULT["dem"]["seeds"]) * 2 == 66
    assert runs[0] == ["b2_phi30", 1, "paper"] and runs[1] == ["b2_phi30", 1, "plateau"]
    # one deposit per width and seed: the three b = 3 m scenes share theirs
    widths = {scene["b"] for scene in DEFAULT["dem"]["scenes"].values()}
    assert len(default.main_deposits()) == len(widths) * 3 == 24
    assert default.first_run("b3_phi20", "paper") == contracts.run_folder("default", "b3_phi20", 1, "paper")


def test_a_deposit_spec_is_the_scenes_spec_at_its_width_and_seed():
    default = plan()
    spec = default.deposit_spec("default", default.deposit_of("b3_phi25", 2))
    assert spec == scenes.deposit_spec(default.dem, default.fidelities["default"], 3.0, 2)
    assert spec == default.scene_deposit_spec("default", "b3_phi35", 2)


def test_cut_fills_come_from_the_widest_deposit_of_their_seed():
    smoke = plan(fidelity="smoke")
    assert smoke.fidelities["smoke"]["deposit_cut"]
    assert smoke.deposit_source("smoke", "b2_seed1") == "b8_seed1"
    assert smoke.deposit_source("smoke", "b8_seed1") is None
    assert plan().deposit_source("default", "b2_seed1") is None


def test_study_points_that_differ_only_in_the_wall_run_share_a_deposit():
    study = plan(fidelity_study=DEFAULT["fidelity_study"])
    scene = "study-seed1"
    assert study.scene_seeds(scene) == [1]
    # i15 changes the inertial number only; damp03 changes the deposition's damping too
    assert study.deposit_fidelity("study-i15", scene, 1) == "study-default"
    assert study.deposit_fidelity("study-damp03", scene, 1) == "study-damp03"
    assert study.deposit_fidelity("default", scene, 1) == "default"


def test_reordering_config_keys_changes_no_job():
    reordered = copy.deepcopy(DEFAULT)
    reordered["dem"] = dict(reversed(list(reordered["dem"].items())))
    assert canonical(reordered["dem"]) == canonical(DEFAULT["dem"])
    validate_config(reordered, SCHEMA)
    assert Plan(reordered).dem == plan().dem

"""The build plan (narrowbackfill.plan.jobs.Plan), asked without Snakemake: the DEM's jobs, the
calibration's, every rule's inputs, the figures' and the report's, and the jobs' resources."""

import copy
import re
from pathlib import Path
from types import SimpleNamespace

import pytest
import yaml

from narrowbackfill.plan import contracts, figures, resources, scenes
from narrowbackfill.plan.config import validate_config
from narrowbackfill.plan.jobs import DEPOSIT_PRIORITY, Plan, canonical
from narrowbackfill.plan.sources import HOST_RATE_SCRIPT

ROOT = Path(__file__).resolve().parents[2]
SCHEMA = ROOT / "workflow/schemas/config.schema.yaml"
DEFAULT = yaml.safe_load((ROOT / "config/config.yaml").read_text())


def plan(**changes):
    config = copy.deepcopy(DEFAULT)
    config.update(changes)
    validate_config(config, SCHEMA)
    return Plan(config, root=ROOT)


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
    assert Plan(reordered, root=ROOT).dem == plan().dem


def _template_pattern(template: str) -> re.Pattern:
    return re.compile(re.sub(r"\\{[a-z_]+\\}", "[^/]+", re.escape(template)))


CONTRACT_PATTERNS = [
    _template_pattern(value)
    for name, value in vars(contracts).items()
    if name.isupper() and isinstance(value, str) and value.startswith("results/")
] + [_template_pattern(template) for template in contracts.BENCHMARKS.values()]


def _paths(value):
    if isinstance(value, dict):
        for item in value.values():
            yield from _paths(item)
    elif isinstance(value, list):
        for item in value:
            yield from _paths(item)
    else:
        yield value


def _is_contract_path(path: str) -> bool:
    """A result path is a contracts template filled in, or a file in a folder that is one."""
    return any(pattern.fullmatch(path) or pattern.fullmatch(path.rsplit("/", 1)[0]) for pattern in CONTRACT_PATTERNS)


@pytest.mark.parametrize("fidelity", ["default", "smoke"])
def test_every_result_path_the_plan_gives_comes_from_a_contract(fidelity):
    build = plan(fidelity=fidelity, fidelity_study={**DEFAULT["fidelity_study"], "include_in_report": True})
    inputs = [
        build.report_inputs(),
        build.study_table_inputs(),
        build.dem_summary_inputs(fidelity),
        build.dem_ensemble_inputs(fidelity),
        build.calibration_inputs(fidelity),
        build.dem_scene_outputs(),
        build.study_run_outputs(),
        *[build.figure_inputs(figure) for figure in build.figure_registry],
        *[build.deposit_inputs(fidelity, deposit) for deposit in build.main_deposits()],
        *[build.translate_inputs(fidelity, scene, seed) for scene, seed, _ in build.dem_runs()],
        *[build.biaxial_inputs(fidelity, test) for test in build.biaxial_tests()],
    ]
    results = [path for path in _paths(inputs) if path.startswith("results/")]
    assert len(results) > 500
    assert [path for path in results if not _is_contract_path(path)] == []


def test_the_calibration_tests_every_mu_s_at_every_pressure_and_seed_on_one_sample_each():
    default = plan()
    calibration = DEFAULT["calibration"]
    tests = default.biaxial_tests()
    assert len(tests) == len(calibration["mu_s"]) * len(calibration["pressures"]) * len(calibration["seeds"]) == 36
    assert len(default.biaxial_samples()) == 6
    test = contracts.biaxial_name(0.6, 80, 2)
    sample = contracts.biaxial_sample_name(80, 2)
    sample_folder = default.biaxial_sample_folder("default", sample)
    assert default.biaxial_inputs("default", test)["sample"] == f"{sample_folder}/sample.json"
    assert default.biaxial_spec("default", test) == scenes.biaxial_spec(
        default.dem, default.fidelities["default"], 0.6, 80, 2
    )


def test_a_cut_fill_reads_the_state_of_its_source_and_a_deposit_only_the_engine():
    smoke = plan(fidelity="smoke")
    cut = smoke.deposit_inputs("smoke", "b2_seed1")
    assert cut["source_state"] == f"{smoke.deposit_folder('smoke', 'b8_seed1')}/state.yade.gz"
    assert set(plan().deposit_inputs("default", "b2_seed1")) == {"engine"}


def test_the_dem_engine_leaves_the_biaxial_test_to_the_calibration():
    sources = plan().sources
    assert "src/narrowbackfill/theory/analytic.py" in sources.solver
    assert "workflow/yade/translate.py" in sources.dem_engine
    assert not any(path.endswith("biaxial.py") for path in sources.dem_engine)
    assert "workflow/yade/biaxial.py" in sources.calibration_engine
    assert all((ROOT / path).exists() for path in (*sources.dem_engine, *sources.calibration_engine, *sources.study))


def test_wider_fills_get_more_time_and_memory_and_an_unknown_rule_is_refused():
    default = plan()
    narrow, wide = (
        default.job_resources("dem_deposit", SimpleNamespace(fidelity="default", deposit=f"b{b}_seed1")) for b in (2, 8)
    )
    assert wide["particles"] > 3 * narrow["particles"] and wide["mem_mb"] >= narrow["mem_mb"]
    assert wide["runtime"] > narrow["runtime"]
    run = SimpleNamespace(fidelity="default", scene="b8_phi30", seed="2", stop="plateau")
    deposit = default.scene_deposit_spec("default", "b8_phi30", 2)
    settings = default.translate_settings("default", "b8_phi30", "plateau")
    assert default.job_resources("dem_translate", run) == resources.translate_resources(deposit, settings)
    with pytest.raises(ValueError, match="'slip' is not a DEM rule"):
        default.job_resources("slip", run)


def test_figure_inputs_follow_the_figure_groups_and_the_first_seed():
    default = plan()
    groups = DEFAULT["dem"]["figures"]
    for name, entry in default.figure_registry.items():
        inputs = default.figure_inputs(name)
        assert inputs["notebook"] == entry.notebook_path and (ROOT / entry.notebook_path).exists()
        for key, what in entry.inputs.items():
            if isinstance(what, figures.GroupFiles):
                assert len(inputs[key]) == len(groups[what.group_key])
                assert all("/seed1/" in path for path in inputs[key])
    with pytest.raises(ValueError, match="figure = 'fig99' is not one of"):
        default.figure_inputs("fig99")


def test_measured_points_are_an_input_only_where_the_user_gave_them(tmp_path):
    config = copy.deepcopy(DEFAULT)
    validate_config(config, SCHEMA)
    (tmp_path / "config/measured").mkdir(parents=True)
    (tmp_path / "config/measured/case1.csv").write_text("z_m,sigma_kPa\n")
    assert Plan(config, root=tmp_path).measured_points("case1") == ["config/measured/case1.csv"]
    assert Plan(config, root=tmp_path).measured_points("case2") == []


def test_figure_parameters_carry_the_inputs_the_configuration_and_the_outputs():
    default = plan()
    figure = next(
        name
        for name, entry in default.figure_registry.items()
        if any(isinstance(what, figures.Config) for what in entry.parameters.values())
    )
    inputs = default.figure_inputs(figure)
    outputs = SimpleNamespace(png="f.png", pdf="f.pdf", csv="f.csv")
    parameters = default.figure_parameters(figure, inputs, outputs)
    assert parameters["figure"] == figure and parameters["png"] == "f.png"
    assert "notebook" not in parameters
    for name, what in default.figure_registry[figure].parameters.items():
        if isinstance(what, figures.Config):
            assert parameters[name] == figures.look_up(DEFAULT | {"fidelity": "default"}, what.path)


def test_the_report_shows_the_study_block_only_when_it_includes_the_study():
    excluded = plan(fidelity_study={**DEFAULT["fidelity_study"], "include_in_report": False})
    included = plan(fidelity_study={**DEFAULT["fidelity_study"], "include_in_report": True})
    assert "fidelity_study" not in excluded.report_config() and "study_points" not in excluded.report_inputs()
    assert "fidelity_study" in included.report_config()
    assert included.report_inputs()["study_points"] == contracts.STUDY_POINTS


def test_the_report_reads_one_benchmark_per_job_upstream_of_it():
    default = plan()
    benchmarks = default.benchmark_files()
    assert len(benchmarks) == len(set(benchmarks))
    runs = len(default.dem_runs())
    assert sum("/dem_translate/" in path for path in benchmarks) == runs
    assert sum("/slip/" in path for path in benchmarks) == runs
    assert sum("/calibration_biaxial/" in path for path in benchmarks) == len(default.biaxial_tests())
    assert sum("/figure/" in path for path in benchmarks) == len(default.report_figures)


def test_a_scene_that_declares_mu_s_takes_no_mu_s_from_the_calibration(tmp_path):
    config = copy.deepcopy(DEFAULT)
    config["dem"]["scenes"]["b2_mu"] = {"b": 2.0, "mu_s": 0.5}
    validate_config(config, SCHEMA)
    build = Plan(config, root=tmp_path)
    assert build.translate_mu_s("default", "b2_mu") is None
    angles = tmp_path / contracts.SCENE_ANGLES.format(fidelity="default")
    angles.parent.mkdir(parents=True)
    angles.write_text("scene,mu_s\nb2_phi30,0.73\n")
    assert build.translate_mu_s("default", "b2_phi30") == 0.73
    with pytest.raises(KeyError, match="b3_phi30"):
        build.translate_mu_s("default", "b3_phi30")


def test_no_calibration_table_yet_refuses_no_scene(tmp_path):
    config = copy.deepcopy(DEFAULT)
    validate_config(config, SCHEMA)
    assert Plan(config, root=tmp_path).unreachable_scenes_message() is None


def adaptive(seeds=None, **level):
    config = copy.deepcopy(DEFAULT)
    config["dem"]["seeds"] = seeds or {"min": 2, "max": 4, "ceiling_particle_steps": 2.0e10}
    config["dem"]["fidelities"]["default"].update(level)
    validate_config(config, SCHEMA)
    return Plan(config, root=ROOT)


def test_seeds_on_demand_start_at_min_and_run_exactly_the_seeds_a_round_granted():
    first = adaptive()
    assert first.seed_design.looks == [2, 3, 4] and first.seed_ceiling == 2.0e10
    assert {seed for _, seed, _ in first.dem_runs()} == {1, 2}
    granted = first.with_seed_counts({"b8_phi30": 4, "b3_phi20": 3})
    runs = granted.dem_runs()
    assert sorted({seed for scene, seed, _ in runs if scene == "b8_phi30"}) == [1, 2, 3, 4]
    assert sorted({seed for scene, seed, _ in runs if scene == "b3_phi20"}) == [1, 2, 3]
    assert len(runs) == 2 * (2 * 11 + 2 + 1)
    # b3_phi20's third seed is a b = 3 m deposit the other b = 3 m scenes do not run
    assert "b3_seed3" in granted.main_deposits() and "b2_seed3" not in granted.main_deposits()
    assert first.dem_runs() == adaptive().dem_runs()  # the plan itself is not changed
    with pytest.raises(ValueError, match="'b9' is not a scene"):
        first.with_seed_counts({"b9": 3})
    with pytest.raises(ValueError, match="fixed list of seeds"):
        plan().with_seed_counts({"b8_phi30": 3})


def test_a_round_reads_every_granted_run_and_deposit_with_the_design():
    granted = adaptive().with_seed_counts({"b8_phi30": 3})
    inputs = granted.seed_round_inputs("default")
    assert len(inputs["metas"]) == len(inputs["slips"]) == len(granted.dem_runs())
    assert inputs["samples"][granted.main_deposits().index("b8_seed3")].endswith("deposits/b8_seed3/sample.json")
    parameters = granted.seed_round_parameters()
    assert parameters["design"] == {"alpha": 0.05, "futility": 2.0, "max_seeds": 4, "min_seeds": 2, "round_seeds": 1}
    assert parameters["scenes"] == list(DEFAULT["dem"]["scenes"]) and parameters["deposit_of"]["b3_phi25"] == 3.0
    assert parameters["runs"] == granted.dem_runs() and parameters["ceiling_particle_steps"] == 2.0e10
    assert parameters["decide_on"] is None
    told = adaptive({"min": 3, "max": 6, "decide_on": ["slip_angle"]}).seed_round_parameters()
    assert told["decide_on"] == ["slip_angle"] and told["ceiling_particle_steps"] is None
    assert plan().seed_design is None and plan().seed_ceiling is None
    # the report reads the rounds that ran; the fixed list has none
    after_two = adaptive().with_seed_counts({"b8_phi30": 3}, rounds=2)
    assert after_two.report_inputs()["seed_rounds"] == [
        contracts.SEED_ROUND.format(fidelity="default", round=index) for index in (0, 1)
    ]
    assert "seed_rounds" not in plan().report_inputs()


def test_deposits_are_scheduled_before_every_other_job_and_the_costliest_first():
    default = plan()
    priorities = {b: default.deposit_priority("default", f"b{b}_seed1") for b in (2, 5, 8)}
    assert DEPOSIT_PRIORITY < priorities[2] < priorities[5] < priorities[8]


def test_the_host_rate_is_measured_first_of_all_jobs_and_again_after_every_yade_job():
    default = plan()
    before, after = (default.host_rate_inputs("default", moment) for moment in ("before", "after"))
    assert before == {"script": HOST_RATE_SCRIPT}
    # after: every YADE record the report reads, so it waits for the last deposit, wall run and test
    report = default.report_inputs()
    for records in ("samples", "wall_metas", "biaxial_metas"):
        assert after[records] == report[records] and after[records]
    deposit = max(default.deposit_priority("default", deposit) for deposit in default.main_deposits())
    assert default.host_rate_priority("before") > deposit and default.host_rate_priority("after") == 0
    assert report["host_rates"] == [
        contracts.HOST_RATE.format(fidelity="default", moment=moment) for moment in ("before", "after")
    ]
    assert sum("/host_rate/" in path for path in default.benchmark_files()) == 2
    with pytest.raises(ValueError, match="moment 'during'"):
        default.host_rate_inputs("default", "during")

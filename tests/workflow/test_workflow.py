"""The Snakemake workflow driven through its command line, in a copy of the project."""

import json
import re
import shutil
import subprocess
from pathlib import Path

import pandas as pd
import pytest
import yaml
from project import SNAKEMAKE, copy_project, planned_jobs, snakemake

from narrowbackfill.plan import figures

ROOT = Path(__file__).resolve().parents[2]
# The report's figures, from the registry (tests/plan/test_figures.py checks the registry itself).
FIGURES = tuple(figures.report_figures(yaml.safe_load((ROOT / "config/config.yaml").read_text())["analytic"]["cases"]))

pytestmark = pytest.mark.workflow


SMOKE = ("--config", "fidelity=smoke")


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    """The whole report built at the smoke fidelity (the DEM scenes included)."""
    directory = copy_project(tmp_path_factory.mktemp("workflow"))
    snakemake(directory, *SMOKE)
    return directory


def test_lint_reports_nothing(tmp_path):
    completed = subprocess.run([*SNAKEMAKE, "--lint"], cwd=copy_project(tmp_path), capture_output=True, text=True)
    assert completed.returncode == 0, completed.stdout + completed.stderr
    assert "good condition" in completed.stdout + completed.stderr, completed.stdout + completed.stderr


def test_plain_snakemake_from_the_root_uses_the_default_profile(tmp_path):
    directory = copy_project(tmp_path)
    completed = subprocess.run(
        [*SNAKEMAKE, "-n", "--cores", "2", "--quiet", "rules"], cwd=directory, capture_output=True, text=True
    )
    assert completed.returncode == 0, completed.stderr
    assert "Using workflow specific profile profiles/default" in completed.stdout + completed.stderr


def test_dry_run_builds_the_whole_dag(tmp_path):
    directory = copy_project(tmp_path)
    jobs = planned_jobs(directory)
    assert jobs["report"] == 1 and jobs["regression"] == 1 and jobs["checks"] == 1
    assert jobs["figure"] == len(FIGURES)
    assert jobs["analytic_case"] == 2 and jobs["analytic_sweep"] == 3 and jobs["analytic_location"] == 2
    config = yaml.safe_load((directory / "config/config.yaml").read_text())
    scenes, calibration = config["dem"]["scenes"], config["calibration"]
    widths = {scene["b"] for scene in scenes.values()}
    seeds = config["dem"]["seeds"]
    assert jobs["dem_deposit"] == len(widths) * len(seeds)  # one deposit per width and seed serves every friction
    assert jobs["dem_translate"] == jobs["slip"] == 2 * len(scenes) * len(seeds) and jobs["dem_summary"] == 1
    assert jobs["dem_ensemble"] == 1
    assert jobs["calibration_biaxial"] == len(calibration["mu_s"]) * len(calibration["pressures"]) * len(
        calibration["seeds"]
    )
    # one compressed sample per pressure and seed serves the tests of every mu_s
    assert jobs["calibration_sample"] == len(calibration["pressures"]) * len(calibration["seeds"])
    assert jobs["calibration_table"] == 1 and jobs["scene_angles"] == 1
    assert jobs["host_rate"] == 2  # the host's YADE rate before the DEM and after it


@pytest.mark.parametrize(
    "change, message",
    [
        ({"analytic": {"study": {"phi": 95}}}, "analytic.study.phi = 95: allowed range (0, 90) deg"),
        ({"analytic": {"study": {"b": -2}}}, "analytic.study.b = -2: allowed range (0, 1000] m"),
        ({"analytic": {"stduy": {}}}, "analytic.stduy: unknown key"),
    ],
)
def test_bad_config_fails_before_any_job(tmp_path, change, message):
    directory = copy_project(tmp_path)
    config = yaml.safe_load((directory / "config/config.yaml").read_text())
    for section, values in change["analytic"].items():
        if section in config["analytic"]:
            config["analytic"][section].update(values)
        else:
            config["analytic"][section] = values
    (directory / "bad.yaml").write_text(yaml.safe_dump(config))
    completed = snakemake(directory, "--configfile", "bad.yaml", check=False)
    assert completed.returncode != 0
    assert message in completed.stdout + completed.stderr
    assert not (directory / "results").exists()


def test_end_to_end_build_of_the_analytical_slice(built):
    for figure in FIGURES:
        for suffix in ("png", "pdf", "csv"):
            path = built / "results/figures" / f"{figure}.{suffix}"
            assert path.stat().st_size > 0, path
    checks = pd.read_csv(built / "results/checks.csv")
    assert list(checks.columns[:3]) == ["check", "reproduced", "published"]
    assert {"tolerance", "passed"} <= set(checks.columns)
    assert checks.loc[checks["strict"], "passed"].all()
    assert (built / "results/regression.ok").exists()
    table2 = pd.read_csv(built / "results/analytic/table2.csv")
    paper = table2[table2["method"] == "paper"]
    assert paper["h0_over_H"].mean() == pytest.approx(0.381, abs=1e-3)


def test_report_is_self_contained_with_every_figure_and_check(built):
    html = (built / "results/report/index.html").read_text()
    assert html.count('src="data:image/png;base64,') == len(FIGURES)
    # each figure's data, the checks and Table 2
    assert html.count('href="data:text/csv;base64,') == len(FIGURES) + 2
    assert 'download="checks.csv"' in html and 'download="table2.csv"' in html
    # a figure index, and the long provenance tables folded
    assert html.count('<li><a href="#fig') == len(FIGURES) and html.count("<details>") >= 4
    assert "narrowbackfill version</td>" in html and not re.search(r"issue \d", html)
    assert 'DEM wall runs (YADE, fidelity "smoke")' in html
    assert "Table 2" in html and "Provenance" in html and "snakemake" in html
    assert "No measured points were supplied" in html
    assert re.search(r"would still cost\s+[\d.e+]+ particle-steps, \d+\.\d\d\s+x the one-seed build", html)
    assert re.search(r'id="build-clock">The jobs behind this report ran from \d{4}-\d\d-\d\d \d\d:\d\d UTC', html)
    # the host's rate, measured by the build before its first YADE job and after its last
    rates = re.search(
        r"([\d.]+e\+0\d)\s+particle-steps per second before the first YADE job.*?and\s+([\d.]+e\+0\d) after", html, re.S
    )
    assert rates and all(float(rate) > 1e4 for rate in rates.groups()), "no host rates in the report"
    assert re.search(r"on a host reading\s+2\.2e\+06 .*? this\s+build would take about \d+\.\d\d h", html, re.S)
    assert not re.search(r'(src|href)="(?!data:|#)', html), "the report links a file outside itself"


def test_rerun_without_changes_does_nothing(built):
    assert planned_jobs(built, *SMOKE) == {}


def test_changing_a_notebook_reruns_only_its_figures(built, tmp_path):
    notebook = built / "notebooks/fig_location.ipynb"
    original = notebook.read_text()
    try:
        notebook.write_text(original.replace("Figure 14", "Figure 14 (edited)", 1))
        assert planned_jobs(built, *SMOKE) == {"figure": 1, "report": 1, "regression": 1, "all": 1}
    finally:
        notebook.write_text(original)


def test_changing_one_parameter_reruns_exactly_what_depends_on_it(built):
    config = yaml.safe_load((built / "config/config.yaml").read_text())
    config["analytic"]["cases"]["case2"]["phi"] = 33.0
    (built / "changed.yaml").write_text(yaml.safe_dump(config, sort_keys=True))
    jobs = planned_jobs(built, "--configfile", "changed.yaml", *SMOKE)
    assert jobs == {"analytic_case": 1, "figure": 1, "report": 1, "regression": 1, "all": 1}


def built_copy(built, destination):
    """A copy of the built project (times kept), for a test that runs jobs in it."""
    shutil.copytree(built, destination, symlinks=True)
    return destination


SCENE_ANGLES = "results/dem/smoke/scene_angles.csv"


def test_changing_a_scene_reruns_its_dem_jobs_and_no_analytical_one(built, tmp_path):
    directory = built_copy(built, tmp_path / "project")
    config = yaml.safe_load((directory / "config/config.yaml").read_text())
    config["dem"]["scenes"]["fig4_b1"]["phi"] = 35.0
    (directory / "changed_scene.yaml").write_text(yaml.safe_dump(config))
    # the scene-angle checkpoint first: until it has run, a dry run cannot know which mu_s moved
    snakemake(directory, SCENE_ANGLES, "--configfile", "changed_scene.yaml", *SMOKE)
    jobs = planned_jobs(directory, "--configfile", "changed_scene.yaml", *SMOKE)
    # The friction angle changes that scene's translations (its mu_s from the calibration),
    # not its deposit, not the calibration, not the other scenes and not the analytical stage.
    seeds = config["dem"]["fidelities"]["smoke"]["seeds"]
    assert jobs["dem_translate"] == 2 * len(seeds) and jobs["slip"] == 2 * len(seeds) and jobs["dem_ensemble"] == 1
    assert not {
        "dem_deposit",
        "calibration_sample",
        "calibration_biaxial",
        "calibration_table",
        "analytic_case",
        "analytic_sweep",
        "analytic_location",
        "analytic_table2",
    } & set(jobs)


def test_changing_one_calibration_point_reruns_only_the_wall_runs_whose_mu_s_moved(built, tmp_path):
    directory = built_copy(built, tmp_path / "project")
    before = pd.read_csv(directory / SCENE_ANGLES).set_index("scene")["mu_s"]
    config = yaml.safe_load((directory / "config/config.yaml").read_text())
    grid = config["calibration"]["mu_s"]
    grid[-1] = round(0.9 * grid[-1], 6)  # the stiffest grain-friction point moved: the scenes near it move
    (directory / "calibration.yaml").write_text(yaml.safe_dump(config))
    snakemake(directory, SCENE_ANGLES, "--configfile", "calibration.yaml", *SMOKE)
    after = pd.read_csv(directory / SCENE_ANGLES).set_index("scene")["mu_s"]
    moved = sorted(scene for scene in before.index if before[scene] != after[scene])
    assert moved and len(moved) < len(before), f"mu_s moved in {moved} of {list(before.index)}"
    output = snakemake(directory, "--configfile", "calibration.yaml", *SMOKE, "-n").stdout
    planned = set(re.findall(r"rule dem_translate:.*?wildcards: fidelity=smoke, scene=(\w+),", output, re.S))
    assert sorted(planned) == moved
    jobs = planned_jobs(directory, "--configfile", "calibration.yaml", *SMOKE)
    seeds, stops = config["dem"]["fidelities"]["smoke"]["seeds"], config["dem"]["loading"]["stops"]
    assert jobs["dem_translate"] == len(moved) * len(seeds) * len(stops)
    assert not {"dem_deposit", "dem_cut", "calibration_sample", "calibration_biaxial"} & set(jobs)


def test_seeds_on_demand_run_more_seeds_on_the_noisier_scene_and_rebuild_to_the_same_seeds(built, tmp_path):
    # Two cheap scenes, seeds 2 to 4, deciding h0/H > 1/3 (a claim the smoke decides in 3-4 seeds;
    # none of the others is decided by 4); the calibration is the built project's (times kept).
    directory = built_copy(built, tmp_path / "project")
    config = yaml.safe_load((directory / "config/config.yaml").read_text())
    smoke = config["dem"]["fidelities"]["smoke"]
    smoke.update(seeds={"min": 2, "max": 4, "decide_on": ["h0_above_third"]}, deposit_cut=False)
    config["dem"]["scenes"] = {name: config["dem"]["scenes"][name] for name in ("fig4_b1", "b2_phi30")}
    config["dem"]["figures"].update(width_scenes=["b2_phi30"], phi_scenes=["b2_phi30"])
    (directory / "config/config.yaml").write_text(yaml.safe_dump(config, sort_keys=False))
    ensemble = "results/dem/smoke/ensemble.csv"
    snakemake(directory, ensemble, *SMOKE)
    rounds = [
        json.loads(path.read_text()) for path in sorted((directory / "results/dem/smoke/rounds").glob("round*.json"))
    ]
    assert rounds and rounds[-1]["done"] and not any(entry["done"] for entry in rounds[:-1])
    for before, after in zip(rounds, rounds[1:]):
        for scene, plan in before["scenes"].items():
            # a scene sent on runs the seeds granted; a stopped one keeps its seeds
            assert after["scenes"][scene]["seeds"] == (plan["seeds"] if plan["stop"] else plan["next_seeds"])
    last = rounds[-1]["scenes"]
    runs = pd.read_csv(directory / "results/dem/smoke/runs.csv")
    for scene, plan in last.items():
        assert sorted(set(runs.loc[runs["scene"] == scene, "seed"])) == list(range(1, plan["seeds"] + 1))
        assert 2 <= plan["seeds"] <= 4 and plan["reason"] in {"decided", "out of reach", "maximum", "no claim"}
    # The scene that ran more seeds is the one whose h0/H scattered more over the seeds both had when
    # the other stopped (at this smoke's bytes: b2_phi30 to 4, fig4_b1 decided at 3).
    seeds = {scene: plan["seeds"] for scene, plan in last.items()}
    assert len(set(seeds.values())) == 2, seeds
    shared = runs[runs["seed"] <= min(seeds.values())]
    scatter = shared.groupby(["scene", "stop"])["h0_over_H_relaxed"].std().groupby("scene").max()
    assert max(seeds, key=seeds.get) == scatter.idxmax(), (seeds, scatter.to_dict())
    assert rounds[-1]["spent_particle_steps"] > rounds[0]["spent_particle_steps"] or len(rounds) == 1
    # the same config rebuilt: the rounds read the same runs, so the same seeds and nothing to run
    assert planned_jobs(directory, ensemble, *SMOKE) == {}


def test_a_failed_strict_check_fails_the_build_after_the_report(built, tmp_path):
    # A copy of the built project (times kept), so only the checks and what follows rerun.
    directory = tmp_path / "project"
    shutil.copytree(built, directory, symlinks=True)
    paper = yaml.safe_load((directory / "config/paper.yaml").read_text())
    paper["checks"][0]["published"] = 0.5
    (directory / "config/paper.yaml").write_text(yaml.safe_dump(paper))
    completed = snakemake(directory, *SMOKE, check=False)
    assert completed.returncode != 0
    assert "strict regression check(s) failed" in completed.stdout + completed.stderr
    assert "Table 2: h0/H, average over b = 2.0-4.0 m: reproduced 0.38" in completed.stdout + completed.stderr
    assert (directory / "results/report/index.html").exists()
    assert not (directory / "results/regression.ok").exists()


def test_dem_rules_write_every_documented_output(built):
    run = built / "results/dem/smoke/scenes/fig4_b1/seed1"
    for stop in ("paper", "plateau"):
        profile = pd.read_csv(run / stop / "profile.csv")
        assert list(profile.columns) == [
            "wall",
            "zone",
            "z_top_m",
            "z_bottom_m",
            "z_centre_m",
            "sigma_x_kPa",
            "tau_kPa",
            "contacts",
        ]
        assert set(profile["wall"]) == {"retaining", "stable"} and len(profile) == 2 * 20
        history = pd.read_csv(run / stop / "history.csv")
        assert {
            "wall_displacement_m",
            "wall_force_kN_per_m",
            "resultant_height_m",
            "phase",
            "sigma_x_kPa_zone00",
            "sigma_x_kPa_zone19",
        } <= set(history.columns)
        assert set(history["phase"]) == {"at_rest", "moving", "relaxing"}
        meta = yaml.safe_load((run / stop / "meta.json").read_text())
        assert meta["complete"] and meta["n_particles"] > 100
        assert meta["wall_displacement_m"] == pytest.approx({"paper": 0.001, "plateau": 0.004}[stop] * 8.5 * 0.25)
        assert meta["wall_force_relaxed_kN_per_m"] < meta["at_rest"]["retaining"]["normal_force_kN_per_m"]
    summary = pd.read_csv(built / "results/dem/smoke/summary.csv")
    config = yaml.safe_load((built / "config/config.yaml").read_text())
    seeds = config["dem"]["fidelities"]["smoke"]["seeds"]
    assert list(summary.loc[summary["scene"] == "fig4_b1", "stop"]) == ["paper", "plateau"] * len(seeds)
    assert list(summary.loc[summary["scene"] == "fig4_b1", "seed"]) == [seed for seed in seeds for _ in range(2)]
    assert len(summary) == 2 * len(config["dem"]["scenes"]) * len(seeds)
    assert summary["gamma_kN_m3"].to_numpy() == pytest.approx(15.2, abs=0.2)
    # the ensemble: one row per scene and stop, n = the seeds
    scenes = pd.read_csv(built / "results/dem/smoke/ensemble.csv")
    assert len(scenes) == 2 * len(config["dem"]["scenes"]) and set(scenes["n_seeds"]) == {len(seeds)}
    assert scenes["E_relaxed_kN_per_m_se"].notna().all()
    profiles = pd.read_csv(built / "results/dem/smoke/ensemble_profiles.csv")
    zones = config["dem"]["loading"]["zones"]
    merged = profiles.groupby(["scene", "stop", "wall"])["zones_merged"].agg(["first", "size"])
    assert len(merged) == 2 * len(config["dem"]["scenes"]) * 2
    assert (zones % merged["first"] == 0).all() and (merged["size"] * merged["first"] == zones).all()
    # a merged zone holds enough contacts to be more than the noise of a force chain or two
    single = profiles[profiles["zones_merged"] < zones]
    assert (single.groupby(["scene", "stop", "wall"])["contacts_mean"].mean() >= 10).all()


def test_a_dem_scene_too_narrow_for_its_particles_fails_before_any_job(tmp_path):
    directory = copy_project(tmp_path)
    config = yaml.safe_load((directory / "config/config.yaml").read_text())
    config["dem"]["fidelities"]["smoke"]["min_particles_across"] = 0
    config["dem"]["fidelities"]["smoke"]["radius_scale"] = 3.0
    (directory / "bad.yaml").write_text(yaml.safe_dump(config))
    completed = snakemake(directory, "--configfile", "bad.yaml", *SMOKE, check=False)
    assert completed.returncode != 0
    output = completed.stdout + completed.stderr
    assert re.search(r"dem\.scenes\.\w+ \(b = [0-9.]+ m\) at fidelity 'smoke': deposit spec: key 'b_m'", output)
    assert not (directory / "results").exists()


def test_report_opens_in_a_browser_with_nothing_missing(built):
    from browser import chromium_path, inspect_page

    if chromium_path() is None:
        pytest.fail("Debian's chromium is missing: make test installs it (the debian-test pins of environment.lock)")
    screenshot = ROOT / "test-artifacts" / "report.png"
    page = inspect_page(built / "results/report/index.html", screenshot)
    assert page["images"] == len(FIGURES)
    assert page["broken"] == []
    assert page["links"] >= len(FIGURES) and page["badLinks"] == []
    assert page["console_errors"] == []
    assert screenshot.stat().st_size > 10_000


def test_a_scene_that_declares_phi_is_calibrated_first(tmp_path):
    directory = copy_project(tmp_path)
    config = yaml.safe_load((directory / "config/config.yaml").read_text())
    config["dem"]["scenes"]["b3_phi28"] = {"b": 3.0, "phi": 28.0}
    (directory / "phi_scene.yaml").write_text(yaml.safe_dump(config))
    target = "results/dem/smoke/scenes/b3_phi28/seed1/paper/meta.json"
    output = snakemake(directory, target, "--configfile", "phi_scene.yaml", *SMOKE, "-n").stdout
    jobs = {
        line.split()[0]: int(line.split()[1])
        for line in output.splitlines()
        if re.match(r"^[a-z_]+\s+\d+$", line.strip())
    }
    calibration = config["calibration"]
    seeds = config["dem"]["fidelities"]["smoke"]["biaxial"].get("seeds", calibration["seeds"])
    assert (
        jobs["calibration_biaxial"] == len(calibration["mu_s"]) * len(calibration["pressures"]) * len(seeds)
        and jobs["calibration_table"] == 1
    )
    # The wall run waits for the scene_angles checkpoint (its mu_s is a parameter read from it, so
    # that a calibration change reruns only the scenes whose mu_s moved): until the checkpoint has
    # run, a dry run shows the wall run with its inputs to be determined, and no deposit.
    assert jobs["scene_angles"] == 1 and jobs["dem_translate"] == 1 and "dem_deposit" not in jobs
    assert "input: <TBD>" in output
    assert "results/calibration/smoke/phi_of_mu.csv" in output


def test_slip_surfaces_of_the_smoke_runs_are_reported(built):
    for stop in ("paper", "plateau"):
        slip = yaml.safe_load((built / f"results/dem/smoke/scenes/b3_phi30/seed1/{stop}/slip.json").read_text())
        assert {
            "found",
            "reason",
            "theta_deg",
            "theta_uncertainty_deg",
            "start_height_m",
            "end_height_m",
            "ends_on",
            "quality",
            "counts",
            "threshold",
        } <= set(slip)
        if slip["found"]:
            assert 5.0 < slip["theta_deg"] < 85.0 and slip["theta_uncertainty_deg"] >= 0.0
        else:
            assert slip["theta_deg"] is None and slip["reason"]
    checks = pd.read_csv(built / "results/checks.csv")
    assert checks["check"].str.contains("Biaxial q/p' at the peak, mu_s = 1.5").any()


def test_every_dem_check_has_a_verdict_and_passes_only_when_it_agrees(built):
    checks = pd.read_csv(built / "results/checks.csv")
    dem = checks[checks["claim"].notna()]
    assert len(dem) > 20 and set(dem["verdict"]) <= {"agrees", "differs", "undecided"}
    assert (dem["passed"] == (dem["verdict"] == "agrees")).all()
    assert dem["margin"].notna().all() and {"interval90_low", "seeds_needed", "p_agrees_holm"} <= set(dem.columns)
    # both methods against the DEM, and the paper's conclusions
    assert {"method_E_h", "method_two_walls_E_h", "width_trend", "h0_above_third"} <= set(dem["claim"])
    runs = pd.read_csv(built / "results/dem/smoke/runs.csv")
    assert {"theta_deg", "theta_kind", "delta_stable_deg"} <= set(runs.columns)
    html = (built / "results/report/index.html").read_text()
    assert re.search(r"The \d+ DEM checks are decided by the rule of", html)


def test_snakemake_report_collects_every_figure(built):
    snakemake(built, *SMOKE, "--report", "snakemake-report.html")
    html = (built / "snakemake-report.html").read_text()
    for figure in FIGURES:
        assert f"{figure}.png" in html
    assert "checks.csv" in html and "table2.csv" in html


def test_a_dry_run_refuses_a_phi_beyond_the_built_calibration_table(built):
    config = yaml.safe_load((built / "config/config.yaml").read_text())
    config["dem"]["scenes"]["b3_phi5"] = {"b": 3.0, "phi": 5.0}  # below what the smoke table reaches (mu_s = 0)
    (built / "low_phi.yaml").write_text(yaml.safe_dump(config))
    completed = snakemake(built, "--configfile", "low_phi.yaml", *SMOKE, "-n", check=False)
    output = completed.stdout + completed.stderr
    assert completed.returncode != 0
    assert "dem.scenes.b3_phi5.phi = 5.0 deg is outside the reachable range" in output
    assert "built calibration table" in output and "remove results/calibration/smoke/phi_of_mu.csv" in output


@pytest.mark.parametrize("without_surface", ["one scene", "every scene"])
def test_the_slip_figure_marks_scenes_without_a_surface_in_any_seed(built, tmp_path, without_surface):
    """The default build has such a scene (b = 3 m, phi = 20 deg at the paper's stop); the smoke
    build does not, so its ensemble is edited: the figure must still pass its layout check."""
    import ast
    import json

    import papermill

    executed = (built / "results/notebooks/fig06.ipynb").read_text()
    injected = next(
        cell for cell in json.loads(executed)["cells"] if "injected-parameters" in cell["metadata"].get("tags", [])
    )
    source = "".join(injected["source"])
    parameters = {
        node.targets[0].id: ast.literal_eval(node.value)
        for node in ast.parse(source).body
        if isinstance(node, ast.Assign)
    }
    ensemble = pd.read_csv(built / parameters["ensemble"])
    chosen = ensemble["stop"].eq(parameters["stop"]) & ensemble["scene"].isin(parameters["labels"].split())
    if without_surface == "one scene":
        chosen &= ensemble["scene"].eq(parameters["labels"].split()[0])
    ensemble.loc[chosen, ["theta_deg_n", "n_surface", "n_band"]] = 0
    ensemble.loc[chosen, ["theta_deg_mean", "theta_deg_se"]] = float("nan")
    ensemble.to_csv(tmp_path / "ensemble.csv", index=False)
    parameters |= {
        "ensemble": str(tmp_path / "ensemble.csv"),
        **{suffix: str(tmp_path / f"fig06.{suffix}") for suffix in ("png", "pdf", "csv")},
    }
    papermill.execute_notebook(
        built / "notebooks/fig_dem_fields.ipynb",
        tmp_path / "fig06.ipynb",
        parameters=parameters,
        kernel_name="python3",
        progress_bar=False,
        cwd=str(built),
    )
    table = pd.read_csv(tmp_path / "fig06.csv")
    ensemble_rows = table[table["source"].str.startswith("ensemble")]
    assert (ensemble_rows["theta_seeds"] == 0).sum() == chosen.sum() > 0
    assert (tmp_path / "fig06.png").stat().st_size > 0

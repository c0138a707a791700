# Helpers shared by the rules: config validation, the figure registry, input functions.
from pathlib import Path

from narrowbackfill.runs import calibration
from narrowbackfill.plan import contracts, figures, scenes
from narrowbackfill.plan.jobs import Plan, canonical
from narrowbackfill.study import design as study_design
from narrowbackfill.plan.config import ConfigError, validate_config

try:
    validate_config(config, workflow.source_path("../schemas/config.schema.yaml"))
except ConfigError as error:
    raise ValueError(f"config error: {error}") from None


def refuse_scenes_beyond_the_built_calibration():
    """A scene's declared phi beyond the reachable range of an already built calibration table of
    this very grid fails while the DAG is built (a dry run too), not after the calibration."""
    path = Path(contracts.CALIBRATION_TABLE.format(fidelity=config["fidelity"]))
    if not path.exists():
        return
    table = calibration.read_table(path)
    grid = {
        **config["calibration"],
        "seeds": scenes.calibration_seeds(config["calibration"], config["dem"]["fidelities"][config["fidelity"]]),
    }
    if not calibration.table_matches_calibration(table, grid):
        return  # another grid: the table will be rebuilt, and scene_angles judges the scenes then
    problems = calibration.unreachable_scenes(config["dem"]["scenes"], table, config["calibration"]["basis"])
    if problems:
        raise ValueError(
            f"config error: {problems[0]}"
            + (f" (and {len(problems) - 1} more)" if len(problems) > 1 else "")
            + f"; declare a reachable phi or mu_s (remove {path} to rebuild the calibration first)"
        )


refuse_scenes_beyond_the_built_calibration()


ANALYTIC = canonical(config["analytic"])
# Source files of the solver (the theory subpackage): a change to them reruns the analytical jobs.
SOLVER_SOURCES = sorted(str(path) for path in Path("src/narrowbackfill/theory").glob("*.py"))
# DEM: the interpreter that has YADE (Debian's python3), and the engine's sources (a change
# reruns the DEM jobs).
YADE_PYTHON = config["yade_python"]
PLAN = Plan(config)
DEM = PLAN.dem
FIDELITY = PLAN.fidelity
# Issue 7: the fidelity study's points are fidelities study-<point> and its seeds scenes
# study-seed<n>; every DEM rule reads FIDELITIES and SCENES (the main workflow's dem_runs()
# and summary still list DEM["scenes"] only).
STUDY = PLAN.study
FIDELITIES = PLAN.fidelities
SCENES = PLAN.scenes


# The dem subpackage but its biaxial spec, which only the calibration runs (as workflow/yade).
DEM_PACKAGE_SOURCES = sorted(
    str(path) for path in Path("src/narrowbackfill/dem").glob("*.py") if path.name != "biaxial.py"
)
DEM_ENGINE_SOURCES = sorted(
    [str(path) for path in Path("workflow/yade").glob("*.py") if path.name != "biaxial.py"] + DEM_PACKAGE_SOURCES
)
CALIBRATION_ENGINE_SOURCES = sorted(
    ["workflow/yade/biaxial.py", "workflow/yade/_scene.py", "src/narrowbackfill/dem/biaxial.py"] + DEM_PACKAGE_SOURCES
)
# The one reader of the runs' records (meta.json, sample.json, slip.json): a change to it reruns
# every table built from them.
RUN_RECORD_SOURCES = ["src/narrowbackfill/runs/dem_cost.py", "src/narrowbackfill/runs/records.py"]
STUDY_SOURCES = sorted(str(path) for path in Path("src/narrowbackfill/study").glob("*.py")) + RUN_RECORD_SOURCES
CALIBRATION = canonical(config["calibration"])
DEM_STOPS = PLAN.stops
SLIP = canonical(config["slip"])
# The figures (the registry, narrowbackfill.plan.figures): the report's and the study's.
FIGURE_REGISTRY = figures.registry(ANALYTIC["cases"])
FIGURES = figures.report_figures(ANALYTIC["cases"])


wildcard_constraints:
    case="|".join(ANALYTIC["cases"]),
    sweep="|".join(figures.SWEEPS.values()),
    parameter="phi|delta",
    figure="|".join(FIGURE_REGISTRY),
    fidelity="|".join(FIDELITIES),
    scene="|".join(SCENES) or "(?!)",
    stop="|".join(DEM_STOPS),
    deposit=r"b[0-9.]+_seed[0-9]+",
    seed=r"[0-9]+",
    test=r"mu[0-9.]+_p[0-9.]+_seed[0-9]+",


def case_parameters(wildcards):
    case = ANALYTIC["cases"][wildcards.case]
    return {key: case[key] for key in ("H", "b", "gamma", "phi", "delta", "q")}


def sweep_values(wildcards):
    return ANALYTIC["sweeps"][wildcards.sweep]


def location_range(wildcards):
    return ANALYTIC["location"][wildcards.parameter]


def measured_points(case):
    """A user-supplied CSV of measured points for a case, or nothing (config/measured/README.md)."""
    path = Path("config/measured") / f"{case}.csv"
    return [str(path)] if path.exists() else []


def figure_input(what, figure):
    """The path (or list of paths) of one input of a registry entry (narrowbackfill.plan.figures)."""
    if isinstance(what, figures.File):
        return what.template.format(fidelity=FIDELITY)
    if isinstance(what, figures.SceneFile):
        return f"{first_run(DEM['figures'][what.scene_key], what.stop)}/{what.name}"
    if isinstance(what, figures.GroupFiles):
        return [f"{first_run(scene, what.stop)}/{what.name}" for scene in DEM["figures"][what.group_key]]
    if isinstance(what, figures.EveryRunFiles):
        return [f"{first_run(scene, stop)}/{what.name}" for scene in DEM["scenes"] for stop in DEM_STOPS]
    if isinstance(what, figures.BiaxialFiles):
        return [f"{biaxial_test_folder(FIDELITY, test)}/{what.name}" for test in biaxial_tests()]
    if isinstance(what, figures.Measured):
        return measured_points(figure.measured)
    raise TypeError(f"figure input {what!r} is not a kind the workflow resolves")


def figure_parameter(what):
    """The value of one parameter of a registry entry."""
    if isinstance(what, figures.Config):
        return figures.look_up(config, what.path)
    if isinstance(what, figures.GroupScenes):
        return " ".join(DEM["figures"][what.group_key])
    if isinstance(what, figures.EveryRunLabels):
        return " ".join(f"{scene}/{scene_seeds(scene)[0]}/{stop}" for scene in DEM["scenes"] for stop in DEM_STOPS)
    return what


def figure_inputs(wildcards):
    if wildcards.figure not in FIGURE_REGISTRY:
        raise ValueError(f"figure = {wildcards.figure!r} is not one of {', '.join(FIGURE_REGISTRY)}")
    figure = FIGURE_REGISTRY[wildcards.figure]
    return {
        "notebook": figure.notebook_path,
        **{name: figure_input(what, figure) for name, what in figure.inputs.items()},
    }


def figure_parameters(wildcards, input, output):
    """Papermill parameters of a figure notebook (strings, numbers and booleans): its inputs'
    paths (lists space-separated; measured points "" when none), its parameters, its outputs."""
    parameters = {
        name: " ".join(map(str, path)) if isinstance(path, list) else str(path)
        for name, path in input.items()
        if name != "notebook"
    }
    figure = FIGURE_REGISTRY[wildcards.figure]
    parameters.update({name: figure_parameter(what) for name, what in figure.parameters.items()})
    parameters.update(figure=wildcards.figure, png=output.png, pdf=output.pdf, csv=output.csv)
    return canonical(parameters)


def report_inputs(wildcards):
    return {
        "figures": expand(f"{contracts.FIGURE}.png", figure=FIGURES),
        "figure_data": expand(f"{contracts.FIGURE}.csv", figure=FIGURES),
        "table2": contracts.TABLE2,
        "checks": contracts.CHECKS,
        "resultants": expand(contracts.ANALYTIC_CASE_RESULTANTS, case=ANALYTIC["cases"]),
        "dem_summary": contracts.SUMMARY.format(fidelity=FIDELITY),
        "scene_angles": contracts.SCENE_ANGLES.format(fidelity=FIDELITY),
        "calibration_table": contracts.CALIBRATION_TABLE.format(fidelity=FIDELITY),
        # What the methods section and the DEM cost in the provenance are computed from.
        "samples": [f"{deposit_folder(FIDELITY, deposit)}/sample.json" for deposit in main_deposits()],
        "wall_metas": [f"{scene_run(*run)}/meta.json" for run in dem_runs()],
        "ensemble": contracts.ENSEMBLE.format(fidelity=FIDELITY),
        "biaxial_metas": [f"{biaxial_test_folder(FIDELITY, test)}/meta.json" for test in biaxial_tests()],
        "biaxial_samples": [f"{biaxial_sample_folder(FIDELITY, sample)}/sample.json" for sample in biaxial_samples()],
        "benchmarks": benchmark_files(),
        "paper": "config/paper.yaml",
        # the figures' titles and captions
        "figure_registry": "src/narrowbackfill/plan/figures.py",
        "template": "report/template.html.j2",
        **study_report_inputs(),
    }


# The configuration the report shows: the fidelity study's block only when the report includes
# the study, so that editing an excluded study reruns no report.
REPORT_CONFIG = canonical(
    {key: value for key, value in config.items() if key != "fidelity_study" or STUDY.get("include_in_report")}
)


def study_report_inputs():
    """The fidelity study's table, recommendation and figure, when fidelity_study.include_in_report."""
    if not STUDY.get("include_in_report"):
        return {}
    return {
        "study_points": contracts.STUDY_POINTS,
        "study_recommendation": contracts.STUDY_RECOMMENDATION,
        "study_figure": contracts.FIGURE.format(figure="figStudy") + ".png",
        "study_figure_data": contracts.FIGURE.format(figure="figStudy") + ".csv",
    }


def benchmark_files():
    """The benchmark TSV of every job upstream of the report (run time and memory per rule), from
    the rules' own templates (contracts.BENCHMARKS) over the jobs of the default target."""
    bench = contracts.benchmark
    return [
        *[bench("analytic_case", case=case) for case in ANALYTIC["cases"]],
        *[bench("analytic_sweep", sweep=sweep) for sweep in figures.SWEEPS.values()],
        *[bench("analytic_location", parameter=parameter) for parameter in ("phi", "delta")],
        bench("analytic_table2"),
        bench("analytic_schematic"),
        *[bench("figure", figure=figure) for figure in FIGURES],
        bench("checks"),
        *[bench("dem_deposit", fidelity=FIDELITY, deposit=deposit) for deposit in main_deposits()],
        *[
            bench("dem_translate", fidelity=FIDELITY, scene=scene, seed=seed, stop=stop)
            for scene, seed, stop in dem_runs()
        ],
        bench("dem_summary", fidelity=FIDELITY),
        bench("dem_ensemble", fidelity=FIDELITY),
        *[bench("slip", fidelity=FIDELITY, scene=scene, seed=seed, stop=stop) for scene, seed, stop in dem_runs()],
        *[bench("calibration_sample", fidelity=FIDELITY, sample=sample) for sample in biaxial_samples()],
        *[bench("calibration_biaxial", fidelity=FIDELITY, test=test) for test in biaxial_tests()],
        bench("calibration_table", fidelity=FIDELITY),
        bench("scene_angles", fidelity=FIDELITY),
    ]


def deposit_folder(fidelity, deposit):
    return contracts.DEPOSIT.format(fidelity=fidelity, deposit=deposit)


def biaxial_test_folder(fidelity, test):
    return contracts.BIAXIAL_TEST.format(fidelity=fidelity, test=test)


def biaxial_sample_folder(fidelity, sample):
    return contracts.BIAXIAL_SAMPLE.format(fidelity=fidelity, sample=sample)


# The DEM's scenes, seeds, runs and deposits: narrowbackfill.plan.jobs.Plan.
scene_seeds = PLAN.scene_seeds
scene_run = PLAN.scene_run
first_run = PLAN.first_run
main_deposits = PLAN.main_deposits
deposit_of = PLAN.deposit_of
deposit_source = PLAN.deposit_source


def deposit_spec_of(wildcards):
    return PLAN.deposit_spec(wildcards.fidelity, wildcards.deposit)


def deposit_inputs(wildcards):
    source = deposit_source(wildcards.fidelity, wildcards.deposit)
    if source is None:
        return {"engine": DEM_ENGINE_SOURCES}
    folder = deposit_folder(wildcards.fidelity, source)
    # layers.npz is written before sample.json, the completion marker: the source is complete with it.
    return {
        "engine": DEM_ENGINE_SOURCES,
        "source_state": f"{folder}/state.yade.gz",
        "source_sample": f"{folder}/sample.json",
    }


def deposit_source_of(wildcards):
    return deposit_source(wildcards.fidelity, wildcards.deposit) or ""


def translate_inputs(wildcards):
    seed = int(wildcards.seed)
    deposit = deposit_folder(
        PLAN.deposit_fidelity(wildcards.fidelity, wildcards.scene, seed), deposit_of(wildcards.scene, seed)
    )
    inputs = {
        "engine": DEM_ENGINE_SOURCES,
        "deposit_spec": f"{deposit}/spec.json",
        "state": f"{deposit}/state.yade.gz",
        "sample": f"{deposit}/sample.json",
    }
    if "phi" in SCENES[wildcards.scene]:
        # Waits for the checkpoint; ancient: a rewritten table reruns a wall run only where its
        # scene's mu_s (translate_mu_s, a parameter) changed. Until the checkpoint has run, a dry
        # run lists every such wall run, since their mu_s are not known yet.
        angles = checkpoints.scene_angles.get(fidelity=wildcards.fidelity).output[0]
        inputs["scene_angles"] = ancient(angles)
    return inputs


def translate_mu_s(wildcards):
    """A phi-declared scene's mu_s from scene_angles.csv (built: translate_inputs waited for it);
    None where the scene declares mu_s (in the settings)."""
    if "phi" not in SCENES[wildcards.scene]:
        return None
    return calibration.scene_mu_s(contracts.SCENE_ANGLES.format(fidelity=wildcards.fidelity), wildcards.scene)


def translate_settings_of(wildcards):
    return PLAN.translate_settings(wildcards.fidelity, wildcards.scene, wildcards.stop)


def dem_scene_outputs(fidelity=FIDELITY):
    """meta.json and slip.json of every run, and the ensemble tables: the DEM part of the default target."""
    return [
        f"{scene_run(scene, seed, stop, fidelity)}/{name}.json"
        for scene, seed, stop in dem_runs()
        for name in ("meta", "slip")
    ] + [contracts.ENSEMBLE.format(fidelity=fidelity)]


def dem_runs(wildcards=None):
    return PLAN.dem_runs()


def dem_summary_inputs(wildcards):
    return {
        "metas": [f"{scene_run(scene, seed, stop, wildcards.fidelity)}/meta.json" for scene, seed, stop in dem_runs()],
        "code": RUN_RECORD_SOURCES,
    }


def dem_ensemble_inputs(wildcards):
    runs = dem_runs()
    return {
        "summary": contracts.SUMMARY.format(fidelity=wildcards.fidelity),
        "slips": [f"{scene_run(*run, wildcards.fidelity)}/slip.json" for run in runs],
        "profiles": [f"{scene_run(*run, wildcards.fidelity)}/profile.csv" for run in runs],
        "code": ["src/narrowbackfill/runs/ensemble.py", *RUN_RECORD_SOURCES],
    }


def slip_files(wildcards=None):
    return [f"{scene_run(*run)}/slip.json" for run in dem_runs()]


def study_run_folders():
    """(point, seed, stop, folder) of every run of the fidelity study."""
    return (
        [
            (point, seed, stop, scene_run(scene, seed, stop, fidelity))
            for point, fidelity, scene, stop, seed in study_design.study_runs(STUDY)
        ]
        if STUDY
        else []
    )


def study_run_outputs():
    return [f"{folder}/{name}.json" for *_, folder in study_run_folders() for name in ("meta", "slip")]


def study_table_runs(wildcards=None):
    """One record per study run: where its outputs and both benchmark TSVs are."""
    records = []
    for point, seed, stop, folder in study_run_folders():
        fidelity, scene = study_design.fidelity_name(point), study_design.scene_name(seed)
        records.append(
            {
                "point": point,
                "seed": seed,
                "stop": stop,
                "fidelity": fidelity,
                "folder": folder,
                "sample": f"{deposit_folder(PLAN.deposit_fidelity(fidelity, scene, seed), deposit_of(scene, seed))}/sample.json",
                "deposit_benchmark": contracts.benchmark(
                    "dem_deposit",
                    fidelity=PLAN.deposit_fidelity(fidelity, scene, seed),
                    deposit=deposit_of(scene, seed),
                ),
                "translate_benchmark": contracts.benchmark(
                    "dem_translate", fidelity=fidelity, scene=scene, seed=seed, stop=stop
                ),
            }
        )
    return records


def study_table_inputs(wildcards):
    runs = study_table_runs()
    return {
        "metas": [f"{run['folder']}/meta.json" for run in runs],
        "profiles": [f"{run['folder']}/profile.csv" for run in runs],
        "slips": [f"{run['folder']}/slip.json" for run in runs],
        "samples": [run["sample"] for run in runs],
        "benchmarks": [run[key] for run in runs for key in ("deposit_benchmark", "translate_benchmark")],
        "code": STUDY_SOURCES,
        **(
            {"calibration": contracts.CALIBRATION_TABLE.format(fidelity=FIDELITY)}
            if STUDY.get("rankine_phi") is None
            else {}
        ),
    }


CALIBRATION_SEEDS = scenes.calibration_seeds(CALIBRATION, FIDELITIES[FIDELITY])


def biaxial_tests():
    return [
        contracts.biaxial_name(mu, pressure, seed)
        for mu in CALIBRATION["mu_s"]
        for pressure in CALIBRATION["pressures"]
        for seed in CALIBRATION_SEEDS
    ]


def biaxial_samples():
    return [
        contracts.biaxial_sample_name(pressure, seed)
        for pressure in CALIBRATION["pressures"]
        for seed in CALIBRATION_SEEDS
    ]


def biaxial_spec_of(wildcards):
    return scenes.biaxial_spec(DEM, FIDELITIES[wildcards.fidelity], *contracts.parse_biaxial_name(wildcards.test))


def biaxial_sample_spec_of(wildcards):
    pressure, seed = contracts.parse_biaxial_sample_name(wildcards.sample)
    return scenes.biaxial_sample_spec(DEM, FIDELITIES[wildcards.fidelity], pressure, seed)


def biaxial_inputs(wildcards):
    _, pressure, seed = contracts.parse_biaxial_name(wildcards.test)
    folder = biaxial_sample_folder(wildcards.fidelity, contracts.biaxial_sample_name(pressure, seed))
    return {
        "engine": CALIBRATION_ENGINE_SOURCES,
        "sample": f"{folder}/sample.json",
        "sample_state": f"{folder}/state.yade.gz",
    }


def calibration_inputs(wildcards):
    folders = [biaxial_test_folder(wildcards.fidelity, test) for test in biaxial_tests()]
    return {
        "metas": [f"{folder}/meta.json" for folder in folders],
        "curves": [f"{folder}/curve.csv" for folder in folders],
        "code": ["src/narrowbackfill/runs/calibration.py", "src/narrowbackfill/dem/biaxial.py"],
    }


# Scheduler resources (issue 8)
# Run time (minutes) and memory (MB) of each DEM job, for a cluster scheduler
# (workflow/profiles/slurm): estimated from the job's spec by narrowbackfill.plan.resources, so
# they follow the scene's particle count and the fidelity. A local run sets no --resources
# limit on them: there they are hints that change no scheduling.
from narrowbackfill.plan import resources as scheduler_resources


def deposit_job_resources(wildcards):
    return scheduler_resources.deposit_resources(deposit_spec_of(wildcards))


def translate_job_resources(wildcards):
    deposit = PLAN.scene_deposit_spec(wildcards.fidelity, wildcards.scene, int(wildcards.seed))
    return scheduler_resources.translate_resources(deposit, translate_settings_of(wildcards))


def biaxial_job_resources(wildcards):
    return scheduler_resources.biaxial_resources(biaxial_spec_of(wildcards))


def biaxial_sample_job_resources(wildcards):
    return scheduler_resources.biaxial_sample_resources(biaxial_sample_spec_of(wildcards))


# {"runtime", "mem_mb", "particles", "steps"} of one job, by DEM rule.
DEM_JOB_RESOURCES = {
    "dem_deposit": deposit_job_resources,
    "dem_translate": translate_job_resources,
    "calibration_biaxial": biaxial_job_resources,
    "calibration_sample": biaxial_sample_job_resources,
}


def dem_runtime(rule):
    """Input function of a DEM rule's runtime resource (minutes)."""
    return lambda wildcards: DEM_JOB_RESOURCES[rule](wildcards)["runtime"]


def dem_mem_mb(rule):
    """Input function of a DEM rule's mem_mb resource (MB)."""
    return lambda wildcards: DEM_JOB_RESOURCES[rule](wildcards)["mem_mb"]

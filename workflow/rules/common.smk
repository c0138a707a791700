# Helpers shared by the rules: config validation, the figure registry, input functions.
import json
import os
import shlex
import sys
from pathlib import Path

from narrowbackfill import scenes
from narrowbackfill.config import ConfigError, validate_config

try:
    validate_config(config, workflow.source_path("../schemas/config.schema.yaml"))
except ConfigError as error:
    raise ValueError(f"config error: {error}") from None

# Shell jobs (papermill) use the tools of the environment Snakemake runs in, activated or not.
os.environ["PATH"] = f"{Path(sys.executable).parent}{os.pathsep}{os.environ.get('PATH', '')}"



def canonical(value):
    """The value with every mapping's keys sorted: reordering keys in a config file changes no
    params and so reruns no job."""
    if isinstance(value, dict):
        return {key: canonical(value[key]) for key in sorted(value)}
    if isinstance(value, list):
        return [canonical(item) for item in value]
    return value


ANALYTIC = canonical(config["analytic"])
# Source files of the solver: a change to them reruns the analytical jobs.
SOLVER_SOURCES = [f"src/narrowbackfill/{name}.py" for name in
                  ("_special", "analytic", "classic", "checks", "methods", "parameters", "studies")]
# DEM: the interpreter that has YADE (Debian's python3), and the engine's sources (a change
# reruns the DEM jobs).
YADE_PYTHON = os.environ.get("NARROWBACKFILL_YADE_PYTHON", "/usr/bin/python3")
DEM = canonical(config["dem"])
FIDELITY = config["fidelity"]
DEM_PACKAGE_SOURCES = sorted(str(path) for path in Path("src/narrowbackfill/dem").glob("*.py"))
DEM_ENGINE_SOURCES = sorted(
    [str(path) for path in Path("workflow/yade").glob("*.py") if path.name != "biaxial.py"]
    + DEM_PACKAGE_SOURCES
)
CALIBRATION_ENGINE_SOURCES = sorted(
    ["workflow/yade/biaxial.py", "workflow/yade/_scene.py", "src/narrowbackfill/calibration.py"]
    + DEM_PACKAGE_SOURCES
)
CALIBRATION = canonical(config["calibration"])
DEM_STOPS = sorted(DEM["loading"]["stops"])
SLIP = canonical(config["slip"])
SWEEP_FIGURES = {"fig11": "width", "fig12": "phi", "fig13": "delta"}
CASE_FIGURES = {f"fig{case['figure']:02d}": name for name, case in ANALYTIC["cases"].items()}
# Figures 5 and 6 at the paper's stop, and again (b) at the plateau stop.
FIELD_FIGURES = {"fig05": ("width_scenes", "paper"), "fig05b": ("width_scenes", "plateau"),
                 "fig06": ("phi_scenes", "paper"), "fig06b": ("phi_scenes", "plateau")}
FIGURES = sorted([*CASE_FIGURES, *SWEEP_FIGURES, *FIELD_FIGURES, "fig02", "fig03", "fig04", "fig14", "figS1",
                  "figS2"])


wildcard_constraints:
    case="|".join(ANALYTIC["cases"]),
    sweep="|".join(SWEEP_FIGURES.values()),
    parameter="phi|delta",
    figure="fig[0-9][0-9]b?|figS[0-9]+",
    fidelity="|".join(DEM["fidelities"]),
    scene="|".join(DEM["scenes"]) or "(?!)",
    stop="|".join(DEM_STOPS),
    deposit=r"b[0-9.]+_seed[0-9]+",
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


def figure_inputs(wildcards):
    figure = wildcards.figure
    if figure in CASE_FIGURES:
        case = CASE_FIGURES[figure]
        return {"notebook": "notebooks/fig_case.ipynb",
                "profiles": f"results/analytic/cases/{case}_profiles.csv",
                "resultants": f"results/analytic/cases/{case}_resultants.csv",
                "measured": measured_points(case)}
    if figure in SWEEP_FIGURES:
        return {"notebook": "notebooks/fig_sweep.ipynb",
                "sweep": f"results/analytic/sweeps/{SWEEP_FIGURES[figure]}.csv"}
    if figure == "fig14":
        return {"notebook": "notebooks/fig_location.ipynb",
                "phi": "results/analytic/location/phi.csv",
                "delta": "results/analytic/location/delta.csv",
                "paper": "config/paper.yaml"}
    if figure == "fig02":
        run = scene_run(DEM["figures"]["model_scene"], "paper")
        return {"notebook": "notebooks/fig_dem_model.ipynb", "field": f"{run}/field.npz", "meta": f"{run}/meta.json"}
    if figure == "fig04":
        scene = DEM["figures"]["profile_scene"]
        paper, plateau = scene_run(scene, "paper"), scene_run(scene, "plateau")
        return {"notebook": "notebooks/fig_dem_profile.ipynb",
                "paper_profile": f"{paper}/profile.csv", "paper_meta": f"{paper}/meta.json",
                "plateau_profile": f"{plateau}/profile.csv", "plateau_meta": f"{plateau}/meta.json",
                "measured": measured_points("fig04")}
    if figure == "fig03":
        folders = [f"results/calibration/biaxial/{FIDELITY}/{test}" for test in biaxial_tests()]
        return {"notebook": "notebooks/fig_calibration.ipynb",
                "curves": [f"{folder}/curve.csv" for folder in folders],
                "metas": [f"{folder}/meta.json" for folder in folders],
                "table": f"results/calibration/{FIDELITY}/phi_of_mu.csv", "paper": "config/paper.yaml"}
    if figure in FIELD_FIGURES:
        group, stop = FIELD_FIGURES[figure]
        folders = [scene_run(scene, stop) for scene in DEM["figures"][group]]
        return {"notebook": "notebooks/fig_dem_fields.ipynb", "angles": f"results/dem/{FIDELITY}/scene_angles.csv",
                "fields": [f"{folder}/field.npz" for folder in folders],
                "metas": [f"{folder}/meta.json" for folder in folders],
                "slips": [f"{folder}/slip.json" for folder in folders]}
    if figure == "figS2":
        folders = [scene_run(scene, stop) for scene in DEM["figures"]["width_scenes"] for stop in DEM_STOPS]
        return {"notebook": "notebooks/fig_dem_theory.ipynb", "angles": f"results/dem/{FIDELITY}/scene_angles.csv",
                "profiles": [f"{folder}/profile.csv" for folder in folders],
                "metas": [f"{folder}/meta.json" for folder in folders]}
    if figure == "figS1":
        return {"notebook": "notebooks/fig_dem_history.ipynb",
                "summary": f"results/dem/{FIDELITY}/summary.csv",
                "histories": [f"results/dem/{FIDELITY}/scenes/{scene}/{stop}/history.csv"
                              for scene, stop in dem_runs()]}
    raise ValueError(f"figure = {figure!r} is not one of {', '.join(FIGURES)}")


def figure_parameters(wildcards, input, output):
    """Papermill parameters of a figure notebook, as one shell-quoted YAML (JSON) document."""
    parameters = {name: " ".join(map(str, path)) if isinstance(path, list) else str(path)
                  for name, path in input.items() if name != "notebook"}
    parameters.update(figure=wildcards.figure, png=output.png, pdf=output.pdf, csv=output.csv)
    if "measured" in input.keys():
        parameters["measured"] = str(input.measured) if input.measured else ""
    if wildcards.figure in FIELD_FIGURES:
        group, stop = FIELD_FIGURES[wildcards.figure]
        scenes_shown = DEM["figures"][group]
        for name in ("fields", "metas", "slips"):
            parameters.pop(name)
        parameters.update(runs=" ".join(scene_run(scene, stop) for scene in scenes_shown),
                          labels=" ".join(scenes_shown), theta_panel=group == "phi_scenes")
    if wildcards.figure == "figS2":
        pairs = [(scene, stop) for scene in DEM["figures"]["width_scenes"] for stop in DEM_STOPS]
        for name in ("profiles", "metas"):
            parameters.pop(name)
        parameters.update(runs=" ".join(scene_run(scene, stop) for scene, stop in pairs),
                          labels=" ".join(scene for scene, _ in pairs))
    if wildcards.figure == "fig03":
        for name in ("curves", "metas"):
            parameters[name] = " ".join(str(path) for path in input[name])
        parameters.update(check_mu_s=CALIBRATION["check_mu_s"])
    if wildcards.figure == "fig04":
        parameters.update(phi=DEM["figures"]["profile_phi"], delta=DEM["figures"]["profile_delta"])
    if wildcards.figure in CASE_FIGURES:
        case = CASE_FIGURES[wildcards.figure]
        parameters.update(case=case, source=ANALYTIC["cases"][case]["source"])
    return shlex.quote(json.dumps(parameters, sort_keys=True))


def report_inputs(wildcards):
    return {
        "figures": expand("results/figures/{figure}.png", figure=FIGURES),
        "figure_data": expand("results/figures/{figure}.csv", figure=FIGURES),
        "table2": "results/analytic/table2.csv",
        "checks": "results/checks.csv",
        "resultants": expand("results/analytic/cases/{case}_resultants.csv", case=ANALYTIC["cases"]),
        "dem_summary": f"results/dem/{FIDELITY}/summary.csv",
        "benchmarks": benchmark_files(),
        "paper": "config/paper.yaml",
        "captions": "report/captions.yaml",
        "template": "report/template.html.j2",
    }


def benchmark_files():
    """The benchmark TSV of every job upstream of the report (run time and memory per rule)."""
    return [
        *expand("results/benchmarks/analytic_case/{case}.tsv", case=ANALYTIC["cases"]),
        *expand("results/benchmarks/analytic_sweep/{sweep}.tsv", sweep=SWEEP_FIGURES.values()),
        *expand("results/benchmarks/analytic_location/{parameter}.tsv", parameter=["phi", "delta"]),
        "results/benchmarks/analytic_table2.tsv",
        *expand("results/benchmarks/figure/{figure}.tsv", figure=FIGURES),
        "results/benchmarks/checks.tsv",
        *expand("results/benchmarks/dem_deposit/{fidelity}_{deposit}.tsv", fidelity=FIDELITY,
                deposit=sorted({deposit_of_scene(scene) for scene in DEM["scenes"]})),
        *[f"results/benchmarks/dem_translate/{FIDELITY}_{scene}_{stop}.tsv" for scene, stop in dem_runs()],
        f"results/benchmarks/dem_summary/{FIDELITY}.tsv",
    ]


def scene_run(scene, stop, fidelity=FIDELITY):
    """Folder of one wall run."""
    return f"results/dem/{fidelity}/scenes/{scene}/{stop}"


def deposit_of_scene(scene):
    return scenes.deposit_name(DEM["scenes"][scene]["b"], DEM["seed"])


def deposit_spec_of(wildcards):
    """The deposit spec of a deposit name b{b}_seed{seed} at a fidelity."""
    width, seed = wildcards.deposit[1:].split("_seed")
    return scenes.deposit_spec(DEM, DEM["fidelities"][wildcards.fidelity], float(width), int(seed))


def translate_inputs(wildcards):
    deposit = f"results/dem/{wildcards.fidelity}/deposits/{deposit_of_scene(wildcards.scene)}"
    inputs = {"engine": DEM_ENGINE_SOURCES, "deposit_spec": f"{deposit}/spec.json",
              "state": f"{deposit}/state.yade.gz", "sample": f"{deposit}/sample.json"}
    if "phi" in DEM["scenes"][wildcards.scene]:
        inputs["calibration"] = f"results/calibration/{wildcards.fidelity}/phi_of_mu.csv"
    return inputs


def translate_settings_of(wildcards):
    return scenes.translate_settings(DEM, DEM["fidelities"][wildcards.fidelity],
                                     DEM["scenes"][wildcards.scene], wildcards.stop)


def dem_scene_outputs(fidelity=FIDELITY):
    """meta.json and slip.json of every scene at every stop: the DEM part of the default target."""
    return expand("results/dem/{fidelity}/scenes/{scene}/{stop}/{name}.json", fidelity=fidelity,
                  scene=DEM["scenes"], stop=DEM_STOPS, name=["meta", "slip"])


def dem_runs(wildcards=None):
    """(scene, stop) of every wall run, in the order of the summary table."""
    return [[scene, stop] for scene in DEM["scenes"] for stop in DEM_STOPS]


def dem_summary_inputs(wildcards):
    return {"metas": [f"results/dem/{wildcards.fidelity}/scenes/{scene}/{stop}/meta.json"
                      for scene, stop in dem_runs()]}


def slip_files(wildcards=None):
    return [f"{scene_run(scene, stop)}/slip.json" for scene, stop in dem_runs()]


def biaxial_tests():
    return [scenes.biaxial_name(mu, pressure, seed) for mu in CALIBRATION["mu_s"]
            for pressure in CALIBRATION["pressures"] for seed in CALIBRATION["seeds"]]


def biaxial_spec_of(wildcards):
    mu, rest = wildcards.test[2:].split("_p")
    pressure, seed = rest.split("_seed")
    return scenes.biaxial_spec(DEM, DEM["fidelities"][wildcards.fidelity], float(mu), float(pressure), int(seed))


def calibration_inputs(wildcards):
    return {"metas": [f"results/calibration/biaxial/{wildcards.fidelity}/{test}/meta.json"
                      for test in biaxial_tests()],
            "code": "src/narrowbackfill/calibration.py"}

"""The figure registry: one entry per figure of the report (showyourwork's figure tree is the model).

Each entry names its notebook, the files it reads, the parameters it is drawn with, its caption
(the key of report/captions.yaml, the figure's name) and the user-supplied measured points it
takes (config/measured/NAME.csv), if any. The workflow (workflow/rules/common.smk) resolves an
entry's inputs into paths and its parameters into values; the report and the tests read the
registry too, so adding a figure touches its entry here and its notebook.

Inputs are descriptions, not paths, because the paths depend on the configuration (the fidelity,
the scenes a figure shows, their seeds):

- ``File(template)``: one file; the template may use {fidelity}.
- ``SceneFile(scene_key, stop, name)``: a file of the first seed's run of the scene named by
  dem.figures.<scene_key>, at a stop.
- ``GroupFiles(group_key, stop, name)``: that file for every scene of dem.figures.<group_key>.
- ``EveryRunFiles(name)``: that file of the first seed's run of every scene at every stop.
- ``BiaxialFiles(name)``: that file of every biaxial test of the calibration.
- ``Measured()``: the user's config/measured/<measured>.csv when it exists, else nothing.

Parameters are constants, ``Config(path)`` (a value of the configuration by its dotted path),
``GroupScenes(group_key)`` (the scene names of a group) or ``EveryRunLabels()``.
"""

from __future__ import annotations

from dataclasses import dataclass, field


@dataclass(frozen=True)
class File:
    template: str


@dataclass(frozen=True)
class SceneFile:
    scene_key: str
    stop: str
    name: str


@dataclass(frozen=True)
class GroupFiles:
    group_key: str
    stop: str
    name: str


@dataclass(frozen=True)
class EveryRunFiles:
    name: str


@dataclass(frozen=True)
class BiaxialFiles:
    name: str


@dataclass(frozen=True)
class Measured:
    pass


@dataclass(frozen=True)
class Config:
    path: str


@dataclass(frozen=True)
class GroupScenes:
    """The scene names of dem.figures.<group_key>, space-separated (a notebook's labels)."""

    group_key: str


@dataclass(frozen=True)
class EveryRunLabels:
    """'scene/seed/stop' of the first seed's run of every scene at every stop (labels, not paths)."""


@dataclass(frozen=True)
class Figure:
    notebook: str
    inputs: dict = field(default_factory=dict)
    parameters: dict = field(default_factory=dict)
    measured: str | None = None
    #: False for a figure outside the default report (the fidelity study's).
    in_report: bool = True

    @property
    def notebook_path(self) -> str:
        return f"notebooks/{self.notebook}.ipynb"


ENSEMBLE = File("results/dem/{fidelity}/ensemble.csv")
ENSEMBLE_PROFILES = File("results/dem/{fidelity}/ensemble_profiles.csv")
SCENE_ANGLES = File("results/dem/{fidelity}/scene_angles.csv")
PAPER = File("config/paper.yaml")
SCHEMATIC = File("results/analytic/schematic.json")

#: The sweeps of Figures 11-13 (config analytic.sweeps).
SWEEPS = {"fig11": "width", "fig12": "phi", "fig13": "delta"}


def _field_figure(group_key: str, stop: str, summary: str) -> Figure:
    """Figures 5 and 6: the first seed's fields of a group of scenes, and the ensemble's theta."""
    return Figure(
        "fig_dem_fields",
        inputs={
            "angles": SCENE_ANGLES,
            "ensemble": ENSEMBLE,
            "fields": GroupFiles(group_key, stop, "field.npz"),
            "metas": GroupFiles(group_key, stop, "meta.json"),
            "slips": GroupFiles(group_key, stop, "slip.json"),
        },
        parameters={"labels": GroupScenes(group_key), "stop": stop, "summary": summary},
    )


STATIC = {
    "fig02": Figure(
        "fig_dem_model",
        inputs={
            "field": SceneFile("model_scene", "paper", "field.npz"),
            "meta": SceneFile("model_scene", "paper", "meta.json"),
        },
    ),
    "fig03": Figure(
        "fig_calibration",
        inputs={
            "curves": BiaxialFiles("curve.csv"),
            "metas": BiaxialFiles("meta.json"),
            "table": File("results/calibration/{fidelity}/phi_of_mu.csv"),
            "paper": PAPER,
        },
        parameters={"check_mu_s": Config("calibration.check_mu_s")},
    ),
    "fig04": Figure(
        "fig_dem_profile",
        inputs={
            "ensemble": ENSEMBLE,
            "ensemble_profiles": ENSEMBLE_PROFILES,
            "meta": SceneFile("profile_scene", "paper", "meta.json"),
            "measured": Measured(),
        },
        parameters={
            "scene": Config("dem.figures.profile_scene"),
            "phi": Config("dem.figures.profile_phi"),
            "delta": Config("dem.figures.profile_delta"),
        },
        measured="fig04",
    ),
    "fig05": _field_figure("width_scenes", "paper", "b"),
    "fig05b": _field_figure("width_scenes", "plateau", "b"),
    "fig06": _field_figure("phi_scenes", "paper", "phi"),
    "fig06b": _field_figure("phi_scenes", "plateau", "phi"),
    "fig07": Figure("fig_arching_element", inputs={"schematic": SCHEMATIC}),
    "fig08": Figure("fig_trapezoid", inputs={"schematic": SCHEMATIC}),
    **{
        name: Figure("fig_sweep", inputs={"sweep": File(f"results/analytic/sweeps/{sweep}.csv")})
        for name, sweep in SWEEPS.items()
    },
    "fig14": Figure(
        "fig_location",
        inputs={
            "phi": File("results/analytic/location/phi.csv"),
            "delta": File("results/analytic/location/delta.csv"),
            "paper": PAPER,
        },
    ),
    "figS1": Figure(
        "fig_dem_history",
        inputs={"summary": File("results/dem/{fidelity}/summary.csv"), "histories": EveryRunFiles("history.csv")},
        parameters={"history_runs": EveryRunLabels()},
    ),
    "figS2": Figure(
        "fig_dem_theory",
        inputs={"angles": SCENE_ANGLES, "ensemble": ENSEMBLE, "ensemble_profiles": ENSEMBLE_PROFILES},
        parameters={"scenes": GroupScenes("width_scenes")},
    ),
    "figStudy": Figure(
        "fig_study",
        inputs={"table": File("results/study/table.csv"), "points": File("results/study/points.csv")},
        in_report=False,
    ),
}


def case_figure(case: str, source: str) -> Figure:
    """Figures 9 and 10: the presented approach and the classic theories for an analytic case,
    against the user's measured points of that case."""
    return Figure(
        "fig_case",
        inputs={
            "profiles": File(f"results/analytic/cases/{case}_profiles.csv"),
            "resultants": File(f"results/analytic/cases/{case}_resultants.csv"),
            "measured": Measured(),
        },
        parameters={"case": case, "source": source},
        measured=case,
    )


def registry(analytic_cases: dict) -> dict[str, Figure]:
    """Every figure by name: the static entries and one per analytic case (config analytic.cases,
    each with its figure number)."""
    cases = {f"fig{case['figure']:02d}": case_figure(name, case["source"]) for name, case in analytic_cases.items()}
    clash = sorted(set(cases) & set(STATIC))
    if clash:
        raise ValueError(f"analytic.cases: figure numbers {clash} are taken by other figures")
    return dict(sorted({**STATIC, **cases}.items()))


def report_figures(analytic_cases: dict) -> list[str]:
    """The figures of the default report, in order."""
    return [name for name, figure in registry(analytic_cases).items() if figure.in_report]


def look_up(config: dict, path: str):
    """The value of a dotted configuration path, e.g. 'dem.figures.profile_phi'."""
    value = config
    for part in path.split("."):
        value = value[part]
    return value

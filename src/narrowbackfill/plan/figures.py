"""The figure registry: one entry per figure of the report (showyourwork's figure tree is the model).

Each entry names its notebook, the files it reads, the parameters it is drawn with, its title and
caption (Jinja templates the report renders with the configuration, the case, the seeds and their
count) and
the user-supplied measured points it takes (config/measured/NAME.csv), if any. The workflow
(narrowbackfill.plan.jobs.Plan) resolves an entry's inputs into paths and its parameters into values;
the report, its scene table and the tests read the registry too, so adding a figure touches its
entry here and its notebook.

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

from narrowbackfill.plan import contracts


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
    #: "Figure N. What it shows"; the report's figure index and the scene table use "Figure N".
    title: str
    #: A Jinja template over config, case, study, seeds, seed_count and measured_note, over several
    #: lines and rendered as one (caption_template).
    caption: str
    inputs: dict = field(default_factory=dict)
    parameters: dict = field(default_factory=dict)
    measured: str | None = None
    #: False for a figure outside the default report (the fidelity study's).
    in_report: bool = True

    @property
    def notebook_path(self) -> str:
        return f"notebooks/{self.notebook}.ipynb"

    @property
    def label(self) -> str:
        """'Figure 5b' of the title 'Figure 5b. Slip surfaces ...'."""
        return self.title.split(".")[0]

    @property
    def caption_template(self) -> str:
        """The caption as one line, as YAML's folded style would join it."""
        return " ".join(self.caption.split())


ENSEMBLE = File(contracts.ENSEMBLE)
ENSEMBLE_PROFILES = File(contracts.ENSEMBLE_PROFILES)
SCENE_ANGLES = File(contracts.SCENE_ANGLES)
PAPER = File("config/paper.yaml")
SCHEMATIC = File(contracts.SCHEMATIC)

STOP_NAMES = {"paper": "paper's stop", "plateau": "plateau stop"}

#: The sweeps of Figures 11-13 (config analytic.sweeps; the analytic_sweep rule's wildcard).
SWEEPS = {"fig11": "width", "fig12": "phi", "fig13": "delta"}


#: The caption of Figures 5 and 6, with STOP and GROUP for the stop and the group of scenes, and
#: AGAINST for what the last panel's ensemble is drawn against.
FIELD_CAPTION = """
    Displacement magnitude over the wall's at the start-of-loading positions (grey: fixed
    cushion), fidelity "{{ config.fidelity }}", wall stopped at {{ config.dem.loading.stops.STOP *
    100 }} % of H and relaxed. Lines: the slip surface fitted by narrowbackfill.runs.slip_surface
    (threshold {{ config.slip.threshold }} of the wall displacement); dashed: the centre line of a
    diffuse band (no localised jump in displacement, but the rise from 25 % to 75 % of it within
    half the fill width); where the field shows neither the panel says so and no line is drawn.
    Scenes: {% for name in config.dem.figures.GROUP %}{{ name }} (b = {{
    config.dem.scenes[name].b }} m{% if config.dem.scenes[name].phi is defined %}, phi = {{
    config.dem.scenes[name].phi }} deg{% else %}, mu_s = {{ config.dem.scenes[name].mu_s }}{%
    endif %}){{ ", " if not loop.last }}{% endfor %}. Panels: the first seed ({{ seeds[0] }}) of
    each scene. The last panel: the seed ensemble of every scene of the figure at this stop (mean
    over the seeds with a surface or a band, one standard error of that mean; the label k/n: how
    many of the n = {{ seed_count }} seeds showed one), against AGAINST.
    """


def _field_figure(number: str, group_key: str, stop: str, summary: str) -> Figure:
    """Figures 5 and 6: the first seed's fields of a group of scenes, and the ensemble's theta
    against b or phi (summary)."""
    shown = "widths" if summary == "b" else "friction angles"
    against = (
        "b, with 45 + phi/2 at the scenes' calibrated phi" if summary == "b" else "the calibrated phi, with 45 + phi/2"
    )
    caption = FIELD_CAPTION.replace("STOP", stop).replace("GROUP", group_key).replace("AGAINST", against)
    return Figure(
        "fig_dem_fields",
        title=f"Figure {number}. Slip surfaces for several {shown}, wall at the {STOP_NAMES[stop]}",
        caption=caption,
        inputs={
            "angles": SCENE_ANGLES,
            "ensemble": ENSEMBLE,
            "fields": GroupFiles(group_key, stop, "field.npz"),
            "metas": GroupFiles(group_key, stop, "meta.json"),
            "slips": GroupFiles(group_key, stop, "slip.json"),
        },
        parameters={"labels": GroupScenes(group_key), "stop": stop, "summary": summary},
    )


def _sweep_figure(sweep: str, title: str, caption: str) -> Figure:
    """Figures 11-13: the presented approach's profiles over one parameter (config analytic.sweeps)."""
    return Figure(
        "fig_sweep", title=title, caption=caption, inputs={"sweep": File(contracts.ANALYTIC_SWEEP.format(sweep=sweep))}
    )


STATIC = {
    "fig02": Figure(
        "fig_dem_model",
        title="Figure 2. The DEM model as built",
        caption="""
        Scene {{ config.dem.figures.model_scene }} at fidelity "{{ config.fidelity }}", its first
        seed ({{ seeds[0] }}): discs at the start of loading coloured by deposition layer ({{
        config.dem.fidelities[config.fidelity].n_layers }} layers), the fixed cushion in grey, the
        retaining wall (red, translating to the left) with its {{ config.dem.loading.zones }}
        measurement zones, and the stable wall. Radii {{ config.dem.material.radius_min }}-{{
        config.dem.material.radius_max }} m times the fidelity's radius scale.
        """,
        inputs={
            "field": SceneFile("model_scene", "paper", "field.npz"),
            "meta": SceneFile("model_scene", "paper", "meta.json"),
        },
    ),
    "fig03": Figure(
        "fig_calibration",
        title="Figure 3. Biaxial calibration",
        caption="""
        Periodic 2-D biaxial tests at fidelity "{{ config.fidelity }}" with the wall scenes'
        particles and contact model, prepared with grain friction {{ config.dem.material.mu_deposit
        }}, sigma_3 held by the lateral servo (its largest deviation is in the methods' list of
        differences): q against axial strain at mu_s = {{ config.calibration.check_mu_s }} for {{
        config.calibration.pressures | join(', ') }} kPa (the first seed); the peak states of every
        seed with the line q/p' = sin(phi) of the seed-mean fit and its standard error (dashed: the
        paper's 0.588); phi against mu_s for the grid {{ config.calibration.mu_s | join(', ') }},
        the mean over n = {{ config.calibration.seeds | length }} seed(s) with bars of one standard
        error of that mean, peak (a moving mean over 0.5 % of axial strain) and residual (mean over
        the last 20 % of the strain; not measured, and not drawn, when the tests end after their
        peak, the biaxial key peak_hold_strain). Scenes that declare phi take mu_s from the {{
        config.calibration.basis }} curve.
        """,
        inputs={
            "curves": BiaxialFiles("curve.csv"),
            "metas": BiaxialFiles("meta.json"),
            "table": File(contracts.CALIBRATION_TABLE),
            "paper": PAPER,
        },
        parameters={"check_mu_s": Config("calibration.check_mu_s")},
    ),
    "fig04": Figure(
        "fig_dem_profile",
        title="Figure 4. Normalised lateral stress against normalised depth: DEM and theory",
        caption="""
        Scene {{ config.dem.figures.profile_scene }} (b = {{
        config.dem.scenes[config.dem.figures.profile_scene].b }} m) at fidelity "{{ config.fidelity
        }}": the DEM stress on the retaining wall after relaxation, at the paper's stop and at the
        plateau stop, as the mean over n = {{ seed_count }} seeds (deposits) with a band of one
        standard error of that mean, neighbouring measurement zones merged until each holds at least
        10 contacts on average (a zone of H / {{ config.dem.loading.zones }} holds two or three at
        the default radii, and its stress is the noise of a force chain or two); the arching
        solution (equation 6) and the presented approach with phi = {{
        config.dem.figures.profile_phi }} deg and delta = {{ config.dem.figures.profile_delta }} deg
        (the centrifuge tests' interface), and the presented approach with the wall friction the DEM
        mobilised (its seed mean). gamma is the first seed's measured unit weight. {{ measured_note
        }}
        """,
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
    "fig05": _field_figure("5", "width_scenes", "paper", "b"),
    "fig05b": _field_figure("5b", "width_scenes", "plateau", "b"),
    "fig06": _field_figure("6", "phi_scenes", "paper", "phi"),
    "fig06b": _field_figure("6b", "phi_scenes", "plateau", "phi"),
    "fig07": Figure(
        "fig_arching_element",
        title="Figure 7. A horizontal layer between two rigid walls, and the Mohr circle beside the wall",
        caption="""
        Drawn for the study case (H = {{ study.H }} m, b = {{ study.b }} m, gamma = {{ study.gamma
        }} kN/m3, phi = {{ study.phi }} deg, delta = {{ study.delta }} deg, q = {{ study.q }} kPa)
        from the computed solution: (a) the layer at mid-depth of the upper rectangle with the
        stresses of equation 4 (thickness exaggerated, width to scale); (b) the limit Mohr circle
        through the wall point (sigma_x, sigma_x tan delta), whose sigma_x / sigma_z reproduces K of
        equation 5. Analytical, no DEM involved.
        """,
        inputs={"schematic": SCHEMATIC},
    ),
    "fig08": Figure(
        "fig_trapezoid",
        title="Figure 8. The trapezoid block and a thin layer of its triangle",
        caption="""
        Drawn for the study case (H = {{ study.H }} m, b = {{ study.b }} m, gamma = {{ study.gamma
        }} kN/m3, phi = {{ study.phi }} deg, delta = {{ study.delta }} deg, q = {{ study.q }} kPa):
        (a) the block ABCD to scale, the slip plane BD at theta = 45 + phi/2, the rectangle AECD and
        the triangle EBD, the lateral stress of the presented approach on the retaining wall and its
        resultant E_h at h0 above the heel; (b) the layer at mid-depth of the triangle with the
        stresses its equilibrium carries (equations 11-13; the stresses drawn balance to round-off,
        a test checks it). Analytical, no DEM involved.
        """,
        inputs={"schematic": SCHEMATIC},
    ),
    "fig11": _sweep_figure(
        SWEEPS["fig11"],
        title="Figure 11. Effect of the backfill width b",
        caption="""
        Profiles of the presented approach for b = {{ config.analytic.sweeps.width | join(', ') }}
        m; H = {{ study.H }} m, gamma = {{ study.gamma }} kN/m3, phi = {{ study.phi }} deg, delta =
        {{ study.delta }} deg, q = {{ study.q }} kPa.
        """,
    ),
    "fig12": _sweep_figure(
        SWEEPS["fig12"],
        title="Figure 12. Effect of the soil friction angle phi",
        caption="""
        Profiles of the presented approach for phi = {{ config.analytic.sweeps.phi | join(', ') }}
        deg; H = {{ study.H }} m, b = {{ study.b }} m, gamma = {{ study.gamma }} kN/m3, delta = {{
        study.delta }} deg, q = {{ study.q }} kPa.
        """,
    ),
    "fig13": _sweep_figure(
        SWEEPS["fig13"],
        title="Figure 13. Effect of the wall friction angle delta",
        caption="""
        Profiles of the presented approach for delta = {{ config.analytic.sweeps.delta | join(', ')
        }} deg; H = {{ study.H }} m, b = {{ study.b }} m, gamma = {{ study.gamma }} kN/m3, phi = {{
        study.phi }} deg, q = {{ study.q }} kPa.
        """,
    ),
    "fig14": Figure(
        "fig_location",
        title="Figure 14. Height of the resultant h0/H against phi and delta",
        caption="""
        Left: phi from {{ config.analytic.location.phi.from }} to {{ config.analytic.location.phi.to
        }} deg at delta = {{ study.delta }} deg; right: delta from {{
        config.analytic.location.delta.from }} to {{ config.analytic.location.delta.to }} deg at phi
        = {{ study.phi }} deg; H = {{ study.H }} m, b = {{ study.b }} m, gamma = {{ study.gamma }}
        kN/m3. Squares: the end points the paper states.
        """,
        inputs={
            "phi": File(contracts.ANALYTIC_LOCATION.format(parameter="phi")),
            "delta": File(contracts.ANALYTIC_LOCATION.format(parameter="delta")),
            "paper": PAPER,
        },
    ),
    "figS1": Figure(
        "fig_dem_history",
        title="Figure S1. DEM: retaining-wall force against wall displacement",
        caption="""
        From at rest to the active state at fidelity "{{ config.fidelity }}", the first seed ({{
        seeds[0] }}) of every scene (dashed: the run that stops at {{ config.dem.loading.stops.paper
        * 100 }} % of H; solid: the run to {{ config.dem.loading.stops.plateau * 100 }} % of H);
        circles: the force after the wall stopped and the fill relaxed, for each of the n = {{ seed_count
        }} seeds. Scenes: {% for name, scene in config.dem.scenes.items() %}{{ name }} (b =
        {{ scene.b }} m, {% if scene.phi is defined %}phi = {{ scene.phi }} deg{% else %}mu_s = {{
        scene.mu_s }}{% endif %}){{ ", " if not loop.last }}{% endfor %}. Beyond the paper.
        """,
        inputs={"summary": File(contracts.SUMMARY), "histories": EveryRunFiles("history.csv")},
        parameters={"history_runs": EveryRunLabels()},
    ),
    "figS2": Figure(
        "fig_dem_theory",
        title="Figure S2. DEM wall stress for every width against the presented approach and Coulomb",
        caption="""
        Relaxed DEM stress on the retaining wall at fidelity "{{ config.fidelity }}" (circles:
        paper's stop; squares: plateau stop) for the scenes of Figure 5, the mean over n = {{ seed_count
        }} seeds with bars of one standard error of that mean, over merged zones of at
        least 10 contacts on average (as Figure 4), with the presented approach and Coulomb at the
        measured unit weight (seed mean), the scene's calibrated phi and the wall friction angle
        mobilised in the DEM (seed mean, capped at phi). Beyond the paper.
        """,
        inputs={"angles": SCENE_ANGLES, "ensemble": ENSEMBLE, "ensemble_profiles": ENSEMBLE_PROFILES},
        parameters={"scenes": GroupScenes("width_scenes")},
    ),
    "figStudy": Figure(
        "fig_study",
        title="Figure F1. The fidelity study: what each numerical choice costs and changes",
        caption="The fidelity study's table and points (results/study/).",
        inputs={"table": File(contracts.STUDY_TABLE), "points": File(contracts.STUDY_POINTS)},
        in_report=False,
    ),
}


def case_figure(case: str, number: int, source: str) -> Figure:
    """Figures 9 and 10: the presented approach and the classic theories for an analytic case,
    against the user's measured points of that case."""
    return Figure(
        "fig_case",
        title=f"Figure {number}. {case_label(case)}: the method against the classic theories",
        caption="""
        Lateral earth pressure on a translating rigid wall, {{ case.source }}: H = {{ case.H }} m, b
        = {{ case.b }} m, gamma = {{ case.gamma }} kN/m3, phi = {{ case.phi }} deg, delta = {{
        case.delta }} deg, q = {{ case.q }} kPa. Analytical, no DEM involved. {{ measured_note }}
        """,
        inputs={
            "profiles": File(contracts.ANALYTIC_CASE_PROFILES.format(case=case)),
            "resultants": File(contracts.ANALYTIC_CASE_RESULTANTS.format(case=case)),
            "measured": Measured(),
        },
        parameters={"case": case, "source": source},
        measured=case,
    )


def case_label(case: str) -> str:
    """'Case 1' of the config's case name 'case1'; other names as they are."""
    number = case.removeprefix("case")
    return f"Case {number}" if number.isdigit() else case


def registry(analytic_cases: dict) -> dict[str, Figure]:
    """Every figure by name: the static entries and one per analytic case (config analytic.cases,
    each with its figure number)."""
    cases = {
        f"fig{case['figure']:02d}": case_figure(name, case["figure"], case["source"])
        for name, case in analytic_cases.items()
    }
    clash = sorted(set(cases) & set(STATIC))
    if clash:
        raise ValueError(f"analytic.cases: figure numbers {clash} are taken by other figures")
    return dict(sorted({**STATIC, **cases}.items()))


def report_figures(analytic_cases: dict) -> list[str]:
    """The figures of the default report, in order."""
    return [name for name, figure in registry(analytic_cases).items() if figure.in_report]


def scenes_shown(entry: Figure, figure_groups: dict) -> set[str]:
    """The wall scenes a figure draws by name (config dem.figures: figure_groups), through its
    SceneFile, GroupFiles and GroupScenes; figures of every run (EveryRunFiles) name none."""
    shown = set()
    for what in (*entry.inputs.values(), *entry.parameters.values()):
        if isinstance(what, SceneFile):
            shown.add(figure_groups[what.scene_key])
        elif isinstance(what, GroupFiles | GroupScenes):
            shown.update(figure_groups[what.group_key])
    return shown


def look_up(config: dict, path: str):
    """The value of a dotted configuration path, e.g. 'dem.figures.profile_phi'."""
    value = config
    for part in path.split("."):
        value = value[part]
    return value

"""The build plan: every job of a validated configuration, what it reads and what it needs.

Which scenes run at which seeds and stops, which deposit each wall run starts from, the
calibration's tests, the spec of each DEM job, the inputs of every rule (the figures' and the
report's included), the jobs' scheduler resources. workflow/rules/common.smk builds one
``Plan(config)`` and the rules ask it; the tests ask it without Snakemake. Paths come from
``contracts``, specs from ``scenes``, resources from ``resources``, the figures from the registry
(``figures``). The few things only Snakemake can do (a checkpoint's output, ``ancient``) stay in
common.smk.
"""

from __future__ import annotations

import copy
from pathlib import Path

from narrowbackfill.plan import contracts, figures, resources, scenes
from narrowbackfill.plan.sources import HOST_RATE_SCRIPT, code_sources
from narrowbackfill.runs import calibration as calibration_table
from narrowbackfill.study import design as study_design

#: The lowest scheduler priority of a deposit job (every other rule but host_rate has Snakemake's
#: default, 0).
DEPOSIT_PRIORITY = 10.0
#: The priority of the host-rate measurement before the DEM: above every deposit, so that it is
#: the build's first job (and, holding every core, the only one while it runs).
HOST_RATE_PRIORITY = 1000.0


def canonical(value):
    """The value with every mapping's keys sorted: reordering keys in a config file changes no
    params and so reruns no job."""
    if isinstance(value, dict):
        return {key: canonical(value[key]) for key in sorted(value)}
    if isinstance(value, list):
        return [canonical(item) for item in value]
    return value


class Plan:
    """The jobs of a configuration: its fidelity levels and scenes (the fidelity study's
    included), their seeds, stops, runs and deposits, the calibration's tests, the figures, and
    what each rule reads. ``root`` is the project folder the relative paths start from."""

    def __init__(self, config: dict, root: Path | str = "."):
        self.root = Path(root)
        self.config = config
        self.sources = code_sources(self.root)
        self.analytic = canonical(config["analytic"])
        self.calibration = canonical(config["calibration"])
        self.slip = canonical(config["slip"])
        self.dem = canonical(config["dem"])
        self.fidelity = config["fidelity"]
        self.study = canonical(config.get("fidelity_study") or {})
        study_levels = study_design.study_fidelities(self.dem, self.study) if self.study else {}
        study_scenes = study_design.study_scenes(self.study) if self.study else {}
        self.fidelities = {**self.dem["fidelities"], **study_levels}
        self.scenes = {**self.dem["scenes"], **study_scenes}
        self.stops = sorted(self.dem["loading"]["stops"])
        self.calibration_seeds = scenes.calibration_seeds(self.calibration, self.fidelities[self.fidelity])
        self.figure_registry = figures.registry(self.analytic["cases"])
        self.report_figures = figures.report_figures(self.analytic["cases"])
        selected = self.fidelities[self.fidelity]
        #: Seeds on demand (runs.sequential.Design) at the selected fidelity, or None: a fixed list.
        self.seed_design = scenes.seed_design(self.dem, selected)
        self.seed_ceiling = scenes.seed_ceiling(self.dem, selected)
        #: The claims about a scene its rounds decide on (None: every one).
        self.seed_claims = scenes.seed_claims(self.dem, selected)
        #: Seeds per main scene the rounds have settled on so far (with_seed_counts); None: the
        #: fixed list, or the first round's 1..min.
        self.seed_counts = None
        self.seed_rounds = 0

    def with_seed_counts(self, counts: dict, rounds: int = 0) -> Plan:
        """The plan with each main scene at seeds 1..counts[scene] at the selected fidelity: the
        runs the rounds of seeds on demand have granted after ``rounds`` rounds (common.smk reads
        them off the checkpoints)."""
        if self.seed_design is None:
            raise ValueError("with_seed_counts: the config gives a fixed list of seeds, not seeds on demand")
        unknown = sorted(set(counts) - set(self.dem["scenes"]))
        if unknown:
            raise ValueError(f"with_seed_counts: {unknown[0]!r} is not a scene of dem.scenes")
        planned = copy.copy(self)
        planned.seed_rounds = int(rounds)
        first = self.seed_design.min_seeds
        planned.seed_counts = {scene: int(counts.get(scene, first)) for scene in self.dem["scenes"]}
        return planned

    def first_seed_counts(self) -> dict:
        """Seeds per main scene in the first round of seeds on demand (min of the design)."""
        return dict.fromkeys(self.dem["scenes"], self.seed_design.min_seeds)

    def scene_seeds(self, scene: str, fidelity: str | None = None) -> list[int]:
        """The deposit seeds a scene runs at: its own seed (the study's scenes), the seeds the rounds
        granted (seeds on demand), else the fidelity's."""
        if "seed" in self.scenes[scene]:
            return [self.scenes[scene]["seed"]]
        if self.seed_counts is not None and scene in self.seed_counts and (fidelity or self.fidelity) == self.fidelity:
            return list(range(1, self.seed_counts[scene] + 1))
        return scenes.wall_seeds(self.dem, self.fidelities[fidelity or self.fidelity])

    def scene_run(self, scene: str, seed: int, stop: str, fidelity: str | None = None) -> str:
        """Folder of one wall run."""
        return contracts.run_folder(fidelity or self.fidelity, scene, seed, stop)

    def first_run(self, scene: str, stop: str) -> str:
        """The run of a scene's first seed: what the one-seed panels (displacement fields) show."""
        return self.scene_run(scene, self.scene_seeds(scene)[0], stop)

    def dem_runs(self) -> list[list]:
        """[scene, seed, stop] of every wall run of the main workflow, in the summary table's order."""
        return [
            [scene, seed, stop]
            for scene in self.dem["scenes"]
            for seed in self.scene_seeds(scene)
            for stop in self.stops
        ]

    def deposit_of(self, scene: str, seed: int) -> str:
        return contracts.deposit_name(self.scenes[scene]["b"], seed)

    def main_deposits(self) -> list[str]:
        """The deposits of the main workflow's scenes (one per width and seed)."""
        return sorted(
            {self.deposit_of(scene, seed) for scene in self.dem["scenes"] for seed in self.scene_seeds(scene)}
        )

    def scene_deposit_spec(self, fidelity: str, scene: str, seed: int) -> dict:
        """The spec of the deposit a scene's wall runs at this seed start from, at a fidelity."""
        return scenes.deposit_spec(self.dem, self.fidelities[fidelity], self.scenes[scene]["b"], seed)

    def deposit_spec(self, fidelity: str, deposit: str) -> dict:
        """The spec of a deposit named b{b}_seed{seed} at a fidelity."""
        width, seed = contracts.parse_deposit_name(deposit)
        return scenes.deposit_spec(self.dem, self.fidelities[fidelity], width, seed)

    def deposit_fidelity(self, fidelity: str, scene: str, seed: int) -> str:
        """The fidelity whose deposit a wall run uses: its own, or for a study fidelity the first
        study fidelity with the same deposit spec (points that differ only in the wall run, e.g. the
        wall speed, share one deposit)."""
        if not fidelity.startswith(study_design.PREFIX):
            return fidelity
        own = self.scene_deposit_spec(fidelity, scene, seed)
        return next(
            name
            for name in sorted(self.fidelities)
            if name.startswith(study_design.PREFIX) and self.scene_deposit_spec(name, scene, seed) == own
        )

    def deposit_source(self, fidelity: str, deposit: str) -> str | None:
        """The name of the wider deposit a deposit is cut from (fidelity key deposit_cut: one packing
        per seed, at the widest b of the scenes that run at that seed, serves every width of the same
        particles), or None: deposited on its own."""
        width, seed = contracts.parse_deposit_name(deposit)
        widths = {self.scenes[scene]["b"] for scene in self.scenes if seed in self.scene_seeds(scene, fidelity)}
        return scenes.cut_source(self.dem, self.fidelities[fidelity], width, seed, widths)

    def translate_settings(self, fidelity: str, scene: str, stop: str) -> dict:
        return scenes.translate_settings(self.dem, self.fidelities[fidelity], self.scenes[scene], stop)

    def first_deposits(self) -> list[tuple[str, dict, str, dict]]:
        """(config key, scene, fidelity, deposit spec) of the first deposit of every scene the build
        runs: each main scene at the selected fidelity and its first seed, in the config's order,
        and the fidelity study's reference scene at every point and seed. What the config check
        judges before any job starts."""
        main = [
            (f"dem.scenes.{name}", self.scenes[name], self.fidelity, self.scene_seeds(name)[0])
            for name in self.config["dem"]["scenes"]
        ]
        study = [
            (
                f"fidelity_study.reference_scene (seed {seed})",
                self.scenes[study_design.scene_name(seed)],
                study_design.fidelity_name(point),
                seed,
            )
            for point in sorted(self.study.get("points", {}))
            for seed in study_design.point_seeds(self.study, point)
        ]
        return [
            (key, scene, level, scenes.deposit_spec(self.dem, self.fidelities[level], scene["b"], seed))
            for key, scene, level, seed in main + study
        ]

    def translate_mu_s(self, fidelity: str, scene: str) -> float | None:
        """A phi-declared scene's mu_s from its fidelity's scene_angles.csv (the rule waits for the
        checkpoint that writes it); None where the scene declares mu_s in its settings."""
        if not self.needs_scene_angles(scene):
            return None
        return calibration_table.scene_mu_s(self.root / contracts.SCENE_ANGLES.format(fidelity=fidelity), scene)

    def needs_scene_angles(self, scene: str) -> bool:
        """Whether a scene's mu_s comes from the calibration (it declares phi)."""
        return "phi" in self.scenes[scene]

    # The calibration: one compressed sample per pressure and seed, one biaxial test per mu_s of it.

    def biaxial_tests(self) -> list[str]:
        return [
            contracts.biaxial_name(mu, pressure, seed)
            for mu in self.calibration["mu_s"]
            for pressure in self.calibration["pressures"]
            for seed in self.calibration_seeds
        ]

    def biaxial_samples(self) -> list[str]:
        return [
            contracts.biaxial_sample_name(pressure, seed)
            for pressure in self.calibration["pressures"]
            for seed in self.calibration_seeds
        ]

    def biaxial_spec(self, fidelity: str, test: str) -> dict:
        return scenes.biaxial_spec(self.dem, self.fidelities[fidelity], *contracts.parse_biaxial_name(test))

    def biaxial_sample_spec(self, fidelity: str, sample: str) -> dict:
        pressure, seed = contracts.parse_biaxial_sample_name(sample)
        return scenes.biaxial_sample_spec(self.dem, self.fidelities[fidelity], pressure, seed)

    def unreachable_scenes_message(self) -> str | None:
        """Why the config's scenes cannot run on the calibration table already built for this very
        grid (a declared phi beyond its reachable range), or None: a dry run refuses such a scene
        while the DAG is built, not after the calibration. Another grid's table is no judge: it
        will be rebuilt, and scene_angles judges the scenes then."""
        path = contracts.CALIBRATION_TABLE.format(fidelity=self.fidelity)
        if not (self.root / path).exists():
            return None
        table = calibration_table.read_table(self.root / path)
        grid = {**self.calibration, "seeds": self.calibration_seeds}
        if not calibration_table.table_matches_calibration(table, grid):
            return None
        problems = calibration_table.unreachable_scenes(self.dem["scenes"], table, self.calibration["basis"])
        if not problems:
            return None
        more = f" (and {len(problems) - 1} more)" if len(problems) > 1 else ""
        return f"{problems[0]}{more}; declare a reachable phi or mu_s (remove {path} to rebuild the calibration first)"

    # What each DEM and calibration rule reads.

    def deposit_folder(self, fidelity: str, deposit: str) -> str:
        return contracts.DEPOSIT.format(fidelity=fidelity, deposit=deposit)

    def biaxial_test_folder(self, fidelity: str, test: str) -> str:
        return contracts.BIAXIAL_TEST.format(fidelity=fidelity, test=test)

    def biaxial_sample_folder(self, fidelity: str, sample: str) -> str:
        return contracts.BIAXIAL_SAMPLE.format(fidelity=fidelity, sample=sample)

    def deposit_inputs(self, fidelity: str, deposit: str) -> dict:
        """The engine, and the state and record of the wider deposit a cut is taken from."""
        source = self.deposit_source(fidelity, deposit)
        if source is None:
            return {"engine": self.sources.dem_engine}
        folder = self.deposit_folder(fidelity, source)
        # layers.npz is written before sample.json, the completion marker: the source is complete with it.
        return {
            "engine": self.sources.dem_engine,
            "source_state": f"{folder}/state.yade.gz",
            "source_sample": f"{folder}/sample.json",
        }

    def translate_inputs(self, fidelity: str, scene: str, seed: int) -> dict:
        """The engine and the deposit a wall run starts from (a phi-declared scene also waits for
        scene_angles.csv: common.smk adds the checkpoint)."""
        deposit = self.deposit_folder(self.deposit_fidelity(fidelity, scene, seed), self.deposit_of(scene, seed))
        return {
            "engine": self.sources.dem_engine,
            "deposit_spec": f"{deposit}/spec.json",
            "state": f"{deposit}/state.yade.gz",
            "sample": f"{deposit}/sample.json",
        }

    def biaxial_inputs(self, fidelity: str, test: str) -> dict:
        _, pressure, seed = contracts.parse_biaxial_name(test)
        folder = self.biaxial_sample_folder(fidelity, contracts.biaxial_sample_name(pressure, seed))
        return {
            "engine": self.sources.calibration_engine,
            "sample": f"{folder}/sample.json",
            "sample_state": f"{folder}/state.yade.gz",
        }

    def calibration_inputs(self, fidelity: str) -> dict:
        folders = [self.biaxial_test_folder(fidelity, test) for test in self.biaxial_tests()]
        return {
            "metas": [f"{folder}/meta.json" for folder in folders],
            "curves": [f"{folder}/curve.csv" for folder in folders],
            "code": ["src/narrowbackfill/runs/calibration.py", "src/narrowbackfill/dem/biaxial.py"],
        }

    def run_files(self, name: str, fidelity: str | None = None) -> list[str]:
        """One file of every wall run of the main workflow."""
        return [f"{self.scene_run(*run, fidelity)}/{name}" for run in self.dem_runs()]

    def dem_summary_inputs(self, fidelity: str) -> dict:
        return {"metas": self.run_files("meta.json", fidelity), "code": self.sources.run_records}

    def dem_ensemble_inputs(self, fidelity: str) -> dict:
        return {
            "summary": contracts.SUMMARY.format(fidelity=fidelity),
            "slips": self.run_files("slip.json", fidelity),
            "profiles": self.run_files("profile.csv", fidelity),
            "code": ["src/narrowbackfill/runs/ensemble.py", *self.sources.run_records],
        }

    def seed_round_inputs(self, fidelity: str) -> dict:
        """What a round of seeds on demand judges and counts: every wall run and deposit the
        rounds so far granted, the calibration's records (the build's particle-steps), the scenes'
        angles and the margins."""
        return {
            "metas": self.run_files("meta.json", fidelity),
            "slips": self.run_files("slip.json", fidelity),
            "samples": [f"{self.deposit_folder(fidelity, deposit)}/sample.json" for deposit in self.main_deposits()],
            "biaxial_metas": [f"{self.biaxial_test_folder(fidelity, test)}/meta.json" for test in self.biaxial_tests()],
            "biaxial_samples": [
                f"{self.biaxial_sample_folder(fidelity, sample)}/sample.json" for sample in self.biaxial_samples()
            ],
            "angles": contracts.SCENE_ANGLES.format(fidelity=fidelity),
            "paper": "config/paper.yaml",
            "code": [
                "src/narrowbackfill/runs/sequential.py",
                "src/narrowbackfill/runs/decision.py",
                "src/narrowbackfill/reporting/paper_checks.py",
                *self.sources.run_records,
            ],
        }

    def seed_round_parameters(self) -> dict:
        """The design, the ceiling, the runs in the inputs' order, the deposits and each scene's."""
        design = self.seed_design
        return canonical(
            {
                "design": {
                    "min_seeds": design.min_seeds,
                    "max_seeds": design.max_seeds,
                    "round_seeds": design.round_seeds,
                    "alpha": design.alpha,
                    "futility": design.futility,
                },
                "ceiling_particle_steps": self.seed_ceiling,
                "decide_on": self.seed_claims,
                "runs": self.dem_runs(),
                "deposits": self.main_deposits(),
                # each scene's deposit by its width b (m), as contracts.parse_deposit_name reads a name
                "deposit_of": {scene: float(self.scenes[scene]["b"]) for scene in self.dem["scenes"]},
                # the order in which a ceiling grants seeds: the config's
                "scenes": list(self.config["dem"]["scenes"]),
                "width_scenes": self.dem["figures"]["width_scenes"],
            }
        )

    def dem_scene_outputs(self) -> list[str]:
        """meta.json and slip.json of every run, and the ensemble table: the DEM part of the
        default target."""
        return [f"{self.scene_run(*run)}/{name}.json" for run in self.dem_runs() for name in ("meta", "slip")] + [
            contracts.ENSEMBLE.format(fidelity=self.fidelity)
        ]

    # Scheduler resources: run time (minutes) and memory (MB) of each DEM job, estimated from its
    # spec (narrowbackfill.plan.resources), so they follow the particle count and the fidelity.

    def job_resources(self, rule: str, wildcards) -> dict:
        """{"runtime", "mem_mb", "particles", "steps"} of one DEM job, by its rule and wildcards."""
        if rule == "dem_deposit":
            return resources.deposit_resources(self.deposit_spec(wildcards.fidelity, wildcards.deposit))
        if rule == "dem_translate":
            deposit = self.scene_deposit_spec(wildcards.fidelity, wildcards.scene, int(wildcards.seed))
            settings = self.translate_settings(wildcards.fidelity, wildcards.scene, wildcards.stop)
            return resources.translate_resources(deposit, settings)
        if rule == "calibration_biaxial":
            return resources.biaxial_resources(self.biaxial_spec(wildcards.fidelity, wildcards.test))
        if rule == "calibration_sample":
            return resources.biaxial_sample_resources(self.biaxial_sample_spec(wildcards.fidelity, wildcards.sample))
        raise ValueError(f"rule {rule!r} is not a DEM rule (dem_deposit, dem_translate, calibration_*)")

    def deposit_priority(self, fidelity: str, deposit: str) -> float:
        """The scheduler priority of a deposit job: above every other job but the host-rate
        measurement before the DEM (10 and more; the other rules have 0), since a deposit gates its
        scenes' wall runs, and among the deposits the costliest first (its expected particle-steps
        in units of 1e9), since the widest fill's deposit and its wall run are the build's longest
        chain. On 2 cores the order changes nothing; a replay of a default build
        (benchmarks/bench_schedule.py) gives 12.2 min at 16 cores with it against 14.9 min with
        the deposits in the DAG's order."""
        expected = resources.deposit_resources(self.deposit_spec(fidelity, deposit))
        return DEPOSIT_PRIORITY + expected["particles"] * expected["steps"] / 1e9

    def host_rate_inputs(self, fidelity: str, moment: str) -> dict:
        """What the host-rate job of `moment` waits for: before the DEM, the script alone (so it
        can run first); after it, every YADE record of the build too (the deposits, the wall runs,
        the biaxial tests), so that it runs once the last YADE job has ended."""
        if moment not in contracts.HOST_RATE_MOMENTS:
            raise ValueError(f"host rate moment {moment!r}: one of {', '.join(contracts.HOST_RATE_MOMENTS)}")
        return {"script": HOST_RATE_SCRIPT, **(self.yade_records(fidelity) if moment == "after" else {})}

    def yade_records(self, fidelity: str) -> dict:
        """The record of every YADE job of the main workflow: the deposits' sample.json, the wall
        runs' and the biaxial tests' meta.json."""
        return {
            "samples": [f"{self.deposit_folder(fidelity, deposit)}/sample.json" for deposit in self.main_deposits()],
            "wall_metas": self.run_files("meta.json", fidelity),
            "biaxial_metas": [f"{self.biaxial_test_folder(fidelity, test)}/meta.json" for test in self.biaxial_tests()],
        }

    def host_rate_priority(self, moment: str) -> float:
        """The measurement before the DEM first of all jobs; the one after it has no hurry."""
        return HOST_RATE_PRIORITY if moment == "before" else 0.0

    def host_rate_files(self) -> list[str]:
        return [
            contracts.HOST_RATE.format(fidelity=self.fidelity, moment=moment) for moment in contracts.HOST_RATE_MOMENTS
        ]

    # The fidelity study's runs (study.design): the ordinary DEM rules at the study's fidelities.

    def study_run_folders(self) -> list[tuple]:
        """(point, seed, stop, folder) of every run of the fidelity study."""
        if not self.study:
            return []
        return [
            (point, seed, stop, self.scene_run(scene, seed, stop, fidelity))
            for point, fidelity, scene, stop, seed in study_design.study_runs(self.study)
        ]

    def study_run_outputs(self) -> list[str]:
        return [f"{folder}/{name}.json" for *_, folder in self.study_run_folders() for name in ("meta", "slip")]

    def study_table_runs(self) -> list[dict]:
        """One record per study run: where its outputs and both benchmark TSVs are."""
        records = []
        for point, seed, stop, folder in self.study_run_folders():
            fidelity, scene = study_design.fidelity_name(point), study_design.scene_name(seed)
            deposit_fidelity, deposit = self.deposit_fidelity(fidelity, scene, seed), self.deposit_of(scene, seed)
            records.append(
                {
                    "point": point,
                    "seed": seed,
                    "stop": stop,
                    "fidelity": fidelity,
                    "folder": folder,
                    "sample": f"{self.deposit_folder(deposit_fidelity, deposit)}/sample.json",
                    "deposit_benchmark": contracts.benchmark("dem_deposit", fidelity=deposit_fidelity, deposit=deposit),
                    "translate_benchmark": contracts.benchmark(
                        "dem_translate", fidelity=fidelity, scene=scene, seed=seed, stop=stop
                    ),
                }
            )
        return records

    def study_table_inputs(self) -> dict:
        runs = self.study_table_runs()
        inputs = {
            "metas": [f"{run['folder']}/meta.json" for run in runs],
            "profiles": [f"{run['folder']}/profile.csv" for run in runs],
            "slips": [f"{run['folder']}/slip.json" for run in runs],
            "samples": [run["sample"] for run in runs],
            "benchmarks": [run[key] for run in runs for key in ("deposit_benchmark", "translate_benchmark")],
            "code": self.sources.study,
        }
        if self.study.get("rankine_phi") is None:
            inputs["calibration"] = contracts.CALIBRATION_TABLE.format(fidelity=self.fidelity)
        return inputs

    # The figures (the registry, narrowbackfill.plan.figures) and the report.

    def measured_points(self, case: str) -> list[str]:
        """A user-supplied CSV of measured points for a case, or nothing (config/measured/README.md)."""
        path = f"config/measured/{case}.csv"
        return [path] if (self.root / path).exists() else []

    def figure_input(self, what, figure: figures.Figure):
        """The path (or list of paths) of one input of a registry entry."""
        groups = self.dem["figures"]
        if isinstance(what, figures.File):
            return what.template.format(fidelity=self.fidelity)
        if isinstance(what, figures.SceneFile):
            return f"{self.first_run(groups[what.scene_key], what.stop)}/{what.name}"
        if isinstance(what, figures.GroupFiles):
            return [f"{self.first_run(scene, what.stop)}/{what.name}" for scene in groups[what.group_key]]
        if isinstance(what, figures.EveryRunFiles):
            return [f"{self.first_run(scene, stop)}/{what.name}" for scene in self.dem["scenes"] for stop in self.stops]
        if isinstance(what, figures.BiaxialFiles):
            return [f"{self.biaxial_test_folder(self.fidelity, test)}/{what.name}" for test in self.biaxial_tests()]
        if isinstance(what, figures.Measured):
            return self.measured_points(figure.measured)
        raise TypeError(f"figure input {what!r} is not a kind the workflow resolves")

    def figure_parameter(self, what):
        """The value of one parameter of a registry entry."""
        if isinstance(what, figures.Config):
            return figures.look_up(self.config, what.path)
        if isinstance(what, figures.GroupScenes):
            return " ".join(self.dem["figures"][what.group_key])
        if isinstance(what, figures.EveryRunLabels):
            return " ".join(
                f"{scene}/{self.scene_seeds(scene)[0]}/{stop}" for scene in self.dem["scenes"] for stop in self.stops
            )
        return what

    def figure_inputs(self, figure: str) -> dict:
        if figure not in self.figure_registry:
            raise ValueError(f"figure = {figure!r} is not one of {', '.join(self.figure_registry)}")
        entry = self.figure_registry[figure]
        return {
            "notebook": entry.notebook_path,
            **{name: self.figure_input(what, entry) for name, what in entry.inputs.items()},
        }

    def figure_parameters(self, figure: str, inputs, outputs) -> dict:
        """Papermill parameters of a figure notebook (strings, numbers and booleans): its inputs'
        paths (lists space-separated; measured points "" when none), its parameters, its outputs."""
        parameters = {
            name: " ".join(map(str, path)) if isinstance(path, list) else str(path)
            for name, path in inputs.items()
            if name != "notebook"
        }
        entry = self.figure_registry[figure]
        parameters.update({name: self.figure_parameter(what) for name, what in entry.parameters.items()})
        parameters.update(figure=figure, png=outputs.png, pdf=outputs.pdf, csv=outputs.csv)
        return canonical(parameters)

    def report_config(self) -> dict:
        """The configuration the report shows: the fidelity study's block only when the report
        includes the study, so that editing an excluded study reruns no report."""
        return canonical(
            {
                key: value
                for key, value in self.config.items()
                if key != "fidelity_study" or self.study.get("include_in_report")
            }
        )

    def report_inputs(self) -> dict:
        fidelity = self.fidelity
        return {
            "figures": [f"{contracts.FIGURE.format(figure=figure)}.png" for figure in self.report_figures],
            "figure_data": [f"{contracts.FIGURE.format(figure=figure)}.csv" for figure in self.report_figures],
            "table2": contracts.TABLE2,
            "checks": contracts.CHECKS,
            "resultants": [contracts.ANALYTIC_CASE_RESULTANTS.format(case=case) for case in self.analytic["cases"]],
            "dem_summary": contracts.SUMMARY.format(fidelity=fidelity),
            "scene_angles": contracts.SCENE_ANGLES.format(fidelity=fidelity),
            "calibration_table": contracts.CALIBRATION_TABLE.format(fidelity=fidelity),
            # What the methods section and the DEM cost in the provenance are computed from.
            **self.yade_records(fidelity),
            "ensemble": contracts.ENSEMBLE.format(fidelity=fidelity),
            "biaxial_samples": [
                f"{self.biaxial_sample_folder(fidelity, sample)}/sample.json" for sample in self.biaxial_samples()
            ],
            "benchmarks": self.benchmark_files(),
            "host_rates": self.host_rate_files(),
            "paper": "config/paper.yaml",
            # the figures' titles and captions
            "figure_registry": "src/narrowbackfill/plan/figures.py",
            "template": "report/template.html.j2",
            **self.study_report_inputs(),
            **self.seed_round_report_inputs(),
        }

    def seed_round_report_inputs(self) -> dict:
        """The rounds of seeds on demand that ran (with_seed_counts' rounds), when there are any."""
        if not self.seed_rounds:
            return {}
        return {
            "seed_rounds": [
                contracts.SEED_ROUND.format(fidelity=self.fidelity, round=index) for index in range(self.seed_rounds)
            ]
        }

    def study_report_inputs(self) -> dict:
        """The fidelity study's table, recommendation and figure, when fidelity_study.include_in_report."""
        if not self.study.get("include_in_report"):
            return {}
        study_figure = contracts.FIGURE.format(figure="figStudy")
        return {
            "study_points": contracts.STUDY_POINTS,
            "study_recommendation": contracts.STUDY_RECOMMENDATION,
            "study_figure": f"{study_figure}.png",
            "study_figure_data": f"{study_figure}.csv",
        }

    def benchmark_files(self) -> list[str]:
        """The benchmark TSV of every job upstream of the report (run time and memory per rule),
        from the rules' own templates (contracts.BENCHMARKS) over the jobs of the default target."""
        bench, fidelity, runs = contracts.benchmark, self.fidelity, self.dem_runs()
        return [
            *[bench("analytic_case", case=case) for case in self.analytic["cases"]],
            *[bench("analytic_sweep", sweep=sweep) for sweep in figures.SWEEPS.values()],
            *[bench("analytic_location", parameter=parameter) for parameter in ("phi", "delta")],
            bench("analytic_table2"),
            bench("analytic_schematic"),
            *[bench("figure", figure=figure) for figure in self.report_figures],
            bench("checks"),
            *[bench("dem_deposit", fidelity=fidelity, deposit=deposit) for deposit in self.main_deposits()],
            *[
                bench("dem_translate", fidelity=fidelity, scene=scene, seed=seed, stop=stop)
                for scene, seed, stop in runs
            ],
            bench("dem_summary", fidelity=fidelity),
            bench("dem_ensemble", fidelity=fidelity),
            *[bench("seed_round", fidelity=fidelity, round=index) for index in range(self.seed_rounds)],
            *[bench("slip", fidelity=fidelity, scene=scene, seed=seed, stop=stop) for scene, seed, stop in runs],
            *[bench("calibration_sample", fidelity=fidelity, sample=sample) for sample in self.biaxial_samples()],
            *[bench("calibration_biaxial", fidelity=fidelity, test=test) for test in self.biaxial_tests()],
            bench("calibration_table", fidelity=fidelity),
            bench("scene_angles", fidelity=fidelity),
            *[bench("host_rate", fidelity=fidelity, moment=moment) for moment in contracts.HOST_RATE_MOMENTS],
        ]

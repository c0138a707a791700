"""The DEM part of the build plan: which scenes run at which seeds and stops, which deposit each
wall run starts from, and the spec of each job, from a validated configuration alone.

workflow/rules/common.smk builds one ``Plan(config)`` and its input functions ask it; the tests
ask it without Snakemake. Paths come from ``contracts``, specs from ``scenes``.
"""

from __future__ import annotations

from narrowbackfill.plan import contracts, scenes
from narrowbackfill.study import design as study_design


def canonical(value):
    """The value with every mapping's keys sorted: reordering keys in a config file changes no
    params and so reruns no job."""
    if isinstance(value, dict):
        return {key: canonical(value[key]) for key in sorted(value)}
    if isinstance(value, list):
        return [canonical(item) for item in value]
    return value


class Plan:
    """The DEM jobs of a configuration: its fidelity levels and scenes (the fidelity study's
    included), their seeds, stops, runs and deposits."""

    def __init__(self, config: dict):
        self.dem = canonical(config["dem"])
        self.fidelity = config["fidelity"]
        self.study = canonical(config.get("fidelity_study") or {})
        study_levels = study_design.study_fidelities(self.dem, self.study) if self.study else {}
        study_scenes = study_design.study_scenes(self.study) if self.study else {}
        self.fidelities = {**self.dem["fidelities"], **study_levels}
        self.scenes = {**self.dem["scenes"], **study_scenes}
        self.stops = sorted(self.dem["loading"]["stops"])

    def scene_seeds(self, scene: str, fidelity: str | None = None) -> list[int]:
        """The deposit seeds a scene runs at: its own seed (the study's scenes), else the fidelity's."""
        if "seed" in self.scenes[scene]:
            return [self.scenes[scene]["seed"]]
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

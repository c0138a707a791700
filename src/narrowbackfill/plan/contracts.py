"""The file contracts between the stages: result folders, job names and benchmark files.

Every rule, helper, benchmark script and test that names a result folder or parses a job name
uses these, so a path changes in one place. Templates use Snakemake's wildcard syntax
({fidelity}, {scene}, ...) and are filled with str.format outside Snakemake. Each name has a
format function and its inverse (tests/plan/test_contracts.py checks the round trips).

Numpy-free and standard-library only: Snakemake imports it to build the DAG, and the YADE
side may too.
"""

from __future__ import annotations

import re

# Folders of one job's outputs.
DEPOSIT = "results/dem/{fidelity}/deposits/{deposit}"
RUN = "results/dem/{fidelity}/scenes/{scene}/seed{seed}/{stop}"
BIAXIAL_SAMPLE = "results/calibration/samples/{fidelity}/{sample}"
BIAXIAL_TEST = "results/calibration/biaxial/{fidelity}/{test}"
# Tables of a fidelity.
CALIBRATION_TABLE = "results/calibration/{fidelity}/phi_of_mu.csv"
SCENE_ANGLES = "results/dem/{fidelity}/scene_angles.csv"
SUMMARY = "results/dem/{fidelity}/summary.csv"
ENSEMBLE = "results/dem/{fidelity}/ensemble.csv"
RUN_TABLE = "results/dem/{fidelity}/runs.csv"
# Seeds on demand: what round {round} (0 first) of the seeds decided, per scene (runs.sequential).
SEED_ROUND = "results/dem/{fidelity}/rounds/round{round}.json"
ENSEMBLE_PROFILES = "results/dem/{fidelity}/ensemble_profiles.csv"
# The host's YADE rate (benchmarks/bench_dem.py) measured {moment} (before, after) the build's DEM.
HOST_RATE = "results/dem/{fidelity}/host_rate/{moment}.json"
HOST_RATE_MOMENTS = ("before", "after")
CALIBRATION_BY_PRESSURE = "results/calibration/{fidelity}/phi_by_pressure.csv"
# The analytical results.
ANALYTIC_CASE_PROFILES = "results/analytic/cases/{case}_profiles.csv"
ANALYTIC_CASE_RESULTANTS = "results/analytic/cases/{case}_resultants.csv"
ANALYTIC_SWEEP = "results/analytic/sweeps/{sweep}.csv"
ANALYTIC_LOCATION = "results/analytic/location/{parameter}.csv"
TABLE2 = "results/analytic/table2.csv"
SCHEMATIC = "results/analytic/schematic.json"
# The fidelity study's tables.
STUDY_TABLE = "results/study/table.csv"
STUDY_POINTS = "results/study/points.csv"
STUDY_RECOMMENDATION = "results/study/recommendation.json"
# A figure without its extension (.png, .pdf, .csv), its executed notebook, and the build's ends.
FIGURE = "results/figures/{figure}"
FIGURE_NOTEBOOK = "results/notebooks/{figure}.ipynb"
CHECKS = "results/checks.csv"
REGRESSION_OK = "results/regression.ok"
REPORT = "results/report/index.html"

#: The benchmark TSV of each rule (run time and memory), by the rule's wildcards.
BENCHMARKS = {
    "analytic_case": "results/benchmarks/analytic_case/{case}.tsv",
    "analytic_sweep": "results/benchmarks/analytic_sweep/{sweep}.tsv",
    "analytic_location": "results/benchmarks/analytic_location/{parameter}.tsv",
    "analytic_table2": "results/benchmarks/analytic_table2.tsv",
    "analytic_schematic": "results/benchmarks/analytic_schematic.tsv",
    "calibration_sample": "results/benchmarks/calibration_sample/{fidelity}_{sample}.tsv",
    "calibration_biaxial": "results/benchmarks/calibration_biaxial/{fidelity}_{test}.tsv",
    "calibration_table": "results/benchmarks/calibration_table/{fidelity}.tsv",
    "scene_angles": "results/benchmarks/scene_angles/{fidelity}.tsv",
    "checks": "results/benchmarks/checks.tsv",
    "dem_deposit": "results/benchmarks/dem_deposit/{fidelity}_{deposit}.tsv",
    "dem_translate": "results/benchmarks/dem_translate/{fidelity}_{scene}_seed{seed}_{stop}.tsv",
    "dem_summary": "results/benchmarks/dem_summary/{fidelity}.tsv",
    "dem_ensemble": "results/benchmarks/dem_ensemble/{fidelity}.tsv",
    "seed_round": "results/benchmarks/seed_round/{fidelity}_round{round}.tsv",
    "slip": "results/benchmarks/slip/{fidelity}_{scene}_seed{seed}_{stop}.tsv",
    "figure": "results/benchmarks/figure/{figure}.tsv",
    "report": "results/benchmarks/report.tsv",
    "host_rate": "results/benchmarks/host_rate/{fidelity}_{moment}.tsv",
    "study_table": "results/benchmarks/study_table.tsv",
}

#: The rules whose jobs run YADE (the aggregating calibration_table, dem_summary and dem_ensemble
#: do not): the share of a build that scales with a host's YADE throughput.
YADE_RULES = ("calibration_sample", "calibration_biaxial", "dem_deposit", "dem_translate", "host_rate")


def benchmark(rule: str, **wildcards) -> str:
    """The benchmark file of one job of a rule."""
    return BENCHMARKS[rule].format(**wildcards)


def run_folder(fidelity: str, scene: str, seed: int, stop: str) -> str:
    """The folder of one wall run's outputs."""
    return RUN.format(fidelity=fidelity, scene=scene, seed=seed, stop=stop)


def deposit_name(b_m: float, seed: int) -> str:
    """Name of the deposit of a (configured, unscaled) width and seed, e.g. 'b2.5_seed1'."""
    return f"b{b_m:g}_seed{seed}"


def parse_deposit_name(name: str) -> tuple[float, int]:
    """(b_m, seed) of a deposit name made by deposit_name."""
    match = re.fullmatch(r"b([0-9.e+-]+)_seed([0-9]+)", name)
    if match is None:
        raise ValueError(f"deposit name {name!r} is not b<width>_seed<seed>")
    return float(match[1]), int(match[2])


def biaxial_name(mu_s: float, pressure_kPa: float, seed: int) -> str:
    """Name of one biaxial test, e.g. 'mu1.5_p20_seed1'."""
    return f"mu{mu_s:g}_p{pressure_kPa:g}_seed{seed}"


def parse_biaxial_name(name: str) -> tuple[float, float, int]:
    """(mu_s, pressure kPa, seed) of a test name made by biaxial_name."""
    match = re.fullmatch(r"mu([0-9.e+-]+)_p([0-9.e+-]+)_seed([0-9]+)", name)
    if match is None:
        raise ValueError(f"biaxial test name {name!r} is not mu<mu_s>_p<pressure>_seed<seed>")
    return float(match[1]), float(match[2]), int(match[3])


def biaxial_sample_name(pressure_kPa: float, seed: int) -> str:
    """Name of one compressed biaxial sample, shared by the tests of every mu_s: 'p20_seed1'."""
    return f"p{pressure_kPa:g}_seed{seed}"


def parse_biaxial_sample_name(name: str) -> tuple[float, int]:
    """(pressure kPa, seed) of a sample name made by biaxial_sample_name."""
    match = re.fullmatch(r"p([0-9.e+-]+)_seed([0-9]+)", name)
    if match is None:
        raise ValueError(f"biaxial sample name {name!r} is not p<pressure>_seed<seed>")
    return float(match[1]), int(match[2])

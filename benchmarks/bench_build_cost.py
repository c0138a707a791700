"""Benchmark (prints, not a test): the DEM cost of a built default report in particle-steps, by
stage, against the one-seed build before issue 15 (5.28e9 particle-steps: 1.37e9 biaxial tests,
0.24e9 compressed samples, 3.05e9 deposition, 0.61e9 wall runs; measured at commit 53409c6).

    .venv/bin/python benchmarks/bench_build_cost.py [--results results] [--fidelity default]
        [--throughput PARTICLE_STEPS_PER_S] [--config CONFIG_YAML]

Reads every sample.json and meta.json of the build (the ones the report's cost table reads) and
prints particle-steps per stage, the ratio to the one-seed build, the floor that no deposition route
serving every width from one packing per seed and particle size goes below (dem_cost.cost_floor: the
calibration and wall runs as built, the widest deposits), and the CPU time this host
would need at its measured YADE throughput (--throughput, e.g. from
`/usr/bin/python3 benchmarks/bench_dem.py`; default: the build's own median). --config names the
configuration the build ran (default: this project's config/config.yaml); give the other clone's
when its results come from another commit, whose calibration grid may differ from this one's.
--against OTHER_RESULTS [--against-config OTHER_CONFIG] adds, stage by stage, the other build's
particle-steps and YADE clock and the ratios of this build's to them (issue 27's before and after:
meaningful for two builds run on one host, back to back).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import yaml

from narrowbackfill.plan import contracts, scenes
from narrowbackfill.runs.dem_cost import COST_TARGET_RATIO, ONE_SEED_BUILD, cost_floor, cost_rows, yade_throughput

REPO = Path(__file__).resolve().parents[1]


def build_records(results: Path, config_path: Path, fidelity: str) -> tuple[list, list, list, list]:
    """A build's YADE records: deposits, wall runs, biaxial tests and compressed samples of the
    calibration grid its config names (results stands for the project's results/ folder)."""
    config = yaml.safe_load(config_path.read_text())
    dem, calibration = config["dem"], config["calibration"]
    level = dem["fidelities"][fidelity]
    dem_dir = results / "dem" / fidelity
    samples = [json.loads(path.read_text()) for path in sorted((dem_dir / "deposits").glob("*/sample.json"))]
    walls = [json.loads(path.read_text()) for path in sorted((dem_dir / "scenes").glob("*/seed*/*/meta.json"))]
    seeds = scenes.calibration_seeds(calibration, level)

    def result(template, **names):
        return results / template.format(fidelity=fidelity, **names).removeprefix("results/")

    tests = [
        json.loads((result(contracts.BIAXIAL_TEST, test=contracts.biaxial_name(mu, p, s)) / "meta.json").read_text())
        for mu in calibration["mu_s"]
        for p in calibration["pressures"]
        for s in seeds
    ]
    compressed = [
        json.loads(
            (result(contracts.BIAXIAL_SAMPLE, sample=contracts.biaxial_sample_name(p, s)) / "sample.json").read_text()
        )
        for p in calibration["pressures"]
        for s in seeds
    ]
    return samples, walls, tests, compressed


def print_against(before, after) -> None:
    """Two builds' cost tables (cost_rows) stage by stage: particle-steps, YADE clock and the
    time per particle-step, after / before; meaningful for builds run on one host."""
    print(
        f"{'stage':34s} {'particle-steps':>23s} {'ratio':>6s} {'YADE clock s':>15s} {'ratio':>6s} {'s per step':>10s}"
    )
    for old, new in zip(before.itertuples(), after.itertuples(), strict=True):
        steps, clock = new.particle_steps / old.particle_steps, new.wall_clock_s / old.wall_clock_s
        print(
            f"{new.stage:34s} {old.particle_steps:11.4g} {new.particle_steps:11.4g} {steps:6.3f} "
            f"{old.wall_clock_s:7.0f} {new.wall_clock_s:7.0f} {clock:6.3f} {clock / steps:10.3f}"
        )


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--results", type=Path, default=REPO / "results")
    parser.add_argument("--fidelity", default="default")
    parser.add_argument("--throughput", type=float, help="this host's YADE particle-steps per second (one core)")
    parser.add_argument("--config", type=Path, default=REPO / "config" / "config.yaml", help="the build's config")
    parser.add_argument("--against", type=Path, help="another build's results/ folder (the 'before')")
    parser.add_argument("--against-config", type=Path, help="that build's config (default: --config)")
    args = parser.parse_args()
    samples, walls, tests, compressed = build_records(args.results, args.config, args.fidelity)
    table = cost_rows(samples, walls, tests, compressed)
    throughput = args.throughput or yade_throughput(walls, tests)
    print(
        f"{args.results} (fidelity {args.fidelity}): {len(samples)} deposits, {len(walls)} wall runs, "
        f"{len(tests)} biaxial tests, {len(compressed)} compressed samples"
    )
    print(
        f"{'stage':34s} {'runs':>5s} {'particle-steps':>15s} {'one-seed build':>15s} {'ratio':>6s} "
        f"{'CPU h at rate':>13s} {'YADE clock h':>12s} {'own rate':>9s}"
    )
    for row in table.itertuples():
        before = ONE_SEED_BUILD.get(row.stage, float("nan"))
        print(
            f"{row.stage:34s} {row.runs:5d} {row.particle_steps:15.3e} {before:15.3e} "
            f"{row.particle_steps / before:6.2f} {row.particle_steps / throughput / 3600:13.2f} "
            f"{row.wall_clock_s / 3600:12.2f} {row.particle_steps / row.wall_clock_s:9.3g}"
        )
    print(
        f"throughput {throughput:.3g} particle-steps/s per core "
        f"({'given' if args.throughput else 'median of the build'}); "
        f"the target of issue 15: at most {COST_TARGET_RATIO:g} x the one-seed build's {ONE_SEED_BUILD['total']:.3g}"
    )
    floor = cost_floor(samples, table)
    print(
        f"floor of any one-packing-per-seed deposition route (every narrower fill free; the calibration and the "
        f"wall runs as built, the {floor['deposits']} widest deposits of each seed and particle size, "
        f"{floor['deposition_particle_steps']:.3g}): {floor['particle_steps']:.3g} particle-steps, "
        f"{floor['ratio_to_one_seed_build']:.2f} x the one-seed build"
    )
    if args.against:
        before = cost_rows(*build_records(args.against, args.against_config or args.config, args.fidelity))
        print(f"\nagainst {args.against} (before -> after, after / before):")
        print_against(before, table)


if __name__ == "__main__":
    main()

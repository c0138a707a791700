import sys

sys.stderr = open(snakemake.log[0], "w")

import json

import pandas as pd
import yaml

from narrowbackfill.plan.contracts import parse_deposit_name
from narrowbackfill.reporting.paper_checks import scene_angles, scene_check_rows
from narrowbackfill.runs import dem_cost, records, sequential
from narrowbackfill.runs.ensemble import run_table

params = snakemake.params.round
design = sequential.Design(**params["design"])
runs = [(scene, int(seed), stop) for scene, seed, stop in params["runs"]]
metas = [records.read_json(path) for path in snakemake.input.metas]
summary = pd.DataFrame(
    [records.summary_row(meta, *run) for meta, run in zip(metas, runs)], columns=records.SUMMARY_COLUMNS
)
slips = {run: records.read_json(path) for run, path in zip(runs, snakemake.input.slips)}
with open(snakemake.input.paper) as stream:
    dem_checks = yaml.safe_load(stream)["dem_checks"]
scene_phi, scene_phi_se = scene_angles(snakemake.input.angles)
rows = scene_check_rows(
    run_table(summary, slips),
    scene_phi,
    scene_phi_se,
    params["width_scenes"],
    dem_checks["method_against_dem"]["stops"],
    dem_checks["margins"],
    params["decide_on"],
)

deposit_of = params["deposit_of"]
samples = {
    parse_deposit_name(name): records.read_json(path) for name, path in zip(params["deposits"], snakemake.input.samples)
}
deposit_cost, run_cost = dem_cost.seed_costs(runs, metas, deposit_of, samples)
stages = dem_cost.cost_rows(
    list(samples.values()),
    metas,
    [records.read_json(path) for path in snakemake.input.biaxial_metas],
    [records.read_json(path) for path in snakemake.input.biaxial_samples],
)
spent = float(stages.set_index("stage").loc["total", "particle_steps"])

seeds_run = {scene: max(seed for name, seed, _ in runs if name == scene) for scene in params["scenes"]}
plans = sequential.plan_round(
    rows, seeds_run, design, deposit_of, deposit_cost, run_cost, spent, params["ceiling_particle_steps"]
)
total = plans.pop("_total")
decided = {
    "round": int(snakemake.wildcards.round),
    "design": params["design"],
    "scenes": plans,
    "spent_particle_steps": total["spent"],
    "granted_particle_steps": total["granted"],
    "ceiling_particle_steps": total["ceiling"],
    # the seeds of every scene in the next round (its own where it stopped) and whether any runs
    "next_seed_counts": {scene: plan["next_seeds"] or plan["seeds"] for scene, plan in plans.items()},
    "done": all(plan["stop"] for plan in plans.values()),
}
with open(snakemake.output[0], "w") as stream:
    json.dump(decided, stream, indent=1, sort_keys=True)
    stream.write("\n")

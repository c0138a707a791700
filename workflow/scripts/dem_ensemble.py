import sys

sys.stderr = open(snakemake.log[0], "w")

import json

import pandas as pd

from narrowbackfill.io import write_csv
from narrowbackfill.runs.ensemble import profile_ensemble, run_table, scene_ensemble

summary = pd.read_csv(snakemake.input.summary)
slips, profiles = {}, []
for slip_path, profile_path, (scene, seed, stop) in zip(
    snakemake.input.slips, snakemake.input.profiles, snakemake.params.runs
):
    with open(slip_path) as stream:
        slips[(scene, int(seed), stop)] = json.load(stream)
    profiles.append(pd.read_csv(profile_path).assign(scene=scene, seed=int(seed), stop=stop))
write_csv(run_table(summary, slips), snakemake.output.runs)
write_csv(scene_ensemble(summary, slips), snakemake.output.scenes)
write_csv(profile_ensemble(pd.concat(profiles, ignore_index=True)), snakemake.output.profiles)

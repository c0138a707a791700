import sys

sys.stderr = open(snakemake.log[0], "w")

import pandas as pd
import yaml

import json

from narrowbackfill.checks import COLUMNS, run_checks, slip_checks
from narrowbackfill.io import write_csv

with open(snakemake.input.paper) as stream:
    checks = yaml.safe_load(stream)["checks"]
slips = {}
for path, (scene, stop) in zip(snakemake.input.slips, snakemake.params.runs):
    with open(path) as stream:
        slips[(scene, stop)] = json.load(stream)
rows = run_checks(checks) + slip_checks(slips, snakemake.params.scene_phi, snakemake.params.width_scenes)
write_csv(pd.DataFrame(rows, columns=COLUMNS), snakemake.output[0])

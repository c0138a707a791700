import sys

sys.stderr = open(snakemake.log[0], "w")

import json

import pandas as pd

from narrowbackfill.io import write_csv
from narrowbackfill.runs.dem_summary import COLUMNS, summary_row

rows = []
for path, (scene, seed, stop) in zip(snakemake.input.metas, snakemake.params.runs):
    with open(path) as stream:
        rows.append(summary_row(json.load(stream), scene, seed, stop))
write_csv(pd.DataFrame(rows, columns=COLUMNS), snakemake.output[0])

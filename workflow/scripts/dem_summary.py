import sys

sys.stderr = open(snakemake.log[0], "w")

import pandas as pd

from narrowbackfill.io import write_csv
from narrowbackfill.runs import records

rows = [
    records.summary_row(records.read_json(path), scene, seed, stop)
    for path, (scene, seed, stop) in zip(snakemake.input.metas, snakemake.params.runs)
]
write_csv(pd.DataFrame(rows, columns=records.SUMMARY_COLUMNS), snakemake.output[0])

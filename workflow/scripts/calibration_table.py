import sys

sys.stderr = open(snakemake.log[0], "w")

import json

import pandas as pd

from narrowbackfill.io import write_csv
from narrowbackfill.runs.calibration import phi_by_pressure, phi_of_mu_table, record_of_test

records = []
for meta_path, curve_path in zip(snakemake.input.metas, snakemake.input.curves):
    with open(meta_path) as stream:
        records.append(record_of_test(json.load(stream), curve=pd.read_csv(curve_path)))
write_csv(phi_of_mu_table(records), snakemake.output.table)
write_csv(phi_by_pressure(records), snakemake.output.by_pressure)

import sys

sys.stderr = open(snakemake.log[0], "w")

import json

from narrowbackfill.calibration import phi_of_mu_table, record_of_test
from narrowbackfill.io import write_csv

records = []
for path in snakemake.input.metas:
    with open(path) as stream:
        records.append(record_of_test(json.load(stream)))
write_csv(phi_of_mu_table(records), snakemake.output[0])

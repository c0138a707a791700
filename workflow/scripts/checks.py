import sys

sys.stderr = open(snakemake.log[0], "w")

import pandas as pd
import yaml

from narrowbackfill.checks import COLUMNS, run_checks
from narrowbackfill.io import write_csv

with open(snakemake.input.paper) as stream:
    checks = yaml.safe_load(stream)["checks"]
write_csv(pd.DataFrame(run_checks(checks), columns=COLUMNS), snakemake.output[0])

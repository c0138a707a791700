import sys

sys.stderr = open(snakemake.log[0], "w")

import pandas as pd

from narrowbackfill.io import write_csv
from narrowbackfill.runs.calibration import SCENE_ANGLE_COLUMNS, scene_angle_rows

table = pd.read_csv(snakemake.input.table)
rows = scene_angle_rows(snakemake.params.scenes, table, snakemake.params.basis)
write_csv(pd.DataFrame(rows, columns=SCENE_ANGLE_COLUMNS), snakemake.output[0])

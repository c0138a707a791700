import sys

sys.stderr = open(snakemake.log[0], "w")

import pandas as pd

from narrowbackfill.calibration import scene_angle_rows
from narrowbackfill.io import write_csv

table = pd.read_csv(snakemake.input.table)
write_csv(pd.DataFrame(scene_angle_rows(snakemake.params.scenes, table, snakemake.params.basis)),
          snakemake.output[0])

import sys

sys.stderr = open(snakemake.log[0], "w")

import pandas as pd
import yaml

import json

from narrowbackfill.checks import COLUMNS, calibration_check, run_checks, slip_checks
from narrowbackfill.io import write_csv

with open(snakemake.input.paper) as stream:
    paper = yaml.safe_load(stream)
checks, dem_checks = paper["checks"], paper["dem_checks"]
angles = pd.read_csv(snakemake.input.angles)
scene_phi = {row.scene: (None if pd.isna(row.phi_deg) else row.phi_deg) for row in angles.itertuples()}
slips = {}
for path, (scene, stop) in zip(snakemake.input.slips, snakemake.params.runs):
    with open(path) as stream:
        slips[(scene, stop)] = json.load(stream)
rows = run_checks(checks) + [calibration_check(pd.read_csv(snakemake.input.calibration), dem_checks["biaxial_q_over_p"])]
rows += slip_checks(slips, scene_phi, snakemake.params.width_scenes, dem_checks["slip_angle_tolerance_deg"])
write_csv(pd.DataFrame(rows, columns=COLUMNS), snakemake.output[0])

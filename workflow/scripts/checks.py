import sys

sys.stderr = open(snakemake.log[0], "w")

import pandas as pd
import yaml

from narrowbackfill.io import write_csv
from narrowbackfill.reporting.paper_checks import (
    COLUMNS,
    calibration_check,
    conclusion_checks,
    decide_family,
    method_checks,
    run_checks,
    scene_angles,
    slip_checks,
)

with open(snakemake.input.paper) as stream:
    paper = yaml.safe_load(stream)
checks, dem_checks = paper["checks"], paper["dem_checks"]
margins = dem_checks["margins"]
scene_phi, scene_phi_se = scene_angles(snakemake.input.angles)
runs = pd.read_csv(snakemake.input.runs)
width_scenes = snakemake.params.width_scenes
stops = dem_checks["method_against_dem"]["stops"]
calibration = pd.read_csv(snakemake.input.calibration)
rows = run_checks(checks) + [calibration_check(calibration, dem_checks["biaxial_q_over_p"], margins["q_over_p"])]
rows += slip_checks(runs, scene_phi, width_scenes, margins["theta_deg"], margins["theta_width_change_deg"])
rows += conclusion_checks(runs, scene_phi, width_scenes, stops)
for stop in stops:
    rows += method_checks(runs, scene_phi, scene_phi_se, width_scenes, stop, margins)
write_csv(pd.DataFrame(decide_family(rows), columns=COLUMNS), snakemake.output[0])

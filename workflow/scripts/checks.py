import sys

sys.stderr = open(snakemake.log[0], "w")

import pandas as pd
import yaml

from narrowbackfill.io import write_csv
from narrowbackfill.reporting.checks import COLUMNS, calibration_check, method_checks, run_checks, slip_checks

with open(snakemake.input.paper) as stream:
    paper = yaml.safe_load(stream)
checks, dem_checks = paper["checks"], paper["dem_checks"]
angles = pd.read_csv(snakemake.input.angles)
scene_phi = {row.scene: (None if pd.isna(row.phi_deg) else row.phi_deg) for row in angles.itertuples()}
ensemble = pd.read_csv(snakemake.input.ensemble)
rows = run_checks(checks) + [
    calibration_check(pd.read_csv(snakemake.input.calibration), dem_checks["biaxial_q_over_p"])
]
rows += slip_checks(ensemble, scene_phi, snakemake.params.width_scenes, dem_checks["slip_angle_tolerance_deg"])
method = dem_checks["method_against_dem"]
for stop in method["stops"]:
    rows += method_checks(
        ensemble,
        scene_phi,
        snakemake.params.width_scenes,
        stop,
        method["E_h_ratio_tolerance"],
        method["h0_over_H_tolerance"],
    )
write_csv(pd.DataFrame(rows, columns=COLUMNS), snakemake.output[0])

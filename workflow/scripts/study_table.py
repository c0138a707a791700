import sys

sys.stderr = open(snakemake.log[0], "w")

import json

import pandas as pd

from narrowbackfill.io import write_csv, write_text
from narrowbackfill.runs import calibration
from narrowbackfill.study import tables

run_files = [
    {
        **run,
        "meta": f"{run['folder']}/meta.json",
        "profile": f"{run['folder']}/profile.csv",
        "slip": f"{run['folder']}/slip.json",
    }
    for run in snakemake.params.runs
]
study = snakemake.params.study
rankine_phi = None
if study.get("rankine_phi") is None:  # the main fidelity's calibration at the reference mu_s
    rankine_phi = calibration.phi_for_mu(
        pd.read_csv(snakemake.input.calibration), study["reference_scene"]["mu_s"], snakemake.params.basis
    )
table, points, recommendation = tables.study_tables(
    run_files, study, snakemake.params.fidelities, snakemake.params.gamma_kN_m3, rankine_phi
)
write_csv(table, snakemake.output.table)
write_csv(points, snakemake.output.points)
write_text(json.dumps(recommendation, indent=2, sort_keys=True) + "\n", snakemake.output.recommendation)
print(points.to_string(), file=sys.stderr)

import sys

sys.stderr = open(snakemake.log[0], "w")

import json

from narrowbackfill import fidelity_study
from narrowbackfill.io import write_csv, write_text

records = [{**run, "meta": f"{run['folder']}/meta.json", "profile": f"{run['folder']}/profile.csv",
            "slip": f"{run['folder']}/slip.json"} for run in snakemake.params.runs]
table, points, recommendation = fidelity_study.study_tables(
    records, snakemake.params.study, snakemake.params.fidelities, snakemake.params.H_m, snakemake.params.gamma_kN_m3)
write_csv(table, snakemake.output.table)
write_csv(points, snakemake.output.points)
write_text(json.dumps(recommendation, indent=2, sort_keys=True) + "\n", snakemake.output.recommendation)
print(points.to_string(), file=sys.stderr)

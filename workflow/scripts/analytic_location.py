import sys

sys.stderr = open(snakemake.log[0], "w")

from narrowbackfill.io import write_csv
from narrowbackfill.theory.studies import location_rows

span = snakemake.params.span
rows = location_rows(snakemake.params.study, snakemake.wildcards.parameter, span["from"], span["to"], span["points"])
write_csv(rows, snakemake.output[0])

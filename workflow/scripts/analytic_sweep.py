import sys

sys.stderr = open(snakemake.log[0], "w")

from narrowbackfill.io import write_csv
from narrowbackfill.theory.studies import sweep_rows

rows = sweep_rows(snakemake.params.study, snakemake.wildcards.sweep, snakemake.params.values, snakemake.params.points)
write_csv(rows, snakemake.output[0])

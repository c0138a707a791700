import sys

sys.stderr = open(snakemake.log[0], "w")

from narrowbackfill.io import write_csv
from narrowbackfill.theory.studies import table2_rows

write_csv(table2_rows(snakemake.params.study, snakemake.params.widths), snakemake.output[0])

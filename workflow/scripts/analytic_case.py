import sys

sys.stderr = open(snakemake.log[0], "w")

from narrowbackfill.io import write_csv
from narrowbackfill.theory.studies import profile_rows, resultant_rows

parameters = snakemake.params.parameters
write_csv(profile_rows(parameters, snakemake.params.points), snakemake.output.profiles)
write_csv(resultant_rows(parameters), snakemake.output.resultants)

import sys

sys.stderr = open(snakemake.log[0], "w")

from narrowbackfill.io import write_text
from narrowbackfill.reporting.context import build_context, render

inputs = dict(snakemake.input.items())
write_text(render(inputs["template"], build_context(inputs, snakemake.params.config)), snakemake.output[0])

import sys

sys.stderr = open(snakemake.log[0], "w")

from narrowbackfill.plan.dem_jobs import run_yade_stage

run_yade_stage(snakemake.params.yade_python, snakemake.input.script, ["--json", snakemake.output[0]], snakemake.log[0])

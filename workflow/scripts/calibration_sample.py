import sys

sys.stderr = open(snakemake.log[0], "w")

from pathlib import Path

from narrowbackfill.dem.runtime import json_text
from narrowbackfill.io import write_text
from narrowbackfill.plan.dem_jobs import run_yade_stage

write_text(json_text(snakemake.params.spec), snakemake.output.spec)
run_yade_stage(
    snakemake.params.yade_python,
    "workflow/yade/biaxial.py",
    ["--spec", snakemake.output.spec, "--out", str(Path(snakemake.output.sample).parent), "--compress-only"],
    snakemake.log[0],
)

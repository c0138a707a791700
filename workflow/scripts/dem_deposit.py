import sys

sys.stderr = open(snakemake.log[0], "w")

from pathlib import Path

from narrowbackfill.dem.runtime import json_text
from narrowbackfill.io import write_text
from narrowbackfill.plan.dem_jobs import run_yade_stage

out = Path(snakemake.output.state).parent
write_text(json_text(snakemake.params.spec), snakemake.output.spec)
if snakemake.params.source:  # cut from the wider deposit of the same seed (fidelity key deposit_cut)
    run_yade_stage(
        snakemake.params.yade_python,
        "workflow/yade/cut.py",
        [
            "--spec",
            snakemake.output.spec,
            "--source",
            str(Path(snakemake.input.source_sample).parent),
            "--out",
            str(out),
        ],
        snakemake.log[0],
    )
else:
    run_yade_stage(
        snakemake.params.yade_python,
        "workflow/yade/deposit.py",
        ["--spec", snakemake.output.spec, "--out", str(out)],
        snakemake.log[0],
    )

import sys

sys.stderr = open(snakemake.log[0], "w")

import json
from pathlib import Path

from narrowbackfill.dem.runtime import json_text
from narrowbackfill.io import write_text
from narrowbackfill.workflow import scenes
from narrowbackfill.workflow.dem_jobs import run_yade_stage

with open(snakemake.input.deposit_spec) as stream:
    deposit = json.load(stream)
with open(snakemake.input.sample) as stream:
    sample = json.load(stream)
mu_s = None
if snakemake.params.settings["phi"] is not None:
    import pandas as pd

    from narrowbackfill.runs.calibration import mu_for_phi

    mu_s = mu_for_phi(
        pd.read_csv(snakemake.input.calibration), snakemake.params.settings["phi"], snakemake.params.calibration_basis
    )
    print(
        f"phi = {snakemake.params.settings['phi']:g} deg -> mu_s = {mu_s:.4g} (calibration, "
        f"{snakemake.params.calibration_basis})",
        file=sys.stderr,
        flush=True,
    )
spec, speed_choice = scenes.translate_spec(snakemake.params.settings, deposit, sample, mu_s)
print(
    f"wall speed {speed_choice['wall_speed_m_s']:.4g} m/s, inertial number "
    f"{speed_choice['inertial_number']:.3g} ({speed_choice['chosen_by']})",
    file=sys.stderr,
    flush=True,
)
write_text(json_text(spec), snakemake.output.spec)
run_yade_stage(
    snakemake.params.yade_python,
    "workflow/yade/translate.py",
    [
        "--spec",
        snakemake.output.spec,
        "--deposit",
        str(Path(snakemake.input.state).parent),
        "--out",
        str(Path(snakemake.output.meta).parent),
    ],
    snakemake.log[0],
)

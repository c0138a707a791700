import sys

sys.stderr = open(snakemake.log[0], "w")

import json
from pathlib import Path

from narrowbackfill.dem.runtime import json_text
from narrowbackfill.io import write_text
from narrowbackfill.plan import scenes
from narrowbackfill.plan.dem_jobs import run_yade_stage

with open(snakemake.input.deposit_spec) as stream:
    deposit = json.load(stream)
with open(snakemake.input.sample) as stream:
    sample = json.load(stream)
mu_s = snakemake.params.mu_s  # a phi-declared scene's, from scene_angles.csv; None: the settings'
if mu_s is not None:
    print(
        f"phi = {snakemake.params.settings['phi']:g} deg -> mu_s = {mu_s:.15g} (scene_angles.csv)",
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

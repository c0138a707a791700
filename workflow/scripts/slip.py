import sys

sys.stderr = open(snakemake.log[0], "w")

import json

from narrowbackfill.dem.runtime import json_text
from narrowbackfill.io import write_text
from narrowbackfill.runs.slip_surface import extract_slip_surface, load_field

with open(snakemake.input.meta) as stream:
    meta = json.load(stream)
settings = snakemake.params.settings
result = extract_slip_surface(
    load_field(snakemake.input.field),
    meta["b_m"],
    meta["H_m"],
    meta["cushion_m"],
    threshold=settings["threshold"],
    n_bootstrap=settings["bootstrap"],
    seed=settings["seed"],
)
summary = (
    f"theta = {result['theta_deg']:.2f} +- {result['theta_uncertainty_deg']:.2f} deg"
    if result["found"]
    else f"no clear surface: {result['reason']}"
)
print(
    f"slip surface of {snakemake.wildcards.scene}, seed {snakemake.wildcards.seed} ({snakemake.wildcards.stop}): "
    f"{summary}",
    file=sys.stderr,
)
write_text(json_text(result), snakemake.output[0])

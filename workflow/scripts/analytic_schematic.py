import json
import sys

sys.stderr = open(snakemake.log[0], "w")

import numpy as np

from narrowbackfill.io import write_text
from narrowbackfill.theory import analytic
from narrowbackfill.theory.schematics import schematic

case = snakemake.params.case
drawn = schematic(case)
z = np.linspace(0.0, case["H"], snakemake.params.points)
arguments = [case[key] for key in ("H", "b", "gamma", "phi", "delta", "q")]
drawn["profile"] = {"z_m": z.tolist(), "sigma_x_kPa": analytic.lateral_stress(z, *arguments).tolist()}
write_text(json.dumps(drawn, indent=1, allow_nan=False) + "\n", snakemake.output[0])

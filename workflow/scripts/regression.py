import sys

sys.stderr = open(snakemake.log[0], "w")

import pandas as pd

from narrowbackfill.io import write_text
from narrowbackfill.reporting.paper_checks import failed_strict

rows = pd.read_csv(snakemake.input.checks).to_dict("records")
failures = failed_strict(rows)
if failures:
    message = f"{len(failures)} strict regression check(s) failed:\n" + "\n".join(f"  - {line}" for line in failures)
    print(message, file=sys.stderr)
    print(message, file=sys.__stderr__)
    sys.exit(1)
write_text(f"{len(rows)} checks, all strict checks passed\n", snakemake.output[0])

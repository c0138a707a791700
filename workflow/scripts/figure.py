import sys

sys.stderr = open(snakemake.log[0], "w")

import papermill

# The kernel is the interpreter running this script (jupyter_client launches the native
# python3 kernel with sys.executable), so no environment needs activating.
papermill.execute_notebook(
    snakemake.input.notebook,
    snakemake.output.notebook,
    parameters=snakemake.params.parameters,
    kernel_name="python3",
    progress_bar=False,
    stderr_file=sys.stderr,
)

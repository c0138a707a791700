# Active earth pressure on retaining walls with a narrow backfill (Yang & Deng 2019), reproduced.
# The stages, their files and their conventions: README.md and config/README.md.
from snakemake.utils import min_version

min_version("9.0")


configfile: "config/config.yaml"


report: "report/workflow.rst"


include: "workflow/rules/common.smk"
include: "workflow/rules/analytic.smk"
include: "workflow/rules/calibration.smk"
include: "workflow/rules/dem.smk"
include: "workflow/rules/figures.smk"
include: "workflow/rules/checks.smk"
include: "workflow/rules/report.smk"
include: "workflow/rules/study.smk"


rule all:
    input:
        contracts.REPORT,
        contracts.REGRESSION_OK,
        dem_scene_outputs,

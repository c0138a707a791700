# What the rules ask: the checked configuration and its build plan (narrowbackfill.plan.jobs.Plan),
# which owns the paths, jobs, inputs and resources and is tested without Snakemake. Here stays
# only what needs Snakemake: the wildcards, the checkpoint a wall run waits for, and the input
# functions' wildcards unpacked into the plan's arguments.
import json

from snakemake.exceptions import WorkflowError

from narrowbackfill.plan import contracts, figures
from narrowbackfill.plan.config import ConfigError, validate_config
from narrowbackfill.plan.jobs import Plan

try:
    validate_config(config, workflow.source_path("../schemas/config.schema.yaml"))
except ConfigError as error:
    raise ValueError(f"config error: {error}") from None

PLAN = Plan(config)
if (unreachable := PLAN.unreachable_scenes_message()) is not None:
    raise ValueError(f"config error: {unreachable}")

# DEM: the interpreter that has YADE (Debian's python3).
YADE_PYTHON = config["yade_python"]
FIDELITY = PLAN.fidelity
SOURCES = PLAN.sources


wildcard_constraints:
    case="|".join(PLAN.analytic["cases"]),
    sweep="|".join(figures.SWEEPS.values()),
    parameter="phi|delta",
    figure="|".join(PLAN.figure_registry),
    fidelity="|".join(PLAN.fidelities),
    scene="|".join(PLAN.scenes) or "(?!)",
    stop="|".join(PLAN.stops),
    deposit=r"b[0-9.]+_seed[0-9]+",
    seed=r"[0-9]+",
    round=r"[0-9]+",
    test=r"mu[0-9.]+_p[0-9.]+_seed[0-9]+",
    moment="|".join(contracts.HOST_RATE_MOMENTS),


def case_parameters(wildcards):
    case = PLAN.analytic["cases"][wildcards.case]
    return {key: case[key] for key in ("H", "b", "gamma", "phi", "delta", "q")}


def sweep_values(wildcards):
    return PLAN.analytic["sweeps"][wildcards.sweep]


def location_range(wildcards):
    return PLAN.analytic["location"][wildcards.parameter]


def figure_inputs(wildcards):
    return PLAN.figure_inputs(wildcards.figure)


def figure_parameters(wildcards, input, output):
    return PLAN.figure_parameters(wildcards.figure, input, output)


def deposit_inputs(wildcards):
    return PLAN.deposit_inputs(wildcards.fidelity, wildcards.deposit)


def deposit_spec_of(wildcards):
    return PLAN.deposit_spec(wildcards.fidelity, wildcards.deposit)


def deposit_source_of(wildcards):
    return PLAN.deposit_source(wildcards.fidelity, wildcards.deposit) or ""


def translate_inputs(wildcards):
    inputs = PLAN.translate_inputs(wildcards.fidelity, wildcards.scene, int(wildcards.seed))
    if PLAN.needs_scene_angles(wildcards.scene):
        # Waits for the checkpoint; ancient: a rewritten table reruns a wall run only where its
        # scene's mu_s (translate_mu_s, a parameter) changed. Until the checkpoint has run, a dry
        # run lists every such wall run, since their mu_s are not known yet.
        angles = checkpoints.scene_angles.get(fidelity=wildcards.fidelity).output[0]
        inputs["scene_angles"] = ancient(angles)
    return inputs


def translate_mu_s(wildcards):
    return PLAN.translate_mu_s(wildcards.fidelity, wildcards.scene)


def translate_settings_of(wildcards):
    return PLAN.translate_settings(wildcards.fidelity, wildcards.scene, wildcards.stop)


# Seeds on demand (a mapping under seeds): the rounds are checkpoints, and the runs of a fidelity
# are those the rounds granted. With a fixed list of seeds the plan is PLAN itself.
def planned(fidelity, rounds=None):
    """The plan at the seeds granted by the rounds before round `rounds` (None: all of them)."""
    if PLAN.seed_design is None or fidelity != FIDELITY:
        return PLAN
    counts, ran = PLAN.first_seed_counts(), 0
    for index in range(len(PLAN.seed_design.looks) if rounds is None else rounds):
        with open(checkpoints.seed_round.get(fidelity=fidelity, round=index).output[0]) as stream:
            decided = json.load(stream)
        counts, ran = decided["next_seed_counts"], index + 1
        if decided["done"]:
            break
    return PLAN.with_seed_counts(counts, ran)


def seed_round_inputs(wildcards):
    return planned(wildcards.fidelity, int(wildcards.round)).seed_round_inputs(wildcards.fidelity)


def seed_round_parameters(wildcards):
    return planned(wildcards.fidelity, int(wildcards.round)).seed_round_parameters()


def planned_runs(wildcards):
    return planned(wildcards.fidelity).dem_runs()


def dem_summary_inputs(wildcards):
    return planned(wildcards.fidelity).dem_summary_inputs(wildcards.fidelity)


def dem_ensemble_inputs(wildcards):
    return planned(wildcards.fidelity).dem_ensemble_inputs(wildcards.fidelity)


def dem_scene_outputs(wildcards):
    return planned(FIDELITY).dem_scene_outputs()


def biaxial_spec_of(wildcards):
    return PLAN.biaxial_spec(wildcards.fidelity, wildcards.test)


def biaxial_sample_spec_of(wildcards):
    return PLAN.biaxial_sample_spec(wildcards.fidelity, wildcards.sample)


def biaxial_inputs(wildcards):
    return PLAN.biaxial_inputs(wildcards.fidelity, wildcards.test)


def calibration_inputs(wildcards):
    return PLAN.calibration_inputs(wildcards.fidelity)


def report_inputs(wildcards):
    return planned(FIDELITY).report_inputs()


# Before the DEM from PLAN itself: the planned() of seeds on demand would wait for the rounds.
def host_rate_inputs(wildcards):
    plan = planned(wildcards.fidelity) if wildcards.moment == "after" else PLAN
    return plan.host_rate_inputs(wildcards.fidelity, wildcards.moment)


def host_rate_priority(wildcards):
    return PLAN.host_rate_priority(wildcards.moment)


def every_core():
    """Every core of a local run, so that a job holding them runs alone; 1 where the run sets no
    core count (a cluster executor, whose jobs each have a node's share of their own)."""
    try:
        return workflow.cores
    except WorkflowError:
        return 1


def study_table_inputs(wildcards):
    return PLAN.study_table_inputs()


# The order in which ready jobs start: the deposits first, the costliest first.
def deposit_priority(wildcards):
    return PLAN.deposit_priority(wildcards.fidelity, wildcards.deposit)


# Scheduler resources (workflow/profiles/slurm). A local run sets no --resources limit on them:
# there they are hints that change no scheduling.
def dem_runtime(rule):
    """Input function of a DEM rule's runtime resource (minutes)."""
    return lambda wildcards: PLAN.job_resources(rule, wildcards)["runtime"]


def dem_mem_mb(rule):
    """Input function of a DEM rule's mem_mb resource (MB)."""
    return lambda wildcards: PLAN.job_resources(rule, wildcards)["mem_mb"]

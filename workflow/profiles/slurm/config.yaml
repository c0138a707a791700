# Cluster profile: every job of the workflow is submitted to SLURM through Snakemake's
# executor plugin (snakemake-executor-plugin-slurm, pinned in environment.lock). On the
# cluster's login node, from the project folder on a file system the nodes share:
#   .venv/bin/snakemake --workflow-profile workflow/profiles/slurm
# It assumes a partition (NARROWBACKFILL_SLURM_PARTITION, else the cluster's default) and
# no job accounting (squeue for job states, no account). README, "Scaling out on SLURM",
# says how to adapt it.

# Submit each job with sbatch; inside its allocation the job runs as one srun step.
executor: slurm
# At most this many jobs queued or running at once (the complete default build has 232).
jobs: 100
# The scheduler's passes every 5 s, as in the local profile (workflow/profiles/default): each
# finished job starts a chain of timer passes of this timespan, so at Snakemake's 100/1s the
# main process on the login node takes a growing share of a core as jobs finish
# (docs/performance.md, "The orchestrator's share"); a finished job still wakes it at once.
max-jobs-per-timespan: "100/5s"
# What a job asks for unless its rule says otherwise. The DEM rules (dem_deposit,
# dem_translate, calibration_biaxial) set their own runtime and mem_mb from the scene's
# particle count and the fidelity (narrowbackfill.plan.resources, via workflow/rules/common.smk).
default-resources:
  # The partition: $NARROWBACKFILL_SLURM_PARTITION; when that is unset or empty, the
  # cluster's default partition (the plugin asks sinfo for the one marked with *).
  slurm_partition: "__import__('os').environ.get('NARROWBACKFILL_SLURM_PARTITION', '')"
  # Wall-clock limit in minutes: the analytical, figure and report jobs take seconds.
  runtime: 15
  # MB: a figure notebook (papermill, matplotlib) peaks near 230 MB; the two Snakemake
  # processes that run the job on its node add about 400 MB.
  mem_mb: 1024
  # Every job of the workflow is single-threaded (DEM jobs run with OMP_NUM_THREADS=1).
  cpus_per_task: 1
# Job states from squeue, which works without accounting (sacct needs an accounting
# storage). The cluster's MinJobAge must be at least 3 x the plugin's status-check interval
# (40 s, so 120 s; SLURM's default is 300 s), or finished jobs leave squeue unseen.
slurm-status-command: squeue
# No account (-A) on submission: a cluster without accounting has none. Where one is
# required, remove this line and set slurm_account under default-resources.
slurm-no-account: true
# Seconds to wait for a finished job's outputs to appear on the shared file system.
latency-wait: 60
# A job killed half-way (time limit, node failure) is rerun instead of trusted; DEM jobs
# resume from their last checkpoint.
rerun-incomplete: true
# Show the command of any shell job in the log (every rule runs a script at present).
printshellcmds: true
# Stop submitting new jobs after a failure, so the first error is the one you read.
keep-going: false

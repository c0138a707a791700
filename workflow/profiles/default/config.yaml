# Local defaults, picked up automatically by Snakemake 9 (workflow/profiles/default/).
# Use both cores of the machine; DEM jobs are single-threaded, so two run side by side.
cores: 2
# A job killed half-way (power cut, Ctrl-C) is rerun instead of trusted.
rerun-incomplete: true
# Show the command of any shell job in the log (every rule runs a script at present; the
# figures run papermill from Python).
printshellcmds: true
# After a failed job, go on with every job that does not depend on it. The default build
# takes hours of DEM work: a cheap failure early on (a figure's layout check, one wall run)
# would otherwise stop all of it, and the hours it could have run meanwhile would be lost.
# The build still ends with an error (make report exits non-zero) when any job failed, and
# the next make report reruns only what failed or did not run.
keep-going: true
# Print the log of each failed job (the logs/ file that its rule names) when it fails, so the
# error is on the screen and not only in one file among hundreds under logs/; with
# keep-going the build runs on past it, so look for it above the later jobs' lines.
show-failed-logs: true
# Snakemake re-runs its scheduler one timespan after every pass that leaves jobs waiting, and
# each finished job starts one more such chain of passes: with the default 100/1s, after n jobs
# about n passes a second (the main process took 12 % of a core after 12 jobs and 30-37 % after
# 50-60 during the default build's wall runs). 5 s makes the passes five times rarer; no job
# starts later (a finished job still wakes the scheduler at once), but Snakemake may wait up to
# 5 s for its last timers before it exits (docs/performance.md, "The orchestrator's share").
max-jobs-per-timespan: "100/5s"

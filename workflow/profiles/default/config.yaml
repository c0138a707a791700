# Local defaults, picked up automatically by Snakemake 9 (workflow/profiles/default/).
# Use both cores of the machine; DEM jobs are single-threaded, so two run side by side.
cores: 2
# A job killed half-way (power cut, Ctrl-C) is rerun instead of trusted.
rerun-incomplete: true
# Show the command of any shell job in the log (every rule runs a script at present; the
# figures run papermill from Python).
printshellcmds: true
# Stop scheduling new jobs after a failure, so the first error is the one you read.
keep-going: false

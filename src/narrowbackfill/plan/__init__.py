"""What Snakemake imports to build the DAG: the config check, scenes and job specs, job
resources, the file contracts (result paths, job names, benchmark files), the figure registry
and the YADE job launcher. Nothing here computes a result."""

"""What is read off the DEM runs: slip surfaces from displacement fields, the per-run summary,
the seed ensembles, the cost in particle-steps and the calibration table phi(mu_s). Runs in the
workflow's environment (scipy, pandas), never next to YADE."""

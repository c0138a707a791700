# Overlay of config/config.yaml (issue 29): the default build with seeds on demand for the claim
# a user of the narrow-fill method needs first, that the resultant of the active thrust sits above
# H/3 at both stops. Each scene runs seeds 1-2, then one more per round while that claim is
# undecided at the sequential design's level and a decision is within reach, at most 4 seeds
# (src/narrowbackfill/runs/sequential.py; docs/dem.md, "Seeds on demand"):
#   make report SNAKEMAKE_ARGS="--configfile config/config.yaml config/seeds_on_demand.yaml"
# The ceiling (particle-steps of the whole build) is 1.2 x the fixed three-seed build's 1.42e10.
dem:
  seeds: {min: 2, max: 4, decide_on: [h0_above_third], ceiling_particle_steps: 1.7e+10}

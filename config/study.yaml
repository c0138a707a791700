# Overlay of config/config.yaml for `make study`: build the DEM fidelity study (issue 7) and put
# its section in the report. Snakemake merges it into the embedded config (--configfile).
fidelity_study:
  include_in_report: true

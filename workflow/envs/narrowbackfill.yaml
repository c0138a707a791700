# The workflow's own software for Snakemake's --software-deployment-method conda: Python
# 3.11 and exactly the hashed pins of environment.lock (the same set `make setup` puts in
# .venv, which is how this project runs by default; conda is not needed for it).
# Not provided by conda: YADE. The DEM rules run the interpreter named by the config key
# yade_python (Debian's python3 with the package yade 2023.02a, installed by `make setup`);
# see README.md, "Set-up".
channels:
  - conda-forge
dependencies:
  - python=3.11
  - pip
  - pip:
      - --require-hashes
      - -r ../../environment.lock

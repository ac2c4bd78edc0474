# Software of every rule, for `snakemake --sdm conda` (untested here: this machine has no
# conda; the default is the active environment, e.g. `make venv`). The post-deploy script
# beside this file installs the package itself into the environment.
channels:
  - conda-forge
dependencies:
  - python >=3.10
  - pip
  - numpy >=1.24
  - numba >=0.59
  - h5py >=3.8
  - pyyaml >=6
  - jsonschema >=4.17
  - scipy >=1.10
  - pandas >=2.0
  - matplotlib-base >=3.7

# Software of the workflow's jobs. On the project machine these come from Debian 12
# (tools/setup-debian.sh: python3-h5py, -matplotlib, -numpy, -scipy, -yaml, -jsonschema);
# this file only exists for `snakemake --use-conda` elsewhere (and for --lint).
# The shearagg executables themselves are built with CMake (bin_dir).
channels:
  - conda-forge
dependencies:
  - python>=3.11
  - numpy
  - scipy
  - matplotlib
  - h5py
  - pyyaml
  - jsonschema

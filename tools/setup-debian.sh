#!/usr/bin/env bash
# Installs the Debian 12 packages shearagg needs. Idempotent: packages already
# present are skipped, so a second run costs a few dpkg queries and no network.
#   tools/setup-debian.sh            build, tests, workflow, trajectories and movies
#   tools/setup-debian.sh slurm      also slurm-wlm + munge (tools/slurm-local.sh, test workflow_slurm)
#   tools/setup-debian.sh paraview   also ParaView's Python (tools/check-paraview.py; ~1 GB)
set -euo pipefail

PKGS=(
  build-essential cmake pkg-config
  libeigen3-dev libhdf5-dev hdf5-tools nlohmann-json3-dev libcli11-dev
  googletest libgtest-dev libbenchmark-dev
  snakemake python3-h5py python3-matplotlib python3-numpy python3-scipy python3-yaml
  python3-jsonschema
  python3-meshio python3-ase ffmpeg
)
for extra in "$@"; do
  case "$extra" in
    slurm) PKGS+=(slurm-wlm munge) ;;
    paraview) PKGS+=(python3-paraview) ;;
    *) echo "setup-debian: unknown package group '$extra' (slurm, paraview)" >&2; exit 2 ;;
  esac
done

missing=()
for p in "${PKGS[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup-debian: all ${#PKGS[@]} packages present"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then SUDO="sudo"; else
    echo "setup-debian: need root or sudo to install: ${missing[*]}" >&2; exit 1
  fi
fi
echo "setup-debian: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"

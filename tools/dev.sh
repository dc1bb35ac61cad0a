#!/usr/bin/env bash
# shearagg developer driver. Every command does its own set-up first (Debian
# packages via tools/setup-debian.sh, then a CMake build), so each works on a fresh
# Debian 12 machine:
#   tools/dev.sh run [CONFIG]  build, then run the Snakemake workflow (default config/quick.yaml);
#                              resumes an interrupted run (also after kill -9: stale lock removed)
#   tools/dev.sh workflow DIR ARGS  the workflow in DIR with snakemake ARGS, without set-up and build
#   tools/dev.sh test          build Release (-Werror) and run every test (the SLURM one as root only)
#   tools/dev.sh test-sanitize the tests again under AddressSanitizer + UBSan (Debug build,
#                              -O1; the long explicit-reference and workflow tests excluded)
#   tools/dev.sh build         Release build only (build/)
#   tools/dev.sh bench         build and run the benchmarks (figures: docs/performance.md)
# SHEARAGG_SKIP_SETUP=1 skips the set-up (tools/setup-debian.sh) of every command, for a
# machine that has the packages but no root or no apt (e.g. a cluster's login node).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
JOBS="${JOBS:-$(nproc 2>/dev/null || echo 2)}"
# The python3 first on PATH may lack h5py/numpy; the project uses Debian's.
export SHEARAGG_PYTHON="${SHEARAGG_PYTHON:-/usr/bin/python3}"

setup() {  # setup [package groups of tools/setup-debian.sh]
  if [ "${SHEARAGG_SKIP_SETUP:-0}" = 1 ]; then
    echo "dev.sh: SHEARAGG_SKIP_SETUP=1: set-up skipped (tools/setup-debian.sh${*:+ $*})"
    return
  fi
  bash "$ROOT/tools/setup-debian.sh" "$@"
}
# Release builds are compiled for this machine's CPU (-march=native: the dense
# hydrodynamic kernels run 2.5-3x faster, whole encounters ~2x, docs/performance.md).
# SHEARAGG_NATIVE=OFF gives a portable build (e.g. to build on a cluster's login node
# for compute nodes with another CPU).
NATIVE="-DSHEARAGG_NATIVE=${SHEARAGG_NATIVE:-ON}"

build() {  # build DIR TYPE [extra cmake args]
  local dir="$1" type="$2"; shift 2
  cmake -S "$ROOT" -B "$ROOT/$dir" -DCMAKE_BUILD_TYPE="$type" "$@" >"$ROOT/$dir.configure.log" 2>&1 ||
    { cat "$ROOT/$dir.configure.log"; exit 1; }
  cmake --build "$ROOT/$dir" -j "$JOBS"
}

# Runs the workflow in DIR (resumable: --rerun-incomplete). A run killed hard (kill -9,
# power cut) leaves Snakemake's lock behind, and Snakemake then refuses to start until
# --unlock. The lock is stale unless a snakemake process still works in DIR: this
# function looks for one (a process whose command line names snakemake and whose working
# folder is DIR) and removes a lock only when there is none; with one it stops with a
# message naming the process (two runs in one folder would corrupt each other's files).
run_workflow() {  # run_workflow DIR SNAKEMAKE-ARGS...
  local dir="$1"; shift
  local smk=(snakemake --snakefile "$ROOT/workflow/Snakefile" --directory "$dir" --cores "$JOBS" --rerun-incomplete)
  if [ -n "$(ls -A "$dir/.snakemake/locks" 2>/dev/null)" ]; then
    local p real
    real="$(cd "$dir" && pwd -P)"
    for p in /proc/[0-9]*; do
      [ "$(readlink "$p/cwd" 2>/dev/null)" = "$real" ] || continue
      # snakemake itself: "snakemake ..." or "python3 /usr/bin/snakemake ..."
      if tr '\0' '\n' <"$p/cmdline" 2>/dev/null | head -n 2 | grep -qE '(^|/)snakemake$'; then
        echo "dev.sh: snakemake (pid ${p#/proc/}) is running in $dir: wait for it or stop it first" >&2
        exit 1
      fi
    done
    echo "dev.sh: removing the stale Snakemake lock of an interrupted run in $dir"
    "${smk[@]}" --unlock "$@" >/dev/null
  fi
  exec "${smk[@]}" "$@"
}

cmd="${1:-}"; shift || true
case "$cmd" in
  build)
    setup; build build Release -DSHEARAGG_WERROR=ON "$NATIVE" ;;
  test)
    # Root also gets the SLURM test (workflow_slurm starts a one-node SLURM: slurm-wlm, munge).
    if [ "$(id -u)" -eq 0 ]; then
      setup slurm; exclude=()
    else
      setup; exclude=(-LE slurm)
      echo "dev.sh: not root: the SLURM test (label slurm) is left out; as root: cd build && ctest -L slurm"
    fi
    build build Release -DSHEARAGG_WERROR=ON "$NATIVE"
    echo "== tests (Release, -Werror) =="
    (cd build && ctest --output-on-failure -j "$JOBS" --timeout 900 "${exclude[@]}")
    ;;
  test-sanitize)
    setup
    echo "== tests under AddressSanitizer + UndefinedBehaviorSanitizer (Debug) =="
    build build-asan Debug -DSHEARAGG_SANITIZE=ON -DSHEARAGG_BENCH=OFF -DSHEARAGG_NATIVE=OFF "-DCMAKE_CXX_FLAGS_DEBUG=-O1 -g"
    # tests/sanitizer/lsan.supp: HDF5's own leaks on the error paths of corrupt files.
    (cd build-asan && ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
       LSAN_OPTIONS="suppressions=$ROOT/tests/sanitizer/lsan.supp:print_suppressions=0" \
       ctest --output-on-failure -j "$JOBS" --timeout 1200 -LE "no_sanitizer")
    ;;
  run)
    setup; build build Release "$NATIVE"
    config="${1:-config/quick.yaml}"
    run_workflow "$ROOT" --configfile "$config" --config "bin_dir=$ROOT/build/tools" python="$SHEARAGG_PYTHON" ;;
  workflow)
    # The second half of 'run' without set-up and build: tools/dev.sh workflow DIR SNAKEMAKE-ARGS...
    [ $# -ge 1 ] || { echo "dev.sh: workflow DIR [snakemake arguments]" >&2; exit 2; }
    dir="$(cd "$1" && pwd)"; shift
    run_workflow "$dir" "$@" ;;
  bench)
    setup; build build Release "$NATIVE"
    for b in build/bench/*; do [ -x "$b" ] && "$b"; done ;;
  *)
    sed -n '2,14p' "$0"; exit 2 ;;
esac

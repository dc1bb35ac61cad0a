#!/usr/bin/env bash
# shearagg developer driver. Every command does its own set-up first (Debian
# packages via tools/setup-debian.sh, then a CMake build), so each works on a fresh
# Debian 12 machine:
#   tools/dev.sh run [CONFIG]  build, then run the Snakemake workflow (default config/quick.yaml)
#   tools/dev.sh test          build Release (-Werror) and run every test
#   tools/dev.sh test-sanitize the tests again under AddressSanitizer + UBSan (Debug build,
#                              -O1; the long explicit-reference and workflow tests excluded)
#   tools/dev.sh build         Release build only (build/)
#   tools/dev.sh bench         build and run the benchmarks (figures: docs/performance.md)
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
JOBS="${JOBS:-$(nproc 2>/dev/null || echo 2)}"
# The python3 first on PATH may lack h5py/numpy; the project uses Debian's.
export SHEARAGG_PYTHON="${SHEARAGG_PYTHON:-/usr/bin/python3}"

setup() { bash "$ROOT/tools/setup-debian.sh"; }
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

cmd="${1:-}"; shift || true
case "$cmd" in
  build)
    setup; build build Release -DSHEARAGG_WERROR=ON "$NATIVE" ;;
  test)
    setup
    build build Release -DSHEARAGG_WERROR=ON "$NATIVE"
    echo "== tests (Release, -Werror) =="
    (cd build && ctest --output-on-failure -j "$JOBS" --timeout 900)
    ;;
  test-sanitize)
    setup
    echo "== tests under AddressSanitizer + UndefinedBehaviorSanitizer (Debug) =="
    build build-asan Debug -DSHEARAGG_SANITIZE=ON -DSHEARAGG_BENCH=OFF -DSHEARAGG_NATIVE=OFF "-DCMAKE_CXX_FLAGS_DEBUG=-O1 -g"
    (cd build-asan && ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
       ctest --output-on-failure -j "$JOBS" --timeout 1200 -LE "no_sanitizer")
    ;;
  run)
    setup; build build Release "$NATIVE"
    config="${1:-config/quick.yaml}"
    exec snakemake --snakefile workflow/Snakefile --configfile "$config" --cores "$JOBS" --rerun-incomplete \
      --config "bin_dir=$ROOT/build/tools" python="$SHEARAGG_PYTHON" ;;
  bench)
    setup; build build Release "$NATIVE"
    for b in build/bench/*; do [ -x "$b" ] && "$b"; done ;;
  *)
    sed -n '2,12p' "$0"; exit 2 ;;
esac

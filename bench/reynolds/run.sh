#!/usr/bin/env bash
# bench/reynolds: reynolds/ (solve-reynolds's library) on synth-fracture grids of 1e4, 1e5 and 1e6
# nodes (bench_reynolds.cpp: one process per size, medians of 3 solves). Run by scripts/bench.sh as
# bash run.sh BUILD RESULTS ; writes RESULTS/reynolds.csv and prints the table.
#   BENCH_QUICK=1                     sizes up to 1e5 nodes only
#   BENCH_REYNOLDS_SIZES="100 200"    chosen grid sizes n (n x n nodes)
#   BENCH_REYNOLDS_VALIDITY=1         also the validity sweep (validity_sweep.py: Navier-Stokes in a
#                                     wavy channel against the cubic law, ~6 min CPU; RESULTS/validity_*)
# One BLAS/OpenMP thread (single-core throughput, as the other benchmarks); the 1e6-node case peaks
# near 2.5 GiB, run under a 5 GiB address-space limit.
set -euo pipefail
BUILD=${1:-build}
RESULTS=${2:-$BUILD/bench/results}
EXE="$BUILD/bench/bench_reynolds"
mkdir -p "$RESULTS"
if [ ! -x "$EXE" ]; then
  echo "bench/reynolds: $EXE not built (cmake --build $BUILD --target bench_reynolds)" >&2
  exit 1
fi
if [ -n "${BENCH_REYNOLDS_SIZES:-}" ]; then
  sizes=($BENCH_REYNOLDS_SIZES)
elif [ -n "${BENCH_QUICK:-}" ]; then
  sizes=(100 317)
else
  sizes=(100 317 1000)
fi
export OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1
out="$RESULTS/reynolds.csv"
(ulimit -v 5242880; "$EXE" "${sizes[@]}") > "$out.tmp"
mv "$out.tmp" "$out"
echo "# reynolds, P1 on a synth-fracture grid, CHOLMOD (load average $(cut -d' ' -f1 /proc/loadavg))"
column -s, -t < "$out"
if [ -n "${BENCH_REYNOLDS_VALIDITY:-}" ]; then
  /usr/bin/python3 "$(dirname "$0")/validity_sweep.py" --bin "$BUILD/bin" --out "$RESULTS"
fi

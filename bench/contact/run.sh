#!/usr/bin/env bash
# bench/contact: solid/ contact (solve-contact's library) on 3D P1 blocks pressed together with
# non-matching meshes, 10^3 to 10^5 nodes (bench_contact.cpp: one process per size, so that the
# peak RSS is that size's). Run by scripts/bench.sh as  bash run.sh BUILD RESULTS ; writes
# RESULTS/contact.csv and prints the table.
#   BENCH_QUICK=1            sizes up to 17 000 nodes only
#   BENCH_CONTACT_SIZES="8 12 18"   chosen sizes n (n and n+1 cells per side; nodes ~ n^3)
# One BLAS/OpenMP thread: the benchmarks measure single-core throughput (scripts/bench.sh), and on a
# shared machine OpenBLAS' spinning threads cost more than they give (docs/contact.md, "Benchmark").
set -euo pipefail
BUILD=${1:-build}
RESULTS=${2:-$BUILD/bench/results}
EXE="$BUILD/bench/bench_contact"
mkdir -p "$RESULTS"
if [ ! -x "$EXE" ]; then
  echo "bench/contact: $EXE not built (cmake --build $BUILD --target bench_contact)" >&2
  exit 1
fi
if [ -n "${BENCH_CONTACT_SIZES:-}" ]; then
  sizes=($BENCH_CONTACT_SIZES)
elif [ -n "${BENCH_QUICK:-}" ]; then
  sizes=(8 12 18)
else
  sizes=(8 12 18 26 44)
fi
export OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1
out="$RESULTS/contact.csv"
"$EXE" "${sizes[@]}" > "$out.tmp"
mv "$out.tmp" "$out"
echo "# solid contact, 3D P1 bent block on a block, non-matching interface (load average $(cut -d' ' -f1 /proc/loadavg))"
column -s, -t < "$out"

#!/usr/bin/env bash
# bench/fsi: fsi-step's coupling iterations with the solver structures kept against --no-solver-reuse
# (solver_reuse.py; docs/scale.md "Solver reuse"). Run by scripts/bench.sh as  bash run.sh BUILD RESULTS ;
# writes RESULTS/fsi.csv and prints the table. BENCH_QUICK=1: one run per mode (else the median of 3).
#   BENCH_FSI_CASES=plate3d   only the 3D plate (rough3 builds its CI scene with make first, ~2 min)
set -euo pipefail
BUILD=${1:-build}
RESULTS=${2:-$BUILD/bench/results}
mkdir -p "$RESULTS"
runs=3
[ -n "${BENCH_QUICK:-}" ] && runs=1
out="$RESULTS/fsi.csv"
/usr/bin/python3 "$(dirname "$0")/solver_reuse.py" "$BUILD" "$RESULTS" --runs "$runs" \
  --cases "${BENCH_FSI_CASES:-plate3d,rough3}" > "$out.tmp"
mv "$out.tmp" "$out"
echo "# fsi-step solver reuse (load average $(cut -d' ' -f1 /proc/loadavg))"
column -s, -t < "$out"

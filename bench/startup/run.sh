#!/usr/bin/env bash
# bench/startup: start-up of the small tools against h5dump (issue 15; docs/architecture.md).
#   bash bench/startup/run.sh BUILD RESULTS   (scripts/bench.sh; BENCH_ONLY=startup make bench)
# Median over STARTUP_RUNS (default 9; 5 with BENCH_QUICK=1) runs of `TOOL --version`: wall time
# and peak RSS, with the shared libraries loaded; writes RESULTS/startup.csv and prints the table.
# Exits 1 when a tool is over the target (30 ms, 20 MiB).
set -euo pipefail
BUILD=${1:-build}
RESULTS=${2:-$BUILD/bench/results}
runs=${STARTUP_RUNS:-$([ -n "${BENCH_QUICK:-}" ] && echo 5 || echo 9)}
exec /usr/bin/python3 "$(dirname "$0")/startup.py" --bin "$BUILD/bin" --runs "$runs" --csv "$RESULTS/startup.csv"

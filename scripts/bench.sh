#!/usr/bin/env bash
# Run every benchmark (`make bench` calls  scripts/bench.sh build ). Results: BUILD/bench/results/.
#
# A benchmark is a folder bench/<name>/:
#   * with an executable-or-not bench/<name>/run.sh: it is run as  bash run.sh BUILD RESULTS  and does
#     everything itself (sizes, peers, CSV, table); convention: write RESULTS/<name>.csv and print a
#     table. bench/transfer/run.sh (fracfsi vs the deal.II peer) and bench/fluid/run.sh (fracfsi vs
#     FEniCSx, 3D sizes) are of this form, and bench/startup/run.sh (the small tools' start-up against
#     h5dump --version, issue 15's target of 30 ms and 20 MiB; BENCH_ONLY=startup for it alone).
#   * without run.sh: every bench/<name>/bench_*.cpp is built by CMake as BUILD/bench/bench_* (see
#     CMakeLists.txt) and run here without arguments; stdout goes to RESULTS/bench_*.txt (or .csv if
#     its first line looks like a CSV header) and is echoed.
# Tables and the commands that regenerate them: docs/benchmarks.md. Benchmarks run one after the other
# (never in parallel: they measure single-core throughput). A failing benchmark does not stop the
# others; the exit status is non-zero if any failed.
#
# Environment: BENCH_ONLY="transfer fluid" runs a subset; BENCH_QUICK=1 asks for small sizes
# (honoured by run.sh scripts); further knobs in each run.sh.
set -uo pipefail
BUILD=${1:-build}
ROOT=$(cd "$(dirname "$0")/.." && pwd)
case "$BUILD" in /*) ;; *) BUILD="$ROOT/$BUILD" ;; esac
RESULTS="$BUILD/bench/results"
mkdir -p "$RESULTS"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
export FRACFSI_SOURCE="$ROOT" FRACFSI_BIN="$BUILD/bin"

wanted() { [ -z "${BENCH_ONLY:-}" ] || [[ " $BENCH_ONLY " == *" $1 "* ]]; }

failed=()
start=$(date +%s)
for dir in "$ROOT"/bench/*/; do
  name=$(basename "$dir")
  wanted "$name" || continue
  t0=$(date +%s)
  if [ -f "$dir/run.sh" ]; then
    echo "== bench/$name (run.sh) =="
    bash "$dir/run.sh" "$BUILD" "$RESULTS" || failed+=("$name")
  else
    shopt -s nullglob
    srcs=("$dir"/bench_*.cpp)
    shopt -u nullglob
    [ ${#srcs[@]} -gt 0 ] || continue
    echo "== bench/$name =="
    for src in "${srcs[@]}"; do
      exe="$BUILD/bench/$(basename "$src" .cpp)"
      if [ ! -x "$exe" ]; then
        echo "  $exe not built" >&2; failed+=("$name/$(basename "$exe")"); continue
      fi
      out="$RESULTS/$(basename "$exe").txt"
      if "$exe" >"$out.tmp"; then
        head -1 "$out.tmp" | grep -Eq '^[A-Za-z_]+(,[A-Za-z_0-9]+)+$' && out="${out%.txt}.csv"
        mv "$out.tmp" "$out"
        cat "$out"
      else
        mv "$out.tmp" "$out"; cat "$out"; failed+=("$name/$(basename "$exe")")
      fi
    done
  fi
  echo "== bench/$name: $(( $(date +%s) - t0 )) s =="
done
echo "bench: $(( $(date +%s) - start )) s wall; results in $RESULTS"
if [ ${#failed[@]} -gt 0 ]; then
  echo "bench: FAILED: ${failed[*]}" >&2
  exit 1
fi

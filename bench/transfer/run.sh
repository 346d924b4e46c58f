#!/usr/bin/env bash
# bench/transfer: assembly of the volume transfer operator (bench_transfer, fracfsi) against
# deal.II's NonMatching::create_coupling_mass_matrix (dealii/dealii_coupling.cc) on the same mesh
# pairs (bench_geometry.hpp). Called by scripts/bench.sh as  bash bench/transfer/run.sh BUILD RESULTS.
#
# Writes RESULTS/transfer.csv (one row per program x mesh pair x variant; medians over the
# repetitions), RESULTS/transfer_summary.csv (table rows, fits, ratios), RESULTS/transfer.log, and
# prints the table (report.py). Environment:
#   BENCH_TRANSFER_2D   immersed boxes per direction, 2D (dst = 2 n^2 triangles)   "23 71 224 708"
#   BENCH_TRANSFER_3D   same, 3D (dst = 6 n^3 tetrahedra)   "6 12 18 26"; add 55 for 1e6 (~15 CPU min)
#   BENCH_TRANSFER_SWEEP_2D / _3D  size of the deal.II quadrature sweep ("equal effort"), 71 / 12
#   BENCH_REPS          repetitions (>= 3; cases below 2e4 destination cells use 2 REPS + 1)   3
#   BENCH_JOBS          1 (default): one run at a time. 2: the fracfsi runs and the deal.II runs in
#                       two concurrent lanes (~40 % less wall time on 2 cores); times are still
#                       CPU times of single-threaded runs, but the lanes share caches and memory
#                       bandwidth (seen: fracfsi up to 30 % slower while deal.II's 2D 1e6 case ran).
#   BENCH_QUICK=1       small sizes only (smoke test)
#   BENCH_DEALII=0      skip the deal.II peer
#   BENCH_INTERSECT=0   skip bench_intersect (the geometry kernel's own benchmark, same folder)
set -euo pipefail
BUILD=$(cd "${1:?usage: run.sh BUILD_DIR RESULTS_DIR}" && pwd)
RESULTS=${2:?usage: run.sh BUILD_DIR RESULTS_DIR}
HERE=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$RESULTS"
RESULTS=$(cd "$RESULTS" && pwd)
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_NUM_THREADS=1 DEAL_II_NUM_THREADS=1

if [ "${BENCH_QUICK:-0}" = 1 ]; then
  N2D=${BENCH_TRANSFER_2D:-"23 71"}; N3D=${BENCH_TRANSFER_3D:-"6 12"}
else
  N2D=${BENCH_TRANSFER_2D:-"23 71 224 708"}; N3D=${BENCH_TRANSFER_3D:-"6 12 18 26"}
fi
SW2D=${BENCH_TRANSFER_SWEEP_2D:-71}; SW3D=${BENCH_TRANSFER_SWEEP_3D:-12}
REPS=${BENCH_REPS:-3}
[ "$REPS" -ge 3 ] || REPS=3
JOBS=${BENCH_JOBS:-1}

FRACFSI="$BUILD/bench/bench_transfer"
[ -x "$FRACFSI" ] || { echo "transfer: $FRACFSI not built (cmake --build $BUILD --target bench_transfer)" >&2; exit 1; }

# --- the deal.II peer: a separate CMake project, built with the system compiler -----------------
DEALII=""
if [ "${BENCH_DEALII:-1}" != 0 ]; then
  DBUILD="$BUILD/bench/dealii"
  echo "  building the deal.II peer in $DBUILD (log: $RESULTS/dealii-build.log)"
  if cmake -S "$HERE/dealii" -B "$DBUILD" -DCMAKE_BUILD_TYPE=Release >"$RESULTS/dealii-build.log" 2>&1 &&
     cmake --build "$DBUILD" >>"$RESULTS/dealii-build.log" 2>&1; then
    DEALII="$DBUILD/dealii_coupling"
  else
    echo "transfer: deal.II peer not built (libdeal.ii-dev >= 9.4 installed? see $RESULTS/dealii-build.log); fracfsi only" >&2
  fi
fi

cells_of() { if [ "$1" = 2 ]; then echo $((2 * $2 * $2)); else echo $((6 * $2 * $2 * $2)); fi; }
reps_for() { if [ "$(cells_of "$1" "$2")" -lt 20000 ]; then echo $((2 * REPS + 1)); else echo "$REPS"; fi; }

# Job lists, one command per line: lane f (fracfsi) and lane d (deal.II).
: >"$RESULTS/.jobs.f"; : >"$RESULTS/.jobs.d"
for dim in 2 3; do
  if [ $dim = 2 ]; then sizes=$N2D; sweep=$SW2D; else sizes=$N3D; sweep=$SW3D; fi
  for n in $sizes; do
    r=$(reps_for $dim $n)
    echo "$FRACFSI --dim $dim --n $n --reps $r --geometry cross --multiplier l2" >>"$RESULTS/.jobs.f"
    echo "$DEALII --dim $dim --n $n --reps $r --geometry cross --q 2" >>"$RESULTS/.jobs.d"
  done
  # one mid size: fracfsi's dual multiplier, the fully immersed geometry (deal.II's documented use
  # case), deal.II's other quadrature degrees ("equal effort")
  r=$(reps_for $dim $sweep)
  case " $sizes " in *" $sweep "*) ;; *)
    echo "$FRACFSI --dim $dim --n $sweep --reps $r --geometry cross --multiplier l2" >>"$RESULTS/.jobs.f"
    echo "$DEALII --dim $dim --n $sweep --reps $r --geometry cross --q 2" >>"$RESULTS/.jobs.d";; esac
  echo "$FRACFSI --dim $dim --n $sweep --reps $r --geometry cross --multiplier dual" >>"$RESULTS/.jobs.f"
  echo "$FRACFSI --dim $dim --n $sweep --reps $r --geometry inside --multiplier l2" >>"$RESULTS/.jobs.f"
  for q in 1 3 4; do echo "$DEALII --dim $dim --n $sweep --reps $r --geometry cross --q $q" >>"$RESULTS/.jobs.d"; done
  echo "$DEALII --dim $dim --n $sweep --reps $r --geometry inside --q 2" >>"$RESULTS/.jobs.d"
done
[ -n "$DEALII" ] || : >"$RESULTS/.jobs.d"

lane() {  # lane NAME: run the lane's jobs in order; CSV rows to .rows.NAME, summaries to the log
  local name=$1 rc=0 cmd out
  : >"$RESULTS/.rows.$name"
  while read -r cmd; do
    [ -n "$cmd" ] || continue
    if out=$($cmd 2>"$RESULTS/.err.$name"); then
      echo "$out" >>"$RESULTS/.rows.$name"
      sed 's/^/  /' "$RESULTS/.err.$name" | tee -a "$RESULTS/transfer.log"
    else
      { echo "  FAILED: $cmd"; sed 's/^/    /' "$RESULTS/.err.$name"; } | tee -a "$RESULTS/transfer.log" >&2
      rc=1
    fi
  done <"$RESULTS/.jobs.$name"
  return $rc
}

: >"$RESULTS/transfer.log"
status=0
t0=$(date +%s)
echo "  $(wc -l <"$RESULTS/.jobs.f") fracfsi + $(wc -l <"$RESULTS/.jobs.d") deal.II runs, $JOBS lane(s)"
if [ "$JOBS" -ge 2 ]; then
  lane f & pf=$!
  lane d & pd=$!
  wait $pf || status=1
  wait $pd || status=1
else
  lane f || status=1
  lane d || status=1
fi
"$FRACFSI" --csv-header >"$RESULTS/transfer.csv"
cat "$RESULTS/.rows.f" "$RESULTS/.rows.d" >>"$RESULTS/transfer.csv"
rm -f "$RESULTS"/.jobs.? "$RESULTS"/.rows.? "$RESULTS"/.err.?
echo "  transfer runs: $(($(date +%s) - t0)) s wall"
python3 "$HERE/report.py" "$RESULTS/transfer.csv" "$RESULTS/transfer_summary.csv" --sweep2d "$SW2D" --sweep3d "$SW3D" |
  tee "$RESULTS/transfer_table.txt" || status=1

# The geometry kernel's own throughput benchmark in this folder (bench_intersect.cpp, owned by
# lib/geom): run with its defaults, output kept beside ours.
if [ "${BENCH_INTERSECT:-1}" != 0 ] && [ -x "$BUILD/bench/bench_intersect" ]; then
  echo "  bench_intersect (lib/geom tet-hex kernel) -> $RESULTS/bench_intersect.txt"
  if "$BUILD/bench/bench_intersect" >"$RESULTS/bench_intersect.txt" 2>&1; then
    grep -E "^==|intersect:" "$RESULTS/bench_intersect.txt" | sed 's/^/  /'
  else
    echo "  bench_intersect FAILED (see $RESULTS/bench_intersect.txt)" >&2; status=1
  fi
fi
exit $status

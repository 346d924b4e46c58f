#!/usr/bin/env bash
# bench/transfer: assembly of the volume transfer operator (bench_transfer, fracfsi) against
# deal.II's NonMatching::create_coupling_mass_matrix (dealii/dealii_coupling.cc) on the same mesh
# pairs (bench_geometry.hpp). Called by scripts/bench.sh as  bench/transfer/run.sh BUILD RESULTS.
#
# Writes RESULTS/transfer.csv (one row per program x mesh pair x variant, medians over the
# repetitions) and RESULTS/transfer_summary.csv, and prints the table (report.py). Environment:
#   BENCH_TRANSFER_2D   immersed boxes per direction, 2D (dst = 2 n^2 triangles)  "23 71 224 708"
#   BENCH_TRANSFER_3D   same, 3D (dst = 6 n^3 tetrahedra)                          "6 12 26 55"
#   BENCH_TRANSFER_SWEEP_2D / _3D   size of the deal.II quadrature sweep ("equal effort")  224 / 26
#   BENCH_REPS          repetitions of the larger cases (>= 3; cases below 2e4 cells use 2x+1)
#   BENCH_QUICK=1       small sizes only (smoke test, ~1 min)
#   BENCH_DEALII=0      skip the deal.II peer
set -euo pipefail
BUILD=$(cd "${1:?usage: run.sh BUILD_DIR RESULTS_DIR}" && pwd)
RESULTS=${2:?usage: run.sh BUILD_DIR RESULTS_DIR}
HERE=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$RESULTS"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_NUM_THREADS=1 DEAL_II_NUM_THREADS=1

if [ "${BENCH_QUICK:-0}" = 1 ]; then
  N2D=${BENCH_TRANSFER_2D:-"23 71"}; N3D=${BENCH_TRANSFER_3D:-"6 12"}
  SW2D=${BENCH_TRANSFER_SWEEP_2D:-71}; SW3D=${BENCH_TRANSFER_SWEEP_3D:-12}
else
  N2D=${BENCH_TRANSFER_2D:-"23 71 224 708"}; N3D=${BENCH_TRANSFER_3D:-"6 12 26 55"}
  SW2D=${BENCH_TRANSFER_SWEEP_2D:-224}; SW3D=${BENCH_TRANSFER_SWEEP_3D:-26}
fi
REPS=${BENCH_REPS:-3}
[ "$REPS" -ge 3 ] || REPS=3

FRACFSI="$BUILD/bench/bench_transfer"
[ -x "$FRACFSI" ] || { echo "transfer: $FRACFSI not built (cmake --build $BUILD --target bench_transfer)" >&2; exit 1; }

# --- the deal.II peer: a separate CMake project, built with the system compiler -----------------
DEALII=""
if [ "${BENCH_DEALII:-1}" != 0 ]; then
  DBUILD="$BUILD/bench/dealii"
  if cmake -S "$HERE/dealii" -B "$DBUILD" -DCMAKE_BUILD_TYPE=Release >"$RESULTS/dealii-build.log" 2>&1 &&
     cmake --build "$DBUILD" >>"$RESULTS/dealii-build.log" 2>&1; then
    DEALII="$DBUILD/dealii_coupling"
  else
    echo "transfer: deal.II peer not built (is libdeal.ii-dev >= 9.4 installed? see $RESULTS/dealii-build.log); fracfsi only" >&2
  fi
fi

CSV="$RESULTS/transfer.csv"
"$FRACFSI" --header --dim 2 --n 2 --reps 1 | head -1 >"$CSV"
reps_for() {  # more repetitions for the small (noisy) cases
  local cells=$1
  if [ "$cells" -lt 20000 ]; then echo $((2 * REPS + 1)); else echo "$REPS"; fi
}
run() {  # run PROGRAM ARGS...: append its CSV row, keep its summary line
  local out
  if out=$("$@" 2>>"$RESULTS/transfer.log"); then
    echo "$out" >>"$CSV"
    tail -1 "$RESULTS/transfer.log" | sed 's/^/  /'
  else
    echo "  FAILED: $*" | tee -a "$RESULTS/transfer.log" >&2
    return 1
  fi
}
: >"$RESULTS/transfer.log"
status=0
t0=$(date +%s)
for dim in 2 3; do
  if [ $dim = 2 ]; then sizes=$N2D; sweep=$SW2D; else sizes=$N3D; sweep=$SW3D; fi
  for n in $sizes; do
    if [ $dim = 2 ]; then cells=$((2 * n * n)); else cells=$((6 * n * n * n)); fi
    r=$(reps_for $cells)
    run "$FRACFSI" --dim $dim --n $n --reps $r --geometry cross --multiplier l2 || status=1
    [ -z "$DEALII" ] || run "$DEALII" --dim $dim --n $n --reps $r --geometry cross --q 2 || status=1
  done
  # deal.II at other quadrature degrees ("equal effort"), fracfsi's dual multiplier, and the
  # fully immersed geometry (deal.II's documented use case), at one mid size.
  cells=$([ $dim = 2 ] && echo $((2 * sweep * sweep)) || echo $((6 * sweep * sweep * sweep)))
  r=$(reps_for $cells)
  case " $sizes " in *" $sweep "*) ;; *) run "$FRACFSI" --dim $dim --n $sweep --reps $r --geometry cross --multiplier l2 || status=1;; esac
  run "$FRACFSI" --dim $dim --n $sweep --reps $r --geometry cross --multiplier dual || status=1
  run "$FRACFSI" --dim $dim --n $sweep --reps $r --geometry inside --multiplier l2 || status=1
  if [ -n "$DEALII" ]; then
    for q in 1 3 4; do run "$DEALII" --dim $dim --n $sweep --reps $r --geometry cross --q $q || status=1; done
    case " $sizes " in *" $sweep "*) ;; *) run "$DEALII" --dim $dim --n $sweep --reps $r --geometry cross --q 2 || status=1;; esac
    run "$DEALII" --dim $dim --n $sweep --reps $r --geometry inside --q 2 || status=1
  fi
done
echo "  transfer runs: $(( $(date +%s) - t0 )) s wall"
python3 "$HERE/report.py" "$CSV" "$RESULTS/transfer_summary.csv" --sweep2d "$SW2D" --sweep3d "$SW3D" || status=1
exit $status

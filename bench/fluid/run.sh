#!/usr/bin/env bash
# bench/fluid (issue 4): fracfsi's solve-fluid against FEniCSx (Debian python3-dolfinx 0.5,
# Taylor-Hood P2-P1) on the body-fitted channels of the 2D benchmark (surf2solid --scene
# benchmark2d --fluid-mesh: the paper's intersecting channels, same triangle mesh for both, at
# h_fluid = a/4, a/8, a/16 and a/24 = 12.5 um, the paper's h_f), and fracfsi alone on a 3D duct of
# ~1e4, 1e5 and 5e5 nodes.
# Called by scripts/bench.sh as  bash run.sh BUILD RESULTS ; the driver is compare.py, the peer
# fenicsx_channels.py. Writes RESULTS/fluid.csv, RESULTS/fluid_table.md, RESULTS/fluid.log.
# Environment:
#   BENCH_QUICK=1          a/4 and the 1e4 duct only, 1 run each (smoke test, ~1 min)
#   BENCH_FLUID_2D         channel mesh sizes as divisors k of the aperture, h_fluid = a/k ("4 8 16 24")
#   BENCH_REPS             runs per case (>= 3; medians), default 3 (the 5e5 duct: 1 run)
#   BENCH_FLUID_PARTS      "2d 3d boxes" (default), or some of them: run those parts only; "boxes" is
#                          boxes.py (issue 17: 3D hex boxes at 1e4 and 1e5 nodes, Stokes and Navier-Stokes,
#                          fracfsi's linear-solver kinds against FEniCSx Q1-Q1 with MUMPS and iterative;
#                          BENCH_BOXES, BENCH_BOXES_KINDS, BENCH_FLUID_MEM_GB: see its docstring)
#   BENCH_FLUID_3D         duct sizes n (4n x n x n hexahedra) instead of "13 29 49"
#   BENCH_FLUID_BIG=0      skip the 5e5-node duct
#   BENCH_FLUID_TIMEOUT    seconds before a 3D run is killed and reported as unfinished (900)
# Needs /usr/bin/python3 with Debian's python3-dolfinx, h5py, scipy (make bench-deps): the first
# python3 on PATH may be another interpreter that cannot see Debian's dist-packages.
set -euo pipefail
BUILD=$(cd "${1:?usage: run.sh BUILD_DIR RESULTS_DIR}" && pwd)
RESULTS=${2:-$BUILD/bench/results}
mkdir -p "$RESULTS"
for t in surf2solid solve-fluid box-mesh; do
  [ -x "$BUILD/bin/$t" ] || { echo "fluid: $BUILD/bin/$t not built" >&2; exit 1; }
done
/usr/bin/python3 -c "import dolfinx, h5py, scipy" 2>/dev/null ||
  { echo "fluid: /usr/bin/python3 cannot import dolfinx/h5py/scipy (make bench-deps)" >&2; exit 1; }
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
PARTS=" ${BENCH_FLUID_PARTS:-2d 3d boxes} "
if [[ $PARTS == *" 2d "* || $PARTS == *" 3d "* ]]; then
  /usr/bin/python3 "$(dirname "$0")/compare.py" "$BUILD" "$RESULTS"
fi
if [[ $PARTS == *" boxes "* ]]; then
  /usr/bin/python3 "$(dirname "$0")/boxes.py" "$BUILD" "$RESULTS"
fi

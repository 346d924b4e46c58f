#!/usr/bin/env bash
# bench/scale: serial vs `mpirun -n 2` wall times of the PETSc fluid and contact solves and of the
# transfer assembly on the same 3D problems (median of 3, ratio); writes RESULTS/scale.csv. docs/scale.md.
#   bash bench/scale/run.sh BUILD RESULTS     (BENCH_QUICK=1: smaller meshes)
set -euo pipefail
exec /usr/bin/python3 "$(dirname "$0")/scale.py" "$@"

#!/usr/bin/env bash
# DFG 2D-2 (Schaefer & Turek 1996, Re 100, periodic) with solve-fluid --coupling cut and BDF2
# (issue 18, acceptance 4; docs/fluid.md "DFG").
#   bash bench/fluid/dfg2d2.sh BIN_DIR WORK_DIR
# Mesh: box of h = D/10, refined once (hanging nodes) to D/20 in the window [0.1,0.8] x [0.08,0.33]
# around the cylinder and the near wake (14 627 nodes). dt = 0.01 s (about 33 steps per period),
# Newton to a reduction of 1e-3 per step (from the extrapolated state: 1-2 iterations). Start:
# 0.5 s with the cylinder spinning (omega R = 0.5 m/s) to break the symmetry, then the resting
# cylinder in restart pieces of CHUNK steps (--initial; an interrupted run resumes at the first
# missing piece). Result: scripts/dfg_coefficients.py over the last 3 periods -> WORK/dfg2d2.json.
# Environment: DFG_CHUNKS (8) pieces of DFG_CHUNK (50) steps; DFG_MEM_KIB (ulimit -v, 4000000).
set -euo pipefail
BIN=$(realpath "$1"); WORK=$2
SRC=$(cd "$(dirname "$0")/../.." && pwd)
mkdir -p "$WORK"; cd "$WORK"
ulimit -v "${DFG_MEM_KIB:-4000000}"
CHUNKS=${DFG_CHUNKS:-8}; CHUNK=${DFG_CHUNK:-50}
PY=/usr/bin/python3
FLOW=(--coupling cut --density 1 --viscosity 1e-3 --parabolic-inflow left=1.5 --no-slip top,bottom
      --flow navier-stokes --time-step 0.01 --tolerance 1e-3 --linear-solver umfpack)
timed() { local tag=$1; shift; /usr/bin/time -f "$tag: %U s user CPU, %e s wall, %M KiB peak" nice -n 5 "$@"; }

[ -f mesh.h5 ] || {
  "$BIN/box-mesh" --size 2.2,0.41 --cells 220,41 -o box10.h5
  $PY "$SRC/scripts/dfg2d2_inputs.py" frame box10.h5 frame.h5 --window 0.1,0.8,0.08,0.33
  "$BIN/refine-by-indicator" box10.h5 frame.h5 --levels 1 --refine-threshold 0.5 -o mesh.h5
}
[ -f cylinder.h5 ] || {
  "$BIN/mesh-convert" "$SRC/data/meshes/dfg_cylinder.msh" -o cylinder.h5
  $PY "$SRC/scripts/dfg2d2_inputs.py" rotation cylinder.h5 --omega 10
}
[ -f spin.h5 ] || timed spin "$BIN/solve-fluid" mesh.h5 --solid cylinder.h5 --solid-velocity rotation "${FLOW[@]}" \
  --steps 50 -o spin.h5
prev=spin.h5; pieces=()
for k in $(seq 1 "$CHUNKS"); do
  [ -f "p$k.h5" ] || timed "p$k" "$BIN/solve-fluid" mesh.h5 --solid cylinder.h5 "${FLOW[@]}" --steps "$CHUNK" \
    --initial "$prev" -o "p$k.h5"
  prev=p$k.h5; pieces+=("p$k.h5")
done
$PY "$SRC/scripts/dfg_coefficients.py" "${pieces[@]}" --periods 3 --json dfg2d2.json

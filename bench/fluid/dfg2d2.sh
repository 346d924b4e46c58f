#!/usr/bin/env bash
# DFG 2D-2 (Schaefer & Turek 1996, Re 100, periodic) with solve-fluid --coupling cut and BDF2
# (issue 18, acceptance 4; docs/fluid.md "DFG").
#   bash bench/fluid/dfg2d2.sh BIN_DIR WORK_DIR
# Mesh: box of h = D/10, refined once (hanging nodes) to D/20 in the window [0.1,0.8] x [0.08,0.33]
# around the cylinder and the near wake (14 627 nodes). Newton to a reduction of 1e-3 per step (from
# the extrapolated velocity: 2 iterations per step at dt = 0.01, 1 at dt = 0.005). Schedule:
#   spin   0.5 s, dt = 0.01, the cylinder spinning (omega R = 0.5 m/s) to break the symmetry;
#   p1..   DFG_COARSE (4) pieces of 50 steps, dt = 0.01, the resting cylinder (to t = 2.5 s);
#   q1..   DFG_FINE (8) pieces of 50 steps, dt = 0.005 (to t = 4.5 s), from the last p piece
#          without its dt = 0.01 history (BDF1 first step).
# Each piece restarts from the previous one (--initial); an interrupted run resumes at the first
# missing piece. Result: scripts/dfg_coefficients.py over the last 3 periods -> WORK/dfg2d2.json
# (and WORK/dfg2d2_dt01.json when DFG_COARSE_ONLY=1: the dt = 0.01 pieces alone, p1..pN).
# Environment: DFG_COARSE, DFG_FINE, DFG_MEM_KIB (ulimit -v, 4000000).
set -euo pipefail
BIN=$(realpath "$1"); WORK=$2
SRC=$(cd "$(dirname "$0")/../.." && pwd)
mkdir -p "$WORK"; cd "$WORK"
ulimit -v "${DFG_MEM_KIB:-4000000}"
COARSE=${DFG_COARSE:-4}; FINE=${DFG_FINE:-8}
PY=/usr/bin/python3
FLOW=(--coupling cut --density 1 --viscosity 1e-3 --parabolic-inflow left=1.5 --no-slip top,bottom
      --flow navier-stokes --tolerance 1e-3 --linear-solver umfpack)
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
  --time-step 0.01 --steps 50 -o spin.h5
# pieces TAG N DT FROM: N pieces TAG1..TAGN of 50 steps of DT, the first from FROM; sets PIECES, LAST.
pieces() {
  local tag=$1 n=$2 dt=$3 prev=$4 k
  PIECES=()
  for k in $(seq 1 "$n"); do
    [ -f "$tag$k.h5" ] || timed "$tag$k" "$BIN/solve-fluid" mesh.h5 --solid cylinder.h5 "${FLOW[@]}" \
      --time-step "$dt" --steps 50 --initial "$prev" -o "$tag$k.h5"
    prev=$tag$k.h5; PIECES+=("$prev")
  done
  LAST=$prev
}
pieces p "$COARSE" 0.01 spin.h5
if [ "${DFG_COARSE_ONLY:-0}" = 1 ]; then
  $PY "$SRC/scripts/dfg_coefficients.py" "${PIECES[@]}" --periods 3 --json dfg2d2_dt01.json
  exit 0
fi
[ -f switch.h5 ] || $PY "$SRC/scripts/dfg2d2_inputs.py" drop-history "$LAST" switch.h5
pieces q "$FINE" 0.005 switch.h5
$PY "$SRC/scripts/dfg_coefficients.py" "${PIECES[@]}" --periods 3 --json dfg2d2.json

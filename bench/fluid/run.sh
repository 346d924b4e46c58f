#!/usr/bin/env bash
# bench/fluid: solve-fluid against FEniCSx (Taylor-Hood) on the 2D channel, and solve-fluid alone on
# 3D channels of 1e4, 1e5 (and 5e5 with BENCH_FLUID_BIG=1) nodes.  bash run.sh BUILD RESULTS
# The body-fitted 2D benchmark channels of the paper need tools/synth-fracture, which has not
# landed yet: the 2D case is a straight channel (10 mm x 1 mm, water, 1 Pa drop).
set -euo pipefail
BUILD=${1:-build}
RESULTS=${2:-$BUILD/bench/results}
mkdir -p "$RESULTS"
exec /usr/bin/python3 "$(dirname "$0")/compare.py" "$BUILD" "$RESULTS"

#!/usr/bin/env bash
# `make demo`: the main job on bundled data. Until the 2D benchmark pipeline lands it meshes the
# benchmark's fluid box, imports a bundled gmsh mesh, writes both and describes them.
set -euo pipefail
BUILD=${1:-build}
BIN=$BUILD/bin
OUT=$BUILD/demo
mkdir -p "$OUT"

# 1. The fluid box of the paper's 2D benchmark: 10 mm x 5 mm, quadrilaterals.
"$BIN/box-mesh" --size 0.01,0.005 --cells 80,40 -o "$OUT/fluid.h5"

# 2. A gmsh mesh with physical groups (data/meshes), imported into the HDF5 layout.
"$BIN/mesh-convert" data/meshes/channel2d_tri_v41.msh -o "$OUT/channel.h5"

# 3. A rigid plate (triangles) immersed in the fluid and the transfer operator T_fsi between them,
#    with the projected indicator T.1 (eq_indicator).
"$BIN/box-mesh" --size 0.006,0.001 --origin 0.002,0.002 --cells 24,4 --simplex -o "$OUT/plate.h5"
"$BIN/assemble-transfer" "$OUT/plate.h5" "$OUT/fluid.h5" --field ones -o "$OUT/transfer.h5"

# 4. Describe what was written.
"$BIN/fracfsi-info" "$OUT/fluid.h5" "$OUT/channel.h5" "$OUT/transfer.h5"

echo "demo: files in $OUT: $(cd "$OUT" && ls *.h5 *.xdmf | tr '\n' ' ')"
echo "demo: open $OUT/fluid.xdmf in ParaView, or see docs/hdf5-layout.md for Python"

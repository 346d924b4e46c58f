#!/usr/bin/env bash
# Build the scenes of von Planta et al. with synth-fracture and surf2solid (docs/geometry.md):
#   make_scenes.sh BIN_DIR OUT_DIR [paper|ci]
# paper (default): benchmark2d, benchmark3d and rough3 at the documented default sizes;
# ci: the same scenes at the sizes the tests use (each meshes in seconds).
# The rough fractures share one upper surface (same --seed) and differ in their lower surfaces
# (--lower-seed), so that the branches are matched to the main fracture at long wavelengths.
set -euo pipefail
BIN=${1:?usage: make_scenes.sh BIN_DIR OUT_DIR [paper|ci]}
OUT=${2:?usage: make_scenes.sh BIN_DIR OUT_DIR [paper|ci]}
MODE=${3:-paper}
mkdir -p "$OUT"

if [ "$MODE" = paper ]; then
  # SynFrac input of the paper: 100 mm x 100 mm, D = 2.5, isotropic, transition and mismatch 10 mm.
  rough=(--size 0.1,0.1 --grid 256,256 --fractal-dimension 2.5 --anisotropy 1 --roughness-std 1e-3
         --transition-length 0.01 --mismatch-length 0.01 --mean-aperture 1e-3 --seed 2019)
  scene=()
  bench3=()
else
  rough=(--size 0.024,0.011 --grid 49,23 --roughness-std 2e-4 --mismatch-length 2e-3
         --transition-length 1e-3 --mean-aperture 5e-4 --seed 11)
  scene=(--size 0.024,0.011,0.011 --h-fracture 5e-4 --h-far 2e-3)
  bench3=(--h-fracture 4e-4 --h-far 1e-3 --h-fluid 2e-4)
fi

"$BIN/synth-fracture" "${rough[@]}" --lower-seed 1 -o "$OUT/fracture_main.h5"
"$BIN/synth-fracture" "${rough[@]}" --lower-seed 2 -o "$OUT/fracture_upper_branch.h5"
"$BIN/synth-fracture" "${rough[@]}" --lower-seed 3 -o "$OUT/fracture_lower_branch.h5"
"$BIN/surf2solid" --scene rough3 "${scene[@]}" "$OUT/fracture_main.h5" "$OUT/fracture_upper_branch.h5" \
  "$OUT/fracture_lower_branch.h5" -o "$OUT/rough3_solid.h5"
"$BIN/surf2solid" --scene benchmark2d -o "$OUT/benchmark2d_solid.h5" --fluid-mesh "$OUT/benchmark2d_channels.h5"
"$BIN/surf2solid" --scene benchmark3d "${bench3[@]}" -o "$OUT/benchmark3d_solid.h5" \
  --fluid-mesh "$OUT/benchmark3d_channels.h5"

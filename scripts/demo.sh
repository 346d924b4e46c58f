#!/usr/bin/env bash
# `make demo`: the paper's 2D benchmark at its CI size, end to end (pipelines/benchmark2d.mk):
# solid and body-fitted channel meshes (surf2solid), the fluid box refined at the channels
# (box-mesh, refine-by-indicator), T_fsi (assemble-transfer), the fictitious-domain and the
# body-fitted Navier-Stokes runs (solve-fluid), their comparison (summary.json) and figures.
set -euo pipefail
BUILD=${1:-build}
OUT=${2:-$BUILD/demo/benchmark2d}
JOBS=${JOBS:-2}
here=$(cd "$(dirname "$0")/.." && pwd)
cd "$here"

make -f pipelines/benchmark2d.mk -j"$JOBS" SIZE=ci OUT="$OUT" BIN="$BUILD/bin"

/usr/bin/python3 - "$OUT/summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
f, u = s["flow_rate"], s["flow_rate"]["units"]
print(f"demo: 2D benchmark, FD {s['nodes']['fd_fluid']} nodes ({s['nodes']['fd_cells_across_aperture']:.0f} cells "
      f"across the 0.3 mm channels), body-fitted {s['nodes']['bf_fluid']} nodes")
for k in ("outlet", "main", "upper", "lower"):
    print(f"demo:   Q[{k}] FD {f[k]['fd']:.4g} BF {f[k]['bf']:.4g} {u} ({100 * f[k]['rel_diff']:+.2f} %)")
print(f"demo:   velocity L2 difference in the channels {100 * s['velocity_l2']['rel_diff_projected']:.2f} %; "
      f"times FD {s['times']['fd_total']:.1f} s, BF {s['times']['bf_total']:.1f} s")
PY
# What the files hold (docs/hdf5-layout.md): the refined fluid mesh with its FD solution, and T_fsi.
# (sed reads its whole input: `head` closing the pipe early is SIGPIPE, exit 141 under pipefail)
"$BUILD/bin/fracfsi-info" "$OUT/fd.h5" "$OUT/transfer.h5" | sed -n '/^    /!p' | sed -n '1,70p'
echo "demo: summary   $OUT/summary.json"
echo "demo: figures   $OUT/velocity_fd_vs_bf.png $OUT/profiles.png"
echo "demo: ParaView  $OUT/fd.xdmf (FD velocity, pressure), $OUT/bf.xdmf (body-fitted), $OUT/solid.xdmf"
echo "demo: rerun     make -f pipelines/benchmark2d.mk OUT=$OUT BIN=$BUILD/bin (SIZE=study: docs/pipelines.md)"

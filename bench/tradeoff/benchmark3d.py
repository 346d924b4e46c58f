"""The 3D benchmark of `make tradeoff` (pipelines/benchmark3d.mk, CI size: the paper's section over a
0.4 mm slice of the width, no-slip front and back). Reference: the Richardson extrapolation of the
body-fitted flow rates (runs at a/8 and a/4, p = 2; the 3D P1 channel mesh converges slowly).

Model reynolds (quick too): MODEL=reynolds, the channel network of solve-reynolds --scene benchmark3d,
and the same with the rectangular duct's side-wall factor applied (the Reynolds equation has no side
walls; docs/reynolds.md). Navier-Stokes (full sweep only; the FD solve takes minutes): the pipeline's
base, volume coupling at LEVELS 2, and the cut cells (COUPLING cut) on the same fluid mesh, sharing
the Reynolds row's body-fitted runs. Error: the largest
relative flow-rate difference over the outlet, the main channel and both branches (the FD rate of
each section taken over the channel only)."""
import os

from benchmark2d import fd_summary, reynolds_row
from sweep_util import fd_model, label, row, tag

BASE = {"LEVELS": "2", "COUPLING": "multiplier"}
SHARED = ["solid.h5", "channels.h5", "bf.h5", "solid_for_coarse_channels.h5", "channels_coarse.h5", "bf_coarse.h5"]


def sweep(quick=False):
    return [] if quick else [{}, {"COUPLING": "cut"}]


def run(bin_dir, out, cfg):
    src, d = os.path.join(out, "reynolds"), os.path.join(out, tag({k: v for k, v in cfg.items() if BASE.get(k) != v}))
    os.makedirs(d, exist_ok=True)
    for n in SHARED:  # the body-fitted runs of the Reynolds row (hard links keep make's timestamps)
        if os.path.exists(os.path.join(src, n)) and not os.path.exists(os.path.join(d, n)):
            os.link(os.path.join(src, n), os.path.join(d, n))
    made = fd_summary(bin_dir, d, "benchmark3d", cfg)
    if made is None:
        return None
    s, mib = made
    t, fr = s["times"], s["flow_rate"]
    error = max(abs(fr[k].get("rel_diff_in_channel_vs_extrapolated", fr[k]["rel_diff_vs_extrapolated"]))
                for k in ("outlet", "main", "upper", "lower"))
    knobs = dict(cfg)
    knobs["cells_across"] = "%.1f" % s["nodes"]["fd_cells_across_aperture"]
    return row("benchmark3d", label(cfg, BASE), knobs, error,
               "max |Q/Q_BF_ext - 1| over outlet, main, branches (FD in the channel)",
               t["fluid"] + t.get("transfer", 0.0) + t["fd"], mib, s["nodes"]["fd_fluid"], model=fd_model(cfg["COUPLING"]))


def rows(bin_dir, out, quick=False):
    rey = reynolds_row(bin_dir, out, mk="benchmark3d", scene="benchmark3d", vs="ext")  # first: its BF runs are shared
    return [r for r in (run(bin_dir, out, {**BASE, **c}) for c in sweep(quick)) if r] + rey

"""The 2D benchmark of `make tradeoff` (pipelines/benchmark2d.mk, CI geometry): one factor at a time
around a base setting, and the mesh level for each coupling variant, the cut cells (COUPLING=cut)
included. Error: the largest relative flow-rate difference over the outlet, the main channel and both
branches (the outlet alone hides errors of opposite sign in the branches) against the body-fitted run
of the same pipeline, each section's FD rate taken over the channel only (compare_benchmark's
fd_in_channel: under COUPLING=cut the infinite plane also integrates the Q1 extension into the rock);
secondary: the relative L2 velocity difference. Cost: the FD chain (refinement, transfer, solve; no
transfer under COUPLING=cut)."""
import json
import os

import h5py

from sweep_util import label, row, tag, tool

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BASE = {"LEVELS": "3", "COUPLING": "multiplier", "PENALTY": "1e-4", "INDICATOR_THRESHOLD": "0.1",
        "SOLID_STABILIZATION": "reaction", "LINEAR_SOLVER": "auto", "FLUID_EXTRA": ""}


def sweep(quick=False):
    if quick:
        return [{"LEVELS": "2"}, {"LEVELS": "2", "COUPLING": "cut"}]
    return ([{"LEVELS": str(l)} for l in (1, 2, 3, 4)]
            + [{"LEVELS": str(l), "COUPLING": "cut"} for l in (1, 2, 3, 4)]
            + [{"LEVELS": str(l), "COUPLING": "penalty", "PENALTY": e} for l in (2, 3) for e in ("1e-2", "1e-4", "1e-8")]
            + [{"INDICATOR_THRESHOLD": t} for t in ("0.3", "0.5")]
            + [{"FLUID_EXTRA": "--quadrature-order 2"}, {"FLUID_EXTRA": "--flow navier-stokes"},
               {"FLUID_EXTRA": "--flow navier-stokes --tolerance 1e-3"},
               {"FLUID_EXTRA": "--flow navier-stokes --tolerance 1e-6"},
               {"LINEAR_SOLVER": "gmres-bilu0", "FLUID_EXTRA": "--linear-tolerance 1e-4"},
               {"LINEAR_SOLVER": "gmres-bilu0", "FLUID_EXTRA": "--linear-tolerance 1e-8"},
               {"SOLID_STABILIZATION": "fluid", "COUPLING": "penalty", "PENALTY": "1e-8"}])


def run(bin_dir, out, cfg):
    d = os.path.join(out, tag({k: v for k, v in cfg.items() if BASE.get(k) != v}))
    if not os.path.exists(os.path.join(d, "summary.json")) and not tool(
            ["make", "-s", "-f", os.path.join(ROOT, "pipelines/benchmark2d.mk"), "SIZE=ci", "OUT=" + d, "BIN=" + bin_dir]
            + ["%s=%s" % kv for kv in cfg.items()] + [os.path.join(d, "summary.json")], cwd=ROOT):
        return None
    s = json.load(open(os.path.join(d, "summary.json")))
    with h5py.File(os.path.join(d, "fd.h5"), "r") as f:
        mib = float(f.attrs["peak_rss_bytes"]) / 2**20
    t = s["times"]
    fr = s["flow_rate"]
    error = max(abs(v.get("rel_diff_in_channel", v["rel_diff"])) for v in fr.values() if isinstance(v, dict))
    knobs = dict(cfg)
    knobs["cells_across"] = "%.1f" % s["nodes"]["fd_cells_across_aperture"]
    knobs["q_outlet_error"] = "%.3g" % abs(s["flow_rate"]["outlet"]["rel_diff"])
    return row("benchmark2d", label(cfg, BASE).replace("FLUID EXTRA ", ""), knobs, error,
               "max |Q_FD/Q_BF - 1| over outlet, main, branches (FD in the channel)",
               t["fluid"] + t.get("transfer", 0.0) + t["fd"], mib,
               s["nodes"]["fd_fluid"], secondary=s["velocity_l2"]["rel_diff_projected"])


def rows(bin_dir, out, quick=False):
    return [r for r in (run(bin_dir, out, {**BASE, **c}) for c in sweep(quick)) if r]

"""The 2D benchmark of `make tradeoff` (pipelines/benchmark2d.mk, CI geometry): one factor at a time
around a base setting, and the mesh level for each coupling variant, the cut cells (COUPLING=cut)
included. Error: the largest relative flow-rate difference over the outlet, the main channel and both
branches (the outlet alone hides errors of opposite sign in the branches) against the body-fitted run
of the same pipeline, each section's FD rate taken over the channel only (compare_benchmark's
fd_in_channel: under COUPLING=cut the infinite plane also integrates the Q1 extension into the rock);
secondary: the relative L2 velocity difference. Cost: the FD chain (refinement, transfer, solve; no
transfer under COUPLING=cut).

Model reynolds (one row, quick too): MODEL=reynolds of the pipeline, solve-reynolds --scene benchmark2d
(the 1D network of the three channels), against the same body-fitted run; cost: that solve."""
import json
import os

import h5py

from sweep_util import fd_model, label, row, tag, tool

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


def fd_summary(bin_dir, d, mk, cfg):
    """pipelines/<mk>.mk's summary.json in d for the setting cfg (made unless there) and the FD solve's
    peak MiB; None if a step failed."""
    if not os.path.exists(os.path.join(d, "summary.json")) and not tool(
            ["make", "-s", "-f", os.path.join(ROOT, "pipelines/%s.mk" % mk), "SIZE=ci", "OUT=" + d, "BIN=" + bin_dir]
            + ["%s=%s" % kv for kv in cfg.items()] + [os.path.join(d, "summary.json")], cwd=ROOT):
        return None
    with h5py.File(os.path.join(d, "fd.h5"), "r") as f:
        return json.load(open(os.path.join(d, "summary.json"))), float(f.attrs["peak_rss_bytes"]) / 2**20


def run(bin_dir, out, cfg):
    made = fd_summary(bin_dir, os.path.join(out, tag({k: v for k, v in cfg.items() if BASE.get(k) != v})),
                      "benchmark2d", cfg)
    if made is None:
        return None
    s, mib = made
    t = s["times"]
    fr = s["flow_rate"]
    error = max(abs(v.get("rel_diff_in_channel", v["rel_diff"])) for v in fr.values() if isinstance(v, dict))
    knobs = dict(cfg)
    knobs["cells_across"] = "%.1f" % s["nodes"]["fd_cells_across_aperture"]
    knobs["q_outlet_error"] = "%.3g" % abs(s["flow_rate"]["outlet"]["rel_diff"])
    return row("benchmark2d", label(cfg, BASE).replace("FLUID EXTRA ", ""), knobs, error,
               "max |Q_FD/Q_BF - 1| over outlet, main, branches (FD in the channel)",
               t["fluid"] + t.get("transfer", 0.0) + t["fd"], mib,
               s["nodes"]["fd_fluid"], secondary=s["velocity_l2"]["rel_diff_projected"], model=fd_model(cfg["COUPLING"]))


def reynolds_row(bin_dir, out, mk="benchmark2d", scene="benchmark2d", vs="bf"):
    """The Reynolds network of pipelines/<mk>.mk MODEL=reynolds against its body-fitted run: the largest
    |Q_R/Q_ref - 1| over outlet, main and branches, Q_ref the body-fitted rate (vs="bf") or its Richardson
    extrapolation (vs="ext", benchmark3d); the knobs carry the 3D side-wall factor's error too."""
    d = os.path.join(out, "reynolds")
    if not os.path.exists(os.path.join(d, "reynolds_vs_bf.json")) and not tool(
            ["make", "-s", "-f", os.path.join(ROOT, "pipelines/%s.mk" % mk), "SIZE=ci", "MODEL=reynolds", "OUT=" + d,
             "BIN=" + bin_dir, os.path.join(d, "reynolds_vs_bf.json")], cwd=ROOT):
        return []
    s = json.load(open(os.path.join(d, "reynolds_vs_bf.json")))
    with h5py.File(os.path.join(d, "reynolds.h5"), "r") as f:
        mib, wall = float(f.attrs["peak_rss_bytes"]) / 2**20, float(f.attrs["wall_time_s"])
        nodes = int(f["mesh/points"].shape[0])
    sec = {k: v for k, v in s["sections"].items() if k != "inlet"}
    key = "ratio" if vs == "ext" else "ratio_vs_bf"
    error = max(abs(v[key] - 1) for v in sec.values())
    knobs = {"MODEL": "reynolds", "ratios": "/".join("%s %.4f" % (k, v[key]) for k, v in sec.items())}
    ref = "BF_ext" if vs == "ext" else "BF"
    out_rows = [row(scene, "Reynolds network", knobs, error, "max |Q/Q_%s - 1| over outlet, main, branches" % ref,
                    wall, mib, nodes, model="reynolds")]
    if s.get("duct_factor"):  # benchmark3d: the rectangular duct's side walls applied afterwards
        e = max(abs(v["rel_diff_duct_vs_extrapolated"]) for v in sec.values())
        out_rows.append(row(scene, "Reynolds network x side-wall factor %.4f" % s["duct_factor"],
                            {**knobs, "duct_factor": "%.4f" % s["duct_factor"]}, e,
                            "max |Q/Q_%s - 1| over outlet, main, branches" % ref, wall, mib, nodes,
                            model="reynolds + duct factor"))
    return out_rows


def rows(bin_dir, out, quick=False):
    return [r for r in (run(bin_dir, out, {**BASE, **c}) for c in sweep(quick)) if r] + reynolds_row(bin_dir, out)

#!/usr/bin/python3
"""make tradeoff: the speed-accuracy trade of the fictitious-domain method on the 2D benchmark
(pipelines/benchmark2d.mk, CI geometry): one factor at a time around a base setting, and the mesh
level for each coupling variant. Error: the largest relative flow-rate difference over the outlet, the
main channel and both branches (the outlet alone hides errors of opposite sign in the branches),
and the relative L2 velocity difference against the body-fitted run of the same pipeline; cost: the FD
chain's wall time (refinement, transfer, solve) and the solve's peak memory.

    bench/tradeoff/run.py BUILD_DIR [OUT_DIR]   -> OUT/tradeoff.csv, OUT/pareto.png, OUT/recommended.md

Partial (issue 8 point 2): the FD Poiseuille channel and the rough scene are not swept yet."""
import csv
import json
import os
import subprocess
import sys
import time

import h5py

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BASE = {"LEVELS": "3", "COUPLING": "multiplier", "PENALTY": "1e-4", "INDICATOR_THRESHOLD": "0.1",
        "SOLID_STABILIZATION": "reaction", "FLUID_EXTRA": ""}
SWEEP = (
    [{"LEVELS": str(l)} for l in (1, 2, 3, 4)]
    + [{"LEVELS": str(l), "COUPLING": "penalty", "PENALTY": e} for l in (2, 3) for e in ("1e-2", "1e-4", "1e-8")]
    + [{"INDICATOR_THRESHOLD": t} for t in ("0.3", "0.5")]
    + [{"FLUID_EXTRA": "--quadrature-order 2"}, {"FLUID_EXTRA": "--flow navier-stokes"},
       {"SOLID_STABILIZATION": "fluid", "COUPLING": "penalty", "PENALTY": "1e-8"}]
)


def run(build, out, cfg):
    tag = "_".join("%s-%s" % (k.lower(), v.replace(" ", "").replace("--", "")) for k, v in cfg.items() if v) or "base"
    d = os.path.join(out, tag)
    if not os.path.exists(os.path.join(d, "summary.json")):
        args = ["make", "-s", "-f", os.path.join(ROOT, "pipelines/benchmark2d.mk"), "SIZE=ci", "OUT=" + d,
                "BIN=" + os.path.join(build, "bin")] + ["%s=%s" % kv for kv in cfg.items()]
        r = subprocess.run(args, cwd=ROOT, capture_output=True, text=True)
        if r.returncode != 0:
            print("tradeoff: %s failed: %s" % (tag, r.stderr.strip().splitlines()[-1:]), file=sys.stderr)
            return None
    s = json.load(open(os.path.join(d, "summary.json")))
    with h5py.File(os.path.join(d, "fd.h5"), "r") as f:
        rss = float(f.attrs["peak_rss_bytes"]) / 2**20
    t = s["times"]
    label = ", ".join("%s %s" % (k.lower().replace("_", " "), v) for k, v in cfg.items() if BASE.get(k) != v) or "base"
    return {"tag": tag, "label": label, **cfg, "fd_nodes": s["nodes"]["fd_fluid"],
            "cells_across": round(s["nodes"]["fd_cells_across_aperture"], 1),
            "q_outlet_error": abs(s["flow_rate"]["outlet"]["rel_diff"]),
            "q_error": s["max_abs_flow_rate_rel_diff"], "l2_error": s["velocity_l2"]["rel_diff_projected"],
            "fd_seconds": t["fluid"] + t["transfer"] + t["fd"], "fd_peak_mib": rss}


def pareto(rows):
    front, best = [], float("inf")
    for r in sorted(rows, key=lambda r: r["fd_seconds"]):
        if r["q_error"] < best:
            front.append(r)
            best = r["q_error"]
    return front


def main(argv):
    build = os.path.abspath(argv[0] if argv else os.path.join(ROOT, "build"))
    out = os.path.abspath(argv[1] if len(argv) > 1 else os.path.join(build, "bench", "tradeoff"))
    os.makedirs(out, exist_ok=True)
    t0 = time.time()
    rows = [r for r in (run(build, out, {**BASE, **c}) for c in SWEEP) if r]
    keys = list(rows[0].keys())
    with open(os.path.join(out, "tradeoff.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        w.writerows(rows)
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7, 5), constrained_layout=True)
    ax.loglog([r["fd_seconds"] for r in rows], [max(r["q_error"], 1e-5) for r in rows], "o", color="0.6")
    fr = pareto(rows)
    ax.loglog([r["fd_seconds"] for r in fr], [max(r["q_error"], 1e-5) for r in fr], "k-o")
    for r in fr:
        ax.annotate(r["label"], (r["fd_seconds"], max(r["q_error"], 1e-5)), fontsize=7, xytext=(4, 4),
                    textcoords="offset points")
    ax.set_xlabel("fictitious-domain chain wall time (s)")
    ax.set_ylabel("max |Q_FD / Q_BF - 1| over outlet, main channel and branches")
    ax.set_title("2D benchmark (CI geometry): speed against accuracy")
    ax.grid(alpha=0.3, which="both")
    fig.savefig(os.path.join(out, "pareto.png"), dpi=120)
    lines = ["| accuracy | fastest setting | max flow-rate error | velocity L2 | FD nodes | time (s) | peak MiB |",
             "|---|---|---|---|---|---|---|"]
    for goal in (0.01, 0.05, 0.20):
        ok = [r for r in rows if r["q_error"] <= goal]
        if not ok:
            lines.append("| %g %% | none reached | | | | | |" % (100 * goal))
            continue
        r = min(ok, key=lambda r: r["fd_seconds"])
        lines.append("| %g %% | %s | %.2f %% | %.2f %% | %d | %.2f | %.0f |" % (
            100 * goal, r["label"], 100 * r["q_error"], 100 * r["l2_error"], r["fd_nodes"], r["fd_seconds"], r["fd_peak_mib"]))
    open(os.path.join(out, "recommended.md"), "w").write("\n".join(lines) + "\n")
    print("\n".join(lines))
    for r in rows:
        print("%-45s Q err %7.3f %%  L2 %6.2f %%  %6d nodes  %6.2f s  %5.0f MiB" % (
            r["label"], 100 * r["q_error"], 100 * r["l2_error"], r["fd_nodes"], r["fd_seconds"], r["fd_peak_mib"]))
    print("tradeoff: %d runs in %.0f s; %s" % (len(rows), time.time() - t0, out))


if __name__ == "__main__":
    main(sys.argv[1:])

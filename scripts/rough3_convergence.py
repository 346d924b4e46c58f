#!/usr/bin/python3
"""The rough intersection scene's convergence study (pipelines/rough3.mk `convergence`).

    rough3_convergence.py OUT_DIR --size ci --steps N --box LX,LY,LZ --dp DP --viscosity MU \
        --grids "16,8,8:0 16,8,8:1 16,8,8:2" --couplings penalty -o OUT_DIR/convergence.json

Reads OUT_DIR/convergence/<coupling>_g<k>/step_NNN.h5 and fsi_reynolds_NNN.h5 (grid k of --grids,
FLUID_CELLS:LEVELS, coarsest first; one solid shared by all) and writes, per load step:
  per grid and coupling: the Navier-Stokes flow per plane and in total, its hydraulic aperture, the
  mean mechanical aperture and contact fraction of the contact solution, and Reynolds on the same
  deformed geometry (flow per plane and in total, hydraulic aperture, Q_NS / Q_Reynolds);
  per coupling, of the three finest grids: the observed order, the Richardson-extrapolated value and
  the GCI band of the total and per-plane flow and the hydraulic aperture (scripts/richardson.py,
  Celik et al. 2008);
and convergence.png: total flow rate against closure, one curve per model (each coupling's grids,
its Richardson value with the GCI band as error bars, Reynolds on the finest grid's states).
"""
import argparse
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from richardson import gci3  # noqa: E402
from rough3_report import PLANES, reynolds_record, step_record  # noqa: E402


def cell_size(box, grid):
    """The fluid's cell size at the fractures: the coarse box cell over 2^levels (largest axis)."""
    cells, levels = grid.split(":")
    return max(L / int(n) for L, n in zip(box, cells.split(","))) / 2 ** int(levels)


def hydraulic_aperture(q, mu, dp, box):
    """a_h^3 = 12 mu Q L / (dp W) with solve-reynolds' rough3 network figures (docs/reynolds.md): W = 2 LY
    (the two branch inlets), L = LX (inlet and outlet centroids at x = 0 and LX, both at z = LZ/2).
    For both models (solve-reynolds writes none with the three pressure boundaries used here)."""
    return (12 * mu * q * box[0] / (dp * 2 * box[1])) ** (1 / 3) if q > 0 else 0.0


def grid_record(state, rey, mu, dp, box):
    s = step_record(state)
    r = reynolds_record(state, rey)
    a_h_rey = hydraulic_aperture(r["flow_rate_m3_s"], mu, dp, box)
    q = s["flow_rate_m3_s"]
    return {"load_m": s["load"], "fluid_nodes": s["fluid_nodes"], "solid_nodes": s["solid_nodes"],
            "time_s": s["time_s"], "peak_rss_bytes": s["peak_rss_bytes"], "coupling_iterations": s["coupling_iterations"],
            "flow_rate_m3_s": q, "hydraulic_aperture_m": hydraulic_aperture(q, mu, dp, box),
            "mean_aperture_m": s["mean_aperture_m"], "contact_fraction": s["contact_fraction"],
            "planes": {k: {"flow_rate_m3_s": v["navier_stokes_flow_rate_m3_s"],
                           "mean_aperture_m": s["planes"].get(k, {}).get("mean_aperture_m"),
                           "contact_fraction": s["planes"].get(k, {}).get("contact_fraction")}
                       for k, v in r["planes"].items()},
            "reynolds": {"flow_rate_m3_s": r["flow_rate_m3_s"], "hydraulic_aperture_m": a_h_rey,
                         "contact_fraction": r["contact_fraction"], "connected": r["connected"],
                         "planes": {k: v["flow_rate_m3_s"] for k, v in r["planes"].items()},
                         "ns_over_reynolds": q / r["flow_rate_m3_s"] if r["connected"] else None}}


def study(h, grids, key, scale):
    """GCI of one quantity over the three finest grids; key picks it from a grid record. Flows below
    CLOSED x scale on all three grids are closed to round-off (~1e-14 of the open flow): no order."""
    f = [key(g) for g in grids[-3:]]
    if max(abs(x) for x in f) < CLOSED * scale:
        return dict(gci3(h[-3:], [1.0, 1.0, 1.0]), f=f, convergence="closed")
    return gci3(h[-3:], f)


CLOSED = 1e-5  # closed: flows below this of the study's largest (the volume coupling leaks ~1e-6 through closed rock)


def plot(doc, png):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    fig, ax = plt.subplots(figsize=(8, 5.2), constrained_layout=True)
    markers = "s^vdo"
    for c, per in doc["couplings"].items():
        steps = per["steps"]
        load = np.array([s["load_m"] for s in steps]) * 1e3
        for k, h in enumerate(per["h_m"]):
            q = np.array([s["grids"][k]["flow_rate_m3_s"] for s in steps], float)
            ax.plot(load, np.where(q > 0, q, np.nan), markers[k % 5] + ":", ms=5, alpha=0.6,
                    label="Navier-Stokes, %s coupling, h = %.3g mm" % (c, h * 1e3))
        ext = [s["richardson"]["flow_rate_m3_s"] for s in steps]
        ok = [i for i, e in enumerate(ext) if e["extrapolated"] is not None and e["extrapolated"] > 0]
        if ok:
            f = np.array([ext[i]["extrapolated"] for i in ok])
            lo = np.array([ext[i]["band"][0] for i in ok])
            hi = np.array([ext[i]["band"][1] for i in ok])
            # error bars: the GCI band f1 (1 +- GCI21), which holds the extrapolated value (clipped > 0: log axis)
            lo = np.clip(lo, f * 1e-3, None)
            ax.errorbar(load[ok], f, yerr=[f - lo, hi - f], fmt="k-o", capsize=4, lw=1.8,
                        label="Navier-Stokes, %s: Richardson value, GCI band (Fs 1.25)" % c)
        qr = np.array([s["grids"][-1]["reynolds"]["flow_rate_m3_s"] for s in steps], float)
        ax.plot(load, np.where(qr > 0, qr, np.nan), "r-D", ms=5, label="Reynolds (local cubic law), %s states" % c)
    ax.set_yscale("log")
    top = max(s["grids"][k]["flow_rate_m3_s"] for per in doc["couplings"].values() for s in per["steps"]
              for k in range(len(per["h_m"])))
    ax.set_ylim(top * CLOSED, top * 3)  # below: closed to round-off (Q ~ 1e-25 ... 1e-14 m^3/s), not shown
    ax.set_xlabel("closure per side (mm)")
    ax.set_ylabel("total flow rate (m$^3$/s)")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8, loc="upper right", title="below %.0e of the largest flow: closed, not shown" % CLOSED,
              title_fontsize=8)
    ax.set_title("rough3 (rough intersection), SIZE=%s, dp = %g Pa: flow rate against closure\n"
                 "models: Navier-Stokes (%s) on %d grids, Richardson extrapolation, Reynolds"
                 % (doc["size"], doc["dp_pa"], ", ".join(doc["couplings"]), len(doc["grids"])), fontsize=10)
    fig.savefig(png, dpi=110)
    plt.close(fig)


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out_dir")
    ap.add_argument("--size", required=True)
    ap.add_argument("--steps", type=int, required=True)
    ap.add_argument("--box", required=True)
    ap.add_argument("--dp", type=float, required=True)
    ap.add_argument("--viscosity", type=float, required=True)
    ap.add_argument("--grids", required=True, help="FLUID_CELLS:LEVELS per grid, coarsest first")
    ap.add_argument("--couplings", required=True)
    ap.add_argument("-o", "--output", required=True)
    a = ap.parse_args(argv)
    box = [float(x) for x in a.box.split(",")]
    grids = a.grids.split()
    if len(grids) < 3:
        print("rough3_convergence.py: error: --grids: need at least three grids, got %d" % len(grids), file=sys.stderr)
        return 2
    h = [cell_size(box, g) for g in grids]
    if any(b >= c for c, b in zip(h, h[1:])):
        print("rough3_convergence.py: error: --grids: not coarsest first (h %s)" % h, file=sys.stderr)
        return 2
    doc = {"scene": "rough3", "size": a.size, "dp_pa": a.dp, "viscosity_pa_s": a.viscosity, "box_m": box,
           "grids": grids, "procedure": "Celik et al. 2008, J. Fluids Eng. 130:078001 (GCI, Fs = 1.25, three finest grids)",
           "couplings": {}}
    for c in a.couplings.split():
        steps, records = [], []
        for n in range(a.steps + 1):
            recs = []
            for k in range(len(grids)):
                d = os.path.join(a.out_dir, "convergence", "%s_g%d" % (c, k))
                state, rey = os.path.join(d, "step_%03d.h5" % n), os.path.join(d, "fsi_reynolds_%03d.h5" % n)
                for p in (state, rey):
                    if not os.path.exists(p):
                        print("rough3_convergence.py: error: %s: missing" % p, file=sys.stderr)
                        return 2
                recs.append(grid_record(state, rey, a.viscosity, a.dp, box))
            records.append(recs)
        q_scale = max(g["flow_rate_m3_s"] for recs in records for g in recs)
        # a_h ~ Q^(1/3): closed where a_h < CLOSED^(1/3) of the largest, i.e. the scale a_max CLOSED^(-2/3)
        a_scale = max(g["hydraulic_aperture_m"] for recs in records for g in recs) * CLOSED ** (-2 / 3)
        for n, recs in enumerate(records):
            fine = recs[-1]
            rich = {"flow_rate_m3_s": study(h, recs, lambda g: g["flow_rate_m3_s"], q_scale),
                    "hydraulic_aperture_m": study(h, recs, lambda g: g["hydraulic_aperture_m"], a_scale),
                    "planes": {lab: study(h, recs, lambda g, lab=lab: g["planes"][lab]["flow_rate_m3_s"], q_scale)
                               for lab, _, _ in PLANES}}
            steps.append({"step": n, "load_m": fine["load_m"], "mean_aperture_m": fine["mean_aperture_m"],
                          "contact_fraction": fine["contact_fraction"],
                          "mean_aperture_cells": [fine["mean_aperture_m"] / x for x in h],
                          "grids": recs, "richardson": rich})
        doc["couplings"][c] = {"h_m": h, "steps": steps}
    png = os.path.join(os.path.dirname(a.output) or ".", "convergence.png")
    tmp_png = png[:-4] + ".tmp%d.png" % os.getpid()
    plot(doc, tmp_png)
    os.replace(tmp_png, png)
    doc["figure"] = os.path.basename(png)
    tmp = a.output + ".tmp%d" % os.getpid()
    with open(tmp, "w") as f:
        json.dump(doc, f, indent=1)
    os.replace(tmp, a.output)
    for c, per in doc["couplings"].items():
        for s in per["steps"]:
            r = s["richardson"]["flow_rate_m3_s"]
            print("rough3 convergence %s step %d (closure %.3g mm, mean aperture %.3g mm, contact %.3f): Q %s m^3/s, "
                  "p %s, Q_ext %s, GCI %s, Q_NS/Q_Reynolds %s" % (
                      c, s["step"], s["load_m"] * 1e3, s["mean_aperture_m"] * 1e3, s["contact_fraction"],
                      " ".join("%.4g" % g["flow_rate_m3_s"] for g in s["grids"]), fmt(r["observed_order"]),
                      fmt(r["extrapolated"]), fmt(r["gci21"]),
                      " ".join(fmt(g["reynolds"]["ns_over_reynolds"]) for g in s["grids"])))
    print("rough3_convergence.py: wrote %s and %s" % (a.output, png))
    return 0


def fmt(x):
    return "-" if x is None else "%.4g" % x


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

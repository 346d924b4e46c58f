#!/usr/bin/python3
"""Compare the Reynolds (local cubic law) channel network of a benchmark with its body-fitted run.

    compare_reynolds_benchmark.py --scene benchmark2d|benchmark3d --dir OUT -o reynolds_vs_bf.json

Reads OUT/reynolds.h5 (solve-reynolds --scene), OUT/bf.h5 and OUT/bf_coarse.h5 (the body-fitted
Navier-Stokes runs at h and 2h, pipelines/benchmark-common.mk) and OUT/solid.h5 (the scene layout).
Per section (outlet, inlet, main, upper, lower): the Reynolds flow rate, the body-fitted ones, their
Richardson extrapolation (p = 2, as compare_benchmark.py) and the ratio Reynolds / BF_ext; in 3D also
the rectangular duct's side-wall factor of the channel's width (docs/reynolds.md, "benchmark3d").
"""
import argparse
import json
import math
import os
import sys

import h5py

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from compare_benchmark import attrs, flow_rates, rel, wall_time  # noqa: E402


def duct_factor(width, aperture, terms=200):
    """Flow of a rectangular duct a x W over that of plates a apart of width W (no side walls):
    1 - (192 a / (pi^5 W)) sum_{n odd} tanh(n pi W / (2 a)) / n^5 (White, Viscous Fluid Flow, 3-48)."""
    s = sum(math.tanh(n * math.pi * width / (2 * aperture)) / n ** 5 for n in range(1, 2 * terms, 2))
    return 1 - 192 * aperture / (math.pi ** 5 * width) * s


def reynolds_rates(path, dim):
    """The Reynolds network's section rates: the channels' flows and the outlet/inlet boundaries
    (benchmark2d: per unit depth, the strip being 1 m deep)."""
    with h5py.File(path, "r") as f:
        ch = {k: float(f["results/channel_flow"][k][0]) for k in f["results/channel_flow"]}
        unknowns = int(f["results/unknowns"][0])
    q = flow_rates(path)
    return {"outlet": q["outlet"], "inlet": -q["inlet"], **ch}, unknowns


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[1])
    ap.add_argument("--scene", required=True)
    ap.add_argument("--dir", required=True)
    ap.add_argument("-o", "--output", required=True)
    a = ap.parse_args()
    d = a.dir
    dim = 3 if a.scene.endswith("3d") else 2
    with h5py.File(os.path.join(d, "solid.h5"), "r") as f:
        scene = {k: (v.decode() if isinstance(v, bytes) else (v.item() if hasattr(v, "item") else v))
                 for k, v in f["scene"].attrs.items()}
    aperture = float(scene["aperture"])
    rey_path, bf_path, coarse_path = (os.path.join(d, n + ".h5") for n in ("reynolds", "bf", "bf_coarse"))
    qr, unknowns = reynolds_rates(rey_path, dim)
    qb = flow_rates(bf_path)
    qb = {"outlet": qb["outlet"], "inlet": -qb["inlet"], "main": qb["main"], "upper": qb["upper"], "lower": qb["lower"]}
    qc = None
    if os.path.exists(coarse_path):
        c = flow_rates(coarse_path)
        qc = {"outlet": c["outlet"], "inlet": -c["inlet"], "main": c["main"], "upper": c["upper"], "lower": c["lower"]}
    factor = duct_factor(float(scene["width"]), aperture) if dim == 3 else None
    sections = {}
    for k in ("outlet", "inlet", "main", "upper", "lower"):
        v = {"reynolds": qr[k], "bf": qb[k], "ratio_vs_bf": qr[k] / qb[k]}
        if qc:
            ext = qb[k] + (qb[k] - qc[k]) / 3.0
            v.update({"bf_coarse": qc[k], "bf_extrapolated": ext, "ratio": qr[k] / ext})
        if factor is not None:
            v["reynolds_times_duct_factor"] = qr[k] * factor
            if qc:
                v["rel_diff_duct_vs_extrapolated"] = rel(qr[k] * factor, v["bf_extrapolated"])
        sections[k] = v
    ra = attrs(rey_path)
    summary = {
        "scene": a.scene, "dim": dim, "units": "m^3/s" if dim == 3 else "m^2/s",
        "aperture": aperture, "scene_layout": scene,
        "sections": sections,
        "reynolds_unknowns": unknowns,
        "duct_factor": factor,
        "times": {"reynolds": wall_time(rey_path), "bf": wall_time(bf_path),
                  "bf_coarse": wall_time(coarse_path) if qc else None, "units": "s"},
        "peak_rss_bytes": {"reynolds": float(ra.get("peak_rss_bytes", float("nan")))},
        "meaning": "ratio = Reynolds / BF extrapolated (Q_h + (Q_h - Q_2h)/3); at constant aperture the "
                   "difference is the entrance and junction loss of the Navier-Stokes flow" +
                   ("" if dim == 2 else " and, in 3D, the side walls (no-slip front and back, the duct "
                    "factor; the Reynolds network has no-flow, not no-slip, sides)"),
    }
    with open(a.output + ".tmp", "w") as f:
        json.dump(summary, f, indent=1)
    os.replace(a.output + ".tmp", a.output)
    parts = ", ".join(f"{k} {v['reynolds']:.5g} (x{v.get('ratio', v['ratio_vs_bf']):.4f})" for k, v in sections.items())
    print(f"compare_reynolds_benchmark: {a.scene}: Reynolds / BF{'_ext' if qc else ''}: {parts}"
          + (f"; duct factor {factor:.4f}" if factor is not None else "") + f"; wrote {a.output}")


if __name__ == "__main__":
    main()

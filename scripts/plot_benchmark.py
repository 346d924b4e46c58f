#!/usr/bin/python3
"""Figures of a benchmark pipeline run (pipelines/benchmark2d.mk, benchmark3d.mk):

    plot_benchmark.py --dir OUT

OUT/velocity_fd_vs_bf.png  velocity magnitude, fictitious domain (top) and body-fitted (bottom);
                           3D: the mid-width section y = W/2, both sampled on one grid
OUT/profiles.png           velocity across the cross-sections (main channel, both branches; 3D also
                           the paper's sampling line), FD against BF, from OUT/summary.json
"""
import argparse
import json
import os
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.tri as mtri  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from compare_benchmark import Mesh  # noqa: E402


def triangulation_2d(mesh):
    """Triangles of a 2D mesh (quads split along a diagonal) for tripcolor."""
    c = mesh.cells
    if c.shape[1] == 3:
        tris = c
    else:
        tris = np.r_[c[:, [0, 1, 2]], c[:, [0, 2, 3]]]
    return mtri.Triangulation(mesh.points[:, 0] * 1e3, mesh.points[:, 1] * 1e3, tris)


def velocity_figure(d, summary, out):
    fd, bf = Mesh(os.path.join(d, "fd.h5")), Mesh(os.path.join(d, "bf.h5"))
    with h5py.File(os.path.join(d, "fd.h5"), "r") as f:
        ufd = f["fields/velocity"][:]
    with h5py.File(os.path.join(d, "bf.h5"), "r") as f:
        ubf = f["fields/velocity"][:]
    dim = summary["dim"]
    sc = summary["scene_layout"]
    L, H = sc["length"] * 1e3, sc["height"] * 1e3
    fig, axes = plt.subplots(2, 1, figsize=(9, 8.2), constrained_layout=True)
    if dim == 2:
        data = [(triangulation_2d(fd), np.linalg.norm(ufd[:, :2], axis=1)),
                (triangulation_2d(bf), np.linalg.norm(ubf[:, :2], axis=1))]
        vmax = max(v.max() for _, v in data)
        for ax, (tri, v), title in zip(axes, data, ("fictitious domain (refined box mesh, rigid immersed solid)",
                                                     "body-fitted (channel mesh)")):
            im = ax.tripcolor(tri, v, shading="gouraud", vmin=0, vmax=vmax, cmap="viridis")
            ax.set_title(title)
    else:
        W = sc["width"]
        x = np.linspace(0, sc["length"], 800)
        z = np.linspace(0, sc["height"], 400)
        X, Z = np.meshgrid(x, z)
        q = np.c_[X.ravel(), np.full(X.size, W / 2), Z.ravel()]
        vals = []
        for m, u in ((fd, ufd), (bf, ubf)):
            v = np.linalg.norm(m.evaluate(u, q), axis=1).reshape(X.shape)
            vals.append(np.nan_to_num(v))
        vmax = max(v.max() for v in vals)
        for ax, v, title in zip(axes, vals, (f"fictitious domain, section y = {W / 2 * 1e3:g} mm",
                                             f"body-fitted, section y = {W / 2 * 1e3:g} mm")):
            im = ax.pcolormesh(X * 1e3, Z * 1e3, v, shading="auto", vmin=0, vmax=vmax, cmap="viridis")
            ax.set_title(title)
    for ax in axes:
        ax.set_aspect("equal")
        ax.set_xlim(0, L)
        ax.set_ylim(0, H)
        ax.set_xlabel("x (mm)")
        ax.set_ylabel("y (mm)" if dim == 2 else "z (mm)")
        for name, p in summary["profiles"].items():
            pts = np.array(p["points"]) * 1e3
            ax.plot(pts[:, 0], pts[:, dim - 1], "w-", lw=0.8)
    fig.colorbar(im, ax=axes, label="|v| (m/s)", shrink=0.8)
    fr = summary["flow_rate"]["outlet"]
    fig.suptitle(f"{summary['scene']} ({summary['size']}): outlet flow rate FD {fr['fd']:.4g}, BF {fr['bf']:.4g} "
                 f"{summary['flow_rate']['units']} ({100 * fr['rel_diff']:+.2f} %)")
    fig.savefig(out, dpi=130)
    plt.close(fig)


def profiles_figure(summary, out):
    prof = dict(summary["profiles"])
    items = [(k, prof[k]) for k in ("upper", "lower", "main") if k in prof]
    if "sampling_line" in summary:
        items.append(("sampling line", summary["sampling_line"]))
    fig, axes = plt.subplots(1, len(items), figsize=(4.2 * len(items), 3.8), constrained_layout=True)
    for ax, (name, p) in zip(np.atleast_1d(axes), items):
        s = np.array(p["z"] if "z" in p else p["s"]) * 1e3
        ax.plot(np.array(p["bf"]) * 1e3, s, "k-", lw=2, label="body-fitted")
        ax.plot(np.array(p["fd"]) * 1e3, s, "r--", lw=1.5, label="fictitious domain")
        ax.set_xlabel("velocity along the section normal (mm/s)" if "z" not in p else "u_x (mm/s)")
        ax.set_ylabel("z (mm)" if "z" in p else "distance across the channel (mm)")
        diff = 100 * p["max_abs_diff_rel"]
        if name == "sampling line":
            ax.set_title(f"x = {summary['flow_rate']['main']['point'][0] * 1e3:g} mm, y = W/2 (max diff {diff:.1f} %)",
                         fontsize=9)
        else:
            q = summary["flow_rate"][name]
            ax.set_title(f"{name}: Q FD/BF - 1 = {100 * q['rel_diff']:+.2f} % (max diff {diff:.1f} %)", fontsize=9)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle(f"{summary['scene']} ({summary['size']}): profiles across the cross-sections", fontsize=10)
    fig.savefig(out, dpi=130)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[1])
    ap.add_argument("--dir", required=True)
    a = ap.parse_args()
    with open(os.path.join(a.dir, "summary.json")) as f:
        summary = json.load(f)
    outs = [os.path.join(a.dir, "velocity_fd_vs_bf.png"), os.path.join(a.dir, "profiles.png")]
    velocity_figure(a.dir, summary, outs[0] + ".tmp.png")
    profiles_figure(summary, outs[1] + ".tmp.png")
    for o in outs:
        os.replace(o + ".tmp.png", o)
    print("plot_benchmark: wrote " + ", ".join(outs))


if __name__ == "__main__":
    main()

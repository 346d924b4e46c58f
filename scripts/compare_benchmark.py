#!/usr/bin/python3
"""Compare the fictitious-domain (FD) and body-fitted (BF) runs of a benchmark pipeline.

    compare_benchmark.py --scene benchmark2d|benchmark3d --dir OUT [--conv RUN/fd.h5 ...] -o summary.json

Reads OUT/{solid,channels,fluid,transfer,fd,bf,fd_on_channels}.h5 (pipelines/benchmark-common.mk)
and writes summary.json with: the flow rates of both methods (outlet and the cross-sections of
solve-fluid's --flux-plane options: main channel and both branches) and their relative difference;
the relative L2 difference of the velocity in the channels, ||P u_FD - u_BF||_M / ||u_BF||_M with
P the L2 projection onto the channel mesh (assemble-transfer --multiplier l2) and M its mass
matrix; velocity profiles across the cross-sections (and in 3D along the paper's sampling line),
each method evaluated on its own mesh with its own shape functions; node counts; the wall times
of every step (provenance attribute wall_time_s); the convergence runs (--conv). docs/pipelines.md.
"""
import argparse
import json
import math
import os
import shlex
import sys

import h5py
import numpy as np
import scipy.sparse as sp
from scipy.spatial import cKDTree

CELL_TYPES = ("quadrilateral", "hexahedron", "triangle", "tetrahedron")


# --------------------------------------------------------------------------------------------
# Meshes and point evaluation
class Mesh:
    def __init__(self, path):
        with h5py.File(path, "r") as f:
            self.dim = int(f["mesh"].attrs["dim"])
            self.points = f["mesh/points"][:, : self.dim]
            blocks = [t for t in CELL_TYPES if f"mesh/cells/{t}" in f]
            if len(blocks) != 1:
                raise SystemExit(f"compare_benchmark: {path}: expected one cell block, found {blocks}")
            self.type = blocks[0]
            self.cells = f[f"mesh/cells/{self.type}/connectivity"][:]
        self.simplex = self.type in ("triangle", "tetrahedron")
        x = self.points[self.cells]  # n x k x d
        self.lo, self.hi = x.min(axis=1), x.max(axis=1)
        if self.simplex:
            self.tree = cKDTree(x.mean(axis=1))
            T = (x[:, 1:, :] - x[:, :1, :]).transpose(0, 2, 1)  # n x d x d
            self.inv = np.linalg.inv(T)
        else:
            self._box_index()

    def _box_index(self):
        # Axis-aligned boxes of a refined box mesh: group the cells by their extent (one group per
        # level); in each group a cell is found from floor((x - origin) / extent).
        self.origin = self.points.min(axis=0)
        ext = self.hi - self.lo
        key = np.round(ext / ext.max() * 2 ** 24).astype(np.int64)
        self.groups = []
        for k in np.unique(key, axis=0):
            ids = np.nonzero((key == k).all(axis=1))[0]
            e = ext[ids].mean(axis=0)
            ijk = np.round((self.lo[ids] - self.origin) / e).astype(np.int64)
            code = self._code(ijk)
            o = np.argsort(code)
            self.groups.append((e, code[o], ids[o]))

    @staticmethod
    def _code(ijk):
        code = np.zeros(len(ijk), dtype=np.int64)
        for c in range(ijk.shape[1]):
            code = code * (1 << 20) + ijk[:, c]
        return code

    def locate(self, q):
        """Cell id containing each point (-1 outside) and the local coordinates."""
        q = np.atleast_2d(np.asarray(q, dtype=float))[:, : self.dim]
        cell = -np.ones(len(q), dtype=np.int64)
        if self.simplex:
            k = min(32, len(self.cells))
            _, cand = self.tree.query(q, k=k)
            lam = np.zeros((len(q), self.dim + 1))
            for j in range(k):
                c = cand[:, j]
                free = cell < 0
                if not free.any():
                    break
                b = np.einsum("nij,nj->ni", self.inv[c], q - self.points[self.cells[c, 0]])
                l = np.c_[1 - b.sum(axis=1), b]
                inside = free & (l.min(axis=1) >= -1e-10)
                cell[inside], lam[inside] = c[inside], l[inside]
            return cell, lam
        span = self.points.max(axis=0) - self.origin
        qq = np.minimum(np.maximum(q, self.origin), self.origin + span * (1 - 1e-13))
        for e, code, ids in self.groups:
            free = cell < 0
            if not free.any():
                break
            ijk = np.floor((qq[free] - self.origin) / e).astype(np.int64)
            c = self._code(ijk)
            pos = np.clip(np.searchsorted(code, c), 0, len(code) - 1)
            hit = code[pos] == c
            idx = np.nonzero(free)[0]
            cell[idx[hit]] = ids[pos[hit]]
        outside = (q < self.origin - 1e-12).any(axis=1) | (q > self.origin + span + 1e-12).any(axis=1)
        cell[outside] = -1
        return cell, None

    def evaluate(self, field, q):
        """FE interpolation of a point field (n_points x m) at q; NaN outside the mesh."""
        q = np.atleast_2d(np.asarray(q, dtype=float))[:, : self.dim]
        field = field.reshape(len(self.points), -1)
        cell, lam = self.locate(q)
        out = np.full((len(q), field.shape[1]), np.nan)
        ok = cell >= 0
        c = cell[ok]
        nodes = self.cells[c]
        if self.simplex:
            out[ok] = np.einsum("nk,nkm->nm", lam[ok], field[nodes])
        else:  # multilinear on axis-aligned boxes, whatever the node order
            xi = (q[ok] - self.lo[c]) / (self.hi[c] - self.lo[c])
            corner = self.points[nodes] > (0.5 * (self.lo[c] + self.hi[c]))[:, None, :]
            w = np.prod(np.where(corner, xi[:, None, :], 1 - xi[:, None, :]), axis=2)
            out[ok] = np.einsum("nk,nkm->nm", w, field[nodes])
        return out


# --------------------------------------------------------------------------------------------
def attrs(path):
    with h5py.File(path, "r") as f:
        return {k: (v.decode() if isinstance(v, bytes) else v) for k, v in f.attrs.items()}


def wall_time(path):
    return float(attrs(path).get("wall_time_s", float("nan")))


def flow_rates(path):
    with h5py.File(path, "r") as f:
        g = f["results/flow_rate"]
        return {k: float(g[k][0]) for k in g}


def flux_planes(path, dim):
    """The --flux-plane NAME=POINT,NORMAL options of a solve-fluid output's command line."""
    words = shlex.split(attrs(path)["command"])
    planes = {}
    for i, w in enumerate(words):
        val = None
        if w == "--flux-plane" and i + 1 < len(words):
            val = words[i + 1]
        elif w.startswith("--flux-plane="):
            val = w.split("=", 1)[1]
        if val:
            name, nums = val.split("=", 1)
            x = [float(t) for t in nums.split(",")]
            n = np.array(x[dim:])
            planes[name] = (np.array(x[:dim]), n / np.linalg.norm(n))
    return planes


def rel(a, b):
    return (a - b) / abs(b) if b != 0 else float("nan")


def mass_matrix(path):
    with h5py.File(path, "r") as f:
        g = f["operators/D"]
        return sp.csr_matrix((g["data"][:], g["indices"][:], g["indptr"][:]), shape=tuple(g.attrs["shape"]))


def section_profile(fd, ufd, bf, ubf, point, normal, half_width, dim, width=None, n=121):
    """Velocity along the line through `point` in the section plane, across the channel (in the
    x-y plane in 2D, the x-z plane in 3D at y = width/2): u . normal for both methods."""
    if dim == 2:
        t = np.array([-normal[1], normal[0]])
        s = np.linspace(-half_width, half_width, n)
        q = point[None, :] + s[:, None] * t[None, :]
    else:
        t = np.array([-normal[2], 0.0, normal[0]])  # in the x-z plane
        s = np.linspace(-half_width, half_width, n)
        q = point[None, :] + s[:, None] * t[None, :]
        q[:, 1] = width / 2
    a = fd.evaluate(ufd, q) @ normal
    b = bf.evaluate(ubf, q) @ normal
    b = np.where(np.isnan(b), 0.0, b)  # outside the channels the body-fitted velocity is 0
    return q, s, a, b


def section_flow_rate(fd, ufd, bf, point, normal, dim, width=None, half=None, n=4001, ny=81):
    """The FD flow rate through the part of a cross-section inside the channel mesh (the exact
    channel): midpoint rule on n samples across (|s| < half) times ny across the width in 3D, the
    samples outside the body-fitted mesh dropped. With COUPLING=cut the FD field's Q1 extension
    into the solid part of the cut cells is not zero, so solve-fluid's infinite-plane flow rate
    (which integrates it too) is not the channel's."""
    if dim == 2:
        t = np.array([-normal[1], normal[0]])
        s = (np.arange(n) + 0.5) / n * 2 * half - half
        q = point[None, :] + s[:, None] * t[None, :]
        w = np.full(n, 2 * half / n)
    else:
        t = np.array([-normal[2], 0.0, normal[0]])
        s = (np.arange(n) + 0.5) / n * 2 * half - half
        y = (np.arange(ny) + 0.5) / ny * width
        S, Y = np.meshgrid(s, y, indexing="ij")
        q = point[None, :] + S.reshape(-1)[:, None] * t[None, :]
        q[:, 1] = Y.reshape(-1)
        w = np.full(len(q), 2 * half / n * width / ny)
    inside = bf.locate(q)[0] >= 0
    vn = np.nan_to_num(fd.evaluate(ufd, q[inside]) @ normal)
    return float(np.sum(w[inside] * vn))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[1])
    ap.add_argument("--scene", required=True)
    ap.add_argument("--dir", required=True)
    ap.add_argument("--size", default="ci")
    ap.add_argument("--notes", default="")
    ap.add_argument("--conv", action="append", default=[])
    ap.add_argument("-o", "--output", required=True)
    a = ap.parse_args()
    d = a.dir
    P = {k: os.path.join(d, k + ".h5") for k in
         ("solid", "channels", "coarse", "fluid", "transfer", "fd", "bf", "fd_on_channels")}

    with h5py.File(P["solid"], "r") as f:
        scene = {k: (v.decode() if isinstance(v, bytes) else (v.item() if hasattr(v, "item") else v))
                 for k, v in f["scene"].attrs.items()}
        solid_nodes = int(f["mesh/points"].shape[0])
    dim = 3 if a.scene.endswith("3d") else 2
    aperture = float(scene["aperture"])

    fd_mesh, bf_mesh = Mesh(P["fd"]), Mesh(P["bf"])
    with h5py.File(P["fd"], "r") as f:
        ufd = f["fields/velocity"][:]
        fd_decisions = [str(s) for s in f.attrs.get("model_decisions", [])]
        fsi = {k: float(f["results/fsi"][k][0]) for k in f["results/fsi"]} if "results/fsi" in f else {}
    with h5py.File(P["bf"], "r") as f:
        ubf = f["fields/velocity"][:]
    with h5py.File(P["fd_on_channels"], "r") as f:
        ufd_proj = f["fields/velocity"][:]
        if not np.allclose(f["mesh/points"][:, :dim], bf_mesh.points):
            raise SystemExit("compare_benchmark: fd_on_channels.h5 and bf.h5 are not on the same mesh")
    with h5py.File(P["fluid"], "r") as f:
        ref = {k: f["results/refine"][k][:].tolist() for k in f["results/refine"]}
    finest = float(ref["finest_width"][0])

    # Flow rates: FD right boundary vs BF outlet, and every cross-section.
    qfd, qbf = flow_rates(P["fd"]), flow_rates(P["bf"])
    planes = flux_planes(P["fd"], dim)
    flow = {"units": "m^3/s" if dim == 3 else "m^2/s",
            "outlet": {"fd": qfd["right"], "bf": qbf["outlet"], "rel_diff": rel(qfd["right"], qbf["outlet"])},
            "inlet": {"fd": -qfd["left"], "bf": -qbf["inlet"], "rel_diff": rel(-qfd["left"], -qbf["inlet"])}}
    for name, (pt, n) in planes.items():
        flow[name] = {"fd": qfd[name], "bf": qbf[name], "rel_diff": rel(qfd[name], qbf[name]),
                      "point": pt.tolist(), "normal": n.tolist()}
    if "upper" in planes and "lower" in planes:
        for m, q in (("fd", qfd), ("bf", qbf)):
            flow[f"branch_sum_vs_outlet_{m}"] = rel(q["upper"] + q["lower"], q["right" if m == "fd" else "outlet"])
    # With a second body-fitted run at twice the mesh size (BF_EXTRAPOLATE=yes): Richardson
    # extrapolation of the body-fitted flow rates, Q_ext = Q_h + (Q_h - Q_2h) / (2^p - 1), p = 2
    # (the L2 order of P1 velocities); each section then also compares FD with Q_ext.
    coarse = os.path.join(d, "bf_coarse.h5")
    if os.path.exists(coarse):
        qc = flow_rates(coarse)
        with h5py.File(coarse, "r") as f:
            flow["bf_coarse_nodes"] = int(f["mesh/points"].shape[0])
        for k, v in flow.items():
            if not isinstance(v, dict):
                continue
            key = {"outlet": "outlet", "inlet": "inlet"}.get(k, k)
            c = qc[key] if key != "inlet" else -qc["inlet"]
            v["bf_coarse"] = c
            v["bf_extrapolated"] = v["bf"] + (v["bf"] - c) / 3.0
            v["rel_diff_bf_coarse_vs_bf"] = rel(c, v["bf"])
            v["rel_diff_vs_extrapolated"] = rel(v["fd"], v["bf_extrapolated"])
    # The FD flow rate of each cross-section restricted to the channel (section_flow_rate).
    width_3d = float(scene.get("width", 0)) if dim == 3 else None
    for name, (pt, n) in planes.items():
        c = pt.copy()
        if name == "main":  # the section's point on the main channel's centre line
            c[dim - 1] = float(scene["height"]) / 2
        v = flow[name]
        v["fd_in_channel"] = section_flow_rate(fd_mesh, ufd, bf_mesh, c, n, dim, width_3d, 0.75 * aperture)
        v["rel_diff_in_channel"] = rel(v["fd_in_channel"], v["bf"])
        if "bf_extrapolated" in v:
            v["rel_diff_in_channel_vs_extrapolated"] = rel(v["fd_in_channel"], v["bf_extrapolated"])
    max_rel = max(abs(v["rel_diff"]) for k, v in flow.items() if isinstance(v, dict))

    # Relative L2 difference in the channels (body-fitted mesh and its mass matrix).
    M = mass_matrix(P["fd_on_channels"])
    e = ufd_proj - ubf
    l2_diff = math.sqrt(sum(e[:, i] @ (M @ e[:, i]) for i in range(dim)))
    l2_bf = math.sqrt(sum(ubf[:, i] @ (M @ ubf[:, i]) for i in range(dim)))
    # The same with the FD field interpolated (not projected) at the body-fitted nodes.
    ufd_int = fd_mesh.evaluate(ufd, bf_mesh.points)
    e2 = np.nan_to_num(ufd_int) - ubf
    l2_int = math.sqrt(sum(e2[:, i] @ (M @ e2[:, i]) for i in range(dim)))

    # Profiles across the sections (each method on its own mesh).
    width = float(scene.get("width", 0)) if dim == 3 else None
    profiles = {}
    for name, (pt, n) in planes.items():
        if name == "main":  # the section's point on the main channel's centre line
            pt = pt.copy()
            pt[dim - 1] = float(scene["height"]) / 2
        q, s, pa, pb = section_profile(fd_mesh, ufd, bf_mesh, ubf, pt, n, 0.75 * aperture, dim, width)
        scale = np.nanmax(np.abs(pb))
        profiles[name] = {"s": s.tolist(), "points": q.tolist(), "fd": np.nan_to_num(pa).tolist(), "bf": pb.tolist(),
                          "max_abs_diff_rel": float(np.nanmax(np.abs(pa - pb)) / scale),
                          "peak_fd": float(np.nanmax(pa)), "peak_bf": float(np.nanmax(pb))}
    sampling = None
    if dim == 3:
        # The paper's profile "at x = 5 mm, y = 2.5 mm" in the horizontal (main) channel: the line
        # x = X_MAIN, y = W/2 across the channel along z (the main channel's centre is z = H/2).
        zc = float(scene["height"]) / 2
        xs = planes["main"][0][0] if "main" in planes else float(scene["length"]) / 2
        z = np.linspace(zc - 0.75 * aperture, zc + 0.75 * aperture, 121)
        q = np.c_[np.full_like(z, xs), np.full_like(z, width / 2), z]
        pa = fd_mesh.evaluate(ufd, q)[:, 0]
        pb = np.nan_to_num(bf_mesh.evaluate(ubf, q)[:, 0])
        sampling = {"line": f"x = {xs:g} m, y = {width / 2:g} m (W/2), z from {z[0]:g} to {z[-1]:g} m "
                            "across the main (horizontal) channel; u_x",
                    "z": z.tolist(), "fd": np.nan_to_num(pa).tolist(), "bf": pb.tolist(),
                    "max_abs_diff_rel": float(np.nanmax(np.abs(pa - pb)) / np.max(np.abs(pb))),
                    "peak_fd": float(np.nanmax(pa)), "peak_bf": float(np.max(pb))}

    times = {k: wall_time(p) for k, p in P.items() if os.path.exists(p)}
    times["fd_total"] = sum(times.get(k, 0) for k in ("coarse", "fluid", "transfer", "fd"))
    times["bf_total"] = times.get("bf", 0)
    times["units"] = "s"

    conv = []
    for path in a.conv:
        q = flow_rates(path)
        run = os.path.basename(os.path.dirname(path))
        with h5py.File(os.path.join(os.path.dirname(path), "fluid.h5"), "r") as f:
            w = float(f["results/refine/finest_width"][0])
            nodes = int(f["mesh/points"].shape[0])
        entry = {"run": run, "finest_width": w, "cells_across_aperture": aperture / w, "nodes": nodes,
                 "outlet": q["right"], "outlet_rel_diff": rel(q["right"], qbf["outlet"]),
                 "wall_time_s": wall_time(path)}
        for name in planes:
            entry[name] = q[name]
            entry[name + "_rel_diff"] = rel(q[name], qbf[name])
        conv.append(entry)

    summary = {
        "scene": a.scene, "size": a.size, "dim": dim,
        "parameters": dict(item.split("=", 1) for item in a.notes.split()) if a.notes else {},
        "scene_layout": scene,
        "flow_rate": flow,
        "max_abs_flow_rate_rel_diff": max_rel,
        "max_abs_flow_rate_rel_diff_vs_extrapolated": max(
            [abs(v["rel_diff_vs_extrapolated"]) for v in flow.values() if isinstance(v, dict)
             and "rel_diff_vs_extrapolated" in v] or [float("nan")]),
        "max_abs_flow_rate_rel_diff_in_channel_vs_extrapolated": max(
            [abs(v.get("rel_diff_in_channel_vs_extrapolated", v.get("rel_diff_vs_extrapolated")))
             for v in flow.values() if isinstance(v, dict) and "rel_diff_vs_extrapolated" in v] or [float("nan")]),
        "velocity_l2": {"rel_diff_projected": l2_diff / l2_bf, "rel_diff_interpolated": l2_int / l2_bf,
                        "norm_bf": l2_bf, "units": "m/s m^(d/2)",
                        "meaning": "||P u_FD - u_BF||_M / ||u_BF||_M over the channel mesh, P the L2 projection "
                                   "(assemble-transfer --multiplier l2), M its mass matrix; 'interpolated': "
                                   "the FD field evaluated at the channel nodes instead of projected"},
        "profiles": profiles,
        "nodes": {"fd_fluid": int(fd_mesh.points.shape[0]), "bf_fluid": int(bf_mesh.points.shape[0]),
                  "solid": solid_nodes, "fd_uniform_at_finest": int(ref["uniform_nodes"][0]),
                  "fd_hanging": int(ref["hanging_nodes"][0]), "fd_finest_width": finest,
                  "fd_cells_across_aperture": aperture / finest,
                  "bf_h_fluid": float(scene.get("h_fluid", float("nan")))},
        "fsi": fsi,
        "times": times,
        "convergence": conv,
        "model_decisions": [
            "rigid solid: the paper's benchmarks prescribe zero velocity on the whole solid, so no solid "
            "solve is run; the FD fluid velocity is tied to 0 on the indicated nodes (solve-fluid --solid "
            "without --solid-velocity)",
            "FD: pressure P_IN on the box's left side, P_OUT on its right side, no-slip on the lateral sides; "
            "BF: the same pressures on inlet/outlet, no-slip on the channel walls",
            "flow rates through the outlet (FD: the whole right side, whose solid part is at rest) and "
            "through the cross-sections of --flux-plane (infinite planes: each crosses one channel only)",
        ] + fd_decisions,
    }
    if sampling:
        summary["sampling_line"] = sampling
    with open(a.output + ".tmp", "w") as f:
        json.dump(summary, f, indent=1)
    os.replace(a.output + ".tmp", a.output)
    fr = flow["outlet"]
    print(f"compare_benchmark: {a.scene} ({a.size}): outlet Q FD {fr['fd']:.5g} BF {fr['bf']:.5g} "
          f"({100 * fr['rel_diff']:+.2f} %), max |rel diff| over sections {100 * max_rel:.2f} %, "
          f"velocity L2 rel diff {l2_diff / l2_bf:.4f} (interpolated {l2_int / l2_bf:.4f}); "
          f"nodes FD {fd_mesh.points.shape[0]} BF {bf_mesh.points.shape[0]}; wrote {a.output}")


if __name__ == "__main__":
    main()

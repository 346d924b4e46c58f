#!/usr/bin/python3
"""The rough intersection scene's report (pipelines/rough3.mk): summary.json and the figures.

    rough3_report.py OUT_DIR --steps N -o OUT_DIR/summary.json [--size ci] [--model LABEL] [--no-figures]

Reads OUT_DIR/step_000.h5 ... step_N.h5 (fsi-step state files, docs/fsi.md) and writes
  summary.json      per load step: load, mean aperture and contact-area fraction per fracture plane,
                    total flow rate, coupling iterations, maximal penetration, time; node counts;
                    with OUT_DIR/fsi_reynolds_NNN.h5 (solve-reynolds on the state's geometry) the
                    Reynolds flow per plane and in total and its ratio to Navier-Stokes ("reynolds")
  closure.png       mean aperture, contact area and flow rate against the load (closure curves)
  planes_NNN.png    per step, the paper's three-plane figure: flow rate per unit width summed over z
                    and the aperture field of each fracture plane (contact in black)
  stress_NNN.png    per step, the paper's stress figure: von Mises at the fracture faces and in the
                    section y = LY/2 (scripts/rough3_stress.py), one log colour scale for all loads
Every title names the scene, --size, --model and the load.
The planes: (1) the upper branch (top body over the wedge), (2) the lower branch (wedge over the
bottom body), (3) the main fracture; each is the non-mortar side of its contact pair.
"""
import argparse
import json
import os
import sys

import h5py
import numpy as np

PLANES = [  # (label, non-mortar boundary, contact pair)
    ("1 upper branch", "top_body_fracture_branch", "wedge_upper_fracture:top_body_fracture_branch"),
    ("2 lower branch", "wedge_lower_fracture", "bottom_body_fracture_branch:wedge_lower_fracture"),
    ("3 main", "top_body_fracture_main", "bottom_body_fracture_main:top_body_fracture_main"),
]


def boundary_nodes(f, root, name):
    """Nodes of the facets of a named boundary."""
    ids = f[root + "mesh/boundaries/" + name][:]
    nodes = []
    for g in f[root + "mesh/facets"].values():
        off, c = g.attrs["offset"], g["connectivity"][:]
        sel = ids[(ids >= off) & (ids < off + len(c))] - off
        nodes.append(c[sel].ravel())
    return np.unique(np.concatenate(nodes))


def result(f, name, default=np.nan):
    key = "results/" + name
    return f[key][()] if key in f else default


def step_record(path):
    with h5py.File(path, "r") as f:
        rec = {"file": os.path.basename(path), "step": int(os.path.basename(path)[5:8]),
               "load": float(f["state"].attrs["load"]),
               "coupling_iterations": int(result(f, "coupling/iterations")[0]),
               "time_s": float(f.attrs["wall_time_s"]), "peak_rss_bytes": int(f.attrs["peak_rss_bytes"]),
               "planes": {}}
        area_total = aperture_area = contact_area = 0.0
        for label, _, pair in PLANES:
            g = "results/plane/" + pair
            if g not in f:
                continue
            a, ap, cf, pen = (float(f[g + "/" + k][0]) for k in ("area", "mean_aperture", "contact_fraction", "max_penetration"))
            rec["planes"][label] = {"pair": pair, "area_m2": a, "mean_aperture_m": ap, "contact_fraction": cf,
                                    "max_penetration_m": pen}
            area_total += a
            aperture_area += a * ap
            contact_area += a * cf
        rec["mean_aperture_m"] = aperture_area / area_total if area_total else 0.0
        rec["contact_fraction"] = contact_area / area_total if area_total else 0.0
        rec["max_penetration_m"] = max([p["max_penetration_m"] for p in rec["planes"].values()] + [0.0])
        rec["flow_rate_m3_s"] = float(f["fluid/results/flow_rate/right"][0]) if "fluid/results/flow_rate/right" in f else 0.0
        rec["solid_nodes"] = int(f["mesh/points"].shape[0])
        rec["fluid_nodes"] = int(f["fluid/mesh/points"].shape[0])
    return rec


# The Reynolds solve of each state (rough3.mk: fsi_reynolds_NNN.h5, one pressure boundary per plane):
# the flow into each plane's inlet (branches) or out of its outlet (main), as PLANES labels them.
REYNOLDS_BOUNDARY = {"1 upper branch": ("upper_left", -1.0), "2 lower branch": ("lower_left", -1.0),
                     "3 main": ("main_right", 1.0)}


def in_rock(f, pts, chunk=500):
    """Which of the points (n x 3) lie inside the deformed solid of the state file f (barycentric
    coordinates >= -1e-12 in a tetrahedron), or None for a state of the volume coupling. In the cut
    mode (fsi-step --coupling cut, /results/cut) the fluid nodes of cut cells inside the rock carry
    the ghost penalty's extension values, which are not flow (docs/fluid.md "Cut cells")."""
    if "results/cut" not in f:
        return None
    x = f["mesh/points"][:].copy()
    u = f["fields/displacement"][:]
    x[:, :u.shape[1]] += u
    tets = f["mesh/cells/tetrahedron/connectivity"][:]
    v0 = x[tets[:, 0]]
    inv = np.linalg.inv(np.stack([x[tets[:, i]] - v0 for i in (1, 2, 3)], axis=2))
    lo, hi = x[tets].min(axis=1), x[tets].max(axis=1)
    inside = np.zeros(len(pts), bool)
    for a in range(0, len(tets), chunk):
        b = slice(a, a + chunk)
        box = np.all((pts[None, :, :] >= lo[b, None, :] - 1e-12) & (pts[None, :, :] <= hi[b, None, :] + 1e-12), axis=2)
        t, n = np.nonzero(box)
        if len(t) == 0:
            continue
        t += a
        lam = np.einsum("kij,kj->ki", inv[t], pts[n] - v0[t])
        ok = np.all(lam >= -1e-12, axis=1) & (lam.sum(axis=1) <= 1 + 1e-12)
        inside[n[ok]] = True
    return inside


def navier_stokes_plane_flow(f, lz):
    """Navier-Stokes flow per plane: the inflow through the fluid's left face above (upper branch) and
    below (lower branch) z = LZ/2, the outflow through the right face (main). Each facet's flow is its
    area times the mean of its corners' v.n (exact for bilinear v on a planar quadrilateral)."""
    x, v = f["fluid/mesh/points"][:], f["fluid/fields/velocity"][:].copy()
    rock = in_rock(f, x)
    if rock is not None:  # cut mode: no flow at nodes inside the rock (extension values)
        v[rock] = 0
    flows = {}
    for side, sign in (("left", 1.0), ("right", -1.0)):  # sign: inflow positive along +x at left
        ids = f["fluid/mesh/boundaries/" + side][:]
        part = []
        for g in f["fluid/mesh/facets"].values():
            off, c = g.attrs["offset"], g["connectivity"][:]
            sel = ids[(ids >= off) & (ids < off + len(c))] - off
            part.append(c[sel])
        q = np.concatenate(part)
        p = x[q]
        if q.shape[1] == 4:
            area = 0.5 * np.linalg.norm(np.cross(p[:, 2] - p[:, 0], p[:, 3] - p[:, 1]), axis=1)
        else:
            area = 0.5 * np.linalg.norm(np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]), axis=1)
        qn = sign * v[q, 0].mean(axis=1) * area
        zc = p[:, :, 2].mean(axis=1)
        if side == "left":
            flows["1 upper branch"] = float(qn[zc > lz / 2].sum())
            flows["2 lower branch"] = float(qn[zc <= lz / 2].sum())
        else:
            flows["3 main"] = float(-qn.sum())
    return flows


def reynolds_record(state, path):
    """Reynolds against Navier-Stokes on the same deformed geometry: flow per plane and in total, ratios."""
    with h5py.File(state, "r") as f:
        lz = float(f["mesh/points"][:, 2].max() - f["mesh/points"][:, 2].min())
        ns = navier_stokes_plane_flow(f, lz)
        ns_total = float(-f["fluid/results/flow_rate/left"][0])
    with h5py.File(path, "r") as g:
        rey = {k: s * float(g["results/flow_rate/" + b][0]) for k, (b, s) in REYNOLDS_BOUNDARY.items()}
        rec = {"file": os.path.basename(path), "contact_fraction": float(g["results/contact_fraction"][0]),
               "flow_imbalance": float(g["results/flow_imbalance"][0]), "islands": int(g["results/islands"][0])}
        p = g["fields/pressure"][:]
        scale = float(g["fields/transmissivity"][:].max()) * float(p.max() - p.min())
    total = rey["1 upper branch"] + rey["2 lower branch"]
    # open from inlet to outlet: the flow is more than round-off of the flow through a square of the
    # largest transmissivity (closed, it is ~1e-15 of that: the imbalance's scale)
    rec["connected"] = bool(total > 1e-8 * scale)
    # None (JSON null) where Navier-Stokes carries exactly no flow: a plane inside the rock of the cut cells
    ratio = lambda a, b: a / b if b != 0 else None  # noqa: E731
    rec.update({"flow_rate_m3_s": total, "navier_stokes_flow_rate_m3_s": ns_total,
                "flow_ratio": ratio(total, ns_total),
                "planes": {k: {"flow_rate_m3_s": rey[k], "navier_stokes_flow_rate_m3_s": ns[k],
                               "flow_ratio": ratio(rey[k], ns[k])} for k in rey}})
    return rec


def field_plot(fig, ax, x, y, z, cmap, label, vmin=None):
    """Filled contours of scattered values; a scatter plot where they do not span a triangulation.
    vmin: the colour scale's floor (the aperture's 0, so that black is contact)."""
    c = None
    levels = 20 if vmin is None else np.linspace(vmin, max(float(np.max(z)), vmin + 1e-12), 21)
    if len(x) >= 3:
        try:
            c = ax.tricontourf(x, y, z, levels=levels, cmap=cmap)
        except (RuntimeError, ValueError):
            c = None
    if c is None:
        c = ax.scatter(x, y, c=z, s=12, cmap=cmap, vmin=vmin)
    fig.colorbar(c, ax=ax, label=label, format="%.2g")


def plane_maps(path, png, title):
    """Flow rate per unit width (|v_xy| integrated over z) and aperture of each plane."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from scipy.spatial import cKDTree

    with h5py.File(path, "r") as f:
        xs = f["mesh/points"][:]
        gap = f["fields/gap"][:]
        active = f["fields/active"][:]
        disp = f["fields/displacement"][:]
        xf = f["fluid/mesh/points"][:]
        v = f["fluid/fields/velocity"][:]
        ind = f["fluid/fields/fsi_indicator"][:] if "fluid/fields/fsi_indicator" in f else np.zeros(len(xf))
        rock = in_rock(f, xf)
        if rock is not None:  # cut mode: the open fluid is outside the rock
            ind = rock.astype(float)
        nodes = [boundary_nodes(f, "", b) for _, b, _ in PLANES]
        load = float(f["state"].attrs["load"])
    # every open fluid node belongs to the plane of the nearest non-mortar node (deformed positions)
    pos = [xs[n] + np.pad(disp[n], ((0, 0), (0, 3 - disp.shape[1]))) for n in nodes]
    tree = cKDTree(np.vstack(pos))
    label = np.concatenate([np.full(len(n), k) for k, n in enumerate(nodes)])
    open_ = np.ravel(ind) < 0.5
    _, near = tree.query(xf)
    plane_of = np.where(open_, label[near], -1)
    speed = np.hypot(v[:, 0], v[:, 1])
    fig, ax = plt.subplots(2, 3, figsize=(13, 6), constrained_layout=True)
    for k, (name, _, _) in enumerate(PLANES):
        # q(x, y) = int |v_xy| dz over the plane's nodes of each (x, y) column (trapezoidal rule)
        sel = np.where(plane_of == k)[0]
        q = {}
        if len(sel):
            key = np.round(xf[sel, :2] / 1e-9).astype(np.int64)
            order = np.lexsort((xf[sel, 2], key[:, 1], key[:, 0]))
            s, kk = sel[order], key[order]
            brk = np.flatnonzero(np.any(np.diff(kk, axis=0) != 0, axis=1)) + 1
            for grp in np.split(np.arange(len(s)), brk):
                z, sp = xf[s[grp], 2], speed[s[grp]]
                q[tuple(xf[s[grp[0]], :2])] = np.trapz(sp, z) if len(grp) > 1 else 0.0
        if q:
            pts = np.array(list(q.keys()))
            vals = np.array(list(q.values()))
            field_plot(fig, ax[0, k], pts[:, 0] * 1e3, pts[:, 1] * 1e3, vals, "viridis", "flow rate per width (m$^2$/s)")
        ax[0, k].set_title("plane %s:\nflow rate summed over z" % name, fontsize=9)
        face = nodes[k]
        n = face[(gap[face] != 0) | (active[face] > 0)]  # constrained nodes only (rim nodes carry no gap)
        field_plot(fig, ax[1, k], xs[n, 0] * 1e3, xs[n, 1] * 1e3, np.maximum(gap[n], 0) * 1e3, "gray", "aperture (mm)", vmin=0.0)
        ax[1, k].set_title("plane %s: aperture (black: contact;\n%d of %d face nodes carry a gap)"
                           % (name, len(n), len(face)), fontsize=9)
        for a in ax[:, k]:
            a.set_xlim(xs[face, 0].min() * 1e3, xs[face, 0].max() * 1e3)  # the whole face, also where
            a.set_ylim(xs[face, 1].min() * 1e3, xs[face, 1].max() * 1e3)  # only a few nodes carry values
            a.set_aspect("equal")
            a.set_xlabel("x (mm)")
            a.set_ylabel("y (mm)")
    fig.suptitle("%s, load %.3g mm per side" % (title, load * 1e3))
    fig.savefig(png, dpi=110)
    plt.close(fig)


def closure_plot(steps, png, title):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    load = np.array([s["load"] for s in steps]) * 1e3
    fig, ax = plt.subplots(1, 3, figsize=(13, 3.8), constrained_layout=True)
    for label, _, _ in PLANES:
        ap = [s["planes"].get(label, {}).get("mean_aperture_m", np.nan) * 1e3 for s in steps]
        cf = [s["planes"].get(label, {}).get("contact_fraction", np.nan) for s in steps]
        ax[0].plot(load, ap, "o-", label="plane " + label)
        ax[1].plot(load, cf, "o-", label="plane " + label)
    ax[0].plot(load, [s["mean_aperture_m"] * 1e3 for s in steps], "k--", label="all")
    ax[1].plot(load, [s["contact_fraction"] for s in steps], "k--", label="all")
    ax[2].plot(load, [s["flow_rate_m3_s"] for s in steps], "ko-")
    ax[0].set_ylabel("mean aperture (mm)")
    ax[1].set_ylabel("contact area fraction")
    ax[2].set_ylabel("total flow rate (m$^3$/s)")
    for a in ax:
        a.set_xlabel("closure per side (mm)")
        a.grid(alpha=0.3)
    ax[0].legend()
    if all(s["flow_rate_m3_s"] > 0 for s in steps) and max(s["flow_rate_m3_s"] for s in steps) > 100 * min(
            s["flow_rate_m3_s"] for s in steps):
        ax[2].set_yscale("log")  # the flow rates span decades
    fig.suptitle("%s: closure curves, loads 0 to %.3g mm per side" % (title, steps[-1]["load"] * 1e3))
    fig.savefig(png, dpi=110)
    plt.close(fig)


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out_dir")
    ap.add_argument("--steps", type=int, required=True)
    ap.add_argument("-o", "--output", required=True)
    ap.add_argument("--size", default="ci", help="the SIZE, for the figures' titles")
    ap.add_argument("--model", default="Navier-Stokes", help="the flow model and coupling, for the titles")
    ap.add_argument("--no-figures", action="store_true")
    a = ap.parse_args(argv)
    paths = [os.path.join(a.out_dir, "step_%03d.h5" % n) for n in range(a.steps + 1)]
    for p in paths:
        if not os.path.exists(p):
            print("rough3_report.py: error: %s: missing step file" % p, file=sys.stderr)
            return 2
    steps = [step_record(p) for p in paths]
    for p, rec in zip(paths, steps):
        rp = p.replace("step_", "fsi_reynolds_")
        if os.path.exists(rp):
            rec["reynolds"] = reynolds_record(p, rp)
    figures = []
    if not a.no_figures:
        from rough3_stress import stress_figure, stress_range
        title = "rough3 (rough intersection), SIZE=%s, %s" % (a.size, a.model)
        closure = os.path.join(a.out_dir, "closure.png")
        closure_plot(steps, closure, title)
        figures.append(closure)
        vrange = stress_range(paths)
        for p in paths:
            png = p.replace("step_", "planes_").replace(".h5", ".png")
            plane_maps(p, png, title)
            spng = p.replace("step_", "stress_").replace(".h5", ".png")
            stress_figure(p, spng, title, vrange)
            figures += [png, spng]
    summary = {"scene": "rough3", "steps": steps, "figures": [os.path.basename(x) for x in figures],
               "series": ["solid_series.xdmf", "fluid_series.xdmf"],
               "total_time_s": sum(s["time_s"] for s in steps)}
    tmp = a.output + ".tmp%d" % os.getpid()
    with open(tmp, "w") as f:
        json.dump(summary, f, indent=1)
    os.replace(tmp, a.output)
    for s in steps:
        print("rough3: step %d load %.3g mm: mean aperture %.4g mm, contact %.3f, Q %.4g m^3/s, %d coupling iterations, %.1f s"
              % (s["step"], s["load"] * 1e3, s["mean_aperture_m"] * 1e3, s["contact_fraction"], s["flow_rate_m3_s"],
                 s["coupling_iterations"], s["time_s"]))
        if "reynolds" in s:
            r = s["reynolds"]
            fmt = lambda v: "closed" if v is None else "%.4g" % v  # noqa: E731
            print("rough3: step %d Reynolds/Navier-Stokes flow: total %s, %s" % (s["step"], fmt(r["flow_ratio"]), ", ".join(
                "%s %s" % (k, fmt(v["flow_ratio"])) for k, v in r["planes"].items())))
    print("rough3: wrote %s and %d figures in %s" % (a.output, len(figures), a.out_dir))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

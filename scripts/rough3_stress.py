"""The rough intersection scene's stress figure (the paper's von Mises figure), from a state file.

    stress_figure(STATE.h5, PNG, title, vrange=None)

Top row: the von Mises stress at each fracture plane's non-mortar face (node value: the mean of the
per-cell von_mises, Pa, of the solid's cells around the node; solve-contact's field, docs/fsi.md
section 2), nodes in contact in black. Bottom: the section y = LY/2 of the solid (every cell the
plane cuts, at its centroid), so the stress concentrations below the contact areas show through the
bodies. Log colour scale (the stresses span decades); vrange = (vmin, vmax) shares it across loads.
"""
import h5py
import numpy as np

from rough3_report import PLANES, boundary_nodes


def node_mean(cells, values, n_nodes):
    """Mean over the cells around each node of a per-cell field."""
    s = np.zeros(n_nodes)
    c = np.zeros(n_nodes)
    for k in range(cells.shape[1]):
        np.add.at(s, cells[:, k], values)
        np.add.at(c, cells[:, k], 1.0)
    return s / np.maximum(c, 1)


def read(path):
    with h5py.File(path, "r") as f:
        x = f["mesh/points"][:]
        cells = np.vstack([g["connectivity"][:] for g in f["mesh/cells"].values()])
        vm = f["fields/von_mises"][:]
        active = f["fields/active"][:]
        nodes = [boundary_nodes(f, "", b) for _, b, _ in PLANES]
        load = float(f["state"].attrs["load"])
    return x, cells, vm, active, nodes, load


def stress_range(paths):
    """(vmin, vmax) over the states, vmin at 1e-4 of the largest (the log scale's useful span)."""
    hi = max(float(h5py.File(p, "r")["fields/von_mises"][:].max()) for p in paths)
    return hi * 1e-4, hi


def stress_figure(path, png, title, vrange=None):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.colors import LogNorm

    x, cells, vm, active, nodes, load = read(path)
    vmin, vmax = vrange or (vm.max() * 1e-4, vm.max())
    norm = LogNorm(vmin=vmin, vmax=vmax)
    nv = np.clip(node_mean(cells, vm, len(x)), vmin, vmax)
    widths = [float(np.ptp(x[n, 0])) for n in nodes]
    widths = [max(w, 0.4 * max(widths)) for w in widths]  # room for the narrow branches' titles
    fig = plt.figure(figsize=(13, 7.4), constrained_layout=True)
    gs = fig.add_gridspec(2, 3, width_ratios=widths)
    levels = np.geomspace(vmin, vmax, 25)
    cmap = "viridis"
    for k, (name, _, _) in enumerate(PLANES):
        ax = fig.add_subplot(gs[0, k])
        n = nodes[k]
        ax.tricontourf(x[n, 0] * 1e3, x[n, 1] * 1e3, nv[n], levels=levels, norm=norm, cmap=cmap)
        c = n[active[n] > 0]
        ax.plot(x[c, 0] * 1e3, x[c, 1] * 1e3, "o", ms=2.5, mfc="k", mec="k", ls="none")
        ax.set_title("plane %s, face\n(black: %d nodes in contact)" % (name, len(c)), fontsize=9)
        ax.set_aspect("equal")
        ax.set_xlabel("x (mm)")
        ax.set_ylabel("y (mm)")
    # the section y = LY/2: cells the plane cuts
    ymid = 0.5 * (x[:, 1].min() + x[:, 1].max())
    y = x[cells, 1]
    cut = (y.min(axis=1) <= ymid) & (y.max(axis=1) >= ymid)
    cen = x[cells[cut]].mean(axis=1)
    ax = fig.add_subplot(gs[1, :])
    ax.scatter(cen[:, 0] * 1e3, cen[:, 2] * 1e3, c=np.clip(vm[cut], vmin, vmax), s=9, norm=norm, cmap=cmap)
    ax.set_aspect("equal")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("z (mm)")
    ax.set_title("section y = %.3g mm: von Mises of the cells it cuts (drawn at their centroids)" % (ymid * 1e3), fontsize=10)
    sm = matplotlib.cm.ScalarMappable(norm=norm, cmap=cmap)
    fig.colorbar(sm, ax=fig.axes, label="von Mises stress (Pa), log scale", shrink=0.8)
    fig.suptitle("%s, load %.3g mm per side" % (title, load * 1e3))
    fig.savefig(png, dpi=110)
    plt.close(fig)

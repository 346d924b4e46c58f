"""The fictitious-domain Poiseuille channel of `make tradeoff`: two rigid plates at rest
(data/meshes/contact/patch2d.geo, gmsh) immersed in a box of Q1 cells refined where they are not
(refine-by-indicator), T_fsi (assemble-transfer), solve-fluid with the pressure drop DP left -> right.
Error: the flow rate through x = L/2 against the cubic law Q = a^3 DP / (12 mu L) per unit width.
With coupling cut (solve-fluid --coupling cut: no transfer) the flow rate is the outlet's, taken on
the fluid part of the boundary facets (the plane x = L/2 would also integrate the Q1 extension of
the velocity into the rock part of the cut cells).

Two geometries on 0.2 mm coarse cells: `aligned` (walls y = 0.8, 1.2 mm on grid lines of every level)
and `offgrid` (walls y = 0.83, 1.17 mm, a = 0.34 mm: between grid lines at every level, where the FD
wall error is O(h), docs/pipelines.md)."""
import os

import h5py

from sweep_util import cost, fd_model, label, row, tag, tool

L, H_PLATE_SOLID, MU, RHO, DP = 4e-3, 1e-4, 1e-3, 1000.0, 0.1
GEOMETRY = {"aligned": (0.8e-3, 0.4e-3), "offgrid": (0.83e-3, 0.34e-3)}  # plate thickness, aperture
COARSE = 2e-4
BASE = {"geometry": "aligned", "levels": "3", "coupling": "multiplier", "penalty": "1e-4", "threshold": "0.1",
        "solid_stabilization": "reaction", "quadrature": "3", "flow": "auto", "tolerance": "1e-9",
        "linear_solver": "auto", "linear_tolerance": "1e-8"}


def sweep(quick=False):
    if quick:
        return [{"levels": "2"}, {"levels": "3"}, {"geometry": "offgrid", "levels": "3"},
                {"levels": "2", "coupling": "cut"}, {"geometry": "offgrid", "levels": "3", "coupling": "cut"}]
    s = [{"geometry": g, "levels": str(l), **c} for g in GEOMETRY for l in range(1, 6)
         for c in ({}, {"coupling": "cut"})]
    for g in GEOMETRY:
        one = [{"coupling": "penalty", "penalty": e} for e in ("1e-2", "1e-4", "1e-8")]
        one += [{"coupling": "augmented", "solid_stabilization": "fluid"}]
        one += [{"threshold": t} for t in ("0.01", "0.3", "0.5")]
        one += [{"quadrature": q} for q in ("2", "4")]
        one += [{"flow": "navier-stokes", "tolerance": t} for t in ("1e-9", "1e-6", "1e-3")]
        one += [{"linear_solver": "gmres-bilu0", "linear_tolerance": t} for t in ("1e-3", "1e-6", "1e-10")]
        one += [{"solid_stabilization": "fluid", "coupling": "penalty", "penalty": "1e-8"}]
        s += [{"geometry": g, **c} for c in one]
    return s


def prepare(bin_dir, d, geometry):
    """plates.msh and coarse.h5 of one geometry (made once)."""
    thick, a = GEOMETRY[geometry]
    os.makedirs(d, exist_ok=True)
    plates, coarse = os.path.join(d, "plates.msh"), os.path.join(d, "coarse.h5")
    if not os.path.exists(plates):
        geo = os.path.join(os.path.dirname(__file__), "..", "..", "data", "meshes", "contact", "patch2d.geo")
        tmp = plates + ".tmp.msh"
        if not tool(["gmsh", "-2", "-format", "msh41", "-setnumber", "W", L, "-setnumber", "H1", thick,
                     "-setnumber", "H2", thick, "-setnumber", "gap", a, "-setnumber", "h_lower", H_PLATE_SOLID,
                     "-setnumber", "h_upper", H_PLATE_SOLID, geo, "-o", tmp]):
            return None
        os.replace(tmp, plates)
    H = 2 * thick + a
    if not os.path.exists(coarse) and not tool([os.path.join(bin_dir, "box-mesh"), "--quiet", "--size", "%g,%g" % (L, H),
                                                "--cells", "%d,%d" % (round(L / COARSE), round(H / COARSE)), "-o", coarse]):
        return None
    return plates, coarse, H


def run(bin_dir, out, cfg):
    g = prepare(bin_dir, os.path.join(out, cfg["geometry"]), cfg["geometry"])
    if g is None:
        return None
    plates, coarse, H = g
    d = os.path.join(out, cfg["geometry"])
    fluid, transfer = os.path.join(d, "fluid_L%s.h5" % cfg["levels"]), os.path.join(d, "transfer_L%s.h5" % cfg["levels"])
    b = lambda t: os.path.join(bin_dir, t)  # noqa: E731
    if not os.path.exists(fluid) and not tool([b("refine-by-indicator"), "--quiet", coarse, plates, "--levels", cfg["levels"],
                                               "--indicator-threshold", "0.99", "-o", fluid]):
        return None
    cut = cfg["coupling"] == "cut"
    if not cut and not os.path.exists(transfer) and not tool(
            [b("assemble-transfer"), "--quiet", plates, fluid, "-o", transfer]):
        return None
    res = os.path.join(d, "fd_%s.h5" % tag({k: v for k, v in cfg.items() if k != "geometry"}))
    coupling = ["--coupling", "cut"] if cut else [
        "--transfer", transfer, "--coupling", cfg["coupling"], "--penalty", cfg["penalty"],
        "--indicator-threshold", cfg["threshold"], "--solid-stabilization", cfg["solid_stabilization"]]
    if not os.path.exists(res) and not tool(
            [b("solve-fluid"), "--quiet", fluid, "--solid", plates, "-o", res, *coupling,
             "--density", RHO, "--viscosity", MU, "--pressure", "left=%g" % DP, "--pressure", "right=0",
             "--no-slip", "top,bottom", "--flux-plane", "mid=%g,%g,1,0" % (L / 2, H / 2), "--quadrature-order", cfg["quadrature"],
             "--flow", cfg["flow"], "--tolerance", cfg["tolerance"], "--linear-solver", cfg["linear_solver"],
             "--linear-tolerance", cfg["linear_tolerance"]]):
        return None
    a = GEOMETRY[cfg["geometry"]][1]
    exact = a ** 3 * DP / (12 * MU * L)
    with h5py.File(res, "r") as f:
        q = float(f["results/flow_rate/" + ("right" if cut else "mid")][0])
        nodes = int(f["mesh/points"].shape[0])
    wall, mib = cost([fluid, res] if cut else [fluid, transfer, res])
    knobs = dict(cfg)
    knobs["cells_across"] = "%.1f" % (a / (COARSE / 2 ** int(cfg["levels"])))
    knobs["q_rel_diff"] = "%+.4g" % (q / exact - 1)
    return row("channel-" + cfg["geometry"], label(cfg, {**BASE, "geometry": cfg["geometry"]}), knobs, abs(q / exact - 1),
               "|Q/Q_cubic - 1| at x = L/2 (cut: at the outlet)", wall, mib, nodes, model=fd_model(cfg["coupling"]))


def rows(bin_dir, out, quick=False):
    return [r for r in (run(bin_dir, out, {**BASE, **c}) for c in sweep(quick)) if r]

#!/usr/bin/python3
"""refine-by-indicator on the 2D benchmark scene (von Planta et al., Sec. "Benchmark problems"):
a 10 mm x 5 mm fluid box, a solid of upper plate, wedge and lower plate leaving two short branch
channels on the left that merge into one main channel on the right (built here as a triangle mesh;
also with `surf2solid --scene benchmark2d` a failure when that tool is missing or fails).

Checks: the finest width covers the channels and their walls, >= 5x fewer nodes than the uniform
mesh of that width, 2:1 balance (rasterised on the finest grid), hanging-node constraints exact for
linear fields (1e-14) and a continuous Q1 interpolant across hanging edges, regions/boundaries with
the coarse measures, the indicator field, exit codes. Prints the figures.

Env: FRACFSI_BIN (tools), FRACFSI_TMP (scratch)."""
import math
import os
import subprocess
import sys
import time
import unittest

import h5py
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
import fracfsi_test  # noqa: E402
from fracfsi_test import check, finish, write_triangle_solid as write_solid  # noqa: E402

BIN = os.environ.get("FRACFSI_BIN", "build/bin")
TMP = os.path.join(os.environ.get("FRACFSI_TMP", "/tmp"), "geometry_refine")
os.makedirs(TMP, exist_ok=True)

L, H, A, XI = 0.01, 0.005, 3e-4, 2e-3          # box, aperture, x of the junction (m)
ANG_UP, ANG_LO = 30.0, 40.0                      # degrees between the main channel and the branches
NX, NY, LEVELS, THRESHOLD = 40, 20, 4, 0.99


def run(*args, expect=0):
    cmd = [os.path.join(BIN, args[0])] + [str(a) for a in args[1:]]
    t0 = time.time()
    r = subprocess.run(cmd, capture_output=True, text=True)
    if expect is not None and r.returncode != expect:
        raise AssertionError("unexpected exit %d (wanted %d): %s\n%s%s" % (r.returncode, expect, " ".join(cmd), r.stdout, r.stderr))
    return r, time.time() - t0


# --- the benchmark solid as a triangle mesh (same layout as lib/solidgeo/benchmark.cpp) ----------
def layout():
    tu, tl = math.radians(ANG_UP), math.radians(ANG_LO)
    yc = 0.5 * H
    J = np.array([XI, yc])
    du, nu = np.array([-math.cos(tu), math.sin(tu)]), np.array([math.sin(tu), math.cos(tu)])
    dl, nl = np.array([-math.cos(tl), -math.sin(tl)]), np.array([math.sin(tl), -math.cos(tl)])
    at_x0 = lambda p, d: p - d * (p[0] / d[0])

    def meet(p, d, q, e):
        s = np.linalg.solve(np.array([d, -e]).T, q - p)
        return p + s[0] * d

    Pu = np.array([XI + 0.5 * A * math.tan(0.5 * tu), yc + 0.5 * A])
    Pl = np.array([XI + 0.5 * A * math.tan(0.5 * tl), yc - 0.5 * A])
    A1, A2 = at_x0(J + 0.5 * A * nu, du), at_x0(J - 0.5 * A * nu, du)
    B1, B2 = at_x0(J + 0.5 * A * nl, dl), at_x0(J - 0.5 * A * nl, dl)
    W = meet(J - 0.5 * A * nu, du, J - 0.5 * A * nl, dl)
    bodies = {
        "upper_plate": [A1, Pu, np.array([L, yc + 0.5 * A]), np.array([L, H]), np.array([0, H])],
        "wedge": [B2, W, A2],
        "lower_plate": [np.array([0, 0]), np.array([L, 0]), np.array([L, yc - 0.5 * A]), Pl, B1],
    }
    # channel centre lines: (start, end) pairs
    centre = [(J, np.array([L, yc])), (J, at_x0(J, du)), (J, at_x0(J, dl))]
    return bodies, centre, (nu, nl)


# --- reading and checking a refined mesh -------------------------------------------------------
def load(path):
    with h5py.File(path, "r") as f:
        m = dict(points=f["mesh/points"][:], quads=f["mesh/cells/quadrilateral/connectivity"][:],
                 lines=f["mesh/facets/line/connectivity"][:],
                 regions={k: f["mesh/regions"][k][:] for k in f["mesh/regions"]},
                 boundaries={k: f["mesh/boundaries"][k][:] for k in f["mesh/boundaries"]},
                 indicator=f["fields/indicator"][:], level=f["fields/level"][:].astype(int),
                 results={k: f["results/refine"][k][()] for k in f["results/refine"]})
        if "mesh/constraints" in f:
            c = f["mesh/constraints"]
            m["cnode"], m["coff"], m["cmas"], m["cw"] = c["node"][:], c["offsets"][:], c["masters"][:], c["weights"][:]
        else:
            m["cnode"], m["coff"], m["cmas"], m["cw"] = (np.zeros(0, int), np.zeros(1, int), np.zeros(0, int),
                                                         np.zeros(0))
    q = m["points"][m["quads"]]
    m["lo"], m["hi"] = q.min(axis=1), q.max(axis=1)
    return m


def raster(m, finest):
    """Cell id per pixel of the finest grid (every pixel covered exactly once)."""
    hx, hy = L / (NX << finest), H / (NY << finest)
    grid = -np.ones((NY << finest, NX << finest), dtype=np.int64)
    count = np.zeros_like(grid)
    i0 = np.rint(m["lo"][:, 0] / hx).astype(int)
    i1 = np.rint(m["hi"][:, 0] / hx).astype(int)
    j0 = np.rint(m["lo"][:, 1] / hy).astype(int)
    j1 = np.rint(m["hi"][:, 1] / hy).astype(int)
    for c in range(len(i0)):
        grid[j0[c]:j1[c], i0[c]:i1[c]] = c
        count[j0[c]:j1[c], i0[c]:i1[c]] += 1
    return grid, count, hx, hy


def q1(m, c, u, x, y):
    lo, hi = m["lo"][c], m["hi"][c]
    s, t = (x - lo[0]) / (hi[0] - lo[0]), (y - lo[1]) / (hi[1] - lo[1])
    n = m["quads"][c]
    return u[n[0]] * (1 - s) * (1 - t) + u[n[1]] * s * (1 - t) + u[n[2]] * s * t + u[n[3]] * (1 - s) * t


def check_mesh(tag, m, centre, normals, summary_only=False):
    finest = int(m["level"].max())
    nodes = len(m["points"])
    uniform = (NX * 2 ** finest + 1) * (NY * 2 ** finest + 1)
    print("%s: %d nodes, uniform at h = %.4g mm: %d nodes, ratio %.2f; cells per level %s; %d hanging"
          % (tag, nodes, L / (NX << finest) * 1e3, uniform, uniform / nodes,
             "/".join(str(int(v)) for v in m["results"]["cells_per_level"]), len(m["cnode"])))
    check(finest == LEVELS, "%s: finest level %d reached" % (tag, finest))
    check(int(m["results"]["uniform_nodes"]) == uniform, "%s: /results/refine/uniform_nodes = %d" % (tag, uniform))
    check(uniform / nodes >= 5, "%s: %.2fx fewer nodes than the uniform mesh of the finest width (>= 5)"
          % (tag, uniform / nodes))
    grid, count, hx, hy = raster(m, finest)
    check(count.min() == 1 and count.max() == 1, "%s: the cells tile the box" % tag)
    lev = m["level"][grid]
    jump = max(np.abs(np.diff(lev, axis=0)).max(), np.abs(np.diff(lev, axis=1)).max())
    check(jump <= 1, "%s: 2:1 balance across edges (max level jump %d)" % (tag, jump))

    # The finest width in the channels: centre lines and both walls, every cell touching the point.
    def level_at(x, y):
        i = min(int(x / hx), grid.shape[1] - 1)
        j = min(int(y / hy), grid.shape[0] - 1)
        cells = {grid[jj, ii] for jj in (j - 1, j, j + 1) for ii in (i - 1, i, i + 1)
                 if 0 <= jj < grid.shape[0] and 0 <= ii < grid.shape[1]}
        return min(m["level"][c] for c in cells
                   if m["lo"][c][0] - 1e-12 <= x <= m["hi"][c][0] + 1e-12 and m["lo"][c][1] - 1e-12 <= y <= m["hi"][c][1] + 1e-12)

    nu, nl = normals
    bad, total = 0, 0
    for k, (p, q) in enumerate(centre):
        d = q - p
        n = np.array([-d[1], d[0]]) / np.linalg.norm(d)
        for t in np.linspace(0.0, 1.0, 200):
            for off in (-0.5 * A, 0.0, 0.5 * A):
                x = p + t * d + off * n
                if not (0 <= x[0] <= L and 0 <= x[1] <= H):
                    continue
                total += 1
                bad += level_at(*x) != finest
    check(bad == 0, "%s: finest width on %d points of the channels' centre lines and walls (%d not)" % (tag, total, bad))
    far = [(8e-3, 4.5e-3), (8e-3, 0.5e-3), (5e-3, 4.0e-3), (5e-3, 1.0e-3)]
    levels_far = [level_at(*p) for p in far]
    check(max(levels_far) <= 1, "%s: coarse inside the plates (levels %s)" % (tag, levels_far))

    # Constraints: masters free, weights 1/2 (edge midpoints in 2D), exact for linear fields.
    cnode, coff, cmas, cw = m["cnode"], m["coff"], m["cmas"], m["cw"]
    check(len(cnode) > 0, "%s: %d hanging nodes" % (tag, len(cnode)))
    check(not np.isin(cmas, cnode).any(), "%s: no master is constrained" % tag)
    check(np.all(np.diff(coff) == 2) and np.allclose(cw, 0.5, atol=0, rtol=0), "%s: 2 masters with weights 1/2" % tag)
    P = m["points"]
    f = 0.3 + 100.0 * P[:, 0] - 70.0 * P[:, 1]
    owner = np.repeat(np.arange(len(cnode)), np.diff(coff))
    fc = np.bincount(owner, weights=cw * f[cmas], minlength=len(cnode))
    err = np.abs(fc - f[cnode]).max() if len(cnode) else 0.0
    check(err <= 1e-14, "%s: constraints reproduce a linear field (max error %.2e)" % (tag, err))
    # Continuity of the constrained Q1 interpolant across every hanging edge, evaluated in units of
    # the finest grid (node coordinates are integers there) so that the test adds no round-off.
    rng = np.random.default_rng(1)
    u = rng.uniform(-1, 1, len(P))
    u[cnode] = np.bincount(owner, weights=cw * u[cmas], minlength=len(cnode))
    G = np.rint(P[:, :2] / np.array([hx, hy]))
    check(np.abs(G - P[:, :2] / np.array([hx, hy])).max() < 1e-6, "%s: nodes on the finest lattice" % tag)
    mg = dict(quads=m["quads"], lo=G[m["quads"]].min(axis=1), hi=G[m["quads"]].max(axis=1))
    def worst_jump(v):
        worst = 0.0
        for k in range(len(cnode)):
            a, b = G[cmas[coff[k]]], G[cmas[coff[k] + 1]]
            e = b - a
            nrm = np.array([-e[1], e[0]]) / np.linalg.norm(e)
            for t in (0.125, 0.375, 0.5, 0.6875, 0.9375):
                x = a + t * e
                vals = []
                for side in (-1, 1):
                    z = x + side * 0.25 * nrm
                    if not (0 < z[0] < grid.shape[1] and 0 < z[1] < grid.shape[0]):
                        continue
                    vals.append(q1(mg, grid[int(z[1]), int(z[0])], v, x[0], x[1]))
                if len(vals) == 2:
                    worst = max(worst, abs(vals[0] - vals[1]))
        return worst

    worst = worst_jump(u)
    raw = worst_jump(rng.uniform(-1, 1, len(P)))
    check(raw > 1e-2, "%s: (control: without the constraints the interpolant jumps by %.2g)" % (tag, raw))
    check(worst < 1e-13, "%s: Q1 interpolant continuous across the hanging edges (max jump %.2e)" % (tag, worst))

    # Regions and boundaries with the coarse measures; boundary facets outward.
    area = np.prod(m["hi"][:, :2] - m["lo"][:, :2], axis=1)
    check(set(m["regions"]) == {"domain"} and len(m["regions"]["domain"]) == len(m["quads"]),
          "%s: region domain holds every cell" % tag)
    check(abs(area[m["regions"]["domain"]].sum() - L * H) < 1e-12 * L * H, "%s: area of domain = %g m^2" % (tag, L * H))
    seg = m["points"][m["lines"]]
    length = np.linalg.norm(seg[:, 1] - seg[:, 0], axis=1)
    want = {"left": H, "right": H, "bottom": L, "top": L}
    check(set(m["boundaries"]) == set(want), "%s: boundaries %s" % (tag, sorted(m["boundaries"])))
    for name, w in want.items():
        ids = m["boundaries"].get(name, np.zeros(0, int))
        check(len(ids) > 0 and abs(length[ids].sum() - w) < 1e-12 * w, "%s: boundary %s: %d facets, length %g m"
              % (tag, name, len(ids), length[ids].sum() if len(ids) else 0))
    t = seg[:, 1, :2] - seg[:, 0, :2]
    outward = np.stack([t[:, 1], -t[:, 0]], axis=1)
    mid = 0.5 * (seg[:, 0, :2] + seg[:, 1, :2]) - np.array([L / 2, H / 2])
    check(np.all((outward * mid).sum(axis=1) > 0), "%s: boundary facets oriented outward" % tag)
    ind = m["indicator"]
    check(len(ind) == nodes and np.all(np.isfinite(ind)), "%s: point field indicator on every node" % tag)
    return nodes, uniform


def main():
    bodies, centre, normals = layout()
    coarse = os.path.join(TMP, "coarse.h5")
    run("box-mesh", "--quiet", "--size", "%g,%g" % (L, H), "--cells", "%d,%d" % (NX, NY), "-o", coarse)
    solid = os.path.join(TMP, "solid.h5")
    ns, nt = write_solid(solid, bodies)
    print("solid: %d nodes, %d triangles (upper plate, wedge, lower plate)" % (ns, nt))

    out = os.path.join(TMP, "refined.h5")
    r, dt = run("refine-by-indicator", coarse, solid, "-o", out, "--levels", LEVELS,
                "--indicator-threshold", THRESHOLD, "--quiet")
    print(r.stdout.strip().splitlines()[-1])
    print("wall time %.2f s" % dt)
    m = load(out)
    check(np.all((m["indicator"] >= 0) & (m["indicator"] <= 1)), "coverage indicator in [0, 1]")
    check_mesh("coverage", m, centre, normals)

    # The dual indicator T.1 also works (its values may leave [0, 1]).
    out_d = os.path.join(TMP, "refined_dual.h5")
    r, dt = run("refine-by-indicator", coarse, solid, "-o", out_d, "--levels", LEVELS,
                "--indicator-threshold", THRESHOLD, "--indicator", "dual", "--quiet")
    md = load(out_d)
    print("dual: %s (%.2f s); T.1 range [%.3f, %.3f]" % (r.stdout.strip().splitlines()[-1], dt, md["indicator"].min(),
                                                         md["indicator"].max()))
    check(int(md["level"].max()) == LEVELS, "dual: finest level reached")

    # --solid-region: the wedge alone leaves the whole box but the wedge as "void".
    out_w = os.path.join(TMP, "refined_wedge.h5")
    run("refine-by-indicator", coarse, solid, "-o", out_w, "--levels", 1, "--indicator-threshold", THRESHOLD,
        "--solid-region", "wedge", "--quiet")
    mw = load(out_w)
    check(mw["level"].max() == 1 and (mw["level"] == 0).sum() < 30,
          "--solid-region wedge: only cells inside the wedge stay coarse (%d of %d coarse cells)"
          % ((mw["level"] == 0).sum(), NX * NY))

    # --indicator cut (issue 19): the cells that carry wall and the fluid near them, never the rock.
    def load_cut(path):
        with h5py.File(path, "r") as f:
            pts, quads = f["mesh/points"][:], f["mesh/cells/quadrilateral/connectivity"][:]
            q = pts[quads]
            area = (q[:, :, 0].max(1) - q[:, :, 0].min(1)) * (q[:, :, 1].max(1) - q[:, :, 1].min(1))
            return dict(state=f["fields/cut_state"][:].ravel().astype(int), frac=f["fields/fluid_fraction"][:].ravel(),
                        level=f["fields/level"][:].ravel().astype(int), area=area, nodes=len(pts),
                        has_indicator="fields/indicator" in f)
    out_c = os.path.join(TMP, "refined_cut.h5")
    r, dt = run("refine-by-indicator", coarse, solid, "-o", out_c, "--levels", LEVELS, "--indicator", "cut", "--quiet")
    mc = load_cut(out_c)
    shoelace = lambda P: 0.5 * abs(sum(P[i][0] * P[i - 1][1] - P[i - 1][0] * P[i][1] for i in range(len(P))))
    fluid_area = L * H - sum(shoelace(b) for b in bodies.values())
    got = float((mc["frac"] * mc["area"]).sum())
    print("cut: %s (%.2f s); fluid area %.6e m^2 (polygons %.6e), nodes %d vs %d (coverage)"
          % (r.stdout.strip().splitlines()[-1], dt, got, fluid_area, mc["nodes"], len(m["points"])))
    check(abs(got - fluid_area) < 1e-9 * L * H, "cut: the fluid fractions integrate to the fluid area (%.3e)" % (got - fluid_area))
    check(np.all(mc["level"][mc["state"] == 1] == LEVELS), "cut: every cell that carries wall is at the finest level")
    check(np.all(mc["level"][mc["state"] == 0] == LEVELS), "cut, --wall-layers all: every fluid cell is at the finest level")
    n_solid_fine = lambda mm, st: int(((mm["level"] == LEVELS) & st).sum())
    fine_solid_cov = int(((m["level"] == LEVELS) & np.all(m["indicator"][m["quads"]] > 1 - 1e-12, axis=1)).sum())
    check(n_solid_fine(mc, mc["state"] == 2) < fine_solid_cov and mc["nodes"] < 0.9 * len(m["points"]),
          "cut: fewer finest cells inside the rock (%d vs %d with coverage) and >= 10 %% fewer nodes (%d vs %d)"
          % (n_solid_fine(mc, mc["state"] == 2), fine_solid_cov, mc["nodes"], len(m["points"])))
    check(not mc["has_indicator"], "cut: no point indicator written (cell fields cut_state, fluid_fraction)")
    out_c1 = os.path.join(TMP, "refined_cut1.h5")
    run("refine-by-indicator", coarse, solid, "-o", out_c1, "--levels", LEVELS, "--indicator", "cut",
        "--wall-layers", 1, "--quiet")
    mc1 = load_cut(out_c1)
    check(np.all(mc1["level"][mc1["state"] == 1] == LEVELS) and mc1["nodes"] < mc["nodes"],
          "cut, --wall-layers 1: walls at the finest level, fewer nodes (%d vs %d)" % (mc1["nodes"], mc["nodes"]))

    # The geometry engineer's scene, when available.
    # surf2solid is part of every build: missing or failing, it is a failure (never a skip).
    s2s = os.path.join(BIN, "surf2solid")
    check(os.path.exists(s2s), "surf2solid is in " + BIN)
    if os.path.exists(s2s):
        solid2 = os.path.join(TMP, "solid_s2s.h5")
        r = subprocess.run([s2s, "--scene", "benchmark2d", "--quiet", "-o", solid2], capture_output=True, text=True)
        if r.returncode == 0:
            out2 = os.path.join(TMP, "refined_s2s.h5")
            r, dt = run("refine-by-indicator", coarse, solid2, "-o", out2, "--levels", LEVELS,
                        "--indicator-threshold", THRESHOLD, "--quiet")
            print("surf2solid: " + r.stdout.strip().splitlines()[-1])
            check_mesh("surf2solid benchmark2d", load(out2), centre, normals)
        else:
            check(False, "surf2solid --scene benchmark2d: exit %d: %s" % (r.returncode, r.stderr.strip()))

    # Exit codes and --help.
    r, _ = run("refine-by-indicator", "--help")
    check("--indicator-threshold" in r.stdout and "--levels" in r.stdout and "--solid-region" in r.stdout,
          "--help lists the options")
    for args, what in [((coarse, solid, "-o", out, "--indicator-threshold", 0.5), "missing --levels"),
                       ((coarse, solid, "-o", out, "--levels", 2), "missing --indicator-threshold"),
                       ((coarse, solid, "-o", out, "--levels", 2, "--indicator-threshold", 1.5), "threshold > 1"),
                       ((coarse, solid, "-o", out, "--levels", 2, "--indicator-threshold", 0.5, "--indicator", "x"),
                        "unknown --indicator"),
                       ((coarse, solid, "-o", out, "--levels", 1, "--indicator-threshold", 0.5, "--solid-region", "x"),
                        "unknown region"),
                       ((solid, solid, "-o", out, "--levels", 1, "--indicator-threshold", 0.5), "triangle fluid mesh"),
                       ((coarse, solid, "-o", out, "--levels", 1, "--indicator", "cut", "--refine-threshold", 0.5),
                        "--refine-threshold with --indicator cut"),
                       ((coarse, solid, "-o", out, "--levels", 1, "--indicator-threshold", 0.5, "--wall-layers", 1),
                        "--wall-layers without --indicator cut"),
                       ((coarse, solid, "-o", out, "--levels", 1, "--indicator", "cut", "--wall-layers", -1),
                        "negative --wall-layers")]:
        r, _ = run("refine-by-indicator", *args, expect=None)
        check(r.returncode == 2 and "error" in r.stderr, "exit 2 on %s: %s" % (what, r.stderr.strip()))

    finish()


class RefineByIndicator(unittest.TestCase):
    def test_refine_by_indicator(self):
        main()


if __name__ == "__main__":
    fracfsi_test.main()  # exit 77 (skipped) when every test was skipped

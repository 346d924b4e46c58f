#!/usr/bin/python3
"""surf2solid on its three scenes: closed, outward bodies whose volumes add up (solid + channels =
box for the benchmarks; bodies = box - fracture void for rough3, the void integrated here from the
synth-fracture heightfields), every named boundary non-empty, facets outward, the CSV / point-cloud /
STL inputs, the CI-size timing, exit codes.

Env: FRACFSI_BIN, FRACFSI_TMP. Prints the measured figures."""
import os
import subprocess
import sys
import time
import unittest

import h5py
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from fracfsi_test import check, finish  # noqa: E402

BIN = os.environ.get("FRACFSI_BIN", "build/bin")
TMP = os.path.join(os.environ.get("FRACFSI_TMP", "/tmp"), "geometry_surf2solid")
os.makedirs(TMP, exist_ok=True)


def run(tool, *args, expect=0):
    cmd = [os.path.join(BIN, tool), "--quiet"] + [str(a) for a in args]
    t0 = time.time()
    r = subprocess.run(cmd, capture_output=True, text=True)
    dt = time.time() - t0
    if expect is not None and r.returncode != expect:
        raise AssertionError("%s exited %d (expected %d)\n%s\n%s" % (" ".join(cmd), r.returncode, expect, r.stdout, r.stderr))
    return r, dt


def tmp(name):
    return os.path.join(TMP, name)


def read_mesh(path):
    f = h5py.File(path, "r")
    m = dict(points=f["mesh/points"][:], dim=int(f["mesh"].attrs["dim"]),
             regions={k: f["mesh/regions"][k][:] for k in f["mesh/regions"]},
             boundaries={k: f["mesh/boundaries"][k][:] for k in f["mesh/boundaries"]},
             results={k: float(f["results"][k][()][0]) for k in f["results"]} if "results" in f else {})
    ctype = "triangle" if m["dim"] == 2 else "tetrahedron"
    ftype = "line" if m["dim"] == 2 else "triangle"
    m["cells"] = f["mesh/cells/%s/connectivity" % ctype][:]
    m["facets"] = f["mesh/facets/%s/connectivity" % ftype][:]
    f.close()
    return m


def cell_measures(m):
    p, c = m["points"], m["cells"]
    if m["dim"] == 2:
        a, b, d = p[c[:, 0]], p[c[:, 1]], p[c[:, 2]]
        return 0.5 * ((b[:, 0] - a[:, 0]) * (d[:, 1] - a[:, 1]) - (d[:, 0] - a[:, 0]) * (b[:, 1] - a[:, 1]))
    a = p[c[:, 0]]
    return np.einsum("ij,ij->i", p[c[:, 1]] - a, np.cross(p[c[:, 2]] - a, p[c[:, 3]] - a)) / 6.0


def region_boundary_faces(m, cells):
    """Faces (sorted node tuples) bounding a set of cells once, with the opposite vertex."""
    c = m["cells"][cells]
    k = c.shape[1]
    faces = {}
    for skip in range(k):
        keep = [a for a in range(k) if a != skip]
        for row, opp in zip(np.sort(c[:, keep], axis=1), c[:, skip]):
            key = tuple(row)
            faces[key] = None if key in faces else opp
    return {f: o for f, o in faces.items() if o is not None}


def check_mesh(label, m, expected_regions, expected_boundaries):
    vol = cell_measures(m)
    check(vol.min() > 0, "%s: all %d cells positively oriented (min measure %.3e)" % (label, len(vol), vol.min()))
    check(set(expected_regions) <= set(m["regions"]), "%s: regions %s" % (label, sorted(m["regions"])))
    missing = set(expected_boundaries) - set(m["boundaries"])
    empty = [n for n, ids in m["boundaries"].items() if len(ids) == 0]
    check(not missing and not empty, "%s: %d named boundaries, all non-empty (missing %s, empty %s)"
          % (label, len(m["boundaries"]), sorted(missing), empty))
    # every boundary face of every region is named, and named facets face outward
    named = {}
    for n, ids in m["boundaries"].items():
        for fid in ids:
            named.setdefault(tuple(sorted(m["facets"][fid])), []).append((n, fid))
    p = m["points"]
    bad_orient = unnamed = 0
    for r in expected_regions:
        faces = region_boundary_faces(m, m["regions"][r])
        for key, opp in faces.items():
            if key not in named:
                unnamed += 1
                continue
            fid = named[key][0][1]
            f = m["facets"][fid]
            if m["dim"] == 2:
                t, w = p[f[1]] - p[f[0]], p[opp] - p[f[0]]
                inside_left = t[0] * w[1] - t[1] * w[0] > 0
                bad_orient += not inside_left
            else:
                n = np.cross(p[f[1]] - p[f[0]], p[f[2]] - p[f[0]])
                bad_orient += np.dot(n, p[opp] - p[f[0]]) >= 0
    check(unnamed == 0 and bad_orient == 0, "%s: every body boundary face named (%d unnamed), outward (%d inward)"
          % (label, unnamed, bad_orient))
    for r in expected_regions:
        faces = region_boundary_faces(m, m["regions"][r])
        if m["dim"] == 3:
            # closed and consistently oriented: sum of outward area vectors vanishes, divergence volume matches
            s = np.zeros(3)
            dv = 0.0
            for key, opp in faces.items():
                f = np.array(key)
                n = np.cross(p[f[1]] - p[f[0]], p[f[2]] - p[f[0]])
                if np.dot(n, p[opp] - p[f[0]]) > 0:
                    n = -n
                s += n / 2
                dv += np.dot(p[f[0]], n) / 6
            v = vol[m["regions"][r]].sum()
            check(np.linalg.norm(s) < 1e-9 * v ** (2 / 3) and abs(dv - v) < 1e-9 * v,
                  "%s: %s closed (|sum n dA| = %.1e) and oriented (divergence volume %.12e vs %.12e)"
                  % (label, r, np.linalg.norm(s), dv, v))
        for k in ("closed", "outward"):
            key = "check_%s_%s" % (k, r)
            if key in m["results"]:
                check(m["results"][key] == 1, "%s: %s reported %s (CGAL)" % (label, r, k))
        key = "check_self_intersecting_" + r
        if key in m["results"]:
            check(m["results"][key] == 0, "%s: %s free of self-intersections (CGAL)" % (label, r))
    return vol


BENCH_BOUNDARIES = ["top", "bottom", "left", "right", "upper_plate_fracture", "wedge_upper_fracture",
                    "wedge_lower_fracture", "lower_plate_fracture"]
BODIES = ["upper_plate", "wedge", "lower_plate"]

def main():
    # 1. benchmark2d: solid + body-fitted channels = 10 mm x 5 mm.
    r, dt = run("surf2solid", "--scene", "benchmark2d", "-o", tmp("b2.h5"), "--fluid-mesh", tmp("b2f.h5"))
    print("     benchmark2d: %.2f s: %s" % (dt, r.stdout.strip()))
    s, fl = read_mesh(tmp("b2.h5")), read_mesh(tmp("b2f.h5"))
    vs = check_mesh("benchmark2d solid", s, BODIES, BENCH_BOUNDARIES)
    vf = check_mesh("benchmark2d fluid", fl, ["fluid"], ["inlet", "outlet", "walls"])
    box = 0.01 * 0.005
    err = abs(vs.sum() + vf.sum() - box) / box
    check(err < 1e-6, "benchmark2d: solid %.10e + fluid %.10e = box %.10e m^2, relative error %.2e"
          % (vs.sum(), vf.sum(), box, err))
    inlet = fl["points"][fl["facets"][fl["boundaries"]["inlet"]]]
    outlet = fl["points"][fl["facets"][fl["boundaries"]["outlet"]]]
    check(np.all(abs(inlet[..., 0]) < 1e-15) and np.all(abs(outlet[..., 0] - 0.01) < 1e-15),
          "benchmark2d: inlet at x = 0 (%d segments, two channels), outlet at x = 10 mm" % len(inlet))
    y_in = inlet[..., 1]
    check(y_in.min() < 0.0025 < y_in.max() and not np.any((y_in > 0.0014) & (y_in < 0.0034)),
          "benchmark2d: the inlet is two separate branch mouths")

    # 2. benchmark3d (CI size): solid + body-fitted channels = 10 x 5 x 5 mm^3.
    r, dt = run("surf2solid", "--scene", "benchmark3d", "-o", tmp("b3.h5"), "--fluid-mesh", tmp("b3f.h5"),
                "--h-fracture", "4e-4", "--h-far", "1e-3", "--h-fluid", "2e-4")
    print("     benchmark3d: %.2f s: %s" % (dt, r.stdout.strip()))
    s, fl = read_mesh(tmp("b3.h5")), read_mesh(tmp("b3f.h5"))
    vs = check_mesh("benchmark3d solid", s, BODIES, BENCH_BOUNDARIES + ["front", "back"])
    vf = check_mesh("benchmark3d fluid", fl, ["fluid"], ["inlet", "outlet", "walls", "front", "back"])
    box = 0.01 * 0.005 * 0.005
    err = abs(vs.sum() + vf.sum() - box) / box
    check(err < 1e-6, "benchmark3d: solid %.10e + fluid %.10e = box %.10e m^3, relative error %.2e"
          % (vs.sum(), vf.sum(), box, err))
    check(dt < 60, "benchmark3d CI size meshed in %.1f s (< 60 s)" % dt)

    # 3. rough3 (CI size): three synth-fracture pairs sharing the upper surface (same --seed).
    LX, LY, LZ, H = 0.024, 0.011, 0.011, 5e-4
    common = ["--size", "%g,%g" % (LX, LY), "--grid", "49,23", "--roughness-std", "2e-4", "--mismatch-length", "2e-3",
              "--transition-length", "1e-3", "--mean-aperture", "5e-4", "--seed", "11"]
    files = []
    for name, ls in (("main", 12), ("upper", 13), ("lower", 14)):
        run("synth-fracture", *common, "--lower-seed", ls, "-o", tmp(name + ".h5"))
        files.append(tmp(name + ".h5"))
    scene = ["--scene", "rough3", "--size", "%g,%g,%g" % (LX, LY, LZ), "--h-fracture", H, "--h-far", "2e-3"]
    r, dt = run("surf2solid", *(scene + files + ["-o", tmp("r3.h5")]))
    print("     rough3: %.2f s: %s" % (dt, r.stdout.strip()))
    check(dt < 60, "rough3 CI size meshed in %.1f s (< 60 s)" % dt)
    R3_BOUNDARIES = ["top", "bottom", "left", "right", "front", "back", "top_body_fracture", "wedge_upper_fracture",
                     "wedge_lower_fracture", "wedge_tip", "bottom_body_fracture"]
    R3_BODIES = ["top_body", "wedge", "bottom_body"]
    m = read_mesh(tmp("r3.h5"))
    vol = check_mesh("rough3", m, R3_BODIES, R3_BOUNDARIES)


    def surfaces(path):
        with h5py.File(path, "r") as f:
            nx, ny = (int(v) for v in f["surface"].attrs["grid"])
            return f["fields/upper"][:].reshape(ny, nx), f["fields/lower"][:].reshape(ny, nx)


    # The void, independently: heights of the four rough faces from the documented layout
    # (docs/geometry.md), integrated piecewise linearly on the grid triangles (00,10,11), (00,11,01).
    U, L = surfaces(files[0])
    Uu, Lu = surfaces(files[1])
    Ul, Ll = surfaces(files[2])
    a_main, a_up, a_low = U - L, Uu - Lu, Ul - Ll
    a_min = 1e-5
    check(min(a_main.min(), a_up.min(), a_low.min()) > a_min,
          "rough3 inputs: no contact (smallest aperture %.3e m > min-aperture), so no gap is raised"
          % min(a_main.min(), a_up.min(), a_low.min()))
    ny, nx = U.shape
    x = np.linspace(0, LX, nx)[None, :]
    xi = 0.4 * LX
    tu = tl = np.tan(np.radians(15))
    cu = LZ / 2 + np.maximum(0, xi - x) * tu
    cl = LZ / 2 - np.maximum(0, xi - x) * tl
    T, B = cu + U, cl + L
    Wu, Wl = T - a_up, B + a_low
    thick = (Wu - Wl).min(axis=0)
    itip = -1
    for i in range(nx):
        if x[0, i] > xi + 1e-12 or thick[i] < 2 * H:
            break
        itip = i
    x_tip = m["results"]["wedge_tip_x"]
    check(abs(x[0, itip] - x_tip) < 1e-12, "rough3: wedge tip at x = %.4g mm (recomputed %.4g mm)" % (1e3 * x_tip, 1e3 * x[0, itip]))
    dx, dy = LX / (nx - 1), LY / (ny - 1)


    def integral(v, i1):
        v = v[:, : i1 + 1]
        return dx * dy / 6 * np.sum(2 * v[:-1, :-1] + v[:-1, 1:] + 2 * v[1:, 1:] + v[1:, :-1])


    void = integral(T - B, nx - 1) - integral(Wu - Wl, itip)
    box = LX * LY * LZ
    bodies = sum(vol[m["regions"][b]].sum() for b in R3_BODIES)
    err = abs(bodies - (box - void)) / box
    check(err < 1e-6, "rough3: bodies %.10e m^3 = box %.10e - void %.10e, relative error %.2e"
          % (bodies, box, void, err))
    check(abs(m["results"]["void_volume"] - void) < 1e-9 * box, "rough3: reported void volume %.10e m^3" % m["results"]["void_volume"])
    for b, ref in (("top_body", integral(LZ - T, nx - 1)), ("wedge", integral(Wu - Wl, itip)), ("bottom_body", integral(B, nx - 1))):
        v = vol[m["regions"][b]].sum()
        check(abs(v - ref) < 1e-9 * box, "rough3: %s volume %.10e m^3 (heightfields %.10e)" % (b, v, ref))
    # the top body's fracture face is the heightfield T at its grid nodes
    p = m["points"]
    nodes = np.unique(m["facets"][m["boundaries"]["top_body_fracture"]])
    i = np.rint(p[nodes, 0] / dx).astype(int)
    j = np.rint(p[nodes, 1] / dy).astype(int)
    check(len(nodes) == nx * ny and np.abs(p[nodes, 2] - T[j, i]).max() < 1e-15,
          "rough3: top_body_fracture is the heightfield T on all %d grid nodes" % (nx * ny))
    for b in R3_BODIES:
        print("     rough3 %s: %d tets, volume %.6e m^3, min/mean scaled Jacobian %.3f/%.3f" % (
            b, len(m["regions"][b]), vol[m["regions"][b]].sum(), m["results"]["quality_min_" + b],
            m["results"]["quality_mean_" + b]))

    # 4. Other inputs give the same bodies: the main fracture as CSV (x, y, upper, lower), the upper branch as
    # two shuffled x,y,z point files, the lower branch as an ASCII STL and a binary PLY surface.
    pts_y, pts_x = np.meshgrid(np.linspace(0, LY, ny), np.linspace(0, LX, nx), indexing="ij")
    with open(tmp("main.csv"), "w") as f:
        f.write("x,y,z_upper,z_lower\n")
        for a, b, c, d in zip(pts_x.ravel(), pts_y.ravel(), U.ravel(), L.ravel()):
            f.write("%.17g,%.17g,%.17g,%.17g\n" % (a, b, c, d))
    rng = np.random.default_rng(0)
    perm = rng.permutation(nx * ny)
    for name, z in (("up_u.xyz", Uu), ("up_l.xyz", Lu)):
        np.savetxt(tmp(name), np.c_[pts_x.ravel()[perm], pts_y.ravel()[perm], z.ravel()[perm]], fmt="%.17g")


    def write_stl(path, z):
        with open(path, "w") as f:
            f.write("solid s\n")
            P = lambda a, b: (pts_x[a, b], pts_y[a, b], z[a, b])
            for jj in range(ny - 1):
                for ii in range(nx - 1):
                    for tri in ((P(jj, ii), P(jj, ii + 1), P(jj + 1, ii + 1)), (P(jj, ii), P(jj + 1, ii + 1), P(jj + 1, ii))):
                        f.write("facet normal 0 0 1\nouter loop\n")
                        for v in tri:
                            f.write("vertex %.17g %.17g %.17g\n" % v)
                        f.write("endloop\nendfacet\n")
            f.write("endsolid s\n")


    def write_ply(path, z):
        """Binary little-endian PLY: double vertices, uchar/int index lists (quads, split by the reader)."""
        verts = np.c_[pts_x.ravel(), pts_y.ravel(), z.ravel()].astype("<f8")
        idx = lambda jj, ii: jj * nx + ii
        with open(path, "wb") as f:
            f.write(("ply\nformat binary_little_endian 1.0\ncomment fracfsi test\nelement vertex %d\n"
                     "property double x\nproperty double y\nproperty double z\nelement face %d\n"
                     "property list uchar int vertex_indices\nend_header\n" % (len(verts), (nx - 1) * (ny - 1))).encode())
            f.write(verts.tobytes())
            for jj in range(ny - 1):
                for ii in range(nx - 1):
                    f.write(np.uint8(4).tobytes())
                    f.write(np.array([idx(jj, ii), idx(jj, ii + 1), idx(jj + 1, ii + 1), idx(jj + 1, ii)], "<i4").tobytes())


    write_stl(tmp("lo_u.stl"), Ul)
    write_ply(tmp("lo_l.ply"), Ll)
    alt = [tmp("main.csv"), tmp("up_u.xyz") + "," + tmp("up_l.xyz"), tmp("lo_u.stl") + "," + tmp("lo_l.ply")]
    r, dt = run("surf2solid", *(scene + alt + ["-o", tmp("r3_alt.h5")]))
    m2 = read_mesh(tmp("r3_alt.h5"))
    same = all(abs(m2["results"]["volume_" + b] - m["results"]["volume_" + b]) < 1e-12 * box for b in R3_BODIES)
    check(same, "rough3 from CSV + shuffled point clouds + STL/PLY: the same body volumes (%.2f s)" % dt)

    # 5. Fractures in contact: the walls are opened to --min-aperture, the bodies stay valid and disjoint.
    contact = []
    for name, ls in (("cmain", 12), ("cupper", 13), ("clower", 14)):
        run("synth-fracture", *(common[:-8] + ["--mismatch-length", "4e-3", "--transition-length", "2e-3",
                                               "--mean-aperture", "5e-5", "--seed", "11", "--lower-seed", ls]),
            "-o", tmp(name + ".h5"))
        contact.append(tmp(name + ".h5"))
    r, dt = run("surf2solid", *(scene + contact + ["-o", tmp("r3c.h5")]))
    mc = read_mesh(tmp("r3c.h5"))
    vc = cell_measures(mc)
    lifted = mc["results"]["lifted_nodes"]
    ok = all(mc["results"]["check_closed_" + b] == 1 and mc["results"]["check_outward_" + b] == 1 and
             mc["results"]["check_self_intersecting_" + b] == 0 for b in R3_BODIES)
    check(lifted > 0 and ok and vc.min() > 0 and mc["results"]["volume_relative_error"] < 1e-12,
          "rough3 with contact: %d face-grid nodes opened to the minimum gap, bodies valid, bodies + void = box to %.1e"
          % (lifted, mc["results"]["volume_relative_error"]))

    # 6. Bad input: exit 2 with one line naming the file or option.
    r, _ = run("surf2solid", "--scene", "rough3", "--size", "0.05,0.011,0.011", "--h-fracture", H, files[0],
               "-o", tmp("bad.h5"), expect=None)
    check(r.returncode == 2 and "main.h5" in r.stderr and len(r.stderr.strip().splitlines()) == 1,
          "surface smaller than the box: exit %d, '%s'" % (r.returncode, r.stderr.strip()))
    r, _ = run("surf2solid", "--scene", "nope", "-o", tmp("bad.h5"), expect=None)
    check(r.returncode == 2 and "--scene" in r.stderr, "unknown scene: exit %d" % r.returncode)
    r, _ = run("surf2solid", "--scene", "benchmark2d", "--branch-angles", "60,60", "-o", tmp("bad.h5"), expect=None)
    check(r.returncode == 2 and "branch" in r.stderr, "branches out of the box: exit %d, '%s'" % (r.returncode, r.stderr.strip()))
    check(not os.path.exists(tmp("bad.h5")), "no output left behind by failed runs")

    finish()
    print("all surf2solid checks passed")


class Surf2solid(unittest.TestCase):
    def test_surf2solid(self):
        main()


if __name__ == "__main__":
    unittest.main()

"""solve-contact on non-matching meshes (data/meshes/contact/*.geo, meshed here by the gmsh CLI):
contact patch test (2D, 3D), 2D Hertz at three resolutions, gap closure, extremes, failure messages.
Figures are printed (ctest --output-on-failure -V shows them)."""
import math
import os
import subprocess
import unittest

import h5py
import numpy as np

BIN = os.environ.get("FRACFSI_BIN", "build/bin")
SRC = os.environ.get("FRACFSI_SOURCE", os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))
TMP = os.path.abspath(os.path.join(os.environ.get("FRACFSI_TMP", "/tmp"), "contact"))
GEO = os.path.join(SRC, "data", "meshes", "contact")
TOOL = os.path.join(BIN, "solve-contact")
E, NU = 1e10, 0.33


def mesh(geo, dim, **params):
    name = geo.replace(".geo", "") + "".join("_%s%g" % kv for kv in sorted(params.items())) + ".msh"
    out = os.path.join(TMP, name)
    if not os.path.exists(out):
        cmd = ["gmsh", "-%d" % dim, "-format", "msh41", "-v", "1"]
        for k, v in params.items():
            cmd += ["-setnumber", k, repr(float(v))]
        subprocess.run(cmd + [os.path.join(GEO, geo), "-o", out + ".tmp"], check=True, stdout=subprocess.DEVNULL)
        os.replace(out + ".tmp", out)
    return out


def solve(msh, *args, expect=0):
    out = os.path.join(TMP, "out_%d.h5" % (abs(hash((msh,) + args)) % 10**12))
    r = subprocess.run([TOOL, msh, "-o", out, "--quiet"] + list(args), capture_output=True, text=True, timeout=600)
    if r.returncode != expect:
        raise AssertionError("exit %d (expected %d): %s %s\n%s" % (r.returncode, expect, msh, " ".join(args),
                                                                  r.stderr + r.stdout))
    if expect != 0:
        return r
    f = h5py.File(out, "r")
    res = {}
    f["results"].visititems(lambda n, o: res.__setitem__(n, o[()]) if isinstance(o, h5py.Dataset) else None)
    fields = {k: f["fields"][k][()] for k in f["fields"]}
    pts = f["mesh/points"][()]
    bnd = {k: f["mesh/boundaries"][k][()] for k in f["mesh/boundaries"]}
    facets = {}
    for t in f["mesh/facets"]:
        facets[t] = (int(f["mesh/facets"][t].attrs["offset"]), f["mesh/facets"][t]["connectivity"][()])
    f.close()
    return dict(res=res, fields=fields, points=pts, boundaries=bnd, facets=facets, stdout=r.stdout)


def active_penetration(o, pair):
    """max over the active contact nodes of |g_k - n_k . [u]_k| (the output's deformed gap there), and their count"""
    act = o["fields"]["active"] > 0.5
    gap = o["fields"]["gap"]
    return (float(np.abs(gap[act]).max()) if act.any() else 0.0), int(act.sum())


def boundary_nodes(o, name):
    nodes = set()
    for fid in o["boundaries"][name]:
        for off, conn in o["facets"].values():
            if off <= fid < off + len(conn):
                nodes.update(conn[fid - off].tolist())
    return np.array(sorted(nodes))


def patch(dim, delta, extra=(), **params):
    geo = "patch2d.geo" if dim == 2 else "patch3d.geo"
    msh = mesh(geo, dim, **params)
    if dim == 2:
        bc = ["--displace", "bottom=free,0", "--displace", "left=0,free", "--displace", "top=free,%r" % -delta]
    else:
        bc = ["--displace", "bottom=free,0,free", "--displace", "left=0,free,free", "--displace", "front=free,free,0",
              "--displace", "top=free,%r,free" % -delta]
    return solve(msh, *(bc + ["--contact", "lower_top:upper_bottom"] + list(extra)))


def closed_form(dim, delta, gap=0.0, E1=E, E2=E, nu=NU):
    c = (1 - nu * nu) if dim == 2 else 1.0
    return max(0.0, delta - gap) / (0.5 * c / E1 + 0.5 * c / E2)


class PatchTest(unittest.TestCase):
    def check_uniform(self, o, p, h, label, geometric_gap=False, uniform=1e-8):
        """Pressure uniform to 1e-8 and equal to the closed form p; no penetration beyond 1e-10 h.
        geometric_gap: p depends on delta - gap, and the gap is known to a few ulps of the coordinates."""
        P = o["fields"]["contact_pressure"]
        act = o["fields"]["active"] > 0.5
        nodes = boundary_nodes(o, "upper_bottom")
        self.assertTrue(act[nodes].all(), label + ": every non-mortar node active")
        mean = P[nodes].mean()
        spread = (P[nodes].max() - P[nodes].min()) / mean
        dev = abs(mean - p) / p
        pen = o["res"]["max_penetration/lower_top:upper_bottom"][0]
        pen_active, _ = active_penetration(o, "lower_top:upper_bottom")
        print("%s: pressure %.12g .. %.12g (closed form %.12g), uniform to %.2e, off the closed form by %.2e, "
              "max penetration %.2e h, at the active nodes |penetration| <= %.2e h, %d Newton iterations" %
              (label, P[nodes].min(), P[nodes].max(), p, spread, dev, pen / h, pen_active / h,
               o["res"]["newton_iterations"][0]))
        self.assertLess(spread, uniform, label)
        tol = 1e-8
        if geometric_gap:  # the gap between coordinates 0.5 and 0.5 + g carries ~4 ulp(0.5) of rounding
            tol += 4 * np.spacing(0.5) * (E / (1 - NU * NU)) / p
        self.assertLess(dev, tol, label)
        self.assertLess(pen, 1e-10 * h, label)
        self.assertLessEqual(pen_active, 1e-10 * h, label + ": |penetration| at every active node")
        return spread

    def test_patch_2d_nonmatching(self):
        o = patch(2, 1e-4, h_lower=0.1, h_upper=0.07)
        self.check_uniform(o, closed_form(2, 1e-4), 0.07, "patch 2D (h 0.1 / 0.07)")
        F = o["res"]["contact_force/lower_top:upper_bottom"]
        R = o["res"]["reaction/top"]
        self.assertAlmostEqual(F[1] / closed_form(2, 1e-4), 1.0, delta=1e-8)
        self.assertAlmostEqual(-R[1] / closed_form(2, 1e-4), 1.0, delta=1e-8)
        self.assertIn("Newton iterations", o["stdout"])

    def test_patch_3d_nonmatching(self):
        o = patch(3, 1e-4, h_lower=0.25, h_upper=0.2)
        self.check_uniform(o, closed_form(3, 1e-4), 0.2, "patch 3D (h 0.25 / 0.2)")
        self.assertAlmostEqual(o["res"]["contact_area/lower_top:upper_bottom"][0], 1.0, delta=1e-10)


class Hertz(unittest.TestCase):
    """Half-cylinder R = 1 on a block, plane strain, same rock both sides, top pushed down by delta."""

    def run_level(self, hc, delta=2e-2):
        msh = mesh("hertz2d.geo", 2, h_contact=hc)
        o = solve(msh, "--displace", "bottom=0,0", "--displace", "top=0,%r" % -delta,
                  "--contact", "block_top:cylinder_surface")
        Estar = 1.0 / (2 * (1 - NU * NU) / E)
        P = o["res"]["contact_force/block_top:cylinder_surface"][1]
        b = math.sqrt(4 * P * 1.0 / (math.pi * Estar))
        p0 = 2 * P / (math.pi * b)
        nodes = boundary_nodes(o, "cylinder_surface")
        act = nodes[o["fields"]["active"][nodes] > 0.5]
        x = o["points"][act, 0]
        p = o["fields"]["contact_pressure"][act]
        # fit p^2 = p0^2 (1 - x^2 / b^2) over the active nodes
        A = np.vstack([np.ones_like(x), x * x]).T
        c = np.linalg.lstsq(A, p * p, rcond=None)[0]
        p0_fit, b_fit = math.sqrt(c[0]), math.sqrt(-c[0] / c[1])
        it = int(o["res"]["newton_iterations"][0])
        pen = o["res"]["max_penetration/block_top:cylinder_surface"][0]
        pen_active, _ = active_penetration(o, "block_top:cylinder_surface")
        return dict(hc=hc, P=P, b=b, p0=p0, b_fit=b_fit, p0_fit=p0_fit, pmax=p.max(), it=it, n=len(o["points"]),
                    active=len(act), pen=pen, pen_active=pen_active)

    def test_hertz_refinement(self):
        # five levels, 16x refinement of the contact mesh; accuracy asserted at h = 0.01 and finest < coarsest
        levels = [self.run_level(hc) for hc in (0.04, 0.02, 0.01, 0.005, 0.0025)]
        print("Hertz 2D, R = 1, E = %g, nu = %g (E* = %.4g):" % (E, NU, E / (2 * (1 - NU * NU))))
        print("  h_contact  nodes  P (N/m)     b_Hertz   b_fit     err_b   p0_Hertz   p0_fit     err_p0  "
              "max p     iterations  max penetration / h  max |penetration| active / h")
        for L in levels:
            L["eb"] = abs(L["b_fit"] / L["b"] - 1)
            L["ep"] = abs(L["p0_fit"] / L["p0"] - 1)
            print("  %-9g  %-5d  %.4e  %.5f  %.5f  %5.2f%%  %.4e  %.4e  %5.2f%%  %.4e  %-10d  %-19.1e  %.1e" %
                  (L["hc"], L["n"], L["P"], L["b"], L["b_fit"], 100 * L["eb"], L["p0"], L["p0_fit"], 100 * L["ep"],
                   L["pmax"], L["it"], L["pen"] / L["hc"], L["pen_active"] / L["hc"]))
        its = [L["it"] for L in levels]
        # growth per halving of h: least-squares slope of the count against log2(1/h)
        x = np.log2(levels[0]["hc"] / np.array([L["hc"] for L in levels]))
        slope = float(np.polyfit(x, np.array(its, dtype=float), 1)[0])
        print("  Newton iterations per level (h = %s): %s; trend %+.2f per halving of h" %
              (", ".join("%g" % L["hc"] for L in levels), ", ".join(str(i) for i in its), slope))
        mid = levels[2]
        self.assertLess(mid["eb"], 0.05)
        self.assertLess(mid["ep"], 0.05)
        self.assertLess(levels[-1]["eb"] + levels[-1]["ep"], levels[0]["eb"] + levels[0]["ep"])
        for L in levels:
            self.assertLessEqual(L["it"], 15)
            self.assertLess(L["pen"], 1e-10 * L["hc"])
            self.assertLessEqual(L["pen_active"], 1e-10 * L["hc"], "|penetration| at every active node")
        # no growth under refinement (issue 5): the finest level needs no more steps than the coarsest, the
        # counts stay within one step of each other, and their trend is flat (the plain active-set method,
        # without the release extrapolation, grows by about one step per halving: 5, 6, 7 at 0.02 ... 0.005)
        self.assertLessEqual(its[-1], its[0], "Newton iterations grow under refinement: %s" % its)
        self.assertLessEqual(max(its) - min(its), 1, "Newton iterations spread under refinement: %s" % its)
        self.assertLess(slope, 0.25, "Newton iterations grow under refinement: %s (%+.2f per halving)" % (its, slope))


class GapClosure(unittest.TestCase):
    def test_zero_force_then_linear(self):
        g = 1e-3
        rows = []
        for f in (0.0, 0.5, 0.999, 1.001, 1.5, 2.0, 3.0):
            o = patch(2, f * g, gap=g, h_lower=0.1, h_upper=0.07)
            F = o["res"]["contact_force/lower_top:upper_bottom"][1]
            rows.append((f * g, F, closed_form(2, f * g, g), int(o["res"]["newton_iterations"][0])))
            pen_active, _ = active_penetration(o, "lower_top:upper_bottom")
            self.assertLessEqual(pen_active, 1e-10 * 0.07, "|penetration| at every active node, delta %g" % (f * g))
            self.assertLess(o["res"]["max_penetration/lower_top:upper_bottom"][0], 1e-10 * 0.07)
        print("gap closure (gap %g m): delta, contact force, closed form, iterations" % g)
        for r in rows:
            print("  %.4g  %.6g  %.6g  %d" % r)
            if r[0] < g:
                self.assertEqual(r[1], 0.0)
            else:
                self.assertAlmostEqual(r[1] / r[2], 1.0, delta=1e-8)


class Extremes(unittest.TestCase):
    def test_nu_049(self):
        o = patch(2, 1e-4, ["--poisson", "0.49"], h_lower=0.1, h_upper=0.07)
        PatchTest.check_uniform(self, o, closed_form(2, 1e-4, nu=0.49), 0.07, "nu = 0.49")

    def test_stiffness_ratio_1e6(self):
        # a stiff non-mortar body moving almost rigidly: solved for about its mean translation (lib/solid
        # semismooth_newton.hpp), so |K| |u| rounding does not reach the multipliers (softer side as non-mortar: 1e-14)
        o = patch(2, 1e-4, ["--young", "upper=1e16"], h_lower=0.1, h_upper=0.07)
        PatchTest.check_uniform(self, o, closed_form(2, 1e-4, E2=1e16), 0.07, "E_upper / E_lower = 1e6")
        o = patch(2, 1e-4, ["--young", "lower=1e16"], h_lower=0.1, h_upper=0.07)
        PatchTest.check_uniform(self, o, closed_form(2, 1e-4, E1=1e16), 0.07, "E_lower / E_upper = 1e6")

    def test_stiffness_ratio_1e12(self):
        # the largest contrast lib/solid/material.cpp accepts (1e16 is refused, tests/cli/test_bad_input_limits.py)
        o = patch(2, 1e-4, ["--young", "lower=1e14", "--young", "upper=1e2"], h_lower=0.1, h_upper=0.07)
        PatchTest.check_uniform(self, o, closed_form(2, 1e-4, E1=1e14, E2=1e2), 0.07, "E_lower / E_upper = 1e12")

    def test_gaps_1e9_to_1e1(self):
        for g in (1e-9, 1e-7, 1e-5, 1e-3, 1e-1):
            o = patch(2, 2 * g, gap=g, h_lower=0.1, h_upper=0.07)
            PatchTest.check_uniform(self, o, closed_form(2, 2 * g, g), 0.07, "gap %g, delta 2 gap" % g, True)

    def test_far_beyond_closure(self):
        g = 1e-6
        o = patch(2, 1e-2, gap=g, h_lower=0.1, h_upper=0.07)  # 1e4 times the gap, 1% strain
        PatchTest.check_uniform(self, o, closed_form(2, 1e-2, g), 0.07, "delta = 1e4 gap", True)


class FluidForce(unittest.TestCase):
    def test_nodal_forces_reach_the_contact(self):
        """--fluid-force: /fields/force (N/m in 2D) on the upper body's top nodes, total -F in y; the upper
        body rests on the lower one (gap 0, all active) and is held in x by the left roller."""
        msh = mesh("patch2d.geo", 2, h_lower=0.1, h_upper=0.07)
        o = solve(msh, "--displace", "bottom=0,0", "--displace", "left=0,free", "--contact", "lower_top:upper_bottom")
        top = boundary_nodes(o, "top")
        F = 2.5e6
        force = np.zeros((len(o["points"]), 2))
        force[top, 1] = -F / len(top)
        path = os.path.join(TMP, "fluid_force.h5")
        with h5py.File(path, "w") as f:
            d = f.create_dataset("fields/force", data=force)
            d.attrs["location"] = "point"
            d.attrs["units"] = "N/m"
        o = solve(msh, "--displace", "bottom=0,0", "--displace", "left=0,free", "--contact", "lower_top:upper_bottom",
                  "--fluid-force", path)
        Fc = o["res"]["contact_force/lower_top:upper_bottom"]
        R = o["res"]["reaction/bottom"]
        pen_active, n_active = active_penetration(o, "lower_top:upper_bottom")
        self.assertGreater(n_active, 0)
        self.assertLessEqual(pen_active, 1e-10 * 0.07, "|penetration| at every active node")
        print("fluid force %.6g N/m on 'top': contact force %.10g, reaction bottom %.10g" % (F, Fc[1], R[1]))
        self.assertAlmostEqual(Fc[1] / F, 1.0, delta=1e-8)
        self.assertAlmostEqual(R[1] / F, 1.0, delta=1e-8)
        with h5py.File(path, "w") as f:
            f.create_dataset("fields/force", data=force[:-1])
        r = solve(msh, "--displace", "bottom=0,0", "--fluid-force", path, expect=2)
        self.assertIn("/fields/force", r.stderr)


class Failures(unittest.TestCase):
    def test_floating_body_is_named(self):
        msh = mesh("patch2d.geo", 2, gap=1e-3, h_lower=0.1, h_upper=0.07)
        r = solve(msh, "--displace", "bottom=0,0", "--traction", "top=0,-1e6", "--contact", "lower_top:upper_bottom",
                  expect=1)
        print("floating body:", r.stderr.strip())
        self.assertIn("body 2 (region 'upper') is not held against rigid motion", r.stderr)

    def test_projection_finds_nothing(self):
        msh = mesh("patch2d.geo", 2, h_lower=0.1, h_upper=0.07)
        r = solve(msh, "--displace", "bottom=0,0", "--displace", "top=0,0", "--contact", "bottom:top",
                  "--search-distance", "0.1", expect=1)
        print("nothing projected:", r.stderr.strip())
        self.assertIn("'bottom:top'", r.stderr)

    def test_bad_input(self):
        msh = mesh("patch2d.geo", 2, h_lower=0.1, h_upper=0.07)
        r = solve(msh, "--displace", "nowhere=0,0", expect=2)
        self.assertIn("nowhere", r.stderr)
        r = solve(msh, "--displace", "top=0,loose", expect=2)
        self.assertIn("--displace", r.stderr)
        r = solve(msh, "--contact", "lower_top", expect=2)
        self.assertIn("MORTAR:NONMORTAR", r.stderr)


if __name__ == "__main__":
    os.makedirs(TMP, exist_ok=True)
    unittest.main(verbosity=2)

#!/usr/bin/python3
"""solve-reynolds end to end (docs/reynolds.md): --help, the cubic law through the tool on a grid of
constant aperture, a synth-fracture grid (layout, conservation, contact fraction, hydraulic aperture
against the flow rate), with the provenance and the summary line; route (b): a solve-contact output
of two blocks 1 mm apart, the upper one pushed down 0.5 mm (open: the gap is 0.5 mm everywhere, so
the cubic law holds), and pushed into contact (closed everywhere: exit 1).

Env: FRACFSI_BIN, FRACFSI_SOURCE, FRACFSI_TMP."""

import os
import re
import shutil
import subprocess
import sys
import unittest

import h5py
import numpy as np

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "cli"))
import cli_common as cc  # noqa: E402

BC = ["--pressure", "xmin=1000", "--pressure", "xmax=0", "--no-slip", "ymin,ymax"]


def scalar(f, name):
    return float(np.ravel(f[name][()])[0])


class SolveReynolds(cc.ToolTestCase):
    PREFIX = "reynolds"

    @classmethod
    def setUpClass(cls):
        super().setUpClass()
        cls.grid = os.path.join(cls.work, "fracture.h5")
        r = cc.run("synth-fracture", "--size", "0.05,0.04", "--grid", "65,53", "--mean-aperture", "4e-4",
                   "--roughness-std", "2e-4", "--seed", "3", "-o", cls.grid, "--quiet")
        if r.rc != 0:
            cls._failed = True
            raise RuntimeError(r.describe())

    def plates(self, name):
        """The synth grid with the constant aperture 0.3 mm (parallel plates)."""
        plates = os.path.join(self.work, name)
        with h5py.File(self.grid) as f, h5py.File(plates, "w") as g:
            for k in f:
                f.copy(k, g)
            g["fields/aperture"][...] = 3e-4
        return plates

    def test_help(self):
        r = cc.run("solve-reynolds", "--help")
        self.assert_exit(r, 0)
        for opt in ["--pressure", "--no-slip", "--viscosity", "--closed-aperture", "--linear-solver", "--output"]:
            self.assertIn(opt, r.out)

    def test_cubic_law_through_the_tool(self):
        plates = self.plates("plates.h5")
        out = os.path.join(self.work, "plates_flow.h5")
        r = cc.run("solve-reynolds", plates, "-o", out, "--viscosity", "2e-3", *BC)
        self.assert_summary(r, "solve-reynolds", only_line=False)
        with h5py.File(out) as f:
            q = 3e-4 ** 3 * 1000 * 0.04 / (12 * 2e-3 * 0.05)
            self.assertAlmostEqual(scalar(f, "results/flow_rate/xmax") / q, 1.0, delta=1e-10)
            self.assertAlmostEqual(scalar(f, "results/hydraulic_aperture") / 3e-4, 1.0, delta=1e-10)
            self.assertEqual(scalar(f, "results/contact_fraction"), 0.0)

    def test_rough_grid_layout_and_conservation(self):
        out = os.path.join(self.work, "flow.h5")
        r = cc.run("solve-reynolds", self.grid, "-o", out, *BC, "--flow", "reynolds")  # Re a/lambda 18: forced
        self.assert_summary(r, "solve-reynolds", only_line=False)
        self.assertIn("a_h", r.out)
        self.assertTrue(os.path.exists(os.path.join(self.work, "flow.xdmf")))
        with h5py.File(self.grid) as g, h5py.File(out) as f:
            n = 65 * 53
            self.assertEqual(f["fields/pressure"].shape, (n,))
            self.assertEqual(f["fields/flux"].shape, (2 * 64 * 52, 3))
            self.assertEqual(f["fields/pressure"].attrs["units"], "Pa")
            a = g["fields/aperture"][:]
            np.testing.assert_array_equal(f["fields/aperture"][:], a)
            self.assertAlmostEqual(scalar(f, "results/contact_fraction"), np.mean(a <= 0), delta=1e-15)
            qin, qout = scalar(f, "results/flow_rate/xmin"), scalar(f, "results/flow_rate/xmax")
            self.assertGreater(qout, 0)
            self.assertLess(abs(qin + qout), 1e-12 * qout)
            self.assertEqual(scalar(f, "results/flow_rate/ymin"), 0.0)
            ah = scalar(f, "results/hydraulic_aperture")
            self.assertAlmostEqual(ah ** 3, 12 * 1e-3 * qout * 0.05 / (1000 * 0.04), delta=1e-12 * ah ** 3)
            p = f["fields/pressure"][:]
            active = f["fields/active"][:] > 0
            self.assertTrue(np.all(p[active] >= -1e-9) and np.all(p[active] <= 1000 + 1e-9))  # maximum principle
            self.assertLess(scalar(f, "results/residual"), 1e-10)
            self.assertIn("model_decisions", f.attrs)

    def test_validity_decision(self):
        # docs/scene-file.md "Model decisions", reynolds: plates at a small pressure apply (no length
        # scale, no slope), recorded with figures; the rough grid at 1000 Pa (Re a/lambda 18, above the
        # measured threshold; its rms slope 0.15 is below that one) is refused with exit 2 and one line
        # naming the file, nothing written; --flow reynolds forces it.
        plates = self.plates("plates_v.h5")
        out = os.path.join(self.work, "plates_v_flow.h5")
        r = cc.run("solve-reynolds", plates, "-o", out, "--pressure", "xmin=1", "--pressure", "xmax=0")
        self.assert_exit(r, 0)
        self.assertIn("reynolds: applies (auto: Re a/lambda = 0", r.err)
        with h5py.File(out) as f:
            decisions = [d.decode() if isinstance(d, bytes) else str(d) for d in np.ravel(f.attrs["model_decisions"])]
            self.assertTrue(any(d.startswith("reynolds: applies") for d in decisions), decisions)
            q = 3e-4 ** 3 * 1 * 0.04 / (12 * 1e-3 * 0.05)  # the cubic law's q = Q / W, rho q / mu
            self.assertAlmostEqual(scalar(f, "results/model/reynolds") / (1000 * q / 0.04 / 1e-3), 1.0, delta=1e-9)
            self.assertEqual(scalar(f, "results/model/reduced_reynolds"), 0.0)
            self.assertNotIn("results/model/correlation_length", f)
        refused = os.path.join(self.work, "refused.h5")
        r = cc.run("solve-reynolds", self.grid, "-o", refused, *BC)
        self.assert_exit(r, 2)
        self.assertEqual(len(r.err.strip().splitlines()[-1:]), 1)
        self.assertIn(self.grid + ": the local cubic law does not hold here", r.err)
        self.assertIn("--flow reynolds forces it", r.err)
        self.assertFalse(os.path.exists(refused))
        r = cc.run("solve-reynolds", self.grid, "-o", refused, *BC, "--flow", "reynolds")
        self.assert_exit(r, 0)
        self.assertIn("reynolds: outside its validity (forced by --flow reynolds", r.err)
        with h5py.File(refused) as f, h5py.File(self.grid) as g:
            below = re.search(r"--reduced-reynolds-below R\n.*?\(default: ([0-9.eE+-]+)\)",
                              cc.run("solve-reynolds", "--help").out, re.S)
            self.assertGreater(scalar(f, "results/model/reduced_reynolds"), float(below.group(1)))
            self.assertEqual(scalar(f, "results/model/correlation_length"), float(g["surface"].attrs["mismatch_length"]))
        r = cc.run("solve-reynolds", self.grid, "-o", refused, *BC, "--flow", "stokes")
        self.assert_exit(r, 2)

    def test_benchmark3d_channel_network(self):
        # benchmark3d's CI channels (docs/reynolds.md, "benchmark3d"): constant normal aperture a = 0.3 mm
        # on the main plane and both branches (30 and 40 degrees, meeting at x = 2 mm), the box 10 x 0.4 x 5
        # mm: written (the narrow network's chart is x-y) and the closed-form network, to 1e-10.
        a, w, mu, xi, ang = 3e-4, 4e-4, 1e-3, 2e-3, (30.0, 40.0)
        grids = []
        for name, scale in (("main", 1.0), ("upper", np.cos(np.radians(ang[0]))), ("lower", np.cos(np.radians(ang[1])))):
            g = os.path.join(self.work, "b3_%s.h5" % name)
            r = cc.run("synth-fracture", "--size", "0.01,%r" % w, "--grid", "101,5", "--roughness-std", "0",
                       "--mean-aperture", repr(a / scale), "-o", g, "--quiet")
            self.assert_exit(r, 0)
            grids.append(g)
        out = os.path.join(self.work, "b3_net.h5")
        r = cc.run("solve-reynolds", "--scene", "rough3", "--size", "0.01,%r,0.005" % w, "--intersection-x", repr(xi),
                   "--branch-angles", "30,40", *grids, "--viscosity", repr(mu), "--pressure", "upper_left=1",
                   "--pressure", "lower_left=1", "--pressure", "main_right=0", "--no-slip", "front,back", "-o", out)
        self.assert_exit(r, 0)
        c = [a ** 3 * w / (12 * mu * length) for length in (xi / np.cos(np.radians(ang[0])), xi / np.cos(np.radians(ang[1])),
                                                            0.01 - xi)]
        pj = (c[0] + c[1]) / sum(c)  # the junction pressure
        with h5py.File(out) as f:
            q = {k: scalar(f, "results/flow_rate/" + k) for k in ("upper_left", "lower_left", "main_right")}
        self.assertAlmostEqual(q["main_right"] / (c[2] * pj), 1.0, delta=1e-10)
        self.assertAlmostEqual(-q["upper_left"] / (c[0] * (1 - pj)), 1.0, delta=1e-10)
        self.assertAlmostEqual(-q["lower_left"] / (c[1] * (1 - pj)), 1.0, delta=1e-10)

    def contact_state(self, name, push):
        geo = os.path.join(cc.SOURCE, "data", "meshes", "contact", "patch3d.geo")
        msh = os.path.join(self.work, "patch.msh")
        if not os.path.exists(msh):
            subprocess.run(["gmsh", "-3", "-format", "msh41", "-v", "1", "-setnumber", "h_lower", "0.25", "-setnumber",
                            "h_upper", "0.2", "-setnumber", "gap", "1e-3", geo, "-o", msh], check=True,
                           stdout=subprocess.DEVNULL)
        out = os.path.join(self.work, name)
        r = cc.run("solve-contact", msh, "-o", out, "--displace", "bottom=free,0,free", "--displace",
                   "left=0,free,free", "--displace", "front=free,free,0", "--displace", "top=free,%r,free" % -push,
                   "--contact", "lower_top:upper_bottom", "--quiet")
        self.assert_exit(r, 0)
        return out

    @unittest.skipIf(shutil.which("gmsh") is None, "gmsh CLI not installed")
    def test_contact_state_route(self):
        state = self.contact_state("open.h5", 5e-4)
        out = os.path.join(self.work, "open_flow.h5")
        r = cc.run("solve-reynolds", state, "-o", out, "--pressure", "xmin=1", "--pressure", "xmax=0")
        self.assert_summary(r, "solve-reynolds", only_line=False)
        self.assertIn("upper_bottom", r.err)  # the aperture decision names the pair
        with h5py.File(out) as f:
            self.assertAlmostEqual(scalar(f, "results/hydraulic_aperture") / 5e-4, 1.0, delta=1e-10)
            self.assertAlmostEqual(scalar(f, "results/flow_rate/xmax") / (5e-4 ** 3 / 12e-3), 1.0, delta=1e-10)
            pos = f["fields/position"][:]
            self.assertLess(np.abs(pos[:, 1] - (0.5 + 1e-3 - 5e-4)).max(), 1e-12)  # the deformed surface
        same = os.path.join(self.work, "open_flow_pair.h5")
        r = cc.run("solve-reynolds", state, "-o", same, "--pressure", "zmin=1", "--pressure", "zmax=0", "--contact",
                   "lower_top:upper_bottom")
        self.assert_exit(r, 0)
        closed = self.contact_state("closed.h5", 2e-3)
        r = cc.run("solve-reynolds", closed, "-o", os.path.join(self.work, "closed_flow.h5"), "--pressure", "xmin=1",
                   "--pressure", "xmax=0")
        self.assert_exit(r, 1)
        self.assertIn("contact", r.err)


    @unittest.skipIf(shutil.which("gmsh") is None, "gmsh CLI not installed")
    def test_contact_state_gap_where_undefined_and_at_round_off(self):
        """Route (b) reads the gap only where the state defines it (/fields/constrained, docs/contact.md):
        the open state with its rim nodes' gap zeroed and marked unconstrained still has a_h = 0.5 mm
        (their neighbours' gap; read as contact the rim would block the inlet); without the field the
        same from 'gap != 0 or active'. Active nodes with a round-off gap (1e-19 m) are contact, not
        open triangles of T ~ 1e-57 that make the matrix singular."""
        state = self.contact_state("open_ext.h5", 5e-4)
        with h5py.File(state) as f:
            nonmortar = f["fields/gap"][:] > 0
            pos = f["mesh/points"][:]
        lo, hi = pos[nonmortar].min(axis=0), pos[nonmortar].max(axis=0)
        rim = nonmortar & ((np.abs(pos[:, 0] - lo[0]) < 1e-9) | (np.abs(pos[:, 2] - hi[2]) < 1e-9))
        self.assertGreater(rim.sum(), 3)

        def variant(name, edit):
            path = os.path.join(self.work, name)
            shutil.copy(state, path)
            with h5py.File(path, "a") as f:
                edit(f)
            out = path[:-3] + "_flow.h5"
            r = cc.run("solve-reynolds", path, "-o", out, "--pressure", "xmin=1", "--pressure", "xmax=0", "--quiet")
            return r, out

        def unconstrained_rim(f):
            f["fields/gap"][rim] = 0.0
            f["fields/constrained"][rim] = 0.0

        def no_field(f):
            f["fields/gap"][rim] = 0.0
            del f["fields/constrained"]

        def read_as_contact(f):
            f["fields/gap"][rim] = 0.0

        for name, edit in (("rim_unconstrained.h5", unconstrained_rim), ("rim_no_field.h5", no_field)):
            r, out = variant(name, edit)
            self.assert_exit(r, 0)
            with h5py.File(out) as f:
                self.assertAlmostEqual(scalar(f, "results/hydraulic_aperture") / 5e-4, 1.0, delta=1e-10, msg=name)
                self.assertEqual(scalar(f, "results/contact_fraction"), 0.0)
        r, out = variant("rim_contact.h5", read_as_contact)  # constrained there, gap 0: contact, the inlet closed
        self.assert_exit(r, 0)
        with h5py.File(out) as f:
            self.assertGreater(scalar(f, "results/contact_fraction"), 0.0)
            self.assertLess(abs(scalar(f, "results/flow_rate/xmax")), 1e-12 * 5e-4 ** 3 / 12e-3)
        band = nonmortar & (pos[:, 0] > lo[0] + 0.4 * (hi[0] - lo[0])) & (pos[:, 0] < lo[0] + 0.6 * (hi[0] - lo[0]))

        def round_off_contact(f):
            f["fields/gap"][band] = 1.0842e-19
            f["fields/active"][band] = 1.0

        r, out = variant("round_off.h5", round_off_contact)  # a band across the flow in contact: no flow
        self.assert_exit(r, 0)
        with h5py.File(out) as f:
            self.assertGreater(scalar(f, "results/contact_fraction"), 0.0)
            self.assertLess(abs(scalar(f, "results/flow_rate/xmax")), 1e-12 * 5e-4 ** 3 / 12e-3)


if __name__ == "__main__":
    unittest.main(verbosity=2)

#!/usr/bin/python3
"""solve-reynolds --scene benchmark2d|benchmark3d end to end (docs/reynolds.md, "benchmark2d",
"benchmark3d"): the scene's channel network built from the layout flags (surf2solid's names and
defaults) against the closed form of three channels (c_k = a^3 D / (12 mu L_k), D = 1 m in 2D, W in
3D; branches L_k = XI / cos(angle), main L - XI), to 1e-10, at the defaults and at other flags;
/results/channel_flow/{main,upper,lower} and its units; the usage errors of the scene flags (exit 2).

Env: FRACFSI_BIN, FRACFSI_SOURCE, FRACFSI_TMP."""

import math
import os
import sys
import unittest

import h5py
import numpy as np

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "cli"))
import cli_common as cc  # noqa: E402


def closed_form(length, depth, a, xi, up, low, mu, dp):
    c = [a ** 3 * depth / (12 * mu * ln) for ln in (xi / math.cos(math.radians(up)), xi / math.cos(math.radians(low)),
                                                    length - xi)]
    pj = (c[0] + c[1]) * dp / sum(c)
    return {"main": c[2] * pj, "upper": c[0] * (dp - pj), "lower": c[1] * (dp - pj)}


class SceneNetwork(cc.ToolTestCase):
    PREFIX = "reynolds_scene"

    def solve(self, name, *flags, mu=1e-3, dp=1.0):
        out = os.path.join(self.work, name)
        r = cc.run("solve-reynolds", *flags, "--viscosity", repr(mu), "--pressure", "inlet=%r" % dp,
                   "--pressure", "outlet=0", "--no-slip", "front,back", "-o", out)
        self.assert_summary(r, "solve-reynolds", only_line=False)
        self.assertIn("channels main", r.out)
        with h5py.File(out) as f:
            q = {k: float(np.ravel(f["results/channel_flow/" + k][()])[0]) for k in ("main", "upper", "lower")}
            units = f["results/channel_flow/main"].attrs["units"]
            outlet = float(np.ravel(f["results/flow_rate/outlet"][()])[0])
            inlet = float(np.ravel(f["results/flow_rate/inlet"][()])[0])
        return q, units.decode() if isinstance(units, bytes) else units, outlet, inlet

    def check(self, q, exact):
        for k in ("main", "upper", "lower"):
            self.assertAlmostEqual(q[k] / exact[k], 1.0, delta=1e-10, msg=k)

    def test_benchmark2d_defaults_and_flags(self):
        q, units, outlet, inlet = self.solve("b2.h5", "--scene", "benchmark2d")
        self.check(q, closed_form(0.01, 1.0, 3e-4, 0.002, 30, 40, 1e-3, 1.0))
        self.assertEqual(units, "m^2/s")
        self.assertAlmostEqual(outlet / q["main"], 1.0, delta=1e-10)  # through the unit depth: per unit depth
        self.assertAlmostEqual(-inlet / (q["upper"] + q["lower"]), 1.0, delta=1e-10)
        q, _, _, _ = self.solve("b2_flags.h5", "--scene", "benchmark2d", "--size", "0.012,0.006", "--aperture", "2e-4",
                                "--intersection-x", "0.003", "--branch-angles", "20,35", mu=2e-3, dp=3.0)
        self.check(q, closed_form(0.012, 1.0, 2e-4, 0.003, 20, 35, 2e-3, 3.0))

    def test_benchmark3d_defaults_and_ci_width(self):
        q, units, _, _ = self.solve("b3.h5", "--scene", "benchmark3d")  # the paper's box, W = 5 mm
        self.check(q, closed_form(0.01, 0.005, 3e-4, 0.002, 30, 40, 1e-3, 1.0))
        self.assertEqual(units, "m^3/s")
        q, _, _, _ = self.solve("b3_ci.h5", "--scene", "benchmark3d", "--size", "0.01,0.0004,0.005")
        self.check(q, closed_form(0.01, 0.0004, 3e-4, 0.002, 30, 40, 1e-3, 1.0))

    def test_usage_errors(self):
        out = os.path.join(self.work, "bad.h5")
        bc = ["--pressure", "inlet=1", "--pressure", "outlet=0", "-o", out]
        for args, names in ((["--scene", "benchmark2d", "x.h5"], ["takes no input"]),
                            (["--scene", "benchmark2d", "--size", "0.01,0.005,0.005"], ["--size"]),
                            (["--scene", "benchmark3d", "--surface-origin", "0,0"], ["--surface-origin"]),
                            (["--scene", "benchmark2d", "--aperture", "-1"], ["--aperture"]),
                            (["--scene", "benchmark2d", "--branch-angles", "80,40"], ["benchmark2d", "branches"]),
                            (["--scene", "rough3", "--aperture", "3e-4", "x.h5"], ["--aperture"]),
                            (["--scene", "channel"], ["--scene", "channel"]),
                            (["--aperture", "3e-4", "x.h5"], ["--aperture", "--scene"]),
                            ([], ["missing input"])):
            r = cc.run("solve-reynolds", *args, *bc)
            self.assert_one_error_line(r, "solve-reynolds", *names)
            self.assertFalse(os.path.exists(out))


if __name__ == "__main__":
    unittest.main()

#!/usr/bin/python3
"""make -f pipelines/rough3.mk MODEL=reynolds at the CI size (docs/reynolds.md, "rough3"): the three
fractures' grids, solve-reynolds --scene rough3 on them; the network's flow is conserved, the
pressure lies between the boundary values, the junction line is shared, and the result is the one a
direct solve-reynolds call gives.

Env: FRACFSI_BIN, FRACFSI_SOURCE, FRACFSI_TMP."""

import os
import subprocess
import sys
import unittest

import h5py
import numpy as np

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "cli"))
import cli_common as cc  # noqa: E402


def scalar(f, name):
    return float(np.ravel(f[name][()])[0])


class Rough3Reynolds(cc.ToolTestCase):
    PREFIX = "reynolds_rough3"

    def test_pipeline(self):
        out = os.path.join(self.work, "r3")
        r = subprocess.run(["make", "-s", "-f", os.path.join(cc.SOURCE, "pipelines", "rough3.mk"), "MODEL=reynolds",
                            "OUT=" + out, "BIN=" + cc.BIN], capture_output=True, text=True, cwd=cc.SOURCE, timeout=120)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        with h5py.File(os.path.join(out, "reynolds.h5")) as f:
            qin, qout = scalar(f, "results/flow_rate/left"), scalar(f, "results/flow_rate/right")
            self.assertGreater(qout, 0)
            self.assertLess(abs(qin + qout), 1e-12 * qout)
            p = f["fields/pressure"][:]
            self.assertTrue(np.all(p >= -1e-12) and np.all(p <= 0.1 + 1e-12))
            pos = f["fields/position"][:]
            xi = 0.4 * 0.012
            line = np.abs(pos[:, 0] - xi) < 1e-12
            self.assertEqual(int(line.sum()), 13)  # one junction line of 13 nodes (ny + 1)
            self.assertLess(np.abs(pos[line, 2] - 0.003).max(), 1e-15)
            decisions = [d.decode() if isinstance(d, bytes) else str(d) for d in np.ravel(f.attrs["model_decisions"])]
            self.assertTrue(any(d.startswith("aperture: rough3 network") for d in decisions), decisions)
        direct = os.path.join(self.work, "direct.h5")
        grids = [os.path.join(out, "fracture_%s.h5" % k) for k in ("main", "upper", "lower")]
        r = cc.run("solve-reynolds", "--scene", "rough3", "--size", "0.012,0.006,0.006", *grids, "--pressure",
                   "left=0.1", "--pressure", "right=0", "-o", direct)
        self.assert_exit(r, 0)
        with h5py.File(direct) as f:
            self.assertEqual(scalar(f, "results/flow_rate/right"), qout)


if __name__ == "__main__":
    unittest.main(verbosity=2)

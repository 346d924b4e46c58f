#!/usr/bin/python3
"""make -f pipelines/rough3.mk MODEL=reynolds at the CI size (docs/reynolds.md, "rough3"): the three
fractures' grids, the solid, a contact solve per load step, and solve-reynolds --scene rough3 on the
grids minus each step's closure. The flow is conserved at every step, falls with the load, the
contact fraction grows; the unloaded step (closure 0) is the plain network's solution, and the
junction line is shared. MODEL=reynolds-fsi (fsi-step --flow reynolds per step) converges and its
Reynolds flow is solve-reynolds' on the same state.

Env: FRACFSI_BIN, FRACFSI_SOURCE, FRACFSI_TMP."""

import csv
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

    def curve(self, model, name, csv_name):
        """Runs pipelines/rough3.mk MODEL=model at the CI size into WORK/name; its curve's rows (steps 0, 1, 2)."""
        out = os.path.join(self.work, name)
        r = subprocess.run(["make", "-s", "-f", os.path.join(cc.SOURCE, "pipelines", "rough3.mk"), "MODEL=" + model,
                            "OUT=" + out, "BIN=" + cc.BIN], capture_output=True, text=True, cwd=cc.SOURCE, timeout=300)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        with open(os.path.join(out, csv_name)) as f:
            rows = list(csv.DictReader(f))
        self.assertEqual([int(x["step"]) for x in rows], [0, 1, 2])  # STEPS = 2 at the CI size
        return out, rows

    def test_closure_curve(self):
        out, rows = self.curve("reynolds", "r3", "reynolds_curve.csv")
        q = [float(x["flow_m3_s"]) for x in rows]
        c = [float(x["contact_fraction"]) for x in rows]
        self.assertTrue(all(a > b for a, b in zip(q, q[1:])), q)  # closing reduces the flow
        self.assertTrue(all(a <= b for a, b in zip(c, c[1:])), c)
        self.assertGreater(c[-1], 0)  # the last step has contact (8e-4 closure, 6e-4 mean aperture)
        for n in range(3):
            with h5py.File(os.path.join(out, "reynolds_%03d.h5" % n)) as f:
                self.assertLess(scalar(f, "results/flow_imbalance"), 1e-12)
                p = f["fields/pressure"][:]
                self.assertTrue(np.all(p >= -1e-12) and np.all(p <= 0.1 + 1e-12))
                decisions = [d.decode() if isinstance(d, bytes) else str(d) for d in np.ravel(f.attrs["model_decisions"])]
                self.assertTrue(any(d.startswith("aperture: rough3 network") and "closure" in d for d in decisions),
                                decisions)
                if n == 0:
                    pos = f["fields/position"][:]
                    line = np.abs(pos[:, 0] - 0.4 * 0.012) < 1e-12
                    self.assertEqual(int(line.sum()), 13)  # one junction line of ny + 1 nodes
                    self.assertLess(np.abs(pos[line, 2] - 0.003).max(), 1e-15)
        # The unloaded step: closure 0 exactly, the network of the grids alone.
        direct = os.path.join(self.work, "direct.h5")
        grids = [os.path.join(out, "fracture_%s.h5" % k) for k in ("main", "upper", "lower")]
        r = cc.run("solve-reynolds", "--scene", "rough3", "--size", "0.012,0.006,0.006", *grids, "--pressure",
                   "left=0.1", "--pressure", "right=0", "--flow", "reynolds", "-o", direct)
        self.assert_exit(r, 0)
        with h5py.File(direct) as f, h5py.File(os.path.join(out, "reynolds_000.h5")) as g:
            self.assertAlmostEqual(scalar(f, "results/flow") / scalar(g, "results/flow"), 1.0, delta=1e-12)


    def test_coupled_closure_curve(self):
        """MODEL=reynolds-fsi: fsi-step --flow reynolds per step (route (b), two-way coupled). Every step
        converges, the flow falls and the contact grows with the load; each state's Reynolds flow is what
        solve-reynolds computes on that state file alone (route (b), the same surface) to 1e-10."""
        out, rows = self.curve("reynolds-fsi", "rfsi", "rfsi_curve.csv")
        q = [float(x["flow_m3_s"]) for x in rows]
        c = [float(x["contact_fraction"]) for x in rows]
        self.assertTrue(all(a > b for a, b in zip(q, q[1:])), q)
        self.assertTrue(all(a <= b for a, b in zip(c, c[1:])) and c[-1] > 0, c)
        self.assertTrue(all(1 <= int(x["coupling_iterations"]) <= 20 for x in rows), rows)
        for n in (0, 1):
            state = os.path.join(out, "rfsi_%03d.h5" % n)
            again = os.path.join(self.work, "again_%d.h5" % n)
            r = cc.run("solve-reynolds", state, "--pressure", "xmin=0.1", "--pressure", "xmax=0", "--no-slip",
                       "ymin,ymax", "--flow", "reynolds", "-o", again)
            self.assert_exit(r, 0)
            with h5py.File(again) as f, h5py.File(state) as g:
                self.assertEqual(int(np.ravel(g["state"].attrs["converged"])[0]), 1)
                self.assertAlmostEqual(scalar(f, "results/flow") / scalar(g, "reynolds/results/flow"), 1.0, delta=1e-10)


if __name__ == "__main__":
    unittest.main(verbosity=2)

#!/usr/bin/python3
"""fsi-step --coupling cut (issue 19, docs/fsi.md "Cut mode") on the scene of test_fsi_step: an
elastic plate clamped at its left end in a channel with free-slip walls and a pressure drop (Stokes).
The plate's faces lie on the fluid grid's lines (the case where the cut jumps under a tiny
displacement unless the deformed solid is snapped onto them, cut_step.cpp).

* The coupling converges to 1e-9 in a few iterations and the plate deflects downstream.
* Momentum balance: the residual-based force on the plate equals dp H in x (the only body that
  resists the pressure drop), to 1e-6, no lift.
* The nodal force (fluid_force, the solid's load) distributes the Nitsche wall flux to the solid
  cells' nodes by the wall points' barycentric coordinates: its sum equals the per-region force that
  FluidSolver computes on its own path (/fluid/results/force) to round-off, and only nodes on the
  plate's boundary carry force.

Env: FRACFSI_BIN, FRACFSI_TMP."""
import os
import sys
import unittest

import h5py
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from fracfsi_test import check, finish, run, scratch  # noqa: E402

tmp = scratch("fsi_step_cut")
L, H, DP = 0.01, 0.005, 1.0
X0, Y0, W, T = 0.003, 0.00225, 0.004, 0.0005
COMMON = ["--displace", "left=0,0", "--young", "1e6", "--poisson", "0.3", "--pressure", "left=%g" % DP,
          "--pressure", "right=0", "--free-slip", "top,bottom", "--stokes", "--coupling", "cut"]


def main():
    run("box-mesh", "--size", "%g,%g" % (L, H), "--cells", "40,20", "-o", tmp("fluid.h5"))
    run("box-mesh", "--size", "%g,%g" % (W, T), "--origin", "%g,%g" % (X0, Y0), "--cells", "24,4", "--simplex",
        "-o", tmp("plate.h5"))
    r = run("fsi-step", tmp("plate.h5"), "--fluid-mesh", tmp("fluid.h5"), "-o", tmp("s1.h5"), *COMMON)
    print(r.stdout.strip())
    with h5py.File(tmp("s1.h5"), "r") as f:
        F = f["results/fluid_force_total"][:]
        it = int(f["results/coupling/iterations"][0])
        steps = f["results/coupling/step_solid"][:], f["results/coupling/step_fluid"][:]
        u = f["fields/displacement"][:]
        fn = f["fields/fluid_force"][:]
        x = f["mesh/points"][:, :2]
        Fr = sum(f["fluid/results/force/" + k][:] for k in f["fluid/results/force"])
    print("cut: fluid force (%.10g, %.3g) N/m, dp H = %.10g; region force (%.10g, %.3g); %d coupling iterations"
          % (F[0], F[1], DP * H, Fr[0], Fr[1], it))
    check(it <= 6 and max(steps[0][-1], steps[1][-1]) <= 1e-9, "cut: converged to 1e-9 in %d iterations" % it)
    check(abs(F[0] - DP * H) <= 1e-6 * DP * H, "cut: momentum balance F_x = dp H within 1e-6 (%.1e)" % abs(F[0] / (DP * H) - 1))
    check(abs(F[1]) <= 1e-6 * DP * H, "cut: no net lift (%.1e N/m)" % F[1])
    check(np.abs(F - Fr).max() <= 1e-12 * DP * H,
          "cut: the nodal forces sum to FluidSolver's region force (%.1e N/m apart)" % np.abs(F - Fr).max())
    on_boundary = (np.abs(x[:, 0] - X0) < 1e-12) | (np.abs(x[:, 0] - X0 - W) < 1e-12) | \
                  (np.abs(x[:, 1] - Y0) < 1e-12) | (np.abs(x[:, 1] - Y0 - T) < 1e-12)
    loaded = np.abs(fn).max(axis=1) > 1e-12 * np.abs(fn).max()  # interior nodes: round-off of the bary only
    check(loaded.any() and not (loaded & ~on_boundary).any(),
          "cut: force only on the plate's boundary nodes (%d of %d loaded)" % (loaded.sum(), on_boundary.sum()))
    check(u[:, 0].max() > 0 and np.abs(u).max() < 1e-3, "cut: the plate deflects downstream (max u_x %.3g m)" % u[:, 0].max())
    # --rigid: one pass, the same force balance.
    run("fsi-step", tmp("plate.h5"), "--fluid-mesh", tmp("fluid.h5"), "-o", tmp("rigid.h5"), "--rigid", *COMMON)
    with h5py.File(tmp("rigid.h5"), "r") as f:
        Fr = f["results/fluid_force_total"][:]
        check(int(f["results/coupling/iterations"][0]) == 1 and abs(Fr[0] - DP * H) <= 1e-6 * DP * H,
              "cut --rigid: one pass, F_x = dp H (%.1e)" % abs(Fr[0] / (DP * H) - 1))
        check(any("cut cells" in d for d in f.attrs["model_decisions"]), "cut: the cut's figures in model_decisions")
    finish()


class FsiStepCut(unittest.TestCase):
    def test_fsi_step_cut(self):
        main()


if __name__ == "__main__":
    unittest.main()

#!/usr/bin/python3
"""fsi-step on a 2D scene: an elastic plate, clamped at its left end, immersed in a channel with
free-slip walls and a pressure drop (Stokes).

* Global momentum balance (exact for the discrete problem): at steady state the only body that
  resists the pressure drop is the solid, so the total fluid force on it, sum_i (B^T y_lambda)_i,
  equals dp * H (N/m) in x, up to the solver tolerances.
* The coupling converges (relative step <= 1e-9) in a few iterations, and the plate deflects in the
  flow direction; a restart from the state file reproduces the same state.
* --rigid runs no solid solve; --max-iterations 1 on a coupled step exits 1 and leaves
  STATE.unconverged.h5 (and no STATE.h5); bad input exits 2 with a one-line error.

Env: FRACFSI_BIN, FRACFSI_TMP."""
import os
import sys
import unittest

import h5py
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from fracfsi_test import check, finish, run, scratch  # noqa: E402

tmp = scratch("fsi_step")
L, H, DP = 0.01, 0.005, 1.0


COMMON = ["--displace", "left=0,0", "--young", "1e6", "--poisson", "0.3",
          "--pressure", "left=%g" % DP, "--pressure", "right=0", "--free-slip", "top,bottom", "--stokes",
          "--coupling", "penalty", "--penalty", "1e-10"]


def main():
    # 1. Meshes: the fluid box (quadrilaterals) and a plate (triangles) across the middle of it.
    run("box-mesh", "--size", "%g,%g" % (L, H), "--cells", "40,20", "-o", tmp("fluid.h5"))
    run("box-mesh", "--size", "0.004,0.0005", "--origin", "0.003,0.00225", "--cells", "24,4", "--simplex",
        "-o", tmp("plate.h5"))
    # 2. A coupled step, its balance, convergence and deflection.
    r = run("fsi-step", tmp("plate.h5"), "--fluid-mesh", tmp("fluid.h5"), "-o", tmp("s1.h5"), *COMMON)
    print(r.stdout.strip())
    with h5py.File(tmp("s1.h5"), "r") as f:
        F = f["results/fluid_force_total"][:]
        steps = f["results/coupling/step_solid"][:], f["results/coupling/step_fluid"][:]
        it = int(f["results/coupling/iterations"][0])
        u = f["fields/displacement"][:]
        has_fluid = "fluid/fields/velocity" in f and "fluid/fields/velocity_old" in f
        step = int(f["state"].attrs["step"])
    print("fluid force on the plate: (%.10g, %.3g) N/m, dp H = %.10g N/m; %d coupling iterations" % (F[0], F[1], DP * H, it))
    print("relative steps solid", steps[0], "fluid", steps[1])
    check(abs(F[0] - DP * H) <= 1e-6 * DP * H, "momentum balance: F_x = dp H within 1e-6 (%.2e)" % (abs(F[0] / (DP * H) - 1)))
    check(abs(F[1]) <= 1e-6 * DP * H, "no net lift on the symmetric plate (%.2e N/m)" % F[1])
    check(it <= 6 and max(steps[0][-1], steps[1][-1]) <= 1e-9, "converged to 1e-9 in %d iterations" % it)
    check(u[:, 0].max() > 0 and np.abs(u).max() < 1e-3, "the plate deflects downstream (max u_x %.3g m)" % u[:, 0].max())
    check(has_fluid and step == 1, "state holds the fluid with its history, /state step = 1")
    # 2b. Aitken relaxation reaches the same fixed point; a fixed factor outside (0, 1] is refused.
    run("fsi-step", tmp("plate.h5"), "--fluid-mesh", tmp("fluid.h5"), "-o", tmp("aitken.h5"), "--relaxation", "aitken",
        *COMMON)
    with h5py.File(tmp("aitken.h5"), "r") as f:
        ua = f["fields/displacement"][:]
        om = f["results/coupling/relaxation"][:]
    check(np.abs(ua - u).max() <= 1e-8 * np.abs(u).max() and om[0] == 1 and np.all((om > 0) & (om <= 1)),
          "--relaxation aitken: same displacement (%.1e rel), factors %s" % (np.abs(ua - u).max() / np.abs(u).max(),
                                                                         np.array2string(om, precision=3)))
    r = run("fsi-step", tmp("plate.h5"), "--fluid-mesh", tmp("fluid.h5"), "-o", tmp("x.h5"), "--relaxation", "1.5",
            *COMMON, expect=2)
    check("--relaxation" in r.stderr, "--relaxation 1.5: exit 2 naming the option")
    # 3. Restart: the next step from the state file, at the same load, stays put.
    run("fsi-step", tmp("s1.h5"), "-o", tmp("s2.h5"), *COMMON)
    with h5py.File(tmp("s2.h5"), "r") as f:
        u2 = f["fields/displacement"][:]
        it2 = int(f["results/coupling/iterations"][0])
    check(np.abs(u2 - u).max() <= 1e-8 * np.abs(u).max() and it2 <= 3,
          "restart at the same load: same displacement (%.2e rel), %d iterations" % (np.abs(u2 - u).max() / np.abs(u).max(), it2))
    # 4. Rigid: no solid solve, one pass, displacement kept (zero).
    r = run("fsi-step", tmp("plate.h5"), "--fluid-mesh", tmp("fluid.h5"), "-o", tmp("rigid.h5"), "--rigid", *COMMON)
    with h5py.File(tmp("rigid.h5"), "r") as f:
        check(int(f["results/coupling/iterations"][0]) == 1 and np.abs(f["fields/displacement"][:]).max() == 0,
              "--rigid: one pass, no displacement")
        check(any("rigid" in d for d in f.attrs["model_decisions"]), "--rigid recorded in model_decisions")
    # 5. A step that cannot converge: exit 1, the last iterate under its own name.
    for p in ("bad.h5", "bad.unconverged.h5"):
        if os.path.exists(tmp(p)):
            os.remove(tmp(p))
    r = run("fsi-step", tmp("plate.h5"), "--fluid-mesh", tmp("fluid.h5"), "-o", tmp("bad.h5"), "--max-iterations", "1",
            *COMMON, expect=1)
    check(not os.path.exists(tmp("bad.h5")) and os.path.exists(tmp("bad.unconverged.h5")),
          "non-converging step: exit 1, bad.unconverged.h5 kept, bad.h5 not written")
    check("did not converge" in r.stderr and r.stderr.count("\n") >= 1, "non-converging step: the message says so")
    # 6. Bad input: exit 2, one line naming what is wrong.
    r = run("fsi-step", tmp("plate.h5"), "-o", tmp("x.h5"), *COMMON, expect=2)
    check("--fluid-mesh" in r.stderr, "first step without --fluid-mesh: exit 2 naming the option")
    r = run("fsi-step", tmp("s1.h5"), "--fluid-mesh", tmp("fluid.h5"), "-o", tmp("x.h5"), *COMMON, expect=2)
    check("--fluid-mesh" in r.stderr, "--fluid-mesh with a state file: exit 2")
    r = run("fsi-step", tmp("s1.h5"), "-o", tmp("x.h5"), *COMMON, "--contact", "nope:left", expect=2)
    check("nope" in r.stderr, "unknown contact boundary: exit 2 naming it")
    r = run("fsi-step", tmp("s1.h5"), "-o", tmp("x.h5"), *COMMON, "--tolerance", "-1", expect=2)
    check("--tolerance" in r.stderr, "negative tolerance: exit 2")
    finish()


class FsiStep(unittest.TestCase):
    def test_fsi_step(self):
        main()


if __name__ == "__main__":
    unittest.main()

#!/usr/bin/python3
"""Moving walls in fsi-step --coupling cut (issue 19, acceptance 1; docs/fsi.md "Cut mode"). The solid
is an elastic body whose whole boundary is displaced by the same vector: it translates rigidly, and
the fluid sees the wall velocity (u - u_n)/dt through the Nitsche condition.

1. Couette-Poiseuille: a slab above the channel 0 < y < a (a = 0.93 mm, off the grid lines) slides
   along it at U; no-slip bottom, pressure drop dp over L. Closed form
     u(y) = U y / a + dp / (2 mu L) y (a - y),   Q = U a / 2 + dp a^3 / (12 mu L),
     force on the slab F_x = dp a / 2 - mu U L / a.
   One BDF step with rho = 1e-6 kg/m^3 (rho a^2 / (mu dt) = 1e-12: the step reaches the steady
   profile). Three resolutions (a / h = 4.65, 9.3, 18.6): the flow rate and the nodal velocity
   converge at order 2 (asserted >= 1.8, with the finest errors bounded); the residual-based force is
   exact (1e-6 asserted).
2. Piston: a block retracting at U from a channel with free-slip walls and an open end (p = 0):
   exact v = (-U, 0), p = 0 in uniform motion. The fluid cells uncovered by the piston change state
   (Solid -> Cut -> Fluid) every other step, and their nodes get the piston's velocity as BDF2
   history (without it the velocity is 7e-4 U off, the pressure 7e-5 Pa). Asserted: exact flow and
   zero pressure (1e-10), and mass conservation outflow + d|Omega_f|/dt = 0 (1e-12 U H) at every
   step, also at the impulsive start from rest.

Env: FRACFSI_BIN, FRACFSI_TMP."""
import os
import sys
import unittest

import h5py
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from fracfsi_test import check, finish, run, scratch  # noqa: E402

tmp = scratch("fsi_step_cut_moving")
MU = 1e-3


def translate(d):
    return [a for side in ("left", "right", "top", "bottom") for a in ("--displace", "%s=%.17g,%.17g" % (side, d[0], d[1]))]


def couette():
    A, U, DP, L, HB = 0.00093, 1e-3, 0.04, 0.004, 0.0012
    Qx = U * A / 2 + DP * A ** 3 / (12 * MU * L)
    Fx = DP * A / 2 - MU * U * L / A
    run("box-mesh", "--size", "0.01,0.001", "--origin", "-0.003,%g" % A, "--cells", "20,2", "--simplex",
        "-o", tmp("slab.h5"))
    eq, ev, hs = [], [], []
    for n in (1, 2, 4):
        run("box-mesh", "--size", "%g,%g" % (L, HB), "--cells", "%d,%d" % (20 * n, 6 * n), "-o", tmp("cf%d.h5" % n))
        out = tmp("couette%d.h5" % n)
        run("fsi-step", tmp("slab.h5"), "--fluid-mesh", tmp("cf%d.h5" % n), "-o", out, "--coupling", "cut",
            "--time-step", "1", "--density", "1e-6", "--viscosity", MU, "--stokes", "--no-slip", "bottom",
            "--pressure", "left=%g" % DP, "--pressure", "right=0", "--young", "1e6", "--poisson", "0.3", *translate((U, 0)))
        with h5py.File(out, "r") as f:
            x = f["fluid/mesh/points"][:]
            v = f["fluid/fields/velocity"][:]
            Q = f["fluid/results/flow_rate/right"][0]
            F = f["results/fluid_force_total"][:]
        fl = x[:, 1] < A
        ue = U * x[fl, 1] / A + DP / (2 * MU * L) * x[fl, 1] * (A - x[fl, 1])
        eq.append(abs(Q / Qx - 1))
        ev.append(np.abs(v[fl, 0] - ue).max() / U)
        hs.append(HB / (6 * n))
        print("Couette-Poiseuille a/h = %.2f: Q %.6g (exact %.6g, %.2e), max |u - u_exact| / U = %.2e, F_x %.8g (exact %.8g)"
              % (A / hs[-1], Q, Qx, eq[-1], ev[-1], F[0], Fx))
        check(abs(F[0] / Fx - 1) <= 1e-6, "a/h = %.2f: the force on the sliding slab is exact (%.1e)" % (A / hs[-1], abs(F[0] / Fx - 1)))
    rq = [np.log(eq[i] / eq[i + 1]) / np.log(2) for i in range(2)]
    rv = [np.log(ev[i] / ev[i + 1]) / np.log(2) for i in range(2)]
    print("Couette-Poiseuille: observed orders flow rate %.2f, %.2f; nodal velocity %.2f, %.2f" % (*rq, *rv))
    check(min(rq) >= 1.8 and min(rv) >= 1.8, "Couette-Poiseuille converges at order 2 (%.2f, %.2f)" % (min(rq), min(rv)))
    check(eq[-1] <= 2e-3 and ev[-1] <= 1.5e-3, "finest: flow rate within 0.2 %% (%.2e), velocity within 0.15 %% of U (%.2e)"
          % (eq[-1], ev[-1]))


def piston():
    U, DT, S0, H, RHO = 1e-3, 0.1, 0.00312, 0.002, 1000.0
    run("box-mesh", "--size", "0.01,%g" % H, "--cells", "40,8", "-o", tmp("channel.h5"))
    run("box-mesh", "--size", "0.005,0.003", "--origin", "%g,-0.0005" % (S0 - 0.005), "--cells", "5,3", "--simplex",
        "-o", tmp("piston.h5"))
    fluid = ["--coupling", "cut", "--time-step", DT, "--free-slip", "top,bottom", "--pressure", "right=0",
             "--young", "1e6", "--poisson", "0.3"]
    prev, changed, fresh = None, 0, 0
    for k in range(1, 6):
        out = tmp("piston%d.h5" % k)
        args = [tmp("piston.h5"), "--fluid-mesh", tmp("channel.h5")] if prev is None else [prev]
        run("fsi-step", *args, "-o", out, *fluid, *translate((-k * U * DT, 0)))
        with h5py.File(out, "r") as f:
            c = {n: f["results/cut/" + n][0] for n in ("newly_active_nodes", "changed_cells", "outflow", "volume_rate")}
            x = f["fluid/mesh/points"][:]
            v = f["fluid/fields/velocity"][:]
            p = f["fluid/fields/pressure"][:]
        bal = c["outflow"] + c["volume_rate"]
        print("piston step %d: %d cells changed state, %d nodes uncovered; outflow %.6g, d|Omega_f|/dt %.6g m^2/s, "
              "balance %.1e" % (k, c["changed_cells"], c["newly_active_nodes"], c["outflow"], c["volume_rate"], bal))
        check(abs(bal) <= 1e-12 * U * H and abs(c["volume_rate"] / (U * H) - 1) <= 1e-9,
              "piston step %d: mass conserved (%.1e of U H)" % (k, abs(bal) / (U * H)))
        if k == 1:  # the fluid set in uniform motion with the piston before t_1: a consistent BDF2 history
            with h5py.File(out, "r+") as f:
                act = np.abs(f["fluid/fields/velocity"][:]).max(axis=1) > 0  # inactive nodes are stored as 0
                for name in ("velocity", "velocity_old"):
                    a = np.zeros(f["fluid/fields/" + name].shape)
                    a[act, 0] = -U
                    f["fluid/fields/" + name][...] = a
                f["fluid/fields/pressure"][...] = 0
        else:
            fl = x[:, 0] > S0 - k * U * DT + 1e-9
            ev, ep = np.abs(v[fl] - [-U, 0]).max() / U, np.abs(p[fl]).max() / (RHO * U * 0.01 / DT)
            print("  max |v - v_exact| / U = %.1e, max |p| / (rho U L / dt) = %.1e" % (ev, ep))
            check(ev <= 1e-10 and ep <= 1e-10, "piston step %d: uniform flow and zero pressure reproduced" % k)
            changed += c["changed_cells"]
            fresh += c["newly_active_nodes"]
        prev = out
    check(changed > 0 and fresh > 0, "piston: cells changed state (%d) and nodes were uncovered (%d)" % (changed, fresh))


def main():
    couette()
    piston()
    finish()


class FsiStepCutMoving(unittest.TestCase):
    def test_fsi_step_cut_moving(self):
        main()


if __name__ == "__main__":
    unittest.main()

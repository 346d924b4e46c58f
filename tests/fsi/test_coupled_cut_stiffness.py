#!/usr/bin/python3
"""The coupled 2D plate of test_coupled_extremes (a plate clamped at its left end in a channel with
free-slip walls, 1 Pa of pressure drop, Stokes) in fsi-step --coupling cut against the volume
coupling (--coupling penalty), over E = 1e14 ... 1e3 Pa (issue 19, acceptance 3; docs/fsi.md
"Cut mode"). The plate's faces lie on the fluid grid's lines.

* Both converge at every E; the cut's iteration counts are those of the volume coupling (at most
  2 more; printed), its momentum balance F_x = dp H holds to 1e-6.
* Linear regime: |u| E is the same at E = 1e14 and 1e6 (1e-6), and the cut's plate deflection
  (max u_x) lies within 15 % of the volume coupling's (two fluid discretisations on a plate four
  fluid cells thick).
* E = 1e1 Pa: converges with the balance, or stops with exit 1 naming the divergence and keeps its
  last iterate, as the volume coupling does.
* The default cut settings (--ghost-penalty 0.01,0.1, --nitsche-penalty 20): the plate's faces move
  off the grid lines by fractions of a cell and leave sliver cells, whose wall terms take their normal
  flux from a neighbour (lib/fluid/cut_force.hpp WallCell; docs/fsi.md "Cut mode"). Before that the
  E = 1e3 iteration did not converge with these settings.

Env: FRACFSI_BIN, FRACFSI_TMP."""
import os
import sys
import unittest

import h5py
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from fracfsi_test import check, finish, run, scratch  # noqa: E402

tmp = scratch("fsi_cut_stiffness")
DP, H = 1.0, 0.005
COMMON = ["--displace", "left=0,0", "--poisson", "0.3", "--free-slip", "top,bottom", "--pressure", "left=%g" % DP,
          "--pressure", "right=0", "--stokes", "--model-solid", "elastic"]
KIND = {"volume": ["--coupling", "penalty", "--penalty", "1e-10", "--solid-stabilization", "reaction"],
        "cut": ["--coupling", "cut"]}


def step(kind, E, expect=0):
    out = tmp("plate_%s_%g.h5" % (kind, E))
    for p in (out, out.replace(".h5", ".unconverged.h5")):
        if os.path.exists(p):
            os.remove(p)
    r = run("fsi-step", tmp("plate.h5"), "--fluid-mesh", tmp("fluid.h5"), "-o", out, "--young", E, *COMMON, *KIND[kind],
            expect=expect)
    if r.returncode:
        return out, r, None
    with h5py.File(out, "r") as f:
        res = dict(F=f["results/fluid_force_total"][:], it=int(f["results/coupling/iterations"][0]),
                   u=np.abs(f["fields/displacement"][:]).max(axis=0))
    return out, r, res


def main():
    run("box-mesh", "--size", "0.01,%g" % H, "--cells", "40,20", "-o", tmp("fluid.h5"))
    run("box-mesh", "--size", "0.004,0.001", "--origin", "0.003,0.002", "--cells", "16,4", "--simplex", "-o", tmp("plate.h5"))
    res = {}
    for E in (1e14, 1e10, 1e6, 1e4, 1e3):
        for kind in ("volume", "cut"):
            _, _, res[kind, E] = step(kind, E)
        c, v = res["cut", E], res["volume", E]
        print("E = %g Pa: coupling iterations volume %d, cut %d; max u_x volume %.4g, cut %.4g m; cut F_x / (dp H) - 1 = %.1e"
              % (E, v["it"], c["it"], v["u"][0], c["u"][0], c["F"][0] / (DP * H) - 1))
        check(c["it"] <= v["it"] + 2, "E = %g: the cut converges like the volume coupling (%d vs %d iterations)"
              % (E, c["it"], v["it"]))
        check(abs(c["F"][0] / (DP * H) - 1) <= 1e-6, "E = %g: cut momentum balance" % E)
        check(abs(c["u"][0] / v["u"][0] - 1) <= 0.15, "E = %g: cut deflection within 15 %% of the volume coupling's (%+.1f %%)"
              % (E, 100 * (c["u"][0] / v["u"][0] - 1)))
    lin = abs(res["cut", 1e14]["u"][0] * 1e14 / (res["cut", 1e6]["u"][0] * 1e6) - 1)
    check(lin <= 1e-6, "cut: |u| E the same at E = 1e14 and 1e6 (%.1e)" % lin)
    out, r, c = step("cut", 1e1, expect=None)
    if r.returncode == 0:
        print("E = 10 Pa: cut converged in %d iterations" % c["it"])
        check(abs(c["F"][0] / (DP * H) - 1) <= 1e-6, "E = 10: converged with the balance")
    else:
        msg = r.stderr.strip().splitlines()[-1]
        print("E = 10 Pa: cut exit %d: %s" % (r.returncode, msg[:200]))
        check(r.returncode == 1 and ("diverges" in msg or "did not converge" in msg)
              and os.path.exists(out.replace(".h5", ".unconverged.h5")) and not os.path.exists(out),
              "E = 10: exit 1 with a named diagnosis, last iterate kept")
    finish()


class CoupledCutStiffness(unittest.TestCase):
    def test_coupled_cut_stiffness(self):
        main()


if __name__ == "__main__":
    unittest.main()

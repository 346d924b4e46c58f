#!/usr/bin/python3
"""Cut cells where bodies touch (issue 19, "Contact"; docs/fluid.md "Cut cells"): the fluid is the box
minus the union of the bodies, and a fluid region enclosed by contact is detected (mesh/components,
the routine of part 1) and pinned, never left singular.

Scene (2D, 1 mm box, 32 x 32 quads, Stokes, 1 Pa from left to right): a lower slab y < 0.3 mm and on
it an upper body that penetrates it by 1e-4 of the box (slight overlap, as contact leaves it):
  * notch:  a bridge on two legs; the notch between the legs is a pocket closed by the contact;
  * filled: the same bridge without the notch;
  * sealed: a wall from the slab to the top of the box (the contact closes the channel).
Checks: the fluid fractions (refine-by-indicator --indicator cut --levels 0) integrate to the box
minus the union, the overlap not subtracted twice; the pocket is one cut-off region and pinned; the
flow with the pocket equals the flow with the notch filled (the pocket's cells share no node with
the open region's, so the two systems agree to round-off); the sealed channel carries no flow.

Env: FRACFSI_BIN (tools), FRACFSI_TMP (scratch)."""
import os
import re
import sys
import unittest

import h5py
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
import fracfsi_test  # noqa: E402
from fracfsi_test import check, finish, run, scratch, write_triangle_solid  # noqa: E402

L = 1e-3      # box, m
PEN = 1e-4    # penetration of the upper body into the slab, relative to L
CELLS = 32


def rect(x0, x1, y0, y1):
    return [np.array([x0, y0]) * L, np.array([x1, y0]) * L, np.array([x1, y1]) * L, np.array([x0, y1]) * L]


SCENES = {
    "notch": {"upper": [rect(0.3, 0.4, 0.3 - PEN, 0.45), rect(0.6, 0.7, 0.3 - PEN, 0.45), rect(0.3, 0.7, 0.45, 0.6)]},
    "filled": {"upper": [rect(0.3, 0.7, 0.3 - PEN, 0.6)]},
    "sealed": {"upper": [rect(0.45, 0.55, 0.3 - PEN, 1.0)]},
}
# Fluid area: the box minus the slab minus the part of the upper body above the slab (the overlap once).
FLUID_AREA = {"notch": L * L * (1 - 0.3 - (2 * 0.1 * 0.15 + 0.4 * 0.15)),
              "filled": L * L * (1 - 0.3 - 0.4 * 0.3), "sealed": L * L * (1 - 0.3 - 0.1 * 0.7)}


def solve(tmp, box, name):
    solid = tmp(name + "_solid.h5")
    write_triangle_solid(solid, {"lower": rect(0, 1, 0, 0.3), **SCENES[name]}, subdivisions=1)
    cut = tmp(name + "_cut.h5")
    run("refine-by-indicator", box, solid, "--levels", 0, "--indicator", "cut", "-o", cut)
    with h5py.File(cut, "r") as f:
        frac = f["fields/fluid_fraction"][:].ravel()
    area = float(frac.sum()) * (L / CELLS) ** 2
    out = tmp(name + "_flow.h5")
    r = run("solve-fluid", box, "--solid", solid, "--coupling", "cut", "--stokes", "--viscosity", 1e-3,
            "--density", 1000, "--pressure", "left=1", "--pressure", "right=0", "--no-slip", "top,bottom",
            "--linear-solver", "umfpack", "--flux-plane", "mid=%g,0,1,0" % (0.5 * L), "-o", out, quiet=False)
    with h5py.File(out, "r") as f:
        q = float(f["results/flow_rate/right"][()][0])
        q_mid = float(f["results/flow_rate/mid"][()][0])
        ok = bool(np.all(np.isfinite(f["fields/velocity"][:])))
    m = re.search(r"cut-off fluid: (\d+) fluid region", r.stdout + r.stderr)
    return dict(area=area, q=q, q_mid=q_mid, regions=int(m.group(1)) if m else 0, finite=ok)


def main():
    tmp = scratch("cut_contact")
    box = tmp("box.h5")
    run("box-mesh", "--size", "%g,%g" % (L, L), "--cells", "%d,%d" % (CELLS, CELLS), "-o", box)
    res = {name: solve(tmp, box, name) for name in SCENES}
    for name, r in res.items():
        print("%-6s fluid area %.9e m^2 (union: %.9e), Q = %.6e m^2/s, cut-off regions %d"
              % (name, r["area"], FLUID_AREA[name], r["q"], r["regions"]))
        check(abs(r["area"] - FLUID_AREA[name]) < 1e-12 * L * L,
              "%s: the fluid fractions integrate to the box minus the union (%.2e m^2 off)"
              % (name, r["area"] - FLUID_AREA[name]))
        check(r["finite"], "%s: finite velocity" % name)
    check(res["notch"]["regions"] == 1 and res["filled"]["regions"] == 0,
          "the pocket closed by contact is one cut-off region (notch %d, filled %d)"
          % (res["notch"]["regions"], res["filled"]["regions"]))
    q_open = res["filled"]["q"]
    check(q_open > 0, "the open channel carries flow (%.3e m^2/s)" % q_open)
    d = abs(res["notch"]["q"] - q_open) / q_open
    check(d < 1e-9, "the pinned pocket leaves the flow unchanged (relative difference %.2e)" % d)
    # The flux plane x = L/2 crosses the pocket, the bridge and the open channel: it sees the fluid only
    # (no extension values of the cut cells' rock part), and carries the outflow up to the
    # discretisation's weak conservation.
    for name in ("notch", "filled"):
        e = res[name]["q_mid"] / res[name]["q"] - 1
        check(abs(e) < 5e-3, "%s: the mid-plane flux is the outflow within 0.5 %% (%+.2e)" % (name, e))
    check(abs(res["sealed"]["q"]) < 1e-9 * q_open,
          "the sealed channel carries no flow (Q = %.2e, %.2e of the open one)" % (res["sealed"]["q"], res["sealed"]["q"] / q_open))
    finish()


class CutContact(unittest.TestCase):
    def test_cut_contact(self):
        main()


if __name__ == "__main__":
    fracfsi_test.main()

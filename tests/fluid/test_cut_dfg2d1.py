"""DFG 2D-1 (Schaefer & Turek 1996, Re 20) with solve-fluid --coupling cut: the cylinder is an immersed
256-gon disc (data/meshes/dfg_cylinder.geo) in a structured quad box; drag and lift coefficients from
/results/force against data/reference/dfg2d1.json (issue 18, acceptance 3; docs/fluid.md "DFG").

  D/h = 20: c_D within 1 % of the reference (always run, 9 s CPU).
  D/h = 40: c_L within 10 % (and c_D within 1 %), opt-in: FRACFSI_DFG_FINE=1 (145 365 nodes, 34 s CPU,
  1.9 GiB with UMFPACK, docs/fluid.md "DFG")."""
import json
import os
import sys
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from fracfsi_test import SRC, check, datasets, finish, main, run, scratch  # noqa: E402

REF = json.load(open(os.path.join(SRC, "data", "reference", "dfg2d1.json")))
CYLINDER = os.path.join(SRC, "data", "meshes", "dfg_cylinder.msh")
path = scratch("cut_dfg2d1")


def coefficients(cells_per_diameter):
    """(c_D, c_L) of the cut-cell run with D/h = cells_per_diameter (square cells)."""
    s = REF["setup"]
    (lx, ly), d = s["channel"], s["cylinder_diameter"]
    h = d / cells_per_diameter
    box, out = path(f"box{cells_per_diameter}.h5"), path(f"fd{cells_per_diameter}.h5")
    run("box-mesh", "--size", f"{lx},{ly}", "--cells", f"{round(lx / h)},{round(ly / h)}", "-o", box)
    # Newton stagnates near 3e-5 of the first residual on this case (the cut cells of fraction
    # ~1e-7 next to the disc), so the reduction asked is 1e-4; 4e-5 moves c_D by < 0.05 %. UMFPACK
    # explicitly: auto's memory fallback to GMRES+BILU0 on a loaded machine did not converge at D/h = 40.
    run("solve-fluid", box, "--solid", CYLINDER, "--coupling", "cut", "--density", s["density"],
        "--viscosity", s["viscosity"], "--parabolic-inflow", "left=0.3", "--no-slip", "top,bottom",
        "--flow", "navier-stokes", "--tolerance", "1e-4", "--linear-solver", "umfpack", "-o", out)
    (f,) = datasets(out, "results/force/cylinder")
    scale = 0.5 * s["density"] * s["u_mean"] ** 2 * d
    return f[0] / scale, f[1] / scale


def check_coefficients(cells_per_diameter, lift):
    """c_D within 1 % of the reference, and with lift=True c_L within 10 %."""
    cd, cl = coefficients(cells_per_diameter)
    ref = REF["reference"]
    print(f"D/h = {cells_per_diameter}: c_D = {cd:.6f} ({100 * (cd / ref['c_D'] - 1):+.3f} %), "
          f"c_L = {cl:.6f} ({100 * (cl / ref['c_L'] - 1):+.2f} %)")
    check(abs(cd / ref["c_D"] - 1) < 0.01, f"c_D {cd:.6f} within 1 % of {ref['c_D']}")
    if lift:
        check(abs(cl / ref["c_L"] - 1) < 0.10, f"c_L {cl:.6f} within 10 % of {ref['c_L']}")
    finish()


class CutDfg2d1(unittest.TestCase):
    def test_drag_at_20_cells_per_diameter(self):
        check_coefficients(20, lift=False)

    @unittest.skipUnless(os.environ.get("FRACFSI_DFG_FINE") == "1", "opt-in: FRACFSI_DFG_FINE=1 (D/h = 40, about 2 min)")
    def test_lift_at_40_cells_per_diameter(self):
        check_coefficients(40, lift=True)


if __name__ == "__main__":
    main()

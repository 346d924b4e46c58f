#!/usr/bin/python3
"""fsi-step --flow reynolds (docs/fsi.md, "fsi-step --flow reynolds"): the Reynolds equation on the
contact pair's fracture, its pressure pushing both faces apart. The scene of route (b) in
tests/reynolds/test_solve_reynolds.py: two unit blocks 1 mm apart (non-matching meshes on the
fracture), the upper one pushed down 0.5 mm, so the fracture stays open (a = 0.5 mm).

* Uniform pressure (--pressure xmin=P --pressure xmax=P): the Reynolds pressure is P everywhere, the
  fluid force on the non-mortar face is P A (out of the upper block, +y) and -P A on the mortar face
  (to 1e-10), and the displacement equals solve-contact's with the traction -P n_out on the two faces
  (to 1e-8). Fails for a wrong sign of the force (the upper block is pulled down: the forces' signs and
  the displacement; seen: -2.0 and 2e-3) and for a mortar side without the transferred force (the lower
  block unloaded; seen: total force P A, displacement off by 1e-3).
* Linear pressure (P in, 0 out): the force per face is P/2 A up to the aperture's variation (bounded
  below), the gap opens against the dry step (solve-contact, no fluid), the coupling converges to 1e-9
  in a few iterations (reported), the state restarts. Fails for a force of P A (a constant pressure)
  and for a force of the wrong sign (the gap closes; seen).
* The rough3 CI scene (three pairs meeting at the wedge tip, rim nodes without contact rows): the
  network flows and the faces' forces balance (to 1e-12).
* Bad input: no pressure boundary, an unknown boundary, --fluid-mesh, no contact pair, a 2D solid: exit
  2, one line.

Env: FRACFSI_BIN, FRACFSI_SOURCE, FRACFSI_TMP."""
import os
import shutil
import subprocess
import sys
import unittest

import h5py
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from fracfsi_test import BIN, SRC, check, decisions, finish, rel, run, scratch  # noqa: E402

tmp = scratch("fsi_step_reynolds")
P = 1000.0  # Pa
PAIR = "lower_top:upper_bottom"
SOLID = ["--displace", "bottom=free,0,free", "--displace", "left=0,free,free", "--displace", "front=free,free,0",
         "--displace", "top=free,-5e-4,free", "--contact", PAIR, "--poisson", "0.3"]


def blocks():
    """Two blocks [0,1]^2 x [0,0.5] and [0,1] x [0.501, 1.001] x [0,1] (data/meshes/contact/patch3d.geo)."""
    msh = tmp("blocks.msh")
    if not os.path.exists(msh):
        subprocess.run(["gmsh", "-3", "-format", "msh41", "-v", "1", "-setnumber", "h_lower", "0.25", "-setnumber",
                        "h_upper", "0.2", "-setnumber", "gap", "1e-3",
                        os.path.join(SRC, "data", "meshes", "contact", "patch3d.geo"), "-o", msh], check=True,
                       stdout=subprocess.DEVNULL)
    return msh


def surface_results(f):
    """The Reynolds pressure, aperture and active flag per surface node; the force on each face and its area."""
    fn = f["reynolds/results/force_nonmortar/" + PAIR][:]
    fm = f["reynolds/results/force_mortar/" + PAIR][:]
    area = float(f["reynolds/results/face_area/" + PAIR][0])
    return [f["reynolds/fields/" + n][:] for n in ("pressure", "aperture", "active")] + [fn, fm, area]


def one_line_error(r, word):
    return word in r.stderr and r.stderr.strip().count("\n") == 0


@unittest.skipIf(shutil.which("gmsh") is None, "gmsh CLI not installed")
class FsiStepReynolds(unittest.TestCase):
    def test_uniform_pressure_is_the_traction_on_both_faces(self):
        msh = blocks()
        out, ref = tmp("uniform.h5"), tmp("traction.h5")
        r = run("fsi-step", msh, "-o", out, "--flow", "reynolds", "--pressure", "xmin=%g" % P, "--pressure",
                "xmax=%g" % P, "--young", "1e9", *SOLID, quiet=False)
        print(r.stdout.strip())
        run("solve-contact", msh, "-o", ref, "--young", "1e9", *SOLID, "--traction", "upper_bottom=0,%g,0" % P,
            "--traction", "lower_top=0,%g,0" % -P)
        with h5py.File(out, "r") as f, h5py.File(ref, "r") as g:
            p, _, active, fn, fm, area = surface_results(f)
            total = f["results/fluid_force_total"][:]
            u, u_ref = f["fields/displacement"][:], g["fields/displacement"][:]
            it = int(f["results/coupling/iterations"][0])
            no_fluid = "fluid" not in f and int(f["state"].attrs["fluid"]) == 0
        print("force non-mortar %s, mortar %s N, P A = %g N; displacement vs traction %.2e; %d iterations"
              % (fn, fm, P * area, rel(u, u_ref), it))
        check(np.all(active == 1) and np.abs(p - P).max() <= 1e-12 * P, "Reynolds pressure = P at every node")
        check(abs(area - 1) <= 1e-12, "non-mortar face area 1 m^2 (%.3e)" % (area - 1))
        check(abs(fn[1] - P * area) <= 1e-10 * P * area and abs(fn[0]) + abs(fn[2]) <= 1e-10 * P * area,
              "non-mortar face: +P A in y (%.2e)" % (fn[1] / (P * area) - 1))
        check(np.abs(fm + fn).max() <= 1e-10 * P * area, "mortar face: -P A (%.2e)" % (np.abs(fm + fn).max() / (P * area)))
        check(np.abs(total).max() <= 1e-10 * P * area, "total fluid force 0 (%.2e N)" % np.abs(total).max())
        check(rel(u, u_ref) <= 1e-8, "displacement = solve-contact with the traction -P n_out on both faces (%.2e)"
              % rel(u, u_ref))
        check(no_fluid and os.path.exists(tmp("uniform_reynolds.xdmf")), "no /fluid, a _reynolds.xdmf sidecar")
        d = decisions(out)
        check(d.get("flow", "").startswith("reynolds (forced by --flow reynolds)"), "flow decision recorded")
        check(d.get("reynolds", "").startswith("applies (forced by --flow reynolds; Re a/lambda = 0"),
              "validity figures recorded as solve-reynolds records them")
        finish()

    def test_linear_pressure_opens_the_gap_and_converges(self):
        msh = blocks()
        out, dry = tmp("linear.h5"), tmp("dry.h5")
        args = ["--flow", "reynolds", "--pressure", "xmin=%g" % P, "--pressure", "xmax=0", "--young", "1e11", *SOLID]
        r = run("fsi-step", msh, "-o", out, *args, quiet=False)
        print(r.stderr.strip())
        run("solve-contact", msh, "-o", dry, "--young", "1e11", *SOLID)
        with h5py.File(out, "r") as f, h5py.File(dry, "r") as g:
            p, a, _, fn, fm, area = surface_results(f)
            q_in, q_out = float(f["reynolds/results/flow_rate/xmin"][0]), float(f["reynolds/results/flow_rate/xmax"][0])
            mean = float(f["results/plane/%s/mean_aperture" % PAIR][0])
            steps = f["results/coupling/step_solid"][:], f["results/coupling/step_fluid"][:]
            it = int(f["results/coupling/iterations"][0])
            u = f["fields/displacement"][:]
            gap_dry = g["fields/gap"][:]
            nm = np.abs(gap_dry) > 0
        dry_mean = float(gap_dry[nm].mean())
        # p(x) between the linear profiles of the extreme transmissivities: |F - P A / 2| <= 3 delta P A,
        # delta the relative aperture variation (T ~ a^3).
        delta = (a.max() - a.min()) / a.mean()
        err = abs(fn[1] / (P * area / 2) - 1)
        print("force per face %.10g N (P A / 2 = %g N, off %.2e, bound 6 delta = %.2e); mean aperture %.10g m, dry "
              "%.10g m; %d coupling iterations, last steps solid %.1e pressure %.1e"
              % (fn[1], P * area / 2, err, 6 * delta, mean, dry_mean, it, steps[0][-1], steps[1][-1]))
        check(delta < 1e-3 and err <= 6 * delta + 1e-12, "force per face P A / 2 within the aperture's variation")
        check(np.abs(fm + fn).max() <= 1e-10 * P * area, "equal and opposite on the mortar face")
        check(p.min() >= -1e-12 * P and p.max() <= P * (1 + 1e-12), "0 <= p <= P")
        check(abs(q_in + q_out) <= 1e-12 * abs(q_out) and q_out > 0, "inflow = outflow (%.2e)" % (q_in + q_out))
        check(mean > dry_mean * (1 + 1e-7), "the gap opens under the pressure (+%.2e relative)" % (mean / dry_mean - 1))
        check(3 <= it <= 6 and max(steps[0][-1], steps[1][-1]) <= 1e-9, "converged to 1e-9 in %d iterations" % it)
        # A restart from the state at the same load stays put.
        r = run("fsi-step", out, "-o", tmp("linear2.h5"), *args)
        with h5py.File(tmp("linear2.h5"), "r") as f:
            u2 = f["fields/displacement"][:]
            it2 = int(f["results/coupling/iterations"][0])
            step = int(f["state"].attrs["step"])
        check(rel(u2, u) <= 1e-8 and it2 <= 3 and step == 2,
              "restart: same displacement (%.1e), %d iterations, step 2" % (rel(u2, u), it2))
        finish()

    def test_rough3_fracture_network(self):
        """The rough3 CI scene (pipelines/rough3.mk's solid, three contact pairs meeting at the wedge tip):
        140 of its 377 fracture nodes are rim nodes without a contact row (their support projects only in
        part). Fails with them closed (no flow: Q = 0, seen) and with their force left on the non-mortar
        side (the faces' totals apart by 0.36 of the largest component, seen)."""
        solid = tmp("rough3/solid.h5")
        subprocess.run(["make", "-s", "-f", os.path.join(SRC, "pipelines", "rough3.mk"), "OUT=" + tmp("rough3"),
                        "BIN=" + BIN, solid], check=True, cwd=SRC, stdout=subprocess.DEVNULL)
        out = tmp("rough3/reynolds_000.h5")
        run("fsi-step", solid, "-o", out, "--flow", "reynolds", "--displace", "left=0,free,free", "--displace",
            "right=0,free,free", "--displace", "front=free,0,free", "--displace", "back=free,0,free", "--displace",
            "wedge_left=0,free,0", "--displace", "top=free,free,0", "--displace", "bottom=free,free,0",
            "--contact", "wedge_upper_fracture:top_body_fracture_branch",
            "--contact", "bottom_body_fracture_main:top_body_fracture_main",
            "--contact", "bottom_body_fracture_branch:wedge_lower_fracture",
            "--young", "1e10", "--poisson", "0.33", "--pressure", "xmin=1e6", "--pressure", "xmax=0",
            "--no-slip", "ymin,ymax")
        with h5py.File(out, "r") as f:
            res = f["reynolds/results"]
            fn = sum(res["force_nonmortar/" + p][:] for p in res["force_nonmortar"])
            fm = sum(res["force_mortar/" + p][:] for p in res["force_mortar"])
            q_in, q_out = float(res["flow_rate/xmin"][0]), float(res["flow_rate/xmax"][0])
            it = int(f["results/coupling/iterations"][0])
        print("rough3 CI at 1 MPa: Q %.4g m^3/s, force on the non-mortar faces %s N, imbalance %.1e, %d coupling "
              "iterations" % (q_out, fn, np.abs(fn + fm).max() / np.abs(fn).max(), it))
        check(np.abs(fn + fm).max() <= 1e-12 * np.abs(fn).max(), "the faces' forces equal and opposite")
        check(q_out > 0 and abs(q_in + q_out) <= 1e-10 * q_out, "the fracture network flows, inflow = outflow")
        check("rim nodes" in decisions(out).get("reynolds aperture", ""), "the rim nodes' aperture rule recorded")
        finish()

    def test_bad_input(self):
        msh = blocks()
        base = ["fsi-step", msh, "-o", tmp("bad.h5"), "--flow", "reynolds", *SOLID]
        r = run(*base, expect=2)
        check(one_line_error(r, "--pressure"), "no pressure boundary: exit 2, one line naming --pressure")
        r = run(*base, "--pressure", "nowhere=1", expect=2)
        check(one_line_error(r, "nowhere") and "upper_bottom_rim" in r.stderr,
              "unknown boundary: exit 2, one line naming it and the known ones")
        r = run(*base, "--pressure", "xmin=1", "--fluid-mesh", msh, expect=2)
        check(one_line_error(r, "--fluid-mesh"), "--fluid-mesh: exit 2 (no fluid mesh under --flow reynolds)")
        r = run("fsi-step", msh, "-o", tmp("bad.h5"), "--flow", "reynolds", "--pressure", "xmin=1", "--displace",
                "bottom=0,0,0", expect=2)
        check(one_line_error(r, "--contact"), "no contact pair: exit 2 naming --contact")
        run("box-mesh", "--size", "1,1", "--cells", "4,4", "-o", tmp("square.h5"))
        r = run("fsi-step", tmp("square.h5"), "-o", tmp("bad.h5"), "--flow", "reynolds", "--contact", "left:right",
                "--displace", "bottom=0,0", "--pressure", "xmin=1", expect=2)
        check(one_line_error(r, "3D"), "a 2D solid: exit 2 (its fractures are lines)")
        check(not os.path.exists(tmp("bad.h5")), "nothing written")
        finish()


if __name__ == "__main__":
    unittest.main()

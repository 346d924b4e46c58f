#!/usr/bin/python3
"""Model decisions of fsi-step and solve-fluid (docs/scene-file.md, "Model decisions"): for each one,
the automatic choice, its record in the provenance attribute model_decisions (and /results/model/*),
and the flag that overrides it; for the rigid solid, the Stokes flow, no contact and the steady solve,
the wall time with and without the decision (the outputs' wall_time_s, best of two runs) and the
saving, printed.

Scenes (2D, CI-sized): the plate-in-channel of test_fsi_step.py (a 4 x 0.5 mm plate clamped at its
left end in a 10 x 5 mm channel, free-slip walls, pressure drop DP left to right) and the contact
patch of tests/solid (two blocks 0.5 mm apart, data/meshes/contact/patch2d.geo, meshed by the gmsh CLI).

* solid: clamped (left=0,0), E = 1e10, DP = 1e-4 Pa -> rigid (no solid solve, one pass); forced
  --model-solid elastic gives the same flow rate within 1e-8 relative. A soft plate (E = 1e6, DP = 1)
  or a roller (left=0,free) -> elastic; --rigid is --model-solid rigid; contradicting flags exit 2.
* contact: no --contact -> none; pairs -> dual-mortar contact; --model-contact none drops them.
* flow: Re = rho U w / mu with U = w^2 DP / (12 mu L), w the mean open width: 0.09 at DP = 1e-4 ->
  Stokes; 922 at DP = 1 -> Navier-Stokes; --flow and --stokes-below override, --stokes still works.
  Stokes and forced Navier-Stokes agree to O(Re) at Re = 0.09.
* time: constant boundary conditions -> steady; --time-step forces BDF2 (5 steps of 10 s from rest
  reach the steady flow rate within 1%: the viscous time w^2 rho / mu is 23 s).

Env: FRACFSI_BIN, FRACFSI_SOURCE, FRACFSI_TMP."""
import os
import subprocess
import sys
import time
import unittest

import h5py
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from fracfsi_test import SRC, check, decisions, finish, scratch  # noqa: E402,F401
import fracfsi_test  # noqa: E402

tmp = scratch("model_decisions")
L, H, MU, RHO = 0.01, 0.005, 1e-3, 1000.0
PLATE = (0.004, 0.0005)
savings = []


def run(tool, *args, expect=0):
    """BIN/tool with exactly these arguments (the calls here say --quiet themselves)."""
    return fracfsi_test.run(tool, *args, expect=expect, quiet=False)


def attr(path, name):
    with h5py.File(path, "r") as f:
        return float(f.attrs[name])


def result(path, name):
    with h5py.File(path, "r") as f:
        return f[name][()]


def timed(tool, out, *args, repeat=2):
    """Runs twice (the machine is shared), returns the smaller wall_time_s and the last stderr."""
    best, r = None, None
    for _ in range(repeat):
        r = run(tool, *args, "-o", out)
        t = attr(out, "wall_time_s")
        best = t if best is None else min(best, t)
    return best, r


def saving(what, t_with, t_without):
    s = "%s: %.3f s with the decision, %.3f s without: %.3f s saved (%.0f%%)" % (
        what, t_with, t_without, t_without - t_with, 100 * (t_without - t_with) / t_without)
    savings.append(s)
    print("time " + s, flush=True)


def channel(dp, young="1e10", left="left=0,0"):
    return ["--displace", left, "--young", young, "--poisson", "0.3", "--pressure", "left=%g" % dp,
            "--pressure", "right=0", "--free-slip", "top,bottom", "--coupling", "penalty", "--penalty", "1e-10"]


def test_solid():
    print("--- solid: rigid or elastic")
    fsi = [tmp("plate.h5"), "--fluid-mesh", tmp("fluid.h5")]
    fsi_c = [tmp("plate_c.h5"), "--fluid-mesh", tmp("fluid_c.h5")]
    t_rigid, r = timed("fsi-step", tmp("rigid_auto.h5"), *fsi, *channel(1e-4))
    d = decisions(tmp("rigid_auto.h5"))
    print("  model: solid: " + d.get("solid", "?"))
    check(d.get("solid", "").startswith("rigid (auto: held at zero displacement"), "clamped stiff plate: rigid (auto)")
    check("model: solid: rigid (auto" in r.stderr, "the decision is printed on stderr")
    check(d.get("contact", "").startswith("none (rigid solid"), "rigid: no contact")
    check(result(tmp("rigid_auto.h5"), "results/model/rigid")[0] == 1, "/results/model/rigid = 1")
    sn = result(tmp("rigid_auto.h5"), "results/coupling/solid_newton_iterations")
    it = int(result(tmp("rigid_auto.h5"), "results/coupling/iterations")[0])
    u = result(tmp("rigid_auto.h5"), "fields/displacement")
    check(it == 1 and sn.sum() == 0 and np.abs(u).max() == 0, "rigid: no solid solve (0 Newton steps), one pass, u = 0")
    t_el, _ = timed("fsi-step", tmp("rigid_forced_elastic.h5"), *fsi, *channel(1e-4), "--model-solid", "elastic")
    d = decisions(tmp("rigid_forced_elastic.h5"))
    check(d.get("solid", "").startswith("elastic (forced by --model-solid elastic"), "--model-solid elastic overrides")
    sn = result(tmp("rigid_forced_elastic.h5"), "results/coupling/solid_newton_iterations")
    check(sn.sum() > 0, "forced elastic: the solid is solved (%d Newton steps)" % sn.sum())
    q_r = result(tmp("rigid_auto.h5"), "fluid/results/flow_rate/right")[0]
    q_e = result(tmp("rigid_forced_elastic.h5"), "fluid/results/flow_rate/right")[0]
    rel = abs(q_r - q_e) / abs(q_e)
    check(rel <= 1e-8, "rigid and elastic agree: Q %.10g vs %.10g (%.1e relative, <= 1e-8)" % (q_r, q_e, rel))
    saving("rigid solid (fsi-step, %d fluid nodes)" % 3321, t_rigid, t_el)
    # Soft plate under a real load, and a roller: elastic (auto), with the reason.
    run("fsi-step", *fsi_c, *channel(1.0, young="1e6"), "--flow", "stokes", "-o", tmp("soft.h5"))
    d = decisions(tmp("soft.h5"))
    check(d.get("solid", "").startswith("elastic (auto: held at zero displacement, fluid-driven displacement"),
          "soft plate under 1 Pa: elastic (auto), the estimate printed")
    # (the plate on one roller is not held in y: the solid solve then fails, after the decision is printed)
    r = run("fsi-step", *fsi_c, *channel(1e-4, left="left=0,free"), "-o", tmp("roller.h5"), expect=None)
    check("model: solid: elastic (auto: not held at zero (--displace left leaves a component free)" in r.stderr,
          "roller (left=0,free): elastic (auto), reason printed")
    # Overrides: --model-solid rigid on the soft plate; --rigid kept; contradictions exit 2.
    run("fsi-step", *fsi_c, *channel(1.0, young="1e6"), "--flow", "stokes", "--model-solid", "rigid", "-o",
        tmp("soft_rigid.h5"))
    check(decisions(tmp("soft_rigid.h5")).get("solid", "").startswith("rigid (forced by --model-solid rigid"),
          "--model-solid rigid overrides")
    r = run("fsi-step", *fsi_c, *channel(1e-4), "--rigid", "--model-solid", "elastic", "-o", tmp("x.h5"), expect=2)
    check("--rigid" in r.stderr, "--rigid with --model-solid elastic: exit 2")
    r = run("fsi-step", *fsi_c, *channel(1e-4), "--model-solid", "soft", "-o", tmp("x.h5"), expect=2)
    check("--model-solid" in r.stderr, "--model-solid soft: exit 2 naming the option")


def test_contact():
    print("--- contact: dual mortar or none")
    # the two blocks 0.5 mm apart, the upper one pushed down by 1 mm: the contact closes the gap (2 semismooth
    # Newton steps), without contact one linear solve
    msh = tmp("patch2d_gap2.msh")
    if not os.path.exists(msh):
        subprocess.run(["gmsh", "-2", "-format", "msh41", "-v", "1", "-setnumber", "h_lower", "0.014", "-setnumber",
                        "h_upper", "0.011", "-setnumber", "gap", "5e-4", os.path.join(SRC, "data", "meshes", "contact", "patch2d.geo"), "-o",
                        msh + ".tmp"], check=True, stdout=subprocess.DEVNULL)
        os.replace(msh + ".tmp", msh)
    run("mesh-convert", "--quiet", msh, "-o", tmp("patch2d.h5"))
    run("box-mesh", "--quiet", "--size", "1,1", "--cells", "2,2", "-o", tmp("patch_fluid.h5"))
    bc = [tmp("patch2d.h5"), "--fluid-mesh", tmp("patch_fluid.h5"), "--dry", "--displace", "bottom=free,0", "--displace",
          "left=0,free", "--displace", "top=free,-1e-3"]
    run("fsi-step", *bc, "-o", tmp("nocontact.h5"))
    d = decisions(tmp("nocontact.h5"))
    check(d.get("contact", "").startswith("none (auto: no --contact pairs)"), "no --contact: none (auto)")
    check(d.get("solid", "").startswith("elastic (auto: not held at zero"), "displaced top: elastic (auto)")
    t_c, _ = timed("fsi-step", tmp("contact.h5"), *bc, "--contact", "lower_top:upper_bottom")
    d = decisions(tmp("contact.h5"))
    check(d.get("contact", "").startswith("frictionless dual-mortar contact on 1 --contact pair (auto)"),
          "--contact given: dual-mortar contact (auto)")
    check(result(tmp("contact.h5"), "results/model/contact_pairs")[0] == 1, "/results/model/contact_pairs = 1")
    fy = result(tmp("contact.h5"), "results/contact_force/lower_top:upper_bottom")[1]
    t_n, _ = timed("fsi-step", tmp("contact_none.h5"), *bc, "--contact", "lower_top:upper_bottom", "--model-contact",
                   "none")
    d = decisions(tmp("contact_none.h5"))
    check(d.get("contact", "").startswith("none (forced by --model-contact none"), "--model-contact none overrides")
    with h5py.File(tmp("contact_none.h5"), "r") as f:
        check("results/contact_force/lower_top:upper_bottom" not in f and
              f["results/model/contact_pairs"][0] == 0, "--model-contact none: no contact solved")
    print("  contact force %.4g N/m with contact; none solved without" % fy)
    saving("no contact (fsi-step --dry, two blocks closing a 0.5 mm gap; the answer differs: "
           "contact is dropped)", t_n, t_c)


def test_flow():
    print("--- flow: Stokes or Navier-Stokes")
    sf = [tmp("fluid.h5"), "--solid", tmp("plate.h5"), "--free-slip", "top,bottom", "--pressure", "right=0",
          "--coupling", "penalty", "--penalty", "1e-10"]
    sf_c = [tmp("fluid_c.h5"), "--solid", tmp("plate_c.h5")] + sf[3:]
    dp = 1e-4
    t_s, r = timed("solve-fluid", tmp("flow_auto.h5"), *sf, "--pressure", "left=%g" % dp)
    d = decisions(tmp("flow_auto.h5"))
    print("  model: flow: " + d.get("flow", "?"))
    w = (L * H - PLATE[0] * PLATE[1]) / L
    re_expected = RHO * (w * w * dp / (12 * MU * L)) * w / MU
    re = result(tmp("flow_auto.h5"), "results/model/reynolds_estimate")[0]
    check(abs(re - re_expected) <= 1e-9 * re_expected, "Re estimate %.4g = rho U w / mu, cubic law (%.4g)" % (re, re_expected))
    check(d.get("flow", "").startswith("Stokes (auto: Re = rho U w / mu = ") and "threshold 1 (--stokes-below)" in d["flow"],
          "DP = 1e-4 Pa: Stokes (auto), estimate and threshold recorded")
    check("model: flow: Stokes (auto: Re" in r.stderr and "Stokes steady" in r.stdout, "printed, and solved as Stokes")
    t_ns, _ = timed("solve-fluid", tmp("flow_ns.h5"), *sf, "--pressure", "left=%g" % dp, "--flow", "navier-stokes")
    d = decisions(tmp("flow_ns.h5"))
    check(d.get("flow", "").startswith("Navier-Stokes (forced by --flow navier-stokes"), "--flow navier-stokes overrides")
    q_s = result(tmp("flow_auto.h5"), "results/flow_rate/right")[0]
    q_n = result(tmp("flow_ns.h5"), "results/flow_rate/right")[0]
    rel = abs(q_s - q_n) / abs(q_n)
    check(rel <= 1e-3, "Stokes and Navier-Stokes agree at Re = %.2g: Q %.8g vs %.8g (%.1e relative, <= 1e-3)"
          % (re, q_s, q_n, rel))
    saving("Stokes (solve-fluid, Re = %.2g, 3321 fluid nodes)" % re, t_s, t_ns)
    # A real pressure drop: Navier-Stokes (auto); the threshold and --stokes override.
    r = run("solve-fluid", *sf_c, "--pressure", "left=1", "--max-iterations", "1", "-o", tmp("flow_hi.h5"), expect=None)
    d = decisions(tmp("flow_hi.h5")) if os.path.exists(tmp("flow_hi.h5")) else {}
    check("model: flow: Navier-Stokes (auto: Re" in r.stderr, "DP = 1 Pa (Re ~ 900): Navier-Stokes (auto), printed")
    run("solve-fluid", *sf_c, "--pressure", "left=1", "--stokes-below", "1e4", "-o", tmp("flow_thr.h5"))
    check(decisions(tmp("flow_thr.h5")).get("flow", "").startswith("Stokes (auto") and
          "threshold 1e+04" in decisions(tmp("flow_thr.h5"))["flow"], "--stokes-below 1e4: Stokes at Re ~ 900")
    run("solve-fluid", *sf_c, "--pressure", "left=1", "--stokes", "-o", tmp("flow_st.h5"))
    check(decisions(tmp("flow_st.h5")).get("flow", "").startswith("Stokes (forced by --stokes"), "--stokes still works")
    run("solve-fluid", *sf_c, "--pressure", "left=%g" % dp, "--channel-width", "1e-3", "-o", tmp("flow_w.h5"))
    re_w = result(tmp("flow_w.h5"), "results/model/reynolds_estimate")[0]
    re_w_expected = RHO * (1e-6 * dp / (12 * MU * L)) * 1e-3 / MU
    check(abs(re_w - re_w_expected) <= 1e-9 * re_w_expected and "--channel-width" in decisions(tmp("flow_w.h5"))["flow"],
          "--channel-width 1e-3: Re = %.3g from the given width" % re_w)
    r = run("solve-fluid", *sf_c, "--pressure", "left=1", "--stokes", "--flow", "navier-stokes", "-o", tmp("x.h5"), expect=2)
    check("--stokes" in r.stderr, "--stokes with --flow navier-stokes: exit 2")
    r = run("solve-fluid", *sf_c, "--pressure", "left=1", "--flow", "euler", "-o", tmp("x.h5"), expect=2)
    check("--flow" in r.stderr, "--flow euler: exit 2 naming the option")
    # fsi-step takes the same decision.
    d = decisions(tmp("rigid_auto.h5"))
    check(d.get("flow", "").startswith("Stokes (auto: Re"), "fsi-step: the same flow decision recorded")
    return t_s


def test_time(t_st):
    """t_st: test_flow's Stokes run, which is this scene's steady solve."""
    print("--- time: steady or BDF2")
    sf = [tmp("fluid.h5"), "--solid", tmp("plate.h5"), "--free-slip", "top,bottom", "--pressure", "right=0",
          "--coupling", "penalty", "--penalty", "1e-10", "--pressure", "left=1e-4"]
    d = decisions(tmp("flow_auto.h5"))
    check(d.get("time", "").startswith("steady (auto: every boundary condition is constant in time"),
          "constant boundary conditions: steady (auto)")
    # The transient alternative: BDF2 from rest towards the same steady state (viscous time w^2 rho / mu = 23 s).
    t_tr, _ = timed("solve-fluid", tmp("transient.h5"), *sf, "--time-step", "10", "--steps", "5", repeat=1)
    d = decisions(tmp("transient.h5"))
    check(d.get("time", "").startswith("BDF2 transient, dt = 10 s (forced by --time-step)"), "--time-step overrides")
    q_st = result(tmp("flow_auto.h5"), "results/flow_rate/right")[0]
    q_tr = result(tmp("transient.h5"), "results/flow_rate/right")[0]
    print("  Q steady %.8g, after 5 BDF2 steps of 10 s %.8g (%.1e relative)" % (q_st, q_tr, abs(q_tr / q_st - 1)))
    check(abs(q_tr / q_st - 1) <= 1e-2, "5 BDF2 steps of 10 s approach the steady flow rate within 1%")
    saving("steady solve (solve-fluid, against 5 BDF2 steps of 10 s to the same state)", t_st, t_tr)


def main():
    run("box-mesh", "--quiet", "--size", "%g,%g" % (L, H), "--cells", "80,40", "-o", tmp("fluid.h5"))
    run("box-mesh", "--quiet", "--size", "%g,%g" % PLATE, "--origin", "0.003,0.00225", "--cells", "48,8", "--simplex",
        "-o", tmp("plate.h5"))
    # coarse copies (test_fsi_step.py's) for the runs that check a decision but are not timed
    run("box-mesh", "--quiet", "--size", "%g,%g" % (L, H), "--cells", "40,20", "-o", tmp("fluid_c.h5"))
    run("box-mesh", "--quiet", "--size", "%g,%g" % PLATE, "--origin", "0.003,0.00225", "--cells", "24,4", "--simplex",
        "-o", tmp("plate_c.h5"))
    t0 = time.time()
    test_solid()
    test_contact()
    t_steady = test_flow()
    test_time(t_steady)
    print("(%.1f s)" % (time.time() - t0))
    print("\ntime saved by each decision (wall_time_s of the outputs, best of two runs):")
    for s in savings:
        print("  " + s)
    finish()


class ModelDecisions(unittest.TestCase):
    def test_model_decisions(self):
        main()


if __name__ == "__main__":
    unittest.main()

#!/usr/bin/python3
"""Coupled extremes of fsi-step (issue 8, point 3), each converging or stopping with exit 1 and a
named diagnosis, never writing a NaN:

* Closure: two elastic blocks with a 0.4 mm channel between them (data/meshes/contact/patch2d.geo),
  Stokes flow through it, the upper block pressed down by 0, 0.2, 0.3 (the channel within one fluid
  cell), 0.4 (full closure) and 0.8 mm (twice beyond closure). The flow rate falls and vanishes at
  closure, contact is active there, nothing penetrates, and the momentum balance F_x = dp H' (H' the
  compressed box height: the fluid box follows the solid) holds exactly at every load. The open
  channel's flow rate is compared with the cubic law.
* Mesh width ratio h_s / h_f from 0.1 to 10 (plate in a channel): converges, balance to 1e-6.
* Very stiff (E = 1e14 Pa) converges; very soft (E = 1e3 and 1e1 Pa against 1 Pa of pressure drop):
  converges with the momentum balance, or stops with exit 1 saying that the coupling diverges (or
  did not converge) and keeps its last iterate (finite) under STATE.unconverged.h5.

Env: FRACFSI_BIN, FRACFSI_SOURCE, FRACFSI_TMP."""
import os
import subprocess
import sys
import unittest

import h5py
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from fracfsi_test import SRC, check, finish, run, scratch  # noqa: E402

tmp = scratch("fsi_extremes")
MU, DP = 1e-3, 1.0


def finite(path):
    with h5py.File(path, "r") as f:
        bad = []
        f.visititems(lambda n, o: bad.append(n) if isinstance(o, h5py.Dataset) and o.dtype.kind == "f"
                     and not np.all(np.isfinite(o[()])) else None)
    return not bad


FLUID = ["--pressure", "left=%g" % DP, "--pressure", "right=0", "--stokes", "--coupling", "penalty",
         "--penalty", "1e-10", "--solid-stabilization", "reaction", "--model-solid", "elastic"]


def closure():
    W, H1, H2, GAP, HF = 0.01, 0.002, 0.002, 4e-4, 1e-4
    subprocess.run(["gmsh", "-2", "-format", "msh41", "-setnumber", "W", str(W), "-setnumber", "H1", str(H1),
                    "-setnumber", "H2", str(H2), "-setnumber", "gap", str(GAP), "-setnumber", "h_lower", "5e-4",
                    "-setnumber", "h_upper", "4e-4", os.path.join(SRC, "data/meshes/contact/patch2d.geo"),
                    "-o", tmp("blocks.msh")], check=True, capture_output=True)
    H = H1 + GAP + H2
    run("box-mesh", "--size", "%g,%g" % (W, H), "--cells", "%d,%d" % (round(W / HF), round(H / HF)), "-o", tmp("box.h5"))
    q, prev = [], None
    for d in (0, 2e-4, 3e-4, 4e-4, 8e-4):
        out = tmp("closure_%g.h5" % d)
        args = [tmp("blocks.msh"), "--fluid-mesh", tmp("box.h5")] if prev is None else [prev]
        run("fsi-step", *args, "-o", out, "--displace", "bottom=0,0", "--displace", "top=0,%g" % -d,
            "--displace", "left=0,free", "--displace", "right=0,free", "--contact", "lower_top:upper_bottom",
            "--no-slip", "top,bottom", "--fluid-follows-solid", "--load", d, *FLUID)
        prev = out
        with h5py.File(out, "r") as f:
            Q = f["fluid/results/flow_rate/right"][0]
            F = f["results/fluid_force_total"][:]
            cf = f["results/plane/lower_top:upper_bottom/contact_fraction"][0]
            pen = f["results/plane/lower_top:upper_bottom/max_penetration"][0]
            it = int(f["results/coupling/iterations"][0])
        q.append(Q)
        print("closure %.2g mm: Q %.4g m^2/s, contact %.2f, penetration %.2g m, F_x %.6g N/m (dp H' %.6g), %d iterations"
              % (d * 1e3, Q, cf, pen, F[0], DP * (H - d), it))
        check(abs(F[0] - DP * (H - d)) <= 1e-6 * DP * H, "closure %.2g mm: momentum balance F_x = dp H'" % (d * 1e3))
        check(pen <= 1e-10 * 4e-4, "closure %.2g mm: no penetration (%.2g m)" % (d * 1e3, pen))
        check(finite(out), "closure %.2g mm: every dataset finite" % (d * 1e3))
        if d >= GAP:
            check(cf > 0.9 and Q < 1e-6 * q[0], "closure %.2g mm: closed (contact %.2f, Q/Q_open %.1e)" % (d * 1e3, cf, Q / q[0]))
    cubic = GAP ** 3 * DP / (12 * MU * W)
    print("open channel: FD %.5g vs cubic law %.5g m^2/s (%+.2f %%, 4 cells across)" % (q[0], cubic, 100 * (q[0] / cubic - 1)))
    check(abs(q[0] / cubic - 1) < 0.08, "open channel within 8 % of the cubic law with 4 cells across")
    check(q[1] < q[0] and q[3] < q[1], "the flow rate falls with closure")


def plate(E, hs, hf, expect=0, name=None):
    L, H = 0.01, 0.005
    fl = tmp("pfluid_%g.h5" % hf)
    if not os.path.exists(fl):
        run("box-mesh", "--size", "%g,%g" % (L, H), "--cells", "%d,%d" % (round(L / hf), round(H / hf)), "-o", fl)
    pl = tmp("plate_%g.h5" % hs)
    if not os.path.exists(pl):
        run("box-mesh", "--size", "0.004,0.001", "--origin", "0.003,0.002", "--cells",
            "%d,%d" % (max(1, round(0.004 / hs)), max(1, round(0.001 / hs))), "--simplex", "-o", pl)
    out = tmp(name or "plate_E%g_%g_%g.h5" % (E, hs, hf))
    for p in (out, out.replace(".h5", ".unconverged.h5")):
        if os.path.exists(p):
            os.remove(p)
    r = run("fsi-step", pl, "--fluid-mesh", fl, "-o", out, "--displace", "left=0,0", "--young", E, "--poisson", "0.3",
            "--free-slip", "top,bottom", *FLUID, expect=expect)
    return out, r


def ratios():
    for hs, hf in ((2.5e-5, 2.5e-4), (2.5e-4, 2.5e-4), (1e-3, 1e-4)):
        out, _ = plate(1e6, hs, hf)
        with h5py.File(out, "r") as f:
            F = f["results/fluid_force_total"][:]
            it = int(f["results/coupling/iterations"][0])
        err = abs(F[0] / (DP * 0.005) - 1)
        print("h_s/h_f = %.2g: F_x/(dp H) - 1 = %.1e, %d iterations" % (hs / hf, err, it))
        check(err <= 1e-6 and finite(out), "h_s/h_f = %.2g: converged, balance, finite" % (hs / hf))


def stiffness():
    out, _ = plate(1e14, 2.5e-4, 2.5e-4)
    with h5py.File(out, "r") as f:
        u = np.abs(f["fields/displacement"][:]).max()
        it = int(f["results/coupling/iterations"][0])
    check(u < 1e-14 and it <= 4, "E = 1e14 Pa: converged in %d iterations, max |u| %.2g m" % (it, u))
    for E in (1e3, 1e1):  # 1 Pa of pressure drop against a plate of E = 1e3 and 1e1 Pa
        out, r = plate(E, 2.5e-4, 2.5e-4, expect=None, name="soft_%g.h5" % E)
        kept = out.replace(".h5", ".unconverged.h5")
        if r.returncode == 0:
            with h5py.File(out, "r") as f:
                F = f["results/fluid_force_total"][:]
                it = int(f["results/coupling/iterations"][0])
                u = np.abs(f["fields/displacement"][:]).max()
            print("E = %g Pa: converged in %d iterations, max |u| %.3g m" % (E, it, u))
            check(abs(F[0] / (DP * 0.005) - 1) <= 1e-6 and finite(out), "E = %g Pa: converged, balance, finite" % E)
        else:
            msg = r.stderr.strip().splitlines()[-1]
            print("E = %g Pa: exit %d: %s" % (E, r.returncode, msg[:220]))
            check(r.returncode == 1 and ("diverges" in msg or "did not converge" in msg) and os.path.exists(kept)
                  and not os.path.exists(out) and finite(kept), "E = %g Pa: exit 1 with a named diagnosis, last iterate kept" % E)


def main():
    closure()
    ratios()
    stiffness()
    finish()


class CoupledExtremes(unittest.TestCase):
    def test_coupled_extremes(self):
        main()


if __name__ == "__main__":
    unittest.main()

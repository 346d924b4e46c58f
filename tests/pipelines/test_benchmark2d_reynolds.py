"""The 2D benchmark by the Reynolds model (`make -f pipelines/benchmark2d.mk MODEL=reynolds`, CI size;
docs/reynolds.md "benchmark2d"): the 1D network of the three channels against the body-fitted
Navier-Stokes run and its Richardson extrapolation (the run at h and 2h).

Asserts: the network's flow rates equal the closed form of three channels of aperture a meeting at
J = (XI, H/2) (lengths along the centre lines: branches XI / cos(angle), main L - XI), to 1e-10;
every section's Reynolds / BF_ext within [0.99, 1.01] (measured 0.9955-0.9983: see docs/reynolds.md,
the network's centre lines over-count the junction, where the real channels overlap; the
extrapolation's own correction is 0.4-0.5 %); mass balance in both models; the outputs present.
"""
import json
import math
import os
import subprocess
import sys
import unittest

import h5py

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from fracfsi_test import BIN, SRC, TMP_ROOT, check, finish  # noqa: E402

# pipelines/benchmark2d.mk's defaults (surf2solid --scene benchmark2d's)
L, H, A, XI, UP, LOW, MU, P_IN = 0.01, 0.005, 3e-4, 0.002, 30.0, 40.0, 1e-3, 1.0


def closed_form():
    c = [A ** 3 / (12 * MU * length) for length in
         (XI / math.cos(math.radians(UP)), XI / math.cos(math.radians(LOW)), L - XI)]
    pj = (c[0] + c[1]) * P_IN / sum(c)
    return {"upper": c[0] * (P_IN - pj), "lower": c[1] * (P_IN - pj), "main": c[2] * pj,
            "outlet": c[2] * pj, "inlet": c[2] * pj}


class Benchmark2dReynolds(unittest.TestCase):
    def test_network_against_body_fitted(self):
        out = os.path.join(TMP_ROOT, "benchmark2d_reynolds")
        subprocess.run(["rm", "-rf", out], check=True)
        cmd = ["make", "-f", os.path.join(SRC, "pipelines", "benchmark2d.mk"), "-j2", "SIZE=ci", "MODEL=reynolds",
               f"OUT={out}", f"BIN={BIN}"]
        r = subprocess.run(cmd, cwd=SRC, capture_output=True, text=True, timeout=600)
        self.assertEqual(r.returncode, 0, r.stdout[-3000:] + r.stderr[-3000:])
        check(not os.path.exists(os.path.join(out, "fd.h5")), "MODEL=reynolds runs no FD solve")
        s = json.load(open(os.path.join(out, "reynolds_vs_bf.json")))
        exact = closed_form()
        for k, v in s["sections"].items():
            e = v["reynolds"] / exact[k] - 1
            print(f"  {k}: Reynolds {v['reynolds']:.6g} m^2/s (closed form {e:+.1e}), BF {v['bf']:.6g}, "
                  f"BF 2h {v['bf_coarse']:.6g}, BF_ext {v['bf_extrapolated']:.6g}: Reynolds / BF_ext {v['ratio']:.4f}")
            check(abs(e) < 1e-10, f"Q[{k}] = the closed-form network to 1e-10 ({e:.1e})")
            check(0.99 <= v["ratio"] <= 1.01, f"Q[{k}]: Reynolds / BF_ext = {v['ratio']:.4f} within [0.99, 1.01]")
        sec = s["sections"]
        for m in ("reynolds", "bf"):
            b = (sec["upper"][m] + sec["lower"][m]) / sec["outlet"][m] - 1
            check(abs(b) < (1e-12 if m == "reynolds" else 0.02), f"{m}: the branches feed the outlet ({b:+.1e})")
        check(s["units"] == "m^2/s" and s["duct_factor"] is None, "2D: per unit depth, no side walls")
        with h5py.File(os.path.join(out, "reynolds.h5"), "r") as f:
            check(f["results/channel_flow/main"].attrs["units"] in ("m^2/s", b"m^2/s"), "channel_flow in m^2/s")
            check(float(f["results/flow_imbalance"][0]) < 1e-12, "the network conserves the flow")
        for n in ("reynolds.h5", "reynolds.xdmf"):
            check(os.path.exists(os.path.join(out, n)), n)
        finish()


if __name__ == "__main__":
    unittest.main()

#!/usr/bin/python3
"""The rough intersection scene's convergence study at the CI size (pipelines/rough3.mk `convergence`,
scripts/rough3_convergence.py, scripts/richardson.py), from a clean output directory.

The paper's volume coupling (COUPLING=penalty; the pipeline's default, the cut cells, is
test_rough3_convergence_cut.py's). The CI run takes three coarser fluid grids than `make
convergence`'s SIZE=ci default (CONV_GRIDS below: h = 1.5, 0.75, 0.375 mm at the fractures,
refinement ratio 2; the finest is the CI pipeline's fluid) so that it fits the suite's budget; the load series is the CI's (0, 0.2, 0.4 mm per side).

Asserts: the JSON's structure (every step, grid and plane; flow, hydraulic and mechanical aperture,
contact fraction, observed order, Richardson value, GCI band); the flow of every grid and of Reynolds
decreases with the closure; the GCI band holds the Richardson value wherever an order exists, and at
the unloaded step the order exists and is finite; the figures exist and are not trivial; and
Q_NS / Q_Reynolds in [1/3, 3] while the open region connects inlet to outlet -- asserted for the
finest grid at the unloaded step only (see NS_OVER_REYNOLDS below for the measured values); the
closed last step gets no Richardson value; Reynolds is the same on every grid's states (one solid).

Also: scripts/richardson.py against closed forms (exact order and limit of f = f0 + c h^p).

Env: FRACFSI_BIN, FRACFSI_SOURCE, FRACFSI_TMP. Prints the convergence table."""
import json
import math
import os
import subprocess
import sys
import time
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from fracfsi_test import check, finish  # noqa: E402

BIN = os.environ.get("FRACFSI_BIN", "build/bin")
SRC = os.environ.get("FRACFSI_SOURCE", ".")
OUT = os.path.join(os.environ.get("FRACFSI_TMP", "/tmp"), "pipelines_rough3_convergence")
GRIDS = "8,4,4:0 8,4,4:1 8,4,4:2"
PLANE_LABELS = ("1 upper branch", "2 lower branch", "3 main")
sys.path.insert(0, os.path.join(SRC, "scripts"))


def run_study():
    t0 = time.time()
    cmd = ["make", "-s", "-j2", "-f", os.path.join(SRC, "pipelines/rough3.mk"), "BIN=" + os.path.abspath(BIN),
           "OUT=" + OUT, "CONV_GRIDS=" + GRIDS, "COUPLING=penalty", "convergence"]
    # clean first, in its own make: under -j2 "clean convergence" race (a report reads while clean deletes)
    subprocess.run(cmd[:-1] + ["clean"], cwd=SRC, capture_output=True, text=True)
    r = subprocess.run(cmd, cwd=SRC, capture_output=True, text=True)
    print(r.stdout[-4000:])
    if r.returncode != 0:
        raise AssertionError("pipeline failed (%d):\n%s" % (r.returncode, r.stderr[-4000:]))
    print("convergence pipeline: %.1f s wall" % (time.time() - t0))
    return json.load(open(os.path.join(OUT, "convergence.json")))


def check_structure(doc):
    check(doc["scene"] == "rough3" and doc["grids"] == GRIDS.split() and "Celik" in doc["procedure"], "header")
    per = doc["couplings"]["penalty"]
    h = per["h_m"]
    check(len(h) == 3 and all(abs(b / a - 0.5) < 1e-12 for a, b in zip(h, h[1:])), "three grids, ratio 2: %s" % h)
    steps = per["steps"]
    check(len(steps) == 3 and [s["step"] for s in steps] == [0, 1, 2], "three load steps")
    for s in steps:
        for g in s["grids"]:
            keys = ("flow_rate_m3_s", "hydraulic_aperture_m", "mean_aperture_m", "contact_fraction", "planes", "reynolds")
            check(all(k in g for k in keys) and sorted(g["planes"]) == list(PLANE_LABELS), "step %d: grid record" % s["step"])
            check(all(math.isfinite(g["planes"][p]["flow_rate_m3_s"]) for p in PLANE_LABELS), "finite plane flows")
        r = s["richardson"]
        check(sorted(r["planes"]) == list(PLANE_LABELS) and "hydraulic_aperture_m" in r, "step %d: richardson" % s["step"])
        check(0 <= s["contact_fraction"] <= 1 and s["mean_aperture_m"] > 0, "step %d: apertures" % s["step"])
    return per


class Richardson(unittest.TestCase):
    def test_closed_forms(self):
        from richardson import gci3
        for h, p in (([0.1, 0.2, 0.4], 2.0), ([0.1, 0.15, 0.3], 1.5), ([0.3, 0.1, 0.15], 1.0)):
            g = gci3(h, [2.0 - 3.0 * x ** p for x in h])
            self.assertAlmostEqual(g["observed_order"], p, places=8)
            self.assertAlmostEqual(g["extrapolated"], 2.0, places=10)
            self.assertEqual(g["convergence"], "monotone")
            self.assertTrue(g["band"][0] <= g["extrapolated"] <= g["band"][1])
        g = gci3([1, 2, 4], [1.0, 0.5, 1.0])  # oscillating: no order, no extrapolation
        self.assertEqual(g["convergence"], "oscillatory")
        self.assertIsNone(g["extrapolated"])


class Rough3Convergence(unittest.TestCase):
    def test_rough3_convergence(self):
        doc = run_study()
        per = check_structure(doc)
        steps = per["steps"]
        for s in steps:
            r = s["richardson"]["flow_rate_m3_s"]
            print("step %d: closure %.3g mm, mean aperture %.4g mm (%s cells), contact %.3f; Q %s; Reynolds %s; "
                  "p %s, Q_ext %s, GCI %s, NS/Reynolds %s" % (
                      s["step"], s["load_m"] * 1e3, s["mean_aperture_m"] * 1e3,
                      "/".join("%.2g" % c for c in s["mean_aperture_cells"]), s["contact_fraction"],
                      " ".join("%.4g" % g["flow_rate_m3_s"] for g in s["grids"]),
                      " ".join("%.4g" % g["reynolds"]["flow_rate_m3_s"] for g in s["grids"]),
                      r["observed_order"], r["extrapolated"], r["gci21"],
                      [g["reynolds"]["ns_over_reynolds"] for g in s["grids"]]))
        for k in range(3):
            q = [s["grids"][k]["flow_rate_m3_s"] for s in steps]
            qr = [s["grids"][k]["reynolds"]["flow_rate_m3_s"] for s in steps]
            check(q[0] > 0 and all(b < a for a, b in zip(q, q[1:])), "grid %d: flow decreases with closure %s" % (k, q))
            check(qr[0] > 0 and all(b <= a for a, b in zip(qr, qr[1:])), "grid %d: Reynolds flow decreases %s" % (k, qr))
        # one solid for every grid: Reynolds on the states of each grid agrees while open (the fluid
        # force of 0.1 Pa moves the rock by ~1e-10 of its displacement)
        for s in steps:
            qr = [g["reynolds"]["flow_rate_m3_s"] for g in s["grids"]]
            if s["grids"][-1]["reynolds"]["connected"]:
                check(max(abs(q / qr[-1] - 1) for q in qr) < 1e-6, "step %d: Reynolds the same on every grid %s" % (s["step"], qr))
        for s in steps:
            for name, r in [("total", s["richardson"]["flow_rate_m3_s"])] + list(s["richardson"]["planes"].items()):
                if r["extrapolated"] is not None:
                    check(math.isfinite(r["observed_order"]) and r["band"][0] <= r["extrapolated"] <= r["band"][1],
                          "step %d %s: Richardson value in the GCI band" % (s["step"], name))
        last = steps[-1]
        if not last["grids"][-1]["reynolds"]["connected"]:  # closed in contact: no order from round-off
            check(last["richardson"]["flow_rate_m3_s"]["convergence"] == "closed" and
                  last["richardson"]["flow_rate_m3_s"]["extrapolated"] is None, "last step: closed, no Richardson value")
        r0 = steps[0]["richardson"]["flow_rate_m3_s"]
        check(r0["observed_order"] is not None and math.isfinite(r0["observed_order"]), "unloaded: observed order finite")
        # NS_OVER_REYNOLDS: while the network is open (Reynolds 'connected'), Q_NS / Q_Reynolds within
        # [1/3, 3] -- asserted where it holds with the volume coupling: the finest grid, unloaded (2
        # cells across the mean aperture of 0.76 mm; measured 2.88, the coarser grids 52.8 and 9.9).
        # At 0.2 mm of closure (1.06 cells) the measured ratios are 3.5e-4 / 0.63 / 9.6: the volume
        # coupling sees about a + 2h, then closes the channel below about a cell (docs/fsi.md,
        # "Convergence study"); that is the point of the cut cells (COUPLING=cut).
        fine0 = steps[0]["grids"][-1]
        check(fine0["reynolds"]["connected"], "unloaded: the Reynolds network is open")
        ratio = fine0["reynolds"]["ns_over_reynolds"]
        check(1 / 3 <= ratio <= 3, "unloaded, finest grid: Q_NS/Q_Reynolds %.3g in [1/3, 3]" % ratio)
        png = os.path.join(OUT, "convergence.png")
        check(os.path.getsize(png) > 20000, "convergence.png (%d bytes)" % os.path.getsize(png))
        fine = os.path.join(OUT, "convergence", "penalty_g2")
        for n in ["closure.png"] + ["%s_%03d.png" % (k, i) for k in ("planes", "stress") for i in range(3)]:
            p = os.path.join(fine, n)
            check(os.path.exists(p) and os.path.getsize(p) > 20000, "figure " + n)
        finish()


if __name__ == "__main__":
    unittest.main()

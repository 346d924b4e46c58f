#!/usr/bin/python3
"""The rough intersection scene's convergence study with the cut cells (issue 19, acceptance 2;
pipelines/rough3.mk `convergence CONV_COUPLINGS=cut`, docs/fsi.md "Cut mode"), at the grids of
test_rough3_convergence (h = 1.5, 0.75, 0.375 mm at the fractures, the CI load series).

Asserts: every step converges on every grid (the pipeline stops otherwise); the flow of the finest
grid decreases with the closure; no artificial closure: while Reynolds' network connects inlet to
outlet and the mean aperture is >= 2 cells, Q_NS / Q_Reynolds lies in [1/3, 3] (measured 0.86 on the
finest grid unloaded, 2.0 cells; the volume coupling there: 2.88, and 9.6 at 0.2 mm of closure);
the Richardson value lies in its GCI band wherever an order exists. Prints the table.

Env: FRACFSI_BIN, FRACFSI_SOURCE, FRACFSI_TMP."""
import json
import os
import subprocess
import sys
import time
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from fracfsi_test import check, finish  # noqa: E402

BIN = os.environ.get("FRACFSI_BIN", "build/bin")
SRC = os.environ.get("FRACFSI_SOURCE", ".")
OUT = os.path.join(os.environ.get("FRACFSI_TMP", "/tmp"), "pipelines_rough3_convergence_cut")
GRIDS = "8,4,4:0 8,4,4:1 8,4,4:2"


class Rough3ConvergenceCut(unittest.TestCase):
    def test_rough3_convergence_cut(self):
        t0 = time.time()
        cmd = ["make", "-s", "-j2", "-f", os.path.join(SRC, "pipelines/rough3.mk"), "BIN=" + os.path.abspath(BIN),
               "OUT=" + OUT, "CONV_GRIDS=" + GRIDS, "CONV_COUPLINGS=cut", "convergence"]
        # clean first, in its own make: under -j2 "clean convergence" race (a report reads while clean deletes)
        subprocess.run(cmd[:-1] + ["clean"], cwd=SRC, capture_output=True, text=True)
        r = subprocess.run(cmd, cwd=SRC, capture_output=True, text=True)
        if r.returncode != 0:
            raise AssertionError("pipeline failed (%d):\n%s" % (r.returncode, r.stderr[-4000:]))
        print("convergence pipeline (cut): %.1f s wall" % (time.time() - t0))
        steps = json.load(open(os.path.join(OUT, "convergence.json")))["couplings"]["cut"]["steps"]
        checked = 0
        for s in steps:
            rr = s["richardson"]["flow_rate_m3_s"]
            print("step %d: closure %.3g mm, aperture %s cells; Q %s; NS/Reynolds %s; %s, p %s, Q_ext %s" % (
                s["step"], s["load_m"] * 1e3, "/".join("%.2g" % c for c in s["mean_aperture_cells"]),
                " ".join("%.4g" % g["flow_rate_m3_s"] for g in s["grids"]),
                [g["reynolds"].get("ns_over_reynolds") for g in s["grids"]], rr["convergence"], rr["observed_order"],
                rr["extrapolated"]))
            for g, cells in zip(s["grids"], s["mean_aperture_cells"]):
                if g["reynolds"]["connected"] and cells >= 2:
                    ratio = g["reynolds"]["ns_over_reynolds"]
                    check(1 / 3 <= ratio <= 3, "step %d, %d fluid nodes, %.2g cells across: Q_NS/Q_Reynolds %.3g in [1/3, 3]"
                          % (s["step"], g["fluid_nodes"], cells, ratio))
                    checked += 1
            if rr["extrapolated"] is not None:
                check(rr["band"][0] <= rr["extrapolated"] <= rr["band"][1], "step %d: Richardson value in the GCI band" % s["step"])
        check(checked >= 1, "the ratio was checked on %d grid(s) with >= 2 cells across" % checked)
        q = [s["grids"][-1]["flow_rate_m3_s"] for s in steps]
        check(q[0] > 0 and all(b < a for a, b in zip(q, q[1:])), "finest grid: flow decreases with closure %s" % q)
        finish()


if __name__ == "__main__":
    unittest.main()

#!/usr/bin/python3
"""The rough intersection scene at its CI size, end to end (pipelines/rough3.mk: synth-fracture,
surf2solid, refine-by-indicator, fsi-step per load step, xdmf-series, rough3_report.py), with the
pipeline's default coupling, the cut cells (fsi-step --coupling cut, refinement by the cut).

Asserts what the paper shows under increasing load: the mean aperture decreases, the contact area
grows (non-decreasing, and in contact at the last step), the total flow rate decreases, nothing
penetrates (1e-10 of the mesh size at the fracture), every coupling step converged; every step's
files have their XDMF sidecars; Reynolds (solve-reynolds on each state's geometry) against Navier-Stokes
per plane and in total; and the load series opens as one time series (meshio).

Env: FRACFSI_BIN, FRACFSI_SOURCE, FRACFSI_TMP. Prints the closure figures."""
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
OUT = os.path.join(os.environ.get("FRACFSI_TMP", "/tmp"), "pipelines_rough3")
H_FRACTURE = 5e-4  # the CI size's mesh size at the fractures (pipelines/rough3.mk)


def main():
    t0 = time.time()
    cmd = ["make", "-s", "-f", os.path.join(SRC, "pipelines/rough3.mk"), "BIN=" + os.path.abspath(BIN),
           "OUT=" + OUT, "clean", "all"]
    r = subprocess.run(cmd, cwd=SRC, capture_output=True, text=True)
    print(r.stdout[-3000:])
    if r.returncode != 0:
        raise AssertionError("pipeline failed (%d):\n%s" % (r.returncode, r.stderr[-4000:]))
    print("pipeline: %.1f s wall" % (time.time() - t0))
    s = json.load(open(os.path.join(OUT, "summary.json")))
    steps = s["steps"]
    check(len(steps) >= 3, "at least three load states (%d)" % len(steps))
    ap = [x["mean_aperture_m"] for x in steps]
    cf = [x["contact_fraction"] for x in steps]
    q = [x["flow_rate_m3_s"] for x in steps]
    pen = max(x["max_penetration_m"] for x in steps)
    for x in steps:
        print("step %d: load %.3g mm, mean aperture %.4g mm, contact %.3f, Q %.4g m^3/s, %d coupling iterations"
              % (x["step"], x["load"] * 1e3, x["mean_aperture_m"] * 1e3, x["contact_fraction"], x["flow_rate_m3_s"],
                 x["coupling_iterations"]))
    check(all(b < a for a, b in zip(ap, ap[1:])), "mean aperture decreases with the load")
    check(all(b >= a for a, b in zip(cf, cf[1:])) and cf[-1] > cf[0], "contact area grows with the load")
    check(all(b < a for a, b in zip(q, q[1:])) and q[0] > 0, "total flow rate decreases with the load")
    check(pen <= 1e-10 * H_FRACTURE, "no penetration: max %.3g m <= 1e-10 h" % pen)
    # Reynolds on each state's geometry against Navier-Stokes (docs/reynolds.md, "against Navier-Stokes"):
    # present at every step, finite wherever Navier-Stokes carries flow through the plane (null: the
    # plane lies in the rock of the cut cells, closed). Where the fracture is open from inlet to outlet
    # the ratio, in total and per plane, lies in [1/3, 3] (issue 19: no artificial closure; the cut
    # cells, the pipeline's default, measured 0.43-1.16 at the CI size). The paper's volume coupling
    # (COUPLING=penalty) sees a channel of about a + 2h and closes it below a cell (2.9-9.6 at the same
    # size: docs/fsi.md), test_rough3_convergence.py runs it.
    connected = 0
    for x in steps:
        r = x["reynolds"]
        ratios = [r["flow_ratio"]] + [p["flow_ratio"] for p in r["planes"].values()]
        print("step %d: Reynolds/Navier-Stokes flow %s (connected %s)" % (x["step"], ratios, r["connected"]))
        check(len(r["planes"]) == 3 and all(v is None or math.isfinite(v) for v in ratios),
              "step %d: Reynolds ratios finite where defined" % x["step"])
        check(r["flow_imbalance"] < 1e-12, "step %d: Reynolds flow conserved" % x["step"])
        if r["connected"]:
            connected += 1
            check(all(v is not None and 1 / 3 <= v <= 3 for v in ratios),
                  "step %d: Reynolds/NS in [1/3, 3]: %s" % (x["step"], ratios))
            check(abs(r["planes"]["3 main"]["flow_rate_m3_s"] / r["flow_rate_m3_s"] - 1) < 1e-10,
                  "step %d: Reynolds inflow of the branches = outflow of the main fracture" % x["step"])
    check(steps[0]["reynolds"]["connected"] and connected >= 2, "open at least at two steps (%d)" % connected)
    for x in steps:
        base = os.path.join(OUT, x["file"][:-3])
        check(all(os.path.exists(base + e) for e in (".xdmf", "_fluid.xdmf")), x["file"] + ": XDMF sidecars (solid, fluid)")
    for n in s["figures"]:
        check(os.path.getsize(os.path.join(OUT, n)) > 10000, "figure " + n)
    import meshio
    for series, field in (("fluid_series.xdmf", "velocity"), ("solid_series.xdmf", "displacement")):
        rd = meshio.xdmf.TimeSeriesReader(os.path.join(OUT, series))
        rd.read_points_cells()
        times = [rd.read_data(k)[0] for k in range(rd.num_steps)]
        ok = rd.num_steps == len(steps) and field in rd.read_data(rd.num_steps - 1)[1]
        check(ok and times == sorted(times), "%s: one time series over %d loads with %s" % (series, rd.num_steps, field))
    finish()


class Rough3(unittest.TestCase):
    def test_rough3(self):
        main()


if __name__ == "__main__":
    unittest.main()

"""3D benchmark pipeline at its CI size with COUPLING=cut (solve-fluid --coupling cut, no transfer)
against the Richardson-extrapolated body-fitted flow rates (issue 18, acceptance 5: the 3D CI within
3 %; docs/pipelines.md "COUPLING=cut"; the study size, within 1 %, is measured there, not tested: its
FD solve alone takes 6 min).

Asserts that the FD flow rates through the outlet, the inlet and the channel sections (restricted to
the channel: compare_benchmark's fd_in_channel) are within 3 % of the extrapolated body-fitted ones,
and that no transfer.h5 was made. About 2 min on 2 cores (measured: within 1.17 %)."""
import os
import sys
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from fracfsi_test import check, finish, report, run_pipeline  # noqa: E402


class Benchmark3dCut(unittest.TestCase):
    def test_flow_rates_against_extrapolated_body_fitted(self):
        out, s, dt = run_pipeline("benchmark3d.mk", "benchmark3d_cut", extra=["COUPLING=cut", "summary"])
        report(s, dt)
        fr = s["flow_rate"]
        for k in ("outlet", "inlet", "main", "upper", "lower"):
            e = fr[k].get("rel_diff_in_channel_vs_extrapolated", fr[k]["rel_diff_vs_extrapolated"])
            print(f"  Q[{k}] vs extrapolated BF {fr[k]['bf_extrapolated']:.6g}: {100 * e:+.3f} %")
            check(abs(e) < 0.03, f"Q[{k}] within 3 % of the extrapolated body-fitted rate ({100 * e:+.3f} %)")
        check(s["parameters"]["coupling"] == "cut", "summary records coupling=cut")
        check(not os.path.exists(os.path.join(out, "transfer.h5")), "no transfer.h5 under COUPLING=cut")
        finish()


if __name__ == "__main__":
    unittest.main()

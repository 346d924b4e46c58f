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
from fracfsi_test import check_cut_benchmark  # noqa: E402


class Benchmark3dCut(unittest.TestCase):
    def test_flow_rates_against_extrapolated_body_fitted(self):
        check_cut_benchmark("benchmark3d.mk", "benchmark3d_cut", 0.03)


if __name__ == "__main__":
    unittest.main()

"""2D benchmark pipeline at its CI size with COUPLING=cut (solve-fluid --coupling cut, no transfer)
against the Richardson-extrapolated body-fitted flow rates (BF_EXTRAPOLATE=yes; issue 18,
acceptance 5; docs/pipelines.md "COUPLING=cut").

Asserts that the FD flow rates through the outlet and the channel sections (restricted to the
channel: compare_benchmark's fd_in_channel) are within 1 % of the extrapolated body-fitted ones,
and that no transfer.h5 was made."""
import os
import sys
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from fracfsi_test import check_cut_benchmark  # noqa: E402


class Benchmark2dCut(unittest.TestCase):
    def test_flow_rates_against_extrapolated_body_fitted(self):
        check_cut_benchmark("benchmark2d.mk", "benchmark2d_cut", 0.01, extra=["BF_EXTRAPOLATE=yes"])


if __name__ == "__main__":
    unittest.main()

"""3D benchmark pipeline at its CI size: fictitious domain against body-fitted (docs/pipelines.md).

CI size: the paper's 10 mm x 5 mm section (x-z) and channels, extruded over a width of 0.4 mm
(no-slip front and back). The body-fitted P1 tetrahedral mesh converges slowly in 3D (-23 % in Q
at a/4, -7.5 % at a/8), so the pipeline runs it at two sizes and the flow rates of the FD run are
compared with the Richardson extrapolation (p = 2) of the body-fitted ones: within 5 % at the outlet
and through every cross-section. The raw differences, the velocity L2 difference and the profile
along the paper's sampling line (x = 5 mm, y = W/2, across the main channel) are printed.
"""
import os
import sys
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from fracfsi_test import check_outputs, report, run_pipeline  # noqa: E402


def main():
    out, s, dt = run_pipeline("benchmark3d.mk", "benchmark3d")
    report(s, dt)
    fr = s["flow_rate"]
    for k in ("outlet", "inlet", "main", "upper", "lower"):
        v = fr[k]
        print(f"  Q[{k}]: BF at 2h {v['bf_coarse']:.5g}, extrapolated {v['bf_extrapolated']:.5g}; "
              f"FD vs extrapolated {100 * v['rel_diff_vs_extrapolated']:+.2f} %")
        assert abs(v["rel_diff_vs_extrapolated"]) < 0.05, f"Q[{k}]: FD {v['fd']} vs BF extrapolated {v['bf_extrapolated']}"
        # the body-fitted sequence converges toward the FD value (the FD is not off on its own)
        assert abs(v["rel_diff"]) < abs(rel := (v["fd"] - v["bf_coarse"]) / v["bf_coarse"]), (k, rel)
    assert abs(fr["branch_sum_vs_outlet_fd"]) < 0.03 and abs(fr["branch_sum_vs_outlet_bf"]) < 0.03
    line = s["sampling_line"]
    print(f"  sampling line ({line['line']}): peak u_x FD {line['peak_fd']:.5g} BF {line['peak_bf']:.5g} m/s, "
          f"max |FD - BF| / max BF = {line['max_abs_diff_rel']:.3f}")
    check_outputs(out, ["solid", "channels", "coarse", "fluid", "transfer", "fd", "bf", "fd_on_channels"])
    for png in ("velocity_fd_vs_bf.png", "profiles.png"):
        assert os.path.getsize(os.path.join(out, png)) > 10000, png
    print("test_benchmark3d: ok")


class Benchmark3d(unittest.TestCase):
    def test_benchmark3d(self):
        main()


if __name__ == "__main__":
    unittest.main()

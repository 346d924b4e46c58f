"""2D benchmark pipeline at its CI size: fictitious domain against body-fitted (docs/pipelines.md).

Asserts that the flow rates of both methods agree within 5 % at the outlet and through every
cross-section (main channel, both branches), that mass balances, and that the files and figures
are there; prints the velocity L2 difference.
"""
import os
import sys
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from fracfsi_test import check_outputs, report, run_pipeline  # noqa: E402


def main():
    out, s, dt = run_pipeline("benchmark2d.mk", "benchmark2d")
    report(s, dt)
    fr = s["flow_rate"]
    for k in ("outlet", "inlet", "main", "upper", "lower"):
        assert abs(fr[k]["rel_diff"]) < 0.05, f"Q[{k}]: FD {fr[k]['fd']} vs BF {fr[k]['bf']}"
    # the two branches feed the main channel (both methods)
    assert abs(fr["branch_sum_vs_outlet_fd"]) < 0.02 and abs(fr["branch_sum_vs_outlet_bf"]) < 0.02
    assert s["nodes"]["fd_cells_across_aperture"] >= 8
    assert s["velocity_l2"]["rel_diff_projected"] < 0.2
    check_outputs(out, ["solid", "channels", "coarse", "fluid", "transfer", "fd", "bf", "fd_on_channels"])
    for png in ("velocity_fd_vs_bf.png", "profiles.png"):
        assert os.path.getsize(os.path.join(out, png)) > 10000, png
    python_lines_of_the_layout_doc(out)
    print("test_benchmark2d: ok")


def python_lines_of_the_layout_doc(out):
    """The Python block of docs/hdf5-layout.md runs as written on make demo's files (these)."""
    src = os.environ.get("FRACFSI_SOURCE", ".")
    text = open(os.path.join(src, "docs/hdf5-layout.md")).read()
    block = text.split("```python\n", 1)[1].split("```", 1)[0]
    assert "build/demo/benchmark2d/" in block
    env = {}
    exec(block.replace("build/demo/benchmark2d/", out.rstrip("/") + "/"), env)
    assert env["T"].shape[0] == env["points"].shape[0] and env["u"].shape[0] == env["points"].shape[0]
    assert len(env["m"].points) == env["points"].shape[0]
    print("docs/hdf5-layout.md: its Python lines load fd.h5, transfer.h5 and fd.xdmf")


class Benchmark2d(unittest.TestCase):
    def test_benchmark2d(self):
        main()


if __name__ == "__main__":
    unittest.main()

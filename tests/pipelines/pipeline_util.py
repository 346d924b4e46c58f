"""Shared helpers of tests/pipelines (not a test itself: CTest only runs test_*.py).

Runs a benchmark pipeline (pipelines/benchmark2d.mk, benchmark3d.mk) at its CI size into
FRACFSI_TMP/<name> with the tools of FRACFSI_BIN and returns its summary.json.
Environment (set by CTest, see CMakeLists.txt): FRACFSI_BIN, FRACFSI_SOURCE, FRACFSI_TMP.
"""
import json
import os
import shutil
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.environ.get("FRACFSI_SOURCE", os.path.dirname(os.path.dirname(HERE)))
BIN = os.environ.get("FRACFSI_BIN", os.path.join(SOURCE, "build", "bin"))
TMP_ROOT = os.environ.get("FRACFSI_TMP", "/tmp/fracfsi-testtmp")


def run_pipeline(makefile, name, jobs=2, extra=()):
    out = os.path.join(TMP_ROOT, name)
    shutil.rmtree(out, ignore_errors=True)
    cmd = ["make", "-f", os.path.join(SOURCE, "pipelines", makefile), f"-j{jobs}", "SIZE=ci",
           f"OUT={out}", f"BIN={BIN}", *extra]
    t0 = time.time()
    r = subprocess.run(cmd, cwd=SOURCE, capture_output=True, text=True, timeout=900)
    dt = time.time() - t0
    if r.returncode != 0:
        sys.stderr.write(r.stdout[-4000:] + r.stderr[-4000:])
        raise AssertionError(f"{' '.join(cmd)} failed with exit {r.returncode}")
    with open(os.path.join(out, "summary.json")) as f:
        summary = json.load(f)
    return out, summary, dt


def report(summary, seconds):
    fr = summary["flow_rate"]
    print(f"{summary['scene']} CI size: pipeline {seconds:.1f} s; nodes FD {summary['nodes']['fd_fluid']} "
          f"(finest h {summary['nodes']['fd_finest_width']:.3g} m, "
          f"{summary['nodes']['fd_cells_across_aperture']:.1f} cells across the aperture), "
          f"BF {summary['nodes']['bf_fluid']}, solid {summary['nodes']['solid']}")
    for k, v in fr.items():
        if isinstance(v, dict):
            print(f"  Q[{k}]: FD {v['fd']:.6g}  BF {v['bf']:.6g} {fr['units']}  rel diff {100 * v['rel_diff']:+.3f} %")
    l2 = summary["velocity_l2"]
    print(f"  velocity relative L2 difference in the channels: {l2['rel_diff_projected']:.4f} (L2-projected FD), "
          f"{l2['rel_diff_interpolated']:.4f} (interpolated FD)")
    t = summary["times"]
    print(f"  times: FD {t['fd_total']:.1f} s (solve {t['fd']:.1f} s), BF {t['bf_total']:.1f} s")


def check_outputs(out, names):
    """Every output has its XDMF sidecars (docs/hdf5-layout.md)."""
    for n in names:
        for suffix in (".h5", ".xdmf", "_boundaries.xdmf"):
            p = os.path.join(out, n + suffix)
            assert os.path.exists(p), f"missing {p}"

"""The one harness of the Python tests (unittest; every tests/**/test_*.py imports what it needs from
here and ends with unittest.main()).

Environment (set by CTest, see CMakeLists.txt): FRACFSI_BIN (the tools), FRACFSI_SOURCE (the
repository), FRACFSI_TMP (a scratch folder), FRACFSI_PETSC (ON in a PETSc build), FRACFSI_MPIEXEC.

  * paths: BIN, SRC, TMP_ROOT, scratch() (a created folder), tmp_path() (an absolute path in TMP_ROOT);
  * checks: check() records a named failure and goes on, finish() fails the test if any was recorded;
  * runs: sh() / run() (a tool, exit code checked), mpi_command() / mpi_run() (on N ranks), the
    contact patch mesh, and the benchmark pipelines (run_pipeline, report, check_outputs);
  * reads: decisions() (the model_decisions attribute), datasets(), rel();
  * main(): unittest.main() that exits SKIP_RETURN_CODE (77, CTest's SKIP_RETURN_CODE of the script
    tests in CMakeLists.txt) when every test of the module was skipped, so CTest reports a skip."""
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
SRC = os.environ.get("FRACFSI_SOURCE", os.path.dirname(HERE))
BIN = os.environ.get("FRACFSI_BIN", os.path.join(SRC, "build", "bin"))
TMP_ROOT = os.environ.get("FRACFSI_TMP", os.path.join(tempfile.gettempdir(), "fracfsi-testtmp"))
PETSC = os.environ.get("FRACFSI_PETSC", "OFF") == "ON"
MPIEXEC = os.environ.get("FRACFSI_MPIEXEC") or "mpirun"
# OpenMPI refuses root without these; one OpenMP thread per rank on the 2-core machine.
MPI_ENV = dict(OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1", OMP_NUM_THREADS="1")
ENV = dict(os.environ, **MPI_ENV)

SKIP_RETURN_CODE = 77

# --- paths ------------------------------------------------------------------------------------


def scratch(name):
    """FRACFSI_TMP/name, created; returns a function mapping a file name into it."""
    d = os.path.join(TMP_ROOT, name)
    os.makedirs(d, exist_ok=True)
    return lambda f: os.path.join(d, f)


def tmp_path(name):
    """FRACFSI_TMP/name as an absolute path (not created)."""
    return os.path.abspath(os.path.join(TMP_ROOT, name))


# --- checks that go on after a failure ----------------------------------------------------------
failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what, flush=True)
    if not ok:
        failures.append(what)


def finish():
    """Fails the running test when a check() failed (and forgets them)."""
    if failures:
        msg = "%d failure(s): %s" % (len(failures), "; ".join(failures))
        failures.clear()
        raise AssertionError(msg)


# --- tool runs ----------------------------------------------------------------------------------


def sh(cmd, expect=0, cwd=None, timeout=600):
    """Runs a command; fails the test if its exit code is not `expect` (None: any)."""
    r = subprocess.run([str(a) for a in cmd], capture_output=True, text=True, cwd=cwd, timeout=timeout)
    if expect is not None and r.returncode != expect:
        raise AssertionError("%s exited %d (expected %d)\n%s\n%s" % (" ".join(map(str, cmd)), r.returncode, expect,
                                                                   r.stdout, r.stderr))
    return r


def run(tool, *args, expect=0, quiet=True):
    """Runs BIN/tool (with --quiet unless quiet=False), as sh()."""
    return sh([os.path.join(BIN, tool)] + (["--quiet"] if quiet else []) + list(args), expect=expect)


def mpi_command(tool, *args, ranks=1):
    """BIN/tool args, prefixed by `MPIEXEC -n ranks --oversubscribe` when ranks > 1."""
    cmd = [os.path.join(BIN, tool), *map(str, args)]
    return [MPIEXEC, "-n", str(ranks), "--oversubscribe"] + cmd if ranks > 1 else cmd


def mpi_run(tool, *args, ranks=1, expect=0, cwd=None, timeout=900, exact=False):
    """Runs mpi_command(); raises AssertionError unless it exits `expect`. Under mpirun (ranks > 1) any
    nonzero exit matches a nonzero `expect` (mpirun may report its own code) unless exact=True."""
    cmd = mpi_command(tool, *args, ranks=ranks)
    p = subprocess.run(cmd, capture_output=True, text=True, env=ENV, timeout=timeout, cwd=cwd)
    if exact or ranks == 1:
        ok = p.returncode == expect
    else:
        ok = (p.returncode != 0) == (expect != 0)
    if not ok:
        raise AssertionError(f"{' '.join(cmd)}: exit {p.returncode}, expected {expect}\n{p.stdout}\n{p.stderr}")
    return p


def patch_mesh(folder):
    """folder/patch3d.msh, the 3D contact patch (data/meshes/contact/patch3d.geo), meshed by gmsh once."""
    msh = os.path.join(folder, "patch3d.msh")
    if not os.path.exists(msh):
        subprocess.run(["gmsh", "-3", "-format", "msh41", "-v", "1", "-setnumber", "h_lower", "0.2",
                        "-setnumber", "h_upper", "0.17", os.path.join(SRC, "data", "meshes", "contact", "patch3d.geo"),
                        "-o", msh + ".tmp.msh"], check=True, stdout=subprocess.DEVNULL)
        os.replace(msh + ".tmp.msh", msh)
    return msh


# --- reads --------------------------------------------------------------------------------------


def decisions(path):
    """The file's model decisions (attribute model_decisions, "what: decision" lines) as a dict."""
    import h5py
    with h5py.File(path, "r") as f:
        d = [x.decode() if isinstance(x, bytes) else str(x) for x in f.attrs.get("model_decisions", [])]
    return {x.split(": ", 1)[0]: x.split(": ", 1)[1] for x in d}


def datasets(path, *names):
    """The values of the named datasets (full paths, e.g. fields/velocity) of an HDF5 file."""
    import h5py
    with h5py.File(path, "r") as f:
        return [f[n][()] for n in names]


def rel(a, b):
    """max |a - b| / max |b|."""
    import numpy as np
    return float(np.abs(a - b).max() / max(np.abs(b).max(), 1e-300))


# --- the benchmark pipelines (pipelines/*.mk) ---------------------------------------------------


def run_pipeline(makefile, name, jobs=2, extra=()):
    """Runs pipelines/makefile at its CI size into FRACFSI_TMP/name; returns (out, summary.json, seconds)."""
    out = os.path.join(TMP_ROOT, name)
    shutil.rmtree(out, ignore_errors=True)
    cmd = ["make", "-f", os.path.join(SRC, "pipelines", makefile), f"-j{jobs}", "SIZE=ci",
           f"OUT={out}", f"BIN={BIN}", *extra]
    t0 = time.time()
    r = subprocess.run(cmd, cwd=SRC, capture_output=True, text=True, timeout=900)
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


def check_cut_benchmark(makefile, name, tolerance, extra=()):
    """pipelines/<makefile> at its CI size with COUPLING=cut (issue 18, acceptance 5): the FD flow rates
    through the outlet, the inlet and the channel sections (over the channel only: compare_benchmark's
    fd_in_channel) within `tolerance` of the Richardson-extrapolated body-fitted ones, coupling=cut
    recorded, no transfer.h5 made."""
    out, s, dt = run_pipeline(makefile, name, extra=["COUPLING=cut", *extra, "summary"])
    report(s, dt)
    fr = s["flow_rate"]
    for k in ("outlet", "inlet", "main", "upper", "lower"):
        e = fr[k].get("rel_diff_in_channel_vs_extrapolated", fr[k]["rel_diff_vs_extrapolated"])
        print(f"  Q[{k}] vs extrapolated BF {fr[k]['bf_extrapolated']:.6g}: {100 * e:+.3f} %")
        check(abs(e) < tolerance,
              f"Q[{k}] within {100 * tolerance:g} % of the extrapolated body-fitted rate ({100 * e:+.3f} %)")
    check(s["parameters"]["coupling"] == "cut", "summary records coupling=cut")
    check(not os.path.exists(os.path.join(out, "transfer.h5")), "no transfer.h5 under COUPLING=cut")
    finish()


def check_outputs(out, names):
    """Every output has its XDMF sidecars (docs/hdf5-layout.md)."""
    for n in names:
        for suffix in (".h5", ".xdmf", "_boundaries.xdmf"):
            p = os.path.join(out, n + suffix)
            assert os.path.exists(p), f"missing {p}"


# --- meshes written by the tests ---------------------------------------------------------------


def write_triangle_solid(path, bodies, subdivisions=2):
    """A 2D solid mesh (docs/hdf5-layout.md) from {region: convex polygon or list of convex polygons}:
    fan triangulation of each polygon, each triangle split 4^subdivisions times, nodes merged."""
    import h5py
    import numpy as np
    pts, tris, regions = [], [], {}
    index = {}

    def node(p):
        k = (round(p[0] * 1e12), round(p[1] * 1e12))
        if k not in index:
            index[k] = len(pts)
            pts.append([p[0], p[1], 0.0])
        return index[k]

    def split(a, b, c, n):
        if n == 0:
            return [(a, b, c)]
        ab, bc, ca = (a + b) / 2, (b + c) / 2, (c + a) / 2
        return split(a, ab, ca, n - 1) + split(ab, b, bc, n - 1) + split(ca, bc, c, n - 1) + split(ab, bc, ca, n - 1)

    for name, polys in bodies.items():
        ids = []
        for poly in (polys if np.ndim(polys[0]) == 2 else [polys]):
            for k in range(1, len(poly) - 1):
                for a, b, c in split(np.asarray(poly[0], float), np.asarray(poly[k], float),
                                     np.asarray(poly[k + 1], float), subdivisions):
                    if (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]) < 0:
                        b, c = c, b
                    ids.append(len(tris))
                    tris.append([node(a), node(b), node(c)])
        regions[name] = ids
    with h5py.File(path, "w") as f:
        g = f.create_group("mesh")
        g.attrs["dim"] = 2
        g["points"] = np.array(pts, dtype=np.float64)
        g["cells/triangle/connectivity"] = np.array(tris, dtype=np.int64)
        g["cells/triangle"].attrs["offset"] = 0
        for name, ids in regions.items():
            g["regions/" + name] = np.array(ids, dtype=np.int64)
    return len(pts), len(tris)


# --- the entry point of a test module ------------------------------------------------------------


def main():
    """unittest.main(); exit 1 on a failure, SKIP_RETURN_CODE when every test was skipped, else 0."""
    result = unittest.main(exit=False).result
    if not result.wasSuccessful():
        sys.exit(1)
    if result.testsRun > 0 and len(result.skipped) == result.testsRun:
        sys.exit(SKIP_RETURN_CODE)
    sys.exit(0)

"""Outputs written with parallel HDF5 under MPI (docs/scale.md "Parallel HDF5 output"): solve-fluid
(3D Stokes duct, --linear-solver petsc) and solve-contact (3D contact patch) serially and under
`mpirun -n 2` write the same layout (every object, shape, dtype, attribute name) with equal values to
the solver tolerance (timings excluded); the 2-rank file records the mpio driver, its XDMF sidecar
parses and opens in meshio; a failing 2-rank run exits 2 and leaves no file and no temporary."""
import glob
import os
import sys
import unittest
import xml.etree.ElementTree as ET

import h5py
import meshio
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
import fracfsi_test  # noqa: E402
from fracfsi_test import PETSC, patch_mesh  # noqa: E402
from fracfsi_test import tmp_path as scratch  # noqa: E402

TMP = scratch("io_parallel_hdf5")

DUCT = ["--density", "1", "--viscosity", "1", "--no-slip", "bottom,top,front,back", "--pressure", "left=1",
        "--pressure", "right=0", "--stokes"]
E, DELTA = 1e10, 1e-4  # the patch of tests/mpi/test_petsc_tools.py
CONTACT = ["--young", repr(E), "--poisson", "0", "--displace", "bottom=free,0,free", "--displace", "left=0,free,free",
           "--displace", "front=free,free,0", "--displace", "top=free,%r,free" % -DELTA,
           "--contact", "lower_top:upper_bottom"]
# Differ by run, not by writer: the clock, the cost, the writer itself.
RUN_ATTRS = {"created", "history", "wall_time_s", "peak_rss_bytes", "hdf5_driver"}
# The linear solver's tolerance (relative) bounds the difference of the 1- and 2-rank solutions, on the
# scale of the largest quantity of the same physical units (a zero gap or side reaction is roundoff
# of the displacement or the load); the iteration counts and residual histories depend on the
# per-rank preconditioner (block Jacobi, GAMG).
RTOL = 1e-6
SOLVER_DEPENDENT = ("results/linear_iterations", "results/residual_history/")


def run(cwd, name, *args, ranks=1, expect=0):
    """A tool run in cwd; the exit code must be `expect`, under mpirun too."""
    return fracfsi_test.mpi_run(name, *args, ranks=ranks, expect=expect, cwd=cwd, exact=True)


def objects(path):
    """{name: (kind, shape, dtype, chunks, compression, attribute names)} for every group and dataset,
    the values of datasets and attributes, and the value scale of each (see RTOL)."""
    out, values, units = {}, {}, {}
    with h5py.File(path, "r") as f:
        def visit(name, obj):
            if isinstance(obj, h5py.Dataset):
                out[name] = ("dataset", obj.shape, obj.dtype.str, obj.chunks, obj.compression, sorted(obj.attrs.keys()))
                values[name] = obj[()]
                if obj.dtype.kind == "f" and obj.attrs.get("units", "1") != "1":
                    units[name] = obj.attrs["units"]
            else:
                out[name] = ("group", None, None, None, None, sorted(obj.attrs.keys()))
            for k, v in obj.attrs.items():
                values[name + "@" + k] = v
        visit("/", f)
        f.visititems(visit)
    largest = {}
    for name, u in units.items():
        largest[u] = max(largest.get(u, 0.0), float(np.abs(values[name]).max(initial=0)))
    scale = {k: float(np.abs(v).max(initial=0)) if np.asarray(v).dtype.kind == "f" else 0.0 for k, v in values.items()}
    for name, u in units.items():
        scale[name] = largest[u]
    return out, values, scale


def timing(name):
    return "seconds" in name


def difference(a, b, scale):
    """Max |a - b| / scale for floats, 0 or inf (unequal) for the rest."""
    a, b = np.asarray(a), np.asarray(b)
    if a.shape != b.shape:
        return float("inf")
    if a.dtype.kind == "f" and b.dtype.kind == "f":
        return float(np.abs(a - b).max(initial=0) / max(scale, 1e-300))
    return 0.0 if np.array_equal(a, b) else float("inf")


@unittest.skipUnless(PETSC, "built without PETSc")
class ParallelOutput(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        os.makedirs(os.path.join(TMP, "fail"), exist_ok=True)
        run(TMP, "box-mesh", "--size", "2,1,1", "--cells", "16,8,8", "-o", "duct.h5", "--quiet")
        patch_mesh(TMP)

    def both(self, tool, args):
        """The same command (the same -o name, in TOOL_serial/ and TOOL_mpi/) on 1 and 2 ranks."""
        out = []
        for d, ranks in ((tool + "_serial", 1), (tool + "_mpi", 2)):
            os.makedirs(os.path.join(TMP, d), exist_ok=True)
            run(os.path.join(TMP, d), tool, *args, "-o", "out.h5", "--quiet", ranks=ranks)
            out.append(os.path.join(TMP, d, "out.h5"))
        return out

    def compare(self, tool, args):
        serial, mpi = self.both(tool, args)
        s_obj, s_val, s_scale = objects(serial)
        m_obj, m_val, _ = objects(mpi)
        self.assertEqual(sorted(m_obj), sorted(s_obj), "the same groups and datasets")
        for name, desc in s_obj.items():
            self.assertEqual(m_obj[name], desc, f"{name}: kind, shape, dtype, chunks, compression, attribute names")
        # the collective write of compressed (chunked) datasets is exercised
        self.assertTrue(any(d[4] == "gzip" for d in m_obj.values()), "no compressed dataset in the test file")
        differ, checked, worst = [], 0, 0.0
        for key, v in s_val.items():
            name, _, attr = key.partition("@")
            if attr in RUN_ATTRS or timing(key) or name.startswith(SOLVER_DEPENDENT):
                continue
            if attr == "model_decisions":  # the 2-rank run may decide more (its partition)
                extra = sorted(set(m_val[key]) - set(v))
                self.assertLessEqual(set(v), set(m_val[key]), "model decisions of the serial run kept")
                print(f"{tool}: decisions of the 2-rank run only: {extra}")
                continue
            checked += 1
            e = difference(m_val[key], v, s_scale[key])
            if e > RTOL:
                differ.append(f"{key}: {e:.1e}")
            worst = max(worst, e)
        print(f"{tool}: {len(s_obj)} objects, {checked} values compared, max rel. difference {worst:.1e}")
        self.assertEqual(differ, [], "values differing between the serial and the 2-rank file")
        with h5py.File(serial, "r") as f, h5py.File(mpi, "r") as g:
            self.assertEqual(f.attrs["hdf5_driver"], "sec2")
            self.assertEqual(g.attrs["hdf5_driver"], "mpio, 2 ranks")
        self.check_xdmf(mpi)
        self.assertEqual(glob.glob(os.path.join(os.path.dirname(mpi), "*.tmp*")), [], "temporary files left behind")

    def check_xdmf(self, h5):
        """Every DataItem of the sidecar names a dataset of the .h5 with its shape; meshio reads it."""
        xdmf = h5[: -len(".h5")] + ".xdmf"
        items = [e for e in ET.parse(xdmf).iter("DataItem") if e.get("Format") == "HDF"]
        self.assertTrue(items)
        with h5py.File(h5, "r") as f:
            for e in items:
                file, ds = e.text.strip().split(":")
                self.assertEqual(file, os.path.basename(h5))
                self.assertEqual(" ".join(map(str, f[ds].shape)), e.get("Dimensions"), ds)
            points = f["mesh/points"].shape[0]
        m = meshio.read(xdmf)
        self.assertEqual(len(m.points), points)

    def test_solve_fluid(self):
        self.compare("solve-fluid", ["../duct.h5", *DUCT, "--linear-solver", "petsc"])

    def test_solve_contact(self):
        self.compare("solve-contact", ["../patch3d.msh", *CONTACT, "--linear-solver", "petsc"])

    def test_failing_run_leaves_nothing(self):
        d = os.path.join(TMP, "fail")
        bad = [a.replace("left=1", "nowhere=1") for a in DUCT]
        r = run(d, "solve-fluid", "../duct.h5", *bad, "--linear-solver", "petsc", "-o", "bad.h5", ranks=2, expect=2)
        self.assertIn("nowhere", r.stderr)
        r = run(d, "solve-fluid", "../duct.h5", *DUCT, "--linear-solver", "petsc", "-o", "missing/bad.h5", ranks=2,
                expect=2)
        self.assertIn("missing/bad.h5: the directory missing does not exist", r.stderr)  # checked before any work
        self.assertEqual(os.listdir(d), [], "a failed run left files behind")


if __name__ == "__main__":
    fracfsi_test.main()  # exit 77 (skipped) when every test was skipped

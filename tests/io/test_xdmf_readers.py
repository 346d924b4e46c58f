"""The XDMF sidecars open in ParaView's own reader (pvpython) and in meshio, with every field,
and the Python lines of docs/hdf5-layout.md load the HDF5 contract (h5py, scipy)."""
import os
import subprocess
import sys
import unittest

import h5py
import meshio
import numpy as np
import scipy.sparse as sp

BIN = os.environ.get("FRACFSI_BIN", "build/bin")
TMP = os.path.abspath(os.path.join(os.environ.get("FRACFSI_TMP", "/tmp"), "xdmf_readers"))
WRITER = os.path.join(os.path.dirname(BIN), "tests", "io_test_output_file")
SAMPLES = ["quad2d", "tri2d", "hex3d", "tet3d"]
FIELDS = {"pressure": "point", "velocity": "point", "von_mises": "cell", "stress": "cell"}

PV_SCRIPT = r"""
import sys, json
from paraview.simple import Xdmf3ReaderS
from paraview import servermanager
out = {}
for path in sys.argv[1:]:
    r = Xdmf3ReaderS(FileName=[path])
    r.UpdatePipeline()
    d = servermanager.Fetch(r)
    pd, cd = d.GetPointData(), d.GetCellData()
    out[path] = {
        "points": d.GetNumberOfPoints(), "cells": d.GetNumberOfCells(),
        "point": {pd.GetArrayName(i): pd.GetArray(i).GetNumberOfComponents() for i in range(pd.GetNumberOfArrays())},
        "cell": {cd.GetArrayName(i): cd.GetArray(i).GetNumberOfComponents() for i in range(cd.GetNumberOfArrays())},
    }
print("JSON" + json.dumps(out))
"""


def setUpModule():
    os.makedirs(TMP, exist_ok=True)
    env = dict(os.environ, FRACFSI_SAMPLES=TMP)
    subprocess.run([WRITER, "--gtest_filter=OutputFile.WritesSamplesWithSidecars"], check=True, env=env,
                   stdout=subprocess.DEVNULL)


class XdmfReaders(unittest.TestCase):
    def test_paraview_reads_every_field(self):
        import json
        paths = [os.path.join(TMP, n + ".xdmf") for n in SAMPLES]
        paths += [os.path.join(TMP, n + "_boundaries.xdmf") for n in SAMPLES]
        r = subprocess.run(["pvpython", "-c", PV_SCRIPT] + paths, capture_output=True, text=True, timeout=300)
        line = [l for l in r.stdout.splitlines() if l.startswith("JSON")]
        self.assertTrue(line, r.stdout + r.stderr)
        got = json.loads(line[0][4:])
        for n in SAMPLES:
            f = h5py.File(os.path.join(TMP, n + ".h5"), "r")
            info = got[os.path.join(TMP, n + ".xdmf")]
            self.assertEqual(info["points"], f["mesh/points"].shape[0], n)
            ncells = sum(f["mesh/cells"][t]["connectivity"].shape[0] for t in f["mesh/cells"])
            self.assertEqual(info["cells"], ncells, n)
            for name, loc in FIELDS.items():
                comps = 1 if f["fields"][name].ndim == 1 else f["fields"][name].shape[1]
                self.assertIn(name, info[loc], f"{n}: {name} missing in ParaView ({info})")
                self.assertEqual(info[loc][name], comps, f"{n}: {name} components")
            self.assertIn("region", info["cell"])
            b = got[os.path.join(TMP, n + "_boundaries.xdmf")]
            nfacets = sum(f["mesh/facets"][t]["connectivity"].shape[0] for t in f["mesh/facets"])
            self.assertEqual(b["cells"], nfacets)
            self.assertIn("boundary", b["cell"])

    def test_meshio_reads_every_field(self):
        for n in SAMPLES:
            m = meshio.read(os.path.join(TMP, n + ".xdmf"))
            f = h5py.File(os.path.join(TMP, n + ".h5"), "r")
            np.testing.assert_array_equal(m.points, f["mesh/points"][:])
            for name, loc in FIELDS.items():
                data = m.point_data.get(name) if loc == "point" else m.cell_data.get(name, [None])[0]
                self.assertIsNotNone(data, f"{n}: {name}")
                np.testing.assert_array_equal(np.asarray(data).reshape(f["fields"][name].shape), f["fields"][name][:])

    def test_docs_python_lines(self):
        f = h5py.File(os.path.join(TMP, "quad2d.h5"), "r")
        points = f["mesh/points"][:]
        quads = f["mesh/cells/quadrilateral/connectivity"][:]
        self.assertEqual(points.shape[1], 3)
        self.assertEqual(quads.shape[1], 4)
        g = f["operators/T"]
        T = sp.csr_matrix((g["data"], g["indices"], g["indptr"]), shape=g.attrs["shape"])
        self.assertEqual(abs(T - sp.identity(points.shape[0])).sum(), 0)
        self.assertEqual(f["fields/velocity"].attrs["units"], "m/s")
        self.assertEqual(f["fields/velocity"].attrs["location"], "point")
        self.assertIsInstance(f.attrs["history"], str)
        np.testing.assert_array_equal(f["results/force/solid"][:], [1, 2, 3])
        self.assertEqual(list(f["mesh/regions"].attrs["names"]), ["domain"])


if __name__ == "__main__":
    unittest.main()

#!/usr/bin/python3
"""Every tool loads only the shared libraries it needs (CMakeLists.txt, docs/architecture.md): the
small tools neither gmsh/OpenCASCADE nor PETSc/MPI and the serial HDF5; surf2solid loads gmsh; in a
PETSc build the solvers load PETSc and OpenMPI's HDF5, never both HDF5 libraries (`ldd`)."""
import os
import subprocess
import sys
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from fracfsi_test import BIN, PETSC  # noqa: E402

SMALL = ["fracfsi-info", "box-mesh", "mesh-convert", "xdmf-series"]
MPI_TOOLS = ["solve-fluid", "solve-contact", "fsi-step", "assemble-transfer", "refine-by-indicator"]
HEAVY = {"gmsh": "libgmsh", "OpenCASCADE": "libTK", "PETSc": "libpetsc", "MPI": "libmpi"}


def libs(tool):
    """The sonames that `ldd` resolves for BIN/tool."""
    out = subprocess.run(["ldd", os.path.join(BIN, tool)], capture_output=True, text=True, check=True).stdout
    return [line.split()[0] for line in out.splitlines() if "=>" in line]


class LinkFootprint(unittest.TestCase):
    def test_small_tools_are_light(self):
        for tool in SMALL:
            with self.subTest(tool=tool):
                names = libs(tool)
                for what, prefix in HEAVY.items():
                    self.assertFalse([n for n in names if n.startswith(prefix)], f"{tool} loads {what}: {names}")
                self.assertIn("libhdf5_serial.so", " ".join(names), f"{tool}: the serial HDF5")
                self.assertNotIn("hdf5_openmpi", " ".join(names), tool)

    def test_surf2solid_loads_gmsh(self):
        self.assertTrue([n for n in libs("surf2solid") if n.startswith("libgmsh")])

    def test_one_hdf5_per_tool(self):
        for tool in SMALL + MPI_TOOLS + ["surf2solid", "synth-fracture"]:
            with self.subTest(tool=tool):
                names = libs(tool)
                hdf5 = [n for n in names if n.startswith("libhdf5")]
                flavours = {"openmpi" if "openmpi" in n else "serial" for n in hdf5}
                self.assertLessEqual(len(flavours), 1, f"{tool}: {hdf5}")

    @unittest.skipUnless(PETSC, "built without PETSc")
    def test_solvers_load_petsc(self):
        for tool in MPI_TOOLS:
            with self.subTest(tool=tool):
                names = libs(tool)
                self.assertTrue([n for n in names if n.startswith("libpetsc")], f"{tool}: {names}")
                self.assertNotIn("hdf5_serial", " ".join(names), tool)


if __name__ == "__main__":
    unittest.main()

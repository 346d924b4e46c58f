"""Shared by the tests that run tools under MPI (tests/{la,io,transfer,fsi}/test_*mpi*, *petsc*, *parallel*):
the env (FRACFSI_BIN, FRACFSI_SOURCE, FRACFSI_TMP, FRACFSI_PETSC, FRACFSI_MPIEXEC), the OpenMPI settings,
tool runs on N ranks, the contact patch mesh, dataset reads and relative differences."""
import os
import subprocess

import h5py
import numpy as np

BIN = os.environ.get("FRACFSI_BIN", "build/bin")
SRC = os.environ.get("FRACFSI_SOURCE", os.path.abspath(os.path.join(os.path.dirname(__file__), "..")))
PETSC = os.environ.get("FRACFSI_PETSC", "OFF") == "ON"
MPIEXEC = os.environ.get("FRACFSI_MPIEXEC") or "mpirun"
# OpenMPI refuses root without these; one OpenMP thread per rank on the 2-core machine.
MPI_ENV = dict(OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1", OMP_NUM_THREADS="1")
ENV = dict(os.environ, **MPI_ENV)


def scratch(name):
    """FRACFSI_TMP/name as an absolute path (not created)."""
    return os.path.abspath(os.path.join(os.environ.get("FRACFSI_TMP", "/tmp"), name))


def command(tool, *args, ranks=1):
    """BIN/tool args, prefixed by `MPIEXEC -n ranks --oversubscribe` when ranks > 1."""
    cmd = [os.path.join(BIN, tool), *map(str, args)]
    return [MPIEXEC, "-n", str(ranks), "--oversubscribe"] + cmd if ranks > 1 else cmd


def run(tool, *args, ranks=1, expect=0, cwd=None, timeout=900, exact=False):
    """Runs command(); raises AssertionError unless it exits `expect`. Under mpirun (ranks > 1) any nonzero
    exit matches a nonzero `expect` (mpirun may report its own code) unless exact=True."""
    cmd = command(tool, *args, ranks=ranks)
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


def datasets(path, *names):
    """The values of the named datasets (full paths, e.g. fields/velocity) of an HDF5 file."""
    with h5py.File(path, "r") as f:
        return [f[n][()] for n in names]


def rel(a, b):
    """max |a - b| / max |b|."""
    return float(np.abs(a - b).max() / max(np.abs(b).max(), 1e-300))

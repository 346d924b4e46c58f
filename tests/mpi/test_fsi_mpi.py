#!/usr/bin/python3
"""solve-fluid and fsi-step under `mpirun -n 2` (docs/scale.md): distributed assembly (each rank its
METIS part of the cells, hanging-node and coupling constraints eliminated element by element) gives
the serial result.

* refine-by-indicator on 2 ranks (the indicator's transfer distributed) writes the serial mesh.
* solve-fluid, fictitious domain on a locally refined fluid mesh (hanging nodes): a channel with a
  solid bed (Stokes, pressure drop), multiplier and penalty coupling. Serial with the default direct
  solver against --linear-solver petsc on 1 and on 2 ranks: velocity and pressure agree to the
  linear tolerance (asserted 1e-7 relative; GMRES at 1e-12); the 2-rank run records its partition.
* A 3D fictitious-domain box at the paper's h_f = 50 um (SI water): petsc converges where PETSc's
  absolute ILU zero-pivot test fails (asserted), equal to UMFPACK on 1 and 2 ranks.
* fsi-step on the refined channel with an elastic plate (penalty coupling): the coupled state from 2
  ranks (petsc for the fluid and the solid steps) equals the serial one (default solvers) to the
  coupling tolerance (asserted 1e-6 relative; coupling at 1e-10).

Skipped (exit 77) when built without PETSc; with PETSc a missing mpirun fails. Env: FRACFSI_BIN, FRACFSI_TMP, FRACFSI_PETSC, FRACFSI_MPIEXEC."""
import os
import shutil
import sys
import unittest

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path[:0] = [HERE, os.path.dirname(HERE)]
import fracfsi_test  # noqa: E402
from fracfsi_test import check, decisions, finish, run, scratch, sh  # noqa: E402
from fracfsi_test import MPI_ENV, rel  # noqa: E402
from fracfsi_test import mpi_command as command  # noqa: E402
from fracfsi_test import datasets as fields  # noqa: E402

tmp = scratch("fsi_mpi")
os.environ.update(MPI_ENV)
L, H, DP = 0.01, 0.005, 1.0
FLUID = ["--pressure", "left=%g" % DP, "--pressure", "right=0", "--free-slip", "top,bottom", "--stokes"]
PETSC = ["--linear-solver", "petsc", "--linear-tolerance", "1e-12"]


def mpirun(tool, *args):
    return sh(command(tool, "--quiet", *args, ranks=2))


def main():
    # Built with PETSc (CMake found it): a missing mpirun is a failure, not a skip.
    check(shutil.which(fracfsi_test.MPIEXEC) is not None, "%s is on the PATH (a PETSc build runs under MPI)"
          % fracfsi_test.MPIEXEC)
    finish()
    # 1. Meshes: the channel (quadrilaterals), a plate and a bed (triangles), the channel refined
    #    twice above the bed (hanging nodes along it), the bed's transfer operator.
    run("box-mesh", "--size", "%g,%g" % (L, H), "--cells", "20,10", "-o", tmp("coarse.h5"))
    run("box-mesh", "--size", "0.004,0.0005", "--origin", "0.003,0.00225", "--cells", "24,4", "--simplex",
        "-o", tmp("plate.h5"))
    run("box-mesh", "--size", "%g,0.002" % L, "--cells", "20,4", "--simplex", "-o", tmp("bed.h5"))
    run("refine-by-indicator", tmp("coarse.h5"), tmp("bed.h5"), "--levels", "2", "--indicator-threshold", "0.99",
        "--indicator", "coverage", "-o", tmp("fluid.h5"))
    # refine-by-indicator under mpirun (its indicator is a volume transfer): the same refined mesh
    mpirun("refine-by-indicator", tmp("coarse.h5"), tmp("bed.h5"), "--levels", "2", "--indicator-threshold", "0.99",
           "--indicator", "coverage", "-o", tmp("fluid_2.h5"))
    mesh = ["mesh/points", "mesh/cells/quadrilateral/connectivity", "mesh/constraints/masters",
            "mesh/constraints/weights"]
    same = all(np.array_equal(x, y) for x, y in zip(fields(tmp("fluid.h5"), *mesh), fields(tmp("fluid_2.h5"), *mesh)))
    di = rel(*fields(tmp("fluid_2.h5"), "fields/indicator") + fields(tmp("fluid.h5"), "fields/indicator"))
    check(same and di <= 1e-14, "refine-by-indicator on 2 ranks writes the serial mesh and constraints (bitwise), "
          "indicator to %.1e (summation order)" % di)
    with h5py.File(tmp("fluid.h5"), "r") as f:
        hanging = len(f["mesh/constraints/node"]) if "mesh/constraints/node" in f else 0
    check(hanging > 0, "the refined fluid mesh has hanging nodes (%d)" % hanging)
    run("assemble-transfer", tmp("bed.h5"), tmp("fluid.h5"), "--field", "ones", "-o", tmp("transfer.h5"))

    # 2. solve-fluid: serial direct vs petsc on 1 and 2 ranks, both couplings.
    for coupling in ["multiplier", "penalty"]:
        fd = [tmp("fluid.h5"), "--solid", tmp("bed.h5"), "--transfer", tmp("transfer.h5"), "--coupling", coupling,
              *FLUID]
        run("solve-fluid", *fd, "-o", tmp("fd_%s_direct.h5" % coupling))
        run("solve-fluid", *fd, *PETSC, "-o", tmp("fd_%s_petsc1.h5" % coupling))
        mpirun("solve-fluid", *fd, *PETSC, "-o", tmp("fd_%s_petsc2.h5" % coupling))
        ref = fields(tmp("fd_%s_direct.h5" % coupling), "fields/velocity", "fields/pressure")
        for tag in ["petsc1", "petsc2"]:
            out = tmp("fd_%s_%s.h5" % (coupling, tag))
            v, p = fields(out, "fields/velocity", "fields/pressure")
            dv, dp = rel(v, ref[0]), rel(p, ref[1])
            print("solve-fluid %s %s: max rel. difference to the direct solve: velocity %.2e, pressure %.2e"
                  % (coupling, tag, dv, dp))
            check(dv <= 1e-7 and dp <= 1e-7, "%s %s equals the serial direct solve (1e-7)" % (coupling, tag))
        part = decisions(tmp("fd_%s_petsc2.h5" % coupling)).get("partition", "")
        print("partition:", part)
        check(part.startswith("METIS") and "2 parts" in part, "the 2-rank run records its METIS partition")

    # 3. 3D fictitious domain at the paper's h_f = 50 um in SI units (water): the PSPG pressure rows
    #    inside the solid are ~1e-14, below PETSc's absolute zero-pivot test of ILU(0) (2.2e-14); the
    #    petsc default drops that test (lib/la/petsc_solver.cpp) and matches UMFPACK on 1 and 2 ranks.
    run("box-mesh", "--size", "0.001,0.0005,0.0005", "--cells", "20,10,10", "-o", tmp("box3.h5"))
    run("box-mesh", "--size", "0.0003,0.0005,0.0002", "--origin", "0.00035,0,0.00015", "--cells", "6,10,4", "--simplex",
        "-o", tmp("block3.h5"))
    run("assemble-transfer", tmp("block3.h5"), tmp("box3.h5"), "--field", "ones", "-o", tmp("t3.h5"))
    fd3 = [tmp("box3.h5"), "--solid", tmp("block3.h5"), "--transfer", tmp("t3.h5"), "--coupling", "multiplier",
           "--solid-stabilization", "reaction", "--pressure", "left=1", "--pressure", "right=0",
           "--no-slip", "top,bottom,front,back", "--density", "1000", "--viscosity", "1e-3"]
    run("solve-fluid", *fd3, "-o", tmp("fd3_direct.h5"))
    r = run("solve-fluid", *fd3, *PETSC, "-o", tmp("fd3_pivot.h5"), "-sub_pc_factor_zeropivot", "2.2e-14", expect=1)
    check("DIVERGED_PC_FAILED" in r.stderr, "with PETSc's absolute pivot test the ILU(0) fails: " + r.stderr.strip()[-80:])
    ref = fields(tmp("fd3_direct.h5"), "fields/velocity", "fields/pressure")
    for ranks in [1, 2]:
        out = tmp("fd3_petsc%d.h5" % ranks)
        (mpirun if ranks == 2 else lambda *a: run(*a))("solve-fluid", *fd3, *PETSC, "-o", out)
        v, p = fields(out, "fields/velocity", "fields/pressure")
        print("3D FD at h = 50 um, petsc on %d rank(s): velocity %.2e, pressure %.2e" % (ranks, rel(v, ref[0]), rel(p, ref[1])))
        check(rel(v, ref[0]) <= 1e-7 and rel(p, ref[1]) <= 1e-7, "3D FD, %d rank(s): equals UMFPACK (1e-7)" % ranks)

    # 4. fsi-step: serial default solvers vs 2 ranks with petsc for fluid and solid.
    fsi = [tmp("plate.h5"), "--fluid-mesh", tmp("fluid.h5"), "--displace", "left=0,0", "--young", "1e6",
           "--poisson", "0.3", "--coupling", "penalty", "--penalty", "1e-10", "--tolerance", "1e-10", *FLUID]
    run("fsi-step", *fsi, "-o", tmp("fsi_serial.h5"))
    mpirun("fsi-step", *fsi, *PETSC, "--contact-linear-solver", "petsc", "-o", tmp("fsi_2.h5"))
    names = ["fields/displacement", "fluid/fields/velocity", "fluid/fields/pressure", "results/fluid_force_total"]
    a, b = fields(tmp("fsi_serial.h5"), *names), fields(tmp("fsi_2.h5"), *names)
    for n, x, y in zip(names, b, a):
        d = rel(x, y)
        print("fsi-step 2 ranks vs serial: %s max rel. difference %.2e" % (n, d))
        check(d <= 1e-6, "fsi-step on 2 ranks: %s equals the serial run (1e-6)" % n)
    finish()


@unittest.skipUnless(fracfsi_test.PETSC, "built without PETSc")
class FsiMpi(unittest.TestCase):
    def test_fsi_mpi(self):
        main()


if __name__ == "__main__":
    fracfsi_test.main()  # exit 77 (skipped) when every test was skipped

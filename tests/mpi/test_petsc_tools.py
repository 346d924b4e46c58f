"""The PETSc backend through the tools (docs/scale.md): solve-fluid (3D Stokes duct, 2D Navier-Stokes
channel) and solve-contact (3D contact patch test) with --linear-solver petsc, serially and under
`mpirun -n 2`, against the default direct solvers: the same fields to the solver tolerance, the
contact patch force equal to the applied load; PETSc options pass through; failures keep their
exit codes. Without PETSc: the PETSc options are a usage error. Figures are printed."""
import os
import sys
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
import fracfsi_test  # noqa: E402
from fracfsi_test import PETSC, datasets, patch_mesh, rel  # noqa: E402
from fracfsi_test import mpi_run as run, tmp_path as scratch  # noqa: E402

TMP = scratch("la_petsc")
os.makedirs(TMP, exist_ok=True)

DUCT = ["--density", "1", "--viscosity", "1", "--no-slip", "bottom,top,front,back", "--pressure", "left=1",
        "--pressure", "right=0", "--stokes"]
CHANNEL = ["--density", "1", "--viscosity", "0.01", "--no-slip", "bottom,top", "--parabolic-inflow", "left=1",
           "--flow", "navier-stokes"]
E, DELTA, H = 1e10, 1e-4, 1.0  # patch: two unit-area blocks of height 0.5 each, top pressed down by DELTA
CONTACT = ["--young", repr(E), "--poisson", "0", "--displace", "bottom=free,0,free", "--displace", "left=0,free,free",
           "--displace", "front=free,free,0", "--displace", "top=free,%r,free" % -DELTA,
           "--contact", "lower_top:upper_bottom"]


def path(name):
    return os.path.join(TMP, name)


def fields(f, *names):
    return datasets(f, *("fields/" + n for n in names))


@unittest.skipUnless(PETSC, "built without PETSc")
class PetscFluid(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        run("box-mesh", "--size", "2,1,1", "--cells", "12,6,6", "-o", path("duct.h5"), "--quiet")
        run("box-mesh", "--size", "4,1", "--cells", "32,8", "-o", path("channel.h5"), "--quiet")

    def compare(self, mesh, args, tag):
        ref = path(f"{tag}_ref.h5")
        run("solve-fluid", path(mesh), "-o", ref, *args, "--linear-solver", "umfpack", "--quiet")
        v0, p0 = fields(ref, "velocity", "pressure")
        for ranks in (1, 2):
            out = path(f"{tag}_petsc{ranks}.h5")
            r = run("solve-fluid", path(mesh), "-o", out, *args, "--linear-solver", "petsc", "--quiet", ranks=ranks)
            self.assertIn("petsc(gmres+bjacobi", r.stdout)
            if ranks > 1:
                self.assertIn("rank 0 of 2", r.stdout)
                self.assertEqual(r.stdout.count("solve-fluid:"), 1)  # one summary line, from rank 0
            v, p = fields(out, "velocity", "pressure")
            ev, ep = rel(v, v0), rel(p - p.mean(), p0 - p0.mean())
            print(f"{tag}: {ranks} rank(s): max rel. difference to umfpack: velocity {ev:.2e}, pressure {ep:.2e}")
            # nonlinear tolerance 1e-9 and linear tolerance 1e-8: both solutions are within ~1e-8 of the exact one
            self.assertLess(ev, 1e-6)
            self.assertLess(ep, 1e-6)

    def test_stokes_duct_3d(self):
        self.compare("duct.h5", DUCT, "duct")

    def test_navier_stokes_channel_2d(self):
        self.compare("channel.h5", CHANNEL, "channel")

    def test_petsc_options_pass_through(self):
        r = run("solve-fluid", path("duct.h5"), "-o", path("duct_bcgs.h5"), *DUCT, "--linear-solver", "petsc",
                "-ksp_type", "bcgs", "-pc_type", "jacobi", "-ksp_max_it", "2000")
        self.assertIn("petsc(bcgs+jacobi)", r.stdout)
        r = run("solve-fluid", path("duct.h5"), "-o", path("duct_dd.h5"), *DUCT, "--linear-solver", "petsc", "--",
                "-ksp_type", "fgmres", "-ksp_mistyped_option", "1")
        self.assertIn("petsc(fgmres+bjacobi)", r.stdout)
        self.assertIn("ksp_mistyped_option", r.stdout)  # PETSc names the unused option

    def test_non_convergence_exit_1(self):
        out = path("duct_fail.h5")
        r = run("solve-fluid", path("duct.h5"), "-o", out, *DUCT, "--linear-solver", "petsc", "-ksp_max_it", "3",
                expect=1)
        self.assertIn("no convergence (DIVERGED_ITS) after 3 iterations", r.stderr)
        self.assertFalse(os.path.exists(out))
        r = run("solve-fluid", path("duct.h5"), "-o", out, *DUCT, "--linear-solver", "petsc", "-ksp_max_it", "3",
                ranks=2, expect=1)
        self.assertIn("DIVERGED_ITS", r.stderr)
        self.assertFalse(os.path.exists(out))

    def test_help_documents_petsc_options(self):
        out = run("solve-fluid", "--help").stdout
        self.assertIn("PETSc options", out)
        self.assertIn("petsc (KSP", out)


@unittest.skipUnless(PETSC, "built without PETSc")
class PetscContact(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.msh = patch_mesh(TMP)

    def test_patch_3d_serial_and_two_ranks(self):
        ref = path("patch_ref.h5")
        run("solve-contact", self.msh, "-o", ref, *CONTACT, "--quiet")
        (u0,) = fields(ref, "displacement")
        # nu = 0, same E: uniform strain DELTA / H, contact pressure E DELTA / H on the unit area
        force = E * DELTA / H
        for ranks in (1, 2):
            out = path(f"patch_petsc{ranks}.h5")
            r = run("solve-contact", self.msh, "-o", out, *CONTACT, "--linear-solver", "petsc", "--quiet", ranks=ranks)
            (u,) = fields(out, "displacement")
            e = rel(u, u0)
            print(f"patch3d: {ranks} rank(s): max rel. displacement difference to cholmod {e:.2e}; stdout: {r.stdout.strip()}")
            self.assertLess(e, 1e-8)
            self.assertIn("force (0, %g, 0)" % force, r.stdout)


@unittest.skipIf(PETSC, "built with PETSc")
class WithoutPetsc(unittest.TestCase):
    def test_petsc_options_are_a_usage_error(self):
        r = run("box-mesh", "--size", "1,1", "--cells", "2,2", "-o", path("b.h5"), "-ksp_type", "cg", expect=2)
        self.assertIn("built without PETSc", r.stderr)

    def test_petsc_kind_not_offered(self):
        self.assertNotIn("petsc", run("solve-fluid", "--help").stdout)


if __name__ == "__main__":
    fracfsi_test.main()  # exit 77 (skipped) when every test was skipped

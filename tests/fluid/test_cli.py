"""solve-fluid as pipelines and fsi-step call it: options, HDF5 layout of the results, the BDF2
history round trip (--initial), the fictitious domain from an assemble-transfer file, the
iterative solver, and exit codes with diagnoses."""
import os
import subprocess
import sys
import unittest

import h5py
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
BIN = os.environ.get("FRACFSI_BIN", "build/bin")
TMP = os.path.join(os.environ.get("FRACFSI_TMP", "/tmp"), "fluid_cli")
os.makedirs(TMP, exist_ok=True)


def tool(name, *args, expect=0):
    p = subprocess.run([os.path.join(BIN, name), *map(str, args)], capture_output=True, text=True)
    if p.returncode != expect:
        raise AssertionError(f"{name} {' '.join(map(str, args))}: exit {p.returncode}, expected {expect}\n"
                             f"{p.stdout}\n{p.stderr}")
    return p


def path(name):
    return os.path.join(TMP, name)


class SolveFluidCli(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        tool("box-mesh", "--size", "2,1", "--cells", "32,16", "-o", path("channel.h5"), "--quiet")

    def test_help_lists_the_interface(self):
        out = tool("solve-fluid", "--help").stdout
        for opt in ["--density", "--viscosity", "--no-slip", "--free-slip", "--velocity", "--parabolic-inflow",
                    "--pressure", "--solid", "--solid-velocity", "--solid-region", "--transfer", "--penalty",
                    "--indicator-threshold", "--coupling", "--steady", "--time-step", "--steps", "--stokes",
                    "--flux-plane", "--initial", "--linear-solver", "--picard"]:
            self.assertIn(opt, out)

    def test_poiseuille_results_layout(self):
        out = path("pois.h5")
        p = tool("solve-fluid", path("channel.h5"), "-o", out, "--density", 1, "--viscosity", 1,
                 "--no-slip", "bottom,top", "--pressure", "left=1", "--pressure", "right=0",
                 "--flux-plane", "mid=1,0,1,0")
        self.assertIn("Q[right]", p.stdout)
        q_exact = 1.0 / (12 * 2.0)
        with h5py.File(out) as f:
            for name in ["velocity", "velocity_old", "pressure"]:
                self.assertIn(name, f["fields"])
            self.assertEqual(f["fields/velocity"].shape, (33 * 17, 2))
            q = f["results/flow_rate/right"][()]
            q = float(np.ravel(q)[0])
            self.assertEqual(f["results/flow_rate/right"].attrs["units"], "m^2/s")
            self.assertLess(abs(q - q_exact) / q_exact, 0.005)
            qm = float(np.ravel(f["results/flow_rate/mid"][()])[0])
            self.assertAlmostEqual(qm, q, delta=5e-3 * q)  # PSPG: mass is conserved to O(h^2) per section
            hist = f["results/residual_history/nonlinear"][:]
            self.assertLess(hist[-1], 1e-9 * hist[0])
            self.assertIn("model_decisions", f.attrs)
            u = f["fields/velocity"][:]
            self.assertAlmostEqual(u[:, 0].max(), 1 / 16, delta=0.01 / 16)  # u_max = dp w^2 / (8 mu L)

    def test_bdf2_history_round_trip(self):
        common = [path("channel.h5"), "--density", 1, "--viscosity", 1, "--no-slip", "bottom,top",
                  "--pressure", "left=1", "--pressure", "right=0", "--time-step", 0.01, "--quiet"]
        tool("solve-fluid", *common, "--steps", 4, "-o", path("t4.h5"))
        tool("solve-fluid", *common, "--steps", 2, "-o", path("t2.h5"))
        tool("solve-fluid", *common, "--steps", 2, "--initial", path("t2.h5"), "-o", path("t22.h5"))
        with h5py.File(path("t4.h5")) as a, h5py.File(path("t22.h5")) as b:
            self.assertLess(np.abs(a["fields/velocity"][:] - b["fields/velocity"][:]).max(), 1e-10)
            self.assertAlmostEqual(float(np.ravel(b["results/time"][()])[0]), 0.04, places=12)

    def test_fictitious_domain_from_a_transfer_file(self):
        # A plate [0,2] x [0,0.5] immersed in the channel: aperture 0.5 between plate and top wall.
        tool("box-mesh", "--size", "2,0.5", "--cells", "24,6", "--simplex", "-o", path("plate.h5"), "--quiet")
        tool("assemble-transfer", path("plate.h5"), path("channel.h5"), "-o", path("T.h5"), "--quiet")
        args = [path("channel.h5"), "--density", 1, "--viscosity", 1, "--no-slip", "bottom,top",
                "--pressure", "left=1", "--pressure", "right=0", "--solid", path("plate.h5"), "--quiet"]
        tool("solve-fluid", *args, "--transfer", path("T.h5"), "-o", path("fd.h5"),
             "--solid-output", path("fd_solid.h5"))
        tool("solve-fluid", *args, "-o", path("fd_fly.h5"), "--coupling", "multiplier")
        q_exact = 0.5 ** 3 / (12 * 2.0)
        with h5py.File(path("fd.h5")) as f, h5py.File(path("fd_fly.h5")) as g:
            q = float(np.ravel(f["results/flow_rate/right"][()])[0])
            self.assertLess(abs(q - q_exact) / q_exact, 0.03)
            self.assertAlmostEqual(q, float(np.ravel(g["results/flow_rate/right"][()])[0]), delta=1e-6 * q_exact)
            self.assertIn("lambda_fsi", f["fields"])
            F = f["results/force/domain"][:]
            self.assertEqual(f["results/force/domain"].attrs["units"], "N")
            self.assertGreater(F[0], 0)  # the flow drags the plate downstream
        with h5py.File(path("fd_solid.h5")) as s:
            self.assertAlmostEqual(s["fields/fluid_force"][:, 0].sum(), F[0], delta=1e-9 * abs(F[0]))

    def test_default_coupling_is_cut_where_it_runs(self):
        # solve-fluid --solid without --coupling (docs/fluid.md "Which coupling"): cut cells on this
        # one-rank quad mesh, the same run as --coupling cut, within the acceptance bound of the cubic
        # law at 8 cells across the aperture; the paper's augmented coupling with --transfer or on a
        # triangle mesh, each decision naming why.
        from fracfsi_test import decisions  # noqa: E402 (tests/ on the path above)
        tool("box-mesh", "--size", "2,0.5", "--cells", "24,6", "--simplex", "-o", path("plate_c.h5"), "--quiet")
        tool("box-mesh", "--size", "2,1", "--cells", "32,16", "--simplex", "-o", path("channel_tri.h5"), "--quiet")
        tool("assemble-transfer", path("plate_c.h5"), path("channel.h5"), "-o", path("T_c.h5"), "--quiet")
        bc = ["--density", 1, "--viscosity", 1, "--no-slip", "bottom,top", "--pressure", "left=1",
              "--pressure", "right=0", "--solid", path("plate_c.h5"), "--quiet"]
        tool("solve-fluid", path("channel.h5"), *bc, "-o", path("auto.h5"))
        tool("solve-fluid", path("channel.h5"), *bc, "-o", path("cut.h5"), "--coupling", "cut")
        tool("solve-fluid", path("channel.h5"), *bc, "-o", path("auto_t.h5"), "--transfer", path("T_c.h5"))
        tool("solve-fluid", path("channel_tri.h5"), *bc, "-o", path("auto_tri.h5"))
        d = decisions(path("auto.h5"))
        self.assertTrue(d["coupling"].startswith("cut (auto"), d["coupling"])
        self.assertTrue(decisions(path("auto_t.h5"))["coupling"].startswith("augmented, the paper's volume coupling "
                                                                            "(auto: --transfer"))
        self.assertIn("quadrilaterals", decisions(path("auto_tri.h5"))["coupling"])
        self.assertNotIn("coupling", decisions(path("cut.h5")))  # an explicit --coupling is no decision
        q_exact = 0.5 ** 3 / (12 * 2.0)
        with h5py.File(path("auto.h5")) as a, h5py.File(path("cut.h5")) as c:
            q = float(np.ravel(a["results/flow_rate/right"][()])[0])
            self.assertEqual(q, float(np.ravel(c["results/flow_rate/right"][()])[0]))
            print(f"default coupling (cut): Q = {q:.6g}, {100 * (q - q_exact) / q_exact:+.3f} % against the cubic law")
            self.assertLess(abs(q - q_exact) / q_exact, 0.025)

    def test_iterative_solver_in_3d(self):
        tool("box-mesh", "--size", "2,1,0.5", "--cells", "8,6,3", "-o", path("duct.h5"), "--quiet")
        args = [path("duct.h5"), "--density", 1, "--viscosity", 1, "--no-slip", "bottom,top",
                "--free-slip", "front,back", "--pressure", "left=1", "--pressure", "right=0", "--quiet"]
        tool("solve-fluid", *args, "-o", path("d_lu.h5"), "--linear-solver", "umfpack")
        p = tool("solve-fluid", *args, "-o", path("d_it.h5"), "--linear-solver", "gmres-bilu0")
        self.assertIn("linear iterations", p.stdout)
        with h5py.File(path("d_lu.h5")) as a, h5py.File(path("d_it.h5")) as b:
            qa = float(np.ravel(a["results/flow_rate/right"][()])[0])
            qb = float(np.ravel(b["results/flow_rate/right"][()])[0])
            self.assertAlmostEqual(qa, qb, delta=1e-6 * qa)
            self.assertGreater(b["results/linear_iterations"][:].max(), 0)
            print(f"gmres-bilu0 iterations per Newton step: {b['results/linear_iterations'][:].astype(int)}")

    def test_exit_codes_and_diagnoses(self):
        ch = path("channel.h5")
        p = tool("solve-fluid", ch, "-o", path("x.h5"), "--no-slip", "nowhere", expect=2)
        self.assertIn("nowhere", p.stderr)
        tool("solve-fluid", ch, "-o", path("x.h5"), "--coupling", "magic", expect=2)
        tool("solve-fluid", ch, "-o", path("x.h5"), "--viscosity", 0, expect=2)
        # A lid at Re 1e6: --flow auto refuses a steady laminar solve (exit 2, the estimate and the
        # --laminar-below limit named, nothing written); forced, Newton fails with the Reynolds diagnosis.
        lid = ("--density", 1, "--viscosity", 1e-6, "--no-slip", "left,right,bottom", "--velocity", "top=1,0",
               "--max-iterations", 3)
        p = tool("solve-fluid", ch, "-o", path("x.h5"), *lid, expect=2)
        self.assertIn("--laminar-below", p.stderr)
        self.assertIn("Re = rho U w / mu = 1e+06", p.stderr)
        self.assertEqual(len(p.stderr.strip().splitlines()), 1)
        self.assertFalse(os.path.exists(path("x.h5")))
        for more in (("--laminar-below", 1e7), ("--time-step", 0.1)):  # a raised limit, a transient run: solved
            p = tool("solve-fluid", ch, "-o", path("x.h5"), *lid, *more, expect=1)  # (Newton's 3 steps fail)
            self.assertNotIn("--laminar-below", p.stderr)
        p = tool("solve-fluid", ch, "-o", path("x.h5"), *lid, "--flow", "navier-stokes", expect=1)
        self.assertIn("Reynolds", p.stderr)
        self.assertFalse(os.path.exists(path("x.h5")))


if __name__ == "__main__":
    unittest.main(verbosity=2)

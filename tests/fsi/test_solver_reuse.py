#!/usr/bin/python3
"""fsi-step keeps its solver structures across the coupling iterations (issue 17, point 4; docs/scale.md
"Solver reuse"), and the results are those of a run that rebuilds them (--no-solver-reuse):

* Scenes: the elastic plate in a channel of test_fsi_step (Stokes) with the penalty and the multiplier
  coupling, and with the cut cells; two elastic blocks closing a fluid channel until they touch
  (contact active, the fluid box following the solid); under `mpirun -n 2` with PETSc for the fluid
  and the contact (a PETSc build only).
* Same results: every numeric dataset of the state file (fields, fluid fields, results; timings aside)
  within 1e-12 of the rebuilding run's, relative to its largest value.
* Reuse happens (results/coupling/reuse/*): one contact set-up for all iterations, fewer contact
  factorisations than contact solves (a solve whose active set is the kept factor's uses it), one
  fluid pattern and one linear solver (volume coupling) with one UMFPACK symbolic analysis for all
  factorisations; the rebuilding run sets up everything once per iteration. The decision line
  "solver reuse" says so.

Env: FRACFSI_BIN, FRACFSI_SOURCE, FRACFSI_TMP, FRACFSI_PETSC, FRACFSI_MPIEXEC."""
import os
import subprocess
import sys
import unittest

import h5py
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
import fracfsi_test  # noqa: E402
from fracfsi_test import MPI_ENV, PETSC, SRC, check, decisions, finish, mpi_command, run, scratch, sh  # noqa: E402

tmp = scratch("fsi_solver_reuse")
L, H, DP = 0.01, 0.005, 1.0
PLATE = ["--displace", "left=0,0", "--young", "1e6", "--poisson", "0.3", "--pressure", "left=%g" % DP,
         "--pressure", "right=0", "--free-slip", "top,bottom", "--stokes"]


def numeric(path):
    out = {}
    with h5py.File(path, "r") as f:
        f.visititems(lambda n, o: out.__setitem__(n, o[()]) if isinstance(o, h5py.Dataset) and o.dtype.kind in "fiu"
                     and "seconds" not in n and "/reuse/" not in n else None)
    return out


def difference(a, b):
    """Largest relative difference over the datasets of two state files, the dataset, and the count."""
    da, db = numeric(a), numeric(b)
    worst, where = 0.0, "-"
    if set(da) != set(db):
        return np.inf, "datasets %s" % sorted(set(da) ^ set(db)), 0
    for k in da:
        x, y = np.asarray(da[k], float), np.asarray(db[k], float)
        if x.shape != y.shape:
            return np.inf, k, len(da)
        scale = max(np.abs(x).max(initial=0), np.abs(y).max(initial=0))
        d = np.abs(x - y).max(initial=0) / scale if scale > 0 else 0.0
        if d > worst:
            worst, where = d, k
    return worst, where, len(da)


def reuse(path):
    with h5py.File(path, "r") as f:
        r = {k: int(v[0]) for k, v in f["results/coupling/reuse"].items() if "seconds" not in k}
        r["iterations"] = int(f["results/coupling/iterations"][0])
        r["contact_solves"] = int(np.count_nonzero(f["results/coupling/solid_newton_iterations"][:]))
        r["active"] = int(f["results/coupling/active_nodes"][:].max())
    return r


def both(name, args, mpi=False):
    """The step with reuse and with --no-solver-reuse: (their difference, reuse record of each)."""
    out = {}
    for mode, extra in (("reuse", []), ("rebuild", ["--no-solver-reuse"])):
        out[mode] = tmp("%s_%s.h5" % (name, mode))
        cmd = [*args, "-o", out[mode], *extra]
        if mpi:
            sh(mpi_command("fsi-step", "--quiet", *cmd, ranks=2))
        else:
            run("fsi-step", *cmd)
    d, where, n = difference(out["reuse"], out["rebuild"])
    r, b = reuse(out["reuse"]), reuse(out["rebuild"])
    print("%s: %d coupling iterations; max relative difference %.2e (%s) over %d datasets\n  reuse   %s\n  rebuild %s"
          % (name, r["iterations"], d, where, n, r, b))
    check(d <= 1e-12, "%s: the same results with and without reuse (%.1e relative, %s)" % (name, d, where))
    check(r["iterations"] == b["iterations"] and r["iterations"] >= 3,
          "%s: the same coupling iterations, at least 3 (%d)" % (name, r["iterations"]))
    check(r["enabled"] == 1 and b["enabled"] == 0, "%s: results/coupling/reuse/enabled records the mode" % name)
    line = decisions(out["reuse"]).get("solver reuse", "")
    check(line.startswith("kept across the coupling iterations"), "%s: the decision line 'solver reuse' (%s)" % (name, line))
    return r, b


def check_kept(name, r, b, volume=True):
    n, solves = r["iterations"], r["contact_solves"]
    check(r["solid_setups"] == 1 and b["solid_setups"] == solves,
          "%s: one contact set-up for %d solves (rebuilding: %d)" % (name, solves, b["solid_setups"]))
    check(r["solid_factorizations"] < b["solid_factorizations"] and r["solid_reused_factors"] >= 1,
          "%s: contact factorisations %d < %d, %d Newton steps on the kept factor" %
          (name, r["solid_factorizations"], b["solid_factorizations"], r["solid_reused_factors"]))
    check(r["solid_analyses"] == 1 and b["solid_analyses"] == solves,
          "%s: one CHOLMOD analysis (rebuilding: %d)" % (name, b["solid_analyses"]))
    fs = r["fluid_solves"]
    check(fs >= n - 1 and b["fluid_solves"] == fs, "%s: %d fluid solves in %d iterations" % (name, fs, n))
    if volume:
        check(r["fluid_setups"] == 1 and r["fluid_linear_solvers"] == 1 and b["fluid_setups"] == fs and
              b["fluid_linear_solvers"] == fs, "%s: one fluid pattern and linear solver for %d solves" % (name, fs))
        check(r["fluid_symbolic_analyses"] == 1 < r["fluid_factorizations"] and b["fluid_symbolic_analyses"] == fs,
              "%s: one UMFPACK symbolic analysis for %d factorisations (rebuilding: %d)" %
              (name, r["fluid_factorizations"], b["fluid_symbolic_analyses"]))


def blocks():
    W, H1, H2, GAP, HF = 0.01, 0.002, 0.002, 4e-4, 2e-4
    geo = dict(W=W, H1=H1, H2=H2, gap=GAP, h_lower=5e-4, h_upper=4e-4)  # test_coupled_extremes' blocks
    numbers = [a for k, v in geo.items() for a in ("-setnumber", k, str(v))]
    subprocess.run(["gmsh", "-2", "-format", "msh41", *numbers, os.path.join(SRC, "data/meshes/contact/patch2d.geo"),
                    "-o", tmp("blocks.msh")], check=True, capture_output=True)
    run("box-mesh", "--size", "%g,%g" % (W, H1 + GAP + H2), "--cells", "%d,%d" % (round(W / HF), round((H1 + GAP + H2) / HF)),
        "-o", tmp("box.h5"))
    return [tmp("blocks.msh"), "--fluid-mesh", tmp("box.h5"), "--displace", "bottom=0,0", "--displace", "top=0,-4.2e-4",
            "--displace", "left=0,free", "--displace", "right=0,free", "--contact", "lower_top:upper_bottom",
            "--no-slip", "top,bottom", "--fluid-follows-solid", "--pressure", "left=%g" % DP, "--pressure", "right=0",
            "--stokes", "--coupling", "penalty", "--relative-penalty", "1e-10", "--solid-stabilization", "reaction",
            "--model-solid", "elastic", "--young", "1e5", "--poisson", "0.3"]


def main():
    run("box-mesh", "--size", "%g,%g" % (L, H), "--cells", "40,20", "-o", tmp("fluid.h5"))
    run("box-mesh", "--size", "0.004,0.0005", "--origin", "0.003,0.00225", "--cells", "24,4", "--simplex",
        "-o", tmp("plate.h5"))
    plate = [tmp("plate.h5"), "--fluid-mesh", tmp("fluid.h5"), *PLATE]
    # 1. Volume coupling, penalty and multiplier: everything kept.
    for coupling in ("penalty", "multiplier"):
        r, b = both(coupling, [*plate, "--coupling", coupling, "--relative-penalty", "1e-10"])
        check_kept(coupling, r, b)
    # 2. Contact: the blocks touch (active set in every contact solve), the fluid box follows the solid.
    r, b = both("contact", blocks())
    check(r["active"] > 0, "contact: the blocks touch (%d active contact nodes)" % r["active"])
    check_kept("contact", r, b)
    # 3. Cut cells: the contact problem kept; the fluid's pattern is the cut's (rebuilt per iteration),
    #    its linear solver kept (UMFPACK re-analyses where the cut's pattern changed).
    r, b = both("cut", [*plate, "--coupling", "cut"])
    check_kept("cut", r, b, volume=False)
    check(r["fluid_linear_solvers"] == 1 and r["fluid_symbolic_analyses"] <= b["fluid_symbolic_analyses"],
          "cut: one fluid linear solver, %d symbolic analyses (rebuilding: %d)" %
          (r["fluid_symbolic_analyses"], b["fluid_symbolic_analyses"]))
    # 4. Two ranks, PETSc for the fluid and the contact (structures kept per rank).
    if PETSC:
        os.environ.update(MPI_ENV)
        r, b = both("mpi", [*plate, "--coupling", "penalty", "--relative-penalty", "1e-10", "--fluid-linear-solver",
                            "petsc", "--fluid-linear-tolerance", "1e-12", "--contact-linear-solver", "petsc"], mpi=True)
        check(r["solid_setups"] == 1 and r["fluid_setups"] == 1 and r["fluid_linear_solvers"] == 1 and
              r["solid_factorizations"] < b["solid_factorizations"],
              "mpi: one contact set-up, one fluid partition and linear solver (%s)" % r)
    finish()


class SolverReuse(unittest.TestCase):
    def test_solver_reuse(self):
        main()


if __name__ == "__main__":
    fracfsi_test.main()

#!/usr/bin/python3
"""fsi-step with its solver structures kept across the coupling iterations against --no-solver-reuse
(issue 17, point 4; docs/scale.md "Solver reuse"): per case the median over the runs of the process's
CPU seconds (user + system: the wall clock of a shared machine is not the run's), of the seconds per
coupling iteration, of the set-up (contact problem: stiffness, contact rows; fluid: dof numbering,
pattern, T_fsi, coupling) and of the fluid's linear solves (factorisations), the counts of set-ups,
symbolic analyses and factorisations, and the largest relative difference of the two state files.

  solver_reuse.py BUILD RESULTS [--runs 3] [--cases plate3d,rough3]
Cases: plate3d (an elastic plate in a 3D channel, Stokes, penalty coupling; built here), rough3 (one
load step of pipelines/rough3.mk SIZE=ci, built with make into RESULTS/fsi_rough3). CSV on stdout."""
import argparse
import os
import resource
import statistics
import subprocess
import sys

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, HERE)
from compare_states import datasets  # noqa: E402


def sh(*cmd, **kw):
    """Runs cmd; returns its CPU seconds (user + system; the wall clock of a shared machine is not its own)."""
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    subprocess.run([str(c) for c in cmd], check=True, stdout=subprocess.DEVNULL, **kw)
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r1.ru_utime + r1.ru_stime - r0.ru_utime - r0.ru_stime


def plate3d(bin_dir, work):
    fluid, plate = os.path.join(work, "fluid.h5"), os.path.join(work, "plate.h5")
    if not os.path.exists(plate):
        sh(os.path.join(bin_dir, "box-mesh"), "--quiet", "--size", "0.01,0.005,0.005", "--cells", "20,10,10", "-o", fluid)
        sh(os.path.join(bin_dir, "box-mesh"), "--quiet", "--size", "0.004,0.0005,0.003", "--origin", "0.003,0.00225,0.001",
           "--cells", "12,2,8", "--simplex", "-o", plate)
    return [plate, "--fluid-mesh", fluid, "--displace", "left=0,0,0", "--young", "1e5", "--poisson", "0.3",
            "--pressure", "left=1", "--pressure", "right=0", "--free-slip", "top,bottom,front,back", "--stokes",
            "--coupling", "penalty", "--relative-penalty", "1e-10", "--tolerance", "1e-6"]


def rough3(bin_dir, work):
    """The pipeline's step 1 (closure 2e-4 m per side) from its step 0."""
    build = os.path.dirname(bin_dir.rstrip("/"))
    sh("make", "-s", "-f", os.path.join(ROOT, "pipelines/rough3.mk"), "SIZE=ci", "OUT=" + work, "BUILD=" + build,
       os.path.join(work, "step_000.h5"), cwd=ROOT)
    return [os.path.join(work, "step_000.h5"), "--displace", "left=0,free,free", "--displace", "right=0,free,free",
            "--displace", "front=free,0,free", "--displace", "back=free,0,free", "--displace", "wedge_left=0,free,0",
            "--contact", "wedge_upper_fracture:top_body_fracture_branch",
            "--contact", "bottom_body_fracture_main:top_body_fracture_main",
            "--contact", "bottom_body_fracture_branch:wedge_lower_fracture",
            "--pressure", "left=0.1", "--pressure", "right=0", "--no-slip", "top,bottom,front,back", "--stokes",
            "--young", "1e10", "--poisson", "0.33", "--density", "1000", "--viscosity", "1e-3", "--coupling", "penalty",
            "--relative-penalty", "1e-8", "--coupling-threshold", "0.5", "--solid-stabilization", "reaction",
            "--fluid-follows-solid", "--tolerance", "1e-9", "--max-iterations", "20", "--load", "0.0002",
            "--displace", "top=free,free,-0.0002", "--displace", "bottom=free,free,0.0002"]


def record(path):
    with h5py.File(path, "r") as f:
        r = {k: float(v[0]) for k, v in f["results/coupling/reuse"].items()}
        r["iterations"] = int(f["results/coupling/iterations"][0])
        r["seconds"] = float(np.sum(f["results/coupling/seconds"][:]))
    return r


def max_difference(a, b):
    with h5py.File(a, "r") as fa, h5py.File(b, "r") as fb:
        da, db = datasets(fa), datasets(fb)
    worst = 0.0
    for k in set(da) & set(db):
        x, y = np.asarray(da[k], float), np.asarray(db[k], float)
        scale = max(np.abs(x).max(initial=0), np.abs(y).max(initial=0))
        if scale > 0:
            worst = max(worst, float(np.abs(x - y).max(initial=0) / scale))
    return worst


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("build")
    ap.add_argument("results")
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--cases", default="plate3d,rough3")
    args = ap.parse_args()
    bin_dir = os.path.join(os.path.abspath(args.build), "bin")
    fsi = os.path.join(bin_dir, "fsi-step")
    cols = ["case", "mode", "fluid_nodes", "iterations", "cpu_s_run", "s_per_iteration", "setup_s_per_iteration",
            "fluid_linear_s_per_iteration", "setup_fraction", "solid_setups", "solid_factorizations",
            "fluid_setups", "fluid_linear_solvers", "fluid_symbolic_analyses", "fluid_factorizations", "max_rel_difference"]
    print(",".join(cols))
    for case in args.cases.split(","):
        work = os.path.join(os.path.abspath(args.results), "fsi_" + case)
        os.makedirs(work, exist_ok=True)
        cmd = {"plate3d": plate3d, "rough3": rough3}[case](bin_dir, work)
        out = {m: os.path.join(work, "%s.h5" % m) for m in ("reuse", "rebuild")}
        recs = {m: [] for m in out}
        for _ in range(args.runs):  # alternating, so that the machine's load hits both alike
            for m in out:
                cpu = sh(fsi, "--quiet", *cmd, "-o", out[m], *(["--no-solver-reuse"] if m == "rebuild" else []),
                         env=dict(os.environ, OMP_NUM_THREADS="1", OPENBLAS_NUM_THREADS="1"))
                recs[m].append(dict(record(out[m]), cpu=cpu))
        with h5py.File(out["reuse"], "r") as f:
            nodes = f["fluid/mesh/points"].shape[0]
        diff = max_difference(out["reuse"], out["rebuild"])
        for m, rs in recs.items():
            med = lambda key: statistics.median(r[key] for r in rs)  # noqa: E731
            n = rs[0]["iterations"]
            setup = med("solid_setup_seconds") + med("fluid_setup_seconds")
            row = [case, m, nodes, n, "%.3g" % med("cpu"), "%.3g" % (med("seconds") / n), "%.3g" % (setup / n),
                   "%.3g" % (med("fluid_linear_seconds") / n), "%.3f" % (setup / med("seconds")),
                   *("%d" % rs[0][k] for k in ("solid_setups", "solid_factorizations", "fluid_setups",
                                               "fluid_linear_solvers", "fluid_symbolic_analyses", "fluid_factorizations")),
                   "%.1e" % diff]
            print(",".join(map(str, row)), flush=True)


if __name__ == "__main__":
    main()

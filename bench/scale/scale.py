"""Strong scaling 1 -> 2 ranks of the PETSc backend (docs/scale.md): solve-fluid (3D Stokes duct, Q1)
and solve-contact (3D contact patch, P1 tets), each with --linear-solver petsc, serially and under
mpirun -n 2; the serial default solver (umfpack / cholmod) as the reference peer. assemble-transfer
from a tet sphere into the same duct: serial, under `mpirun -n 1` and `-n 2`. Median of 3 wall
times per case, ratios against the 1-rank run of the same script."""
import csv
import os
import re
import statistics
import subprocess
import sys
import time

import h5py
import numpy as np

BUILD = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else "build")
RESULTS = os.path.abspath(sys.argv[2] if len(sys.argv) > 2 else os.path.join(BUILD, "bench", "results"))
SRC = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
BIN = os.path.join(BUILD, "bin")
TMP = os.path.join(RESULTS, "scale_tmp")
QUICK = os.environ.get("BENCH_QUICK") == "1"
ENV = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1", OMP_NUM_THREADS="1")
os.makedirs(TMP, exist_ok=True)


def run(cmd, ranks=1):
    if ranks > 1 or ranks == -1:  # -1: one rank under mpirun
        ranks = abs(ranks)
        cmd = ["mpirun", "-n", str(ranks), "--bind-to", "none"] + cmd
    t0 = time.perf_counter()
    p = subprocess.run(cmd, capture_output=True, text=True, env=ENV)
    dt = time.perf_counter() - t0
    if p.returncode != 0:
        raise SystemExit(f"scale: {' '.join(cmd)} failed ({p.returncode}):\n{p.stderr}")
    return dt, p.stdout


def solve_seconds(out):
    """the part the tool records: fluid /results/seconds_linear_solve, contact sum of newton_step_seconds,
    transfer /results/transfer/seconds (the whole assembly on the slowest rank)"""
    with h5py.File(out) as f:
        if "transfer" in f["results"]:
            return float(np.ravel(f["results/transfer/seconds"][()])[0])
        if "seconds_linear_solve" in f["results"]:
            return float(np.ravel(f["results/seconds_linear_solve"][()])[0])
        return float(np.sum(f["results/newton_step_seconds"][()]))


def median_of_3(cmd, ranks=1):
    """median wall time of the tool and median solve time from its output"""
    walls, solves = [], []
    for _ in range(3):
        walls.append(run(cmd, ranks)[0])
        solves.append(solve_seconds(cmd[cmd.index("-o") + 1]))
    return statistics.median(walls), statistics.median(solves)


help_text = subprocess.run([os.path.join(BIN, "solve-fluid"), "--help"], capture_output=True, text=True).stdout
if "petsc (KSP" not in help_text:
    print("bench/scale: built without PETSc (FRACFSI_WITH_PETSC=OFF): skipped")
    sys.exit(0)

cells = "24,12,12" if QUICK else "40,20,20"
duct = os.path.join(TMP, "duct.h5")
subprocess.run([os.path.join(BIN, "box-mesh"), "--size", "2,1,1", "--cells", cells, "-o", duct, "--quiet"], check=True)
h = "0.1" if QUICK else "0.06"
patch = os.path.join(TMP, f"patch3d_{h}.msh")
if not os.path.exists(patch):
    subprocess.run(["gmsh", "-3", "-format", "msh41", "-v", "1", "-setnumber", "h_lower", h, "-setnumber", "h_upper",
                    str(0.9 * float(h)), os.path.join(SRC, "data", "meshes", "contact", "patch3d.geo"), "-o", patch],
                   check=True, stdout=subprocess.DEVNULL)

fluid = [os.path.join(BIN, "solve-fluid"), duct, "-o", os.path.join(TMP, "f.h5"), "--density", "1", "--viscosity", "1",
         "--no-slip", "bottom,top,front,back", "--pressure", "left=1", "--pressure", "right=0", "--stokes", "--quiet"]
contact = [os.path.join(BIN, "solve-contact"), patch, "-o", os.path.join(TMP, "c.h5"), "--young", "1e10",
           "--poisson", "0.3", "--displace", "bottom=free,0,free", "--displace", "left=0,free,free",
           "--displace", "front=free,free,0", "--displace", "top=free,-1e-4,free", "--contact",
           "lower_top:upper_bottom", "--quiet"]

# transfer: an unstructured tet sphere (gmsh) inside the duct, about as many cells as the duct
hs = "0.08" if QUICK else "0.05"
sphere = os.path.join(TMP, f"sphere_{hs}.msh")
if not os.path.exists(sphere):
    geo = os.path.join(TMP, "sphere.geo")
    with open(geo, "w") as g:
        g.write('SetFactory("OpenCASCADE");\nSphere(1) = {1, 0.5, 0.5, 0.4};\nPhysical Volume("solid") = {1};\n')
    subprocess.run(["gmsh", "-3", "-format", "msh41", "-v", "1", "-clmax", hs, geo, "-o", sphere + ".tmp.msh"],
                   check=True, stdout=subprocess.DEVNULL)
    os.replace(sphere + ".tmp.msh", sphere)
transfer = [os.path.join(BIN, "assemble-transfer"), sphere, duct, "-o", os.path.join(TMP, "t.h5"), "--quiet"]


def transfer_row():
    """serial; 1 rank under mpirun (the peer of the 2-rank run); 2 ranks. solve = /results/transfer/seconds"""
    run(transfer[:transfer.index("-o") + 1] + [transfer[transfer.index("-o") + 1].replace("t.h5", "t1.h5")] +
        transfer[transfer.index("-o") + 2:])
    wd, sd = median_of_3(transfer)
    w1, s1 = median_of_3(transfer, ranks=-1)
    w2, s2 = median_of_3(transfer, ranks=2)
    out = run(transfer, ranks=2)[1]
    with h5py.File(transfer[transfer.index("-o") + 1]) as f:
        per = np.ravel(f["results/transfer/candidate_pairs_per_rank"][()]).astype(int).tolist()
        sec = np.ravel(f["results/transfer/seconds_per_rank"][()]).round(2).tolist()
        cpu = np.ravel(f["results/transfer/cpu_seconds_per_rank"][()]).round(2).tolist()
    with h5py.File(transfer[transfer.index("-o") + 1].replace("t.h5", "t1.h5")) as f:
        cpu1 = np.ravel(f["results/transfer/cpu_seconds_per_rank"][()]).round(2).tolist()
    return dict(solve="transfer", problem=os.path.basename(sphere) + "->duct", serial_default="serial",
                default_wall_s=round(wd, 3), default_solve_s=round(sd, 3),
                petsc_1rank_wall_s=round(w1, 3), petsc_1rank_solve_s=round(s1, 3),
                petsc_2rank_wall_s=round(w2, 3), petsc_2rank_solve_s=round(s2, 3),
                solve_speedup_1_to_2=round(s1 / s2, 3), wall_speedup_1_to_2=round(w1 / w2, 3),
                summary=out.strip().splitlines()[-1] + f"; pairs per rank {per}, seconds per rank {sec} "
                f"(CPU {cpu}; serial CPU {cpu1})")


rows = []
for name, cmd, direct in [("fluid", fluid, "umfpack"), ("contact", contact, "cholmod")]:
    _, out = run(cmd + ["--linear-solver", "petsc"])
    wd, sd = median_of_3(cmd + ["--linear-solver", direct])
    w1, s1 = median_of_3(cmd + ["--linear-solver", "petsc"])
    w2, s2 = median_of_3(cmd + ["--linear-solver", "petsc"], ranks=2)
    rows.append(dict(solve=name, problem=os.path.basename(cmd[1]), serial_default=direct,
                     default_wall_s=round(wd, 3), default_solve_s=round(sd, 3),
                     petsc_1rank_wall_s=round(w1, 3), petsc_1rank_solve_s=round(s1, 3),
                     petsc_2rank_wall_s=round(w2, 3), petsc_2rank_solve_s=round(s2, 3),
                     solve_speedup_1_to_2=round(s1 / s2, 3), wall_speedup_1_to_2=round(w1 / w2, 3),
                     summary=out.strip().splitlines()[-1]))
rows.append(transfer_row())

with open(os.path.join(RESULTS, "scale.csv"), "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
    w.writeheader()
    w.writerows(rows)
print(f"{'':8} {'':24} {'default (serial)':>22} {'petsc, 1 rank':>16} {'petsc, 2 ranks':>16} {'speed-up 1->2':>14}")
print(f"{'solve':8} {'problem':24} {'':8} {'wall':>6} {'solve':>6} {'wall':>7} {'solve':>7} {'wall':>7} {'solve':>7} "
      f"{'wall':>6} {'solve':>6}")
for r in rows:
    print(f"{r['solve']:8} {r['problem']:24} {r['serial_default']:8} {r['default_wall_s']:6.2f} {r['default_solve_s']:6.2f} "
          f"{r['petsc_1rank_wall_s']:7.2f} {r['petsc_1rank_solve_s']:7.2f} {r['petsc_2rank_wall_s']:7.2f} "
          f"{r['petsc_2rank_solve_s']:7.2f} {r['wall_speedup_1_to_2']:6.2f} {r['solve_speedup_1_to_2']:6.2f}")
for r in rows:
    print(f"  {r['solve']}: {r['summary']}")
print("seconds, median of 3; wall: the whole tool run (read, assembly - split over the ranks -, solve, parallel write); "
      "solve: fluid /results/seconds_linear_solve, contact the Newton steps, transfer the assembly alone "
      "(/results/transfer/seconds, slowest rank); transfer's '1 rank' is the serial tool under mpirun -n 1 "
      "(docs/scale.md)")

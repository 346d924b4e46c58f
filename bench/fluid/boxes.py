"""bench/fluid part "boxes" (issue 17): 3D hex boxes of ~1e4 and ~1e5 nodes (n^3 cells of the cube
[0, 1 mm]^3, water, 1 Pa from x = 0 to x = L, no-slip y and z sides; Re = 83 by the cubic law),
Stokes and Navier-Stokes, fracfsi's linear-solver kinds side by side with FEniCSx on the same mesh
(fenicsx_box.py: Q1-Q1 pressure-stabilised, MUMPS and its best iterative setting).

usage: boxes.py BUILD RESULTS   (run.sh calls it for BENCH_FLUID_PARTS containing "boxes")
Environment: BENCH_BOXES cell counts n ("22 46"), BENCH_REPS runs per case (median; 3),
BENCH_BOXES_KINDS ("umfpack fieldsplit gmres-bilu0"; "fieldsplit-gamg" is fieldsplit with GAMG + SOR on
the velocity block through PETSc options), BENCH_BOXES_FLOWS ("stokes ns"),
BENCH_BOXES_PEER (FEniCSx's solvers, "mumps iterative"), BENCH_FLUID_MEM_GB address-space limit of
each run (14), BENCH_FLUID_TIMEOUT seconds (900). A case that cannot run is reported with its reason:
MUMPS above 6e4 nodes (7.1 GB at 5e4 nodes, fill ~ n^(4/3): > 14 GB), UMFPACK's own estimate (exit 1).
Cut-cell series (docs/fluid.md "Linear solvers"): BENCH_CUT cell counts n ("12 18 24"; empty: none) of
the 4 x 1 x 1 mm box of 4n x n x n hexahedra cut by a 0.3 mm tetrahedral slab tilted by 4 degrees (two
0.35 mm channels), --coupling cut, Stokes, kinds BENCH_CUT_KINDS ("umfpack gmres-bilu0 fieldsplit").
Writes RESULTS/fluid_boxes.csv and RESULTS/fluid_boxes.md.
"""
import json
import os
import resource
import statistics
import subprocess
import sys
import threading
import time

import h5py
import numpy as np

BUILD, RESULTS = sys.argv[1], sys.argv[2]
BIN = os.path.join(BUILD, "bin")
HERE = os.path.dirname(os.path.abspath(__file__))
TMP = os.path.join(RESULTS, "fluid_boxes_tmp")
os.makedirs(TMP, exist_ok=True)
SIZES = [int(n) for n in os.environ.get("BENCH_BOXES", "22 46").split()]
REPEAT = int(os.environ.get("BENCH_REPS", "3"))
KINDS = os.environ.get("BENCH_BOXES_KINDS", "umfpack fieldsplit gmres-bilu0").split()
FLOWS = os.environ.get("BENCH_BOXES_FLOWS", "stokes ns").split()
PEER = os.environ.get("BENCH_BOXES_PEER", "mumps iterative").split()
MEM = int(float(os.environ.get("BENCH_FLUID_MEM_GB", "14")) * 2 ** 30)
TIMEOUT = float(os.environ.get("BENCH_FLUID_TIMEOUT", "900"))
L, RHO, MU, DP = 1e-3, 1000.0, 1e-3, 1.0
ENV = dict(os.environ, OMP_NUM_THREADS="1", OPENBLAS_NUM_THREADS="1")
LOG = open(os.path.join(RESULTS, "fluid_boxes.log"), "w")


def limit():
    resource.setrlimit(resource.RLIMIT_AS, (MEM, MEM))


def run(cmd):
    """(cpu_s, wall_s, peak_rss_bytes, stdout) of cmd under the memory limit; raises on failure"""
    LOG.write("$ " + " ".join(cmd) + "\n")
    LOG.flush()
    out_path, err_path = os.path.join(TMP, ".stdout"), os.path.join(TMP, ".stderr")
    with open(out_path, "w") as fo, open(err_path, "w") as fe:
        t0 = time.perf_counter()
        p = subprocess.Popen(cmd, stdout=fo, stderr=fe, env=ENV, preexec_fn=limit)
        timer = threading.Timer(TIMEOUT, p.kill)
        timer.start()
        _, status, ru = os.wait4(p.pid, 0)  # this child's own CPU time and peak RSS
        timer.cancel()
        wall = time.perf_counter() - t0
    out, err = open(out_path).read(), open(err_path).read()
    LOG.write(out + err)
    rc = os.waitstatus_to_exitcode(status)
    if rc:
        raise RuntimeError((err.strip().splitlines() or [f"exit {rc}"])[-1][:160] + (f" (killed after {TIMEOUT:.0f} s)"
                                                                                     if wall >= TIMEOUT else ""))
    return ru.ru_utime + ru.ru_stime, wall, ru.ru_maxrss * 1024, out


def measured(cmd):
    """run cmd REPEAT times: medians of CPU and wall, the largest peak RSS, the last stdout"""
    runs = [run(cmd) for _ in range(REPEAT)]
    return (statistics.median(r[0] for r in runs), statistics.median(r[1] for r in runs), max(r[2] for r in runs),
            runs[-1][3])


def fracfsi(n, flow, kind):
    mesh = os.path.join(TMP, f"box{n}.h5")
    if not os.path.exists(mesh):
        run([f"{BIN}/box-mesh", "--size", f"{L},{L},{L}", "--cells", f"{n},{n},{n}", "-o", mesh, "--quiet"])
    out = os.path.join(TMP, f"box{n}_{flow}_{kind}.h5")
    cmd = [f"{BIN}/solve-fluid", mesh, "-o", out, "--density", str(RHO), "--viscosity", str(MU), "--pressure",
           f"left={DP:g}", "--pressure", "right=0", "--no-slip", "bottom,top,front,back", "--linear-solver", kind,
           "--quiet"] + (["--stokes"] if flow == "stokes" else ["--flow", "navier-stokes"])
    if kind == "fieldsplit-gamg":  # docs/fluid.md "Linear solvers", Options
        cmd[cmd.index(kind)] = "fieldsplit"
        cmd += ["-fieldsplit_u_pc_type", "gamg", "-fieldsplit_u_mg_levels_ksp_type", "richardson",
                "-fieldsplit_u_mg_levels_pc_type", "sor"]
    cpu, wall, _, _ = measured(cmd)
    with h5py.File(out) as f:
        its = f["results/linear_iterations"][()].astype(int)
        return dict(nodes=f["mesh/points"].shape[0], cpu=cpu, wall=wall, peak=float(f.attrs["peak_rss_bytes"]),
                    newton=int(np.sum(f["results/nonlinear_iterations"][()])), its=int(its.max()),
                    q=float(np.ravel(f["results/flow_rate/right"][()])[0]),
                    method=str(f["results/linear_iterations"].attrs.get("method", kind)))


CUT = [int(n) for n in os.environ.get("BENCH_CUT", "12 18 24").split()]
CUT_KINDS = os.environ.get("BENCH_CUT_KINDS", "umfpack gmres-bilu0 fieldsplit").split()


def tilted_slab():
    """The slab (0.3 mm thick about z = 0.5 mm, through the box in y, overhanging x) tilted by 4 degrees"""
    path = os.path.join(TMP, "slab.h5")
    if os.path.exists(path):
        return path
    run([f"{BIN}/box-mesh", "--size", "4.4e-3,1.6e-3,0.3e-3", "--origin", "-0.2e-3,-0.3e-3,0.35e-3", "--cells",
         "22,8,2", "--simplex", "-o", path, "--quiet"])
    with h5py.File(path, "r+") as f:
        P = f["mesh/points"][()]
        a, xc, zc = np.deg2rad(4.0), 2e-3, 0.5e-3
        x, z = P[:, 0] - xc, P[:, 2] - zc
        P[:, 0], P[:, 2] = xc + np.cos(a) * x - np.sin(a) * z, zc + np.sin(a) * x + np.cos(a) * z
        f["mesh/points"][...] = P
    return path


def fracfsi_cut(n, kind):
    mesh = os.path.join(TMP, f"slot{n}.h5")
    if not os.path.exists(mesh):
        run([f"{BIN}/box-mesh", "--size", "4e-3,1e-3,1e-3", "--cells", f"{4 * n},{n},{n}", "-o", mesh, "--quiet"])
    out = os.path.join(TMP, f"slot{n}_{kind}.h5")
    cmd = [f"{BIN}/solve-fluid", mesh, "--solid", tilted_slab(), "--coupling", "cut", "-o", out, "--density", str(RHO),
           "--viscosity", str(MU), "--pressure", f"left={DP:g}", "--pressure", "right=0", "--no-slip",
           "bottom,top,front,back", "--linear-solver", kind, "--flow", "stokes", "--quiet"]
    cpu, wall, _, _ = measured(cmd)
    with h5py.File(out) as f:
        its = f["results/linear_iterations"][()].astype(int)
        return dict(nodes=f["mesh/points"].shape[0], cpu=cpu, wall=wall, peak=float(f.attrs["peak_rss_bytes"]),
                    newton=int(np.sum(f["results/nonlinear_iterations"][()])), its=int(its.max()) if its.size else 0,
                    q=float(np.ravel(f["results/flow_rate/right"][()])[0]),
                    method=str(f["results/linear_iterations"].attrs.get("method", kind)))


def fenicsx(n, flow, solver):
    if solver == "mumps" and (n + 1) ** 3 > 60000:
        raise RuntimeError("not run: MUMPS needs > 14 GB here (7.1 GB at 5e4 nodes, fill ~ n^(4/3))")
    cmd = ["/usr/bin/python3", os.path.join(HERE, "fenicsx_box.py"), str(n), str(L), str(RHO), str(MU), str(DP), flow,
           solver]
    if not fenicsx.warm:
        run(cmd)  # FFCx JIT of the forms, cached in ~/.cache/fenics: not timed
        fenicsx.warm = True
    cpu, wall, peak, out = measured(cmd)
    d = json.loads(out.strip().splitlines()[-1])
    return dict(nodes=d["nodes"], cpu=cpu, wall=wall, peak=peak, newton=d["newton"], its=d["linear_iterations"],
                q=d["flow_rate"], method=solver)


fenicsx.warm = False
have_dolfinx = subprocess.run(["/usr/bin/python3", "-c", "import dolfinx"], capture_output=True).returncode == 0
rows = []
for n in SIZES:
    for flow in FLOWS:
        cases = [("fracfsi", k, lambda k=k: fracfsi(n, flow, k)) for k in KINDS]
        if have_dolfinx:
            cases += [("FEniCSx", s, lambda s=s: fenicsx(n, flow, s)) for s in PEER]
        for tool, kind, f in cases:
            try:
                r = f()
                r.update(tool=tool, kind=kind, n=n, flow=flow, error="")
            except Exception as e:  # noqa: BLE001 (a case that cannot run is a row of the table)
                r = dict(tool=tool, kind=kind, n=n, flow=flow, error=str(e).splitlines()[0][:160], nodes=(n + 1) ** 3)
            rows.append(r)
            print(json.dumps(r), flush=True)

for n in CUT:
    for kind in CUT_KINDS:
        try:
            r = fracfsi_cut(n, kind)
            r.update(tool="fracfsi", kind=kind, n=n, flow="stokes, cut slot", error="")
        except Exception as e:  # noqa: BLE001
            r = dict(tool="fracfsi", kind=kind, n=n, flow="stokes, cut slot", error=str(e).splitlines()[0][:160],
                     nodes=(4 * n + 1) * (n + 1) ** 2)
        rows.append(r)
        print(json.dumps(r), flush=True)

with open(os.path.join(RESULTS, "fluid_boxes.csv"), "w") as f:
    f.write("cells,nodes,flow,tool,kind,newton,linear_iterations_max,wall_s,cpu_s,peak_mib,kb_per_node,flow_rate,note\n")
    for r in rows:
        if r["error"]:
            f.write(f"{r['n']},{r['nodes']},{r['flow']},{r['tool']},{r['kind']},,,,,,,,\"{r['error']}\"\n")
        else:
            f.write(f"{r['n']},{r['nodes']},{r['flow']},{r['tool']},{r['kind']},{r['newton']},{r['its']},{r['wall']:.2f},"
                    f"{r['cpu']:.2f},{r['peak'] / 2 ** 20:.0f},{r['peak'] / 1024 / r['nodes']:.1f},{r['q']:.4e},\n")
md = [f"3D box, {REPEAT} runs per case (medians; peak = largest), Re 83 (cubic law), water, 1 Pa over 1 mm", "",
      "| nodes | flow | tool | kind | Newton | lin. its (max) | wall s | CPU s | peak MiB | KB/node | Q m³/s |",
      "|---|---|---|---|---|---|---|---|---|---|---|"]
for r in rows:
    if r["error"]:
        md.append(f"| {r['nodes']} | {r['flow']} | {r['tool']} | {r['kind']} | {r['error']} ||||||")
    else:
        md.append(f"| {r['nodes']} | {r['flow']} | {r['tool']} | {r['kind']} | {r['newton']} | {r['its']} | "
                  f"{r['wall']:.1f} | {r['cpu']:.1f} | {r['peak'] / 2 ** 20:.0f} | {r['peak'] / 1024 / r['nodes']:.1f} | "
                  f"{r['q']:.4e} |")
open(os.path.join(RESULTS, "fluid_boxes.md"), "w").write("\n".join(md) + "\n")
print("\n".join(md))

"""Driver of bench/fluid (see run.sh).

1. The body-fitted alternative of the 2D benchmark: surf2solid --scene benchmark2d --fluid-mesh
   writes the triangle mesh of the paper's intersecting channels (inlet/outlet/walls); solve-fluid
   (P1-P1 SUPG/PSPG/LSIC) and FEniCSx (fenicsx_channels.py, Taylor-Hood P2-P1) solve steady
   Navier-Stokes on that same mesh (water, 1 Pa inlet, 0 Pa outlet, no-slip walls); reported:
   CPU time, DOFs, flow rates, the relative L2 difference of the two velocity fields.
2. fracfsi alone on a 3D duct (box-mesh hexahedra, no-slip sides, 1 Pa drop) at ~1e4, 1e5, 5e5
   nodes with --linear-solver auto: CPU and wall time, peak memory, Q against the exact duct flow.

Times are process CPU seconds (user + sys, from wait4) unless marked wall; medians over REPEAT
runs (BENCH_REPS, default 3; BENCH_QUICK=1: 1 run, coarse sizes). Writes RESULTS/fluid.csv,
RESULTS/fluid_table.md and prints the tables.
"""
import json
import os
import statistics
import subprocess
import sys
import time

import h5py
import numpy as np

BUILD, RESULTS = sys.argv[1], sys.argv[2]
BIN = os.path.join(BUILD, "bin")
HERE = os.path.dirname(os.path.abspath(__file__))
TMP = os.path.join(RESULTS, "fluid_tmp")
os.makedirs(TMP, exist_ok=True)
QUICK = os.environ.get("BENCH_QUICK") == "1"
REPEAT = 1 if QUICK else max(3, int(os.environ.get("BENCH_REPS", "3")))
RHO, MU, P_IN, P_OUT = 1000.0, 1e-3, 1.0, 0.0
APERTURE = 3e-4                                  # surf2solid's default channel width
ENV = dict(os.environ, OMP_NUM_THREADS="1", OPENBLAS_NUM_THREADS="1", OMPI_ALLOW_RUN_AS_ROOT="1",
           OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
LOG = open(os.path.join(RESULTS, "fluid.log"), "w")


def run(cmd, timeout=None):
    """run cmd; returns (cpu_s, wall_s, max_rss_bytes, stdout); raises on failure/timeout"""
    out_path, err_path = os.path.join(TMP, ".stdout"), os.path.join(TMP, ".stderr")
    LOG.write("$ " + " ".join(cmd) + "\n")
    LOG.flush()
    with open(out_path, "w") as fo, open(err_path, "w") as fe:
        t0 = time.perf_counter()
        p = subprocess.Popen(cmd, stdout=fo, stderr=fe, env=ENV)
        deadline = None if timeout is None else t0 + timeout
        while True:
            pid, status, ru = os.wait4(p.pid, os.WNOHANG)
            if pid:
                break
            if deadline and time.perf_counter() > deadline:
                p.kill()
                _, _, ru = os.wait4(p.pid, 0)
                raise TimeoutError(f"{' '.join(cmd)}: killed after {timeout:.0f} s wall ({ru.ru_utime + ru.ru_stime:.0f} s "
                                   f"CPU, {ru.ru_maxrss / 2 ** 20:.2f} GiB peak)\n" + open(err_path).read()[-2000:])
            time.sleep(0.02)
        wall = time.perf_counter() - t0
    out, err = open(out_path).read(), open(err_path).read()
    LOG.write(out + err)
    rc = os.waitstatus_to_exitcode(status)
    if rc:
        raise RuntimeError(f"{' '.join(cmd)}: exit {rc}\n{err}")
    return ru.ru_utime + ru.ru_stime, wall, ru.ru_maxrss * 1024, out


# solve-fluid since 1dba204 picks Stokes below a Reynolds estimate of 1 (--flow auto); the channels
# here have Re ~ 0.2 (2D) and ~ 3 (duct): ask for Navier-Stokes explicitly, as FEniCSx solves it.
_help = subprocess.run([f"{BIN}/solve-fluid", "--help"], capture_output=True, text=True).stdout
NS = ["--flow", "navier-stokes"] if "--flow" in _help else []


def med(xs):
    return statistics.median(xs)


# ---------------------------------------------------------------- 2D: the benchmark's channels
def channels_mesh(h):
    mesh = os.path.join(TMP, f"channels_h{h:.3g}.h5")
    _, _, _, out = run([f"{BIN}/surf2solid", "--scene", "benchmark2d", "-o", os.path.join(TMP, "solid2d.h5"),
                        "--fluid-mesh", mesh, "--h-fluid", repr(h), "--quiet"])
    with h5py.File(mesh) as f:
        nodes, cells = f["mesh/points"].shape[0], f["mesh/cells/triangle/connectivity"].shape[0]
    return mesh, nodes, cells


def fracfsi_2d(mesh):
    out = mesh.replace(".h5", "_fracfsi.h5")
    runs = [run([f"{BIN}/solve-fluid", mesh, "-o", out, "--density", str(RHO), "--viscosity", str(MU),
                 "--pressure", f"inlet={P_IN:g}", "--pressure", f"outlet={P_OUT:g}", "--no-slip", "walls", "--quiet"] + NS)
            for _ in range(REPEAT)]
    with h5py.File(out) as f:
        r = dict(q_in=float(np.ravel(f["results/flow_rate/inlet"][()])[0]),
                 q_out=float(np.ravel(f["results/flow_rate/outlet"][()])[0]),
                 dofs=3 * f["mesh/points"].shape[0], newton=int(np.sum(f["results/nonlinear_iterations"][()])),
                 peak_mib=float(f.attrs["peak_rss_bytes"]) / 2 ** 20, tool_wall=float(f.attrs["wall_time_s"]),
                 asm_lin=float(np.sum(f["results/seconds_assembly"][()]) + np.sum(f["results/seconds_linear_solve"][()])))
    r.update(cpu=med([x[0] for x in runs]), wall=med([x[1] for x in runs]), summary=runs[-1][3].strip().splitlines()[-1])
    return r, out


def fenicsx_2d(mesh, frout):
    cmd = ["/usr/bin/python3", os.path.join(HERE, "fenicsx_channels.py"), mesh, frout, str(RHO), str(MU),
           str(P_IN), str(P_OUT)]
    run(cmd)  # warm-up: FFCx JIT of the forms (cached in ~/.cache/fenics), not timed
    runs = []
    for _ in range(REPEAT):
        cpu, wall, rss, out = run(cmd)
        runs.append((cpu, wall, rss, json.loads(out.strip().splitlines()[-1])))
    d = runs[-1][3]
    d.update(proc_cpu=med([x[0] for x in runs]), proc_wall=med([x[1] for x in runs]),
             peak_mib=max(x[2] for x in runs) / 2 ** 20,
             cpu=med([x[3]["setup_cpu_s"] + x[3]["solve_cpu_s"] for x in runs]),
             solve_cpu=med([x[3]["solve_cpu_s"] for x in runs]))
    return d


rows = []
md = []
PARTS = os.environ.get("BENCH_FLUID_PARTS", "2d 3d").split()
densities = [] if "2d" not in PARTS else [int(k) for k in os.environ.get("BENCH_FLUID_2D", "4" if QUICK else "4 8 16 24").split()]
print(f"2D benchmark channels (surf2solid --scene benchmark2d --fluid-mesh, aperture {APERTURE * 1e3:g} mm), water, "
      f"inlet {P_IN:g} Pa, outlet {P_OUT:g} Pa, no-slip walls; CPU s, median of {REPEAT}")
hdr2 = ("h_fluid", "triangles", "nodes", "fracfsi s", "FEniCSx s", "ratio", "FEniCSx proc s", "fracfsi asm+lin wall s",
        "FEniCSx Newton s", "DOFs fracfsi",
        "DOFs FEniCSx", "Q fracfsi", "Q FEniCSx", "Q diff", "rel L2 diff", "peak MiB fr/fx")
print(" | ".join(hdr2))
md.append("| " + " | ".join(hdr2) + " |")
md.append("|" + "---|" * len(hdr2))
for k in densities:
    h = APERTURE / k
    mesh, nodes, cells = channels_mesh(h)
    fr, frout = fracfsi_2d(mesh)
    fx = fenicsx_2d(mesh, frout)
    assert fx["cells"] == cells and fx["vertices"] == nodes
    qdiff = (fr["q_out"] - fx["flow_rate_outlet"]) / fx["flow_rate_outlet"]
    cells_row = [f"a/{k}", str(cells), str(nodes), f"{fr['cpu']:.3g}", f"{fx['cpu']:.3g}",
                 f"{fr['cpu'] / fx['cpu']:.2f}", f"{fx['proc_cpu']:.3g}", f"{fr['asm_lin']:.3g}",
                 f"{fx['solve_cpu']:.3g}", str(fr["dofs"]), str(fx["dofs"]),
                 f"{fr['q_out']:.5e}", f"{fx['flow_rate_outlet']:.5e}", f"{100 * qdiff:+.2f}%", f"{fx['rel_l2']:.2e}",
                 f"{fr['peak_mib']:.0f}/{fx['peak_mib']:.0f}"]
    print(" | ".join(cells_row))
    md.append("| " + " | ".join(cells_row) + " |")
    rows.append(dict(case=f"2d_channels_a/{k}", h=h, cells=cells, nodes=nodes, fracfsi_cpu_s=fr["cpu"],
                     fracfsi_wall_s=fr["wall"], fracfsi_assembly_linear_s=fr["asm_lin"], fenicsx_cpu_s=fx["cpu"], fenicsx_solve_cpu_s=fx["solve_cpu"],
                     fenicsx_process_cpu_s=fx["proc_cpu"], fenicsx_process_wall_s=fx["proc_wall"],
                     ratio_cpu=fr["cpu"] / fx["cpu"], ratio_process_cpu=fr["cpu"] / fx["proc_cpu"],
                     fracfsi_dofs=fr["dofs"], fenicsx_dofs=fx["dofs"], fracfsi_q_outlet=fr["q_out"],
                     fracfsi_q_inlet=fr["q_in"], fenicsx_q_outlet=fx["flow_rate_outlet"],
                     fenicsx_q_inlet=fx["flow_rate_inlet"], q_rel_diff=qdiff, rel_l2=fx["rel_l2"],
                     rel_l2_vertices=fx["rel_l2_vertices"], fracfsi_newton=fr["newton"], fenicsx_newton=fx["newton"],
                     fracfsi_peak_mib=fr["peak_mib"], fenicsx_peak_mib=fx["peak_mib"]))
    LOG.write(f"fracfsi summary: {fr['summary']}\n")
print("  (fracfsi s: solve-fluid process CPU incl. HDF5 I/O; FEniCSx s: mesh + spaces + forms + Newton CPU inside "
      "the script, imports excluded; FEniCSx proc s: whole python process; ratio = fracfsi s / FEniCSx s;\n"
      "   fracfsi asm+lin wall s: solve-fluid's own assembly + linear-solve timers (wall, last run); FEniCSx Newton s: "
      "NewtonSolver.solve CPU)")


# ---------------------------------------------------------------- 3D duct, fracfsi alone
L, W = 0.01, 0.001


def fracfsi_3d(n, reps, timeout):
    # duct L x W x W, 4n x n x n hexahedra: (4n+1)(n+1)^2 nodes
    mesh, out = os.path.join(TMP, f"duct_{n}.h5"), os.path.join(TMP, f"duct_{n}_out.h5")
    run([f"{BIN}/box-mesh", "--size", f"{L},{W},{W}", "--cells", f"{4 * n},{n},{n}", "-o", mesh, "--quiet"])
    nodes = (4 * n + 1) * (n + 1) ** 2
    runs = []
    for _ in range(reps):
        runs.append(run([f"{BIN}/solve-fluid", mesh, "-o", out, "--density", str(RHO), "--viscosity", str(MU),
                         "--no-slip", "bottom,top,front,back", "--pressure", f"left={P_IN:g}", "--pressure",
                         f"right={P_OUT:g}", "--linear-solver", "auto"] + NS, timeout=timeout))
    with h5py.File(out) as f:
        assert f["mesh/points"].shape[0] == nodes
        q = float(np.ravel(f["results/flow_rate/right"][()])[0])
        its = f["results/linear_iterations"][:].astype(int).tolist()
        method = f["results/linear_iterations"].attrs.get("method", "")
        method = method.decode() if isinstance(method, bytes) else str(method)
        peak = float(f.attrs["peak_rss_bytes"]) / 2 ** 20
        tool_wall = float(f.attrs["wall_time_s"])
        t_asm = float(np.sum(f["results/seconds_assembly"][()]))
        t_lin = float(np.sum(f["results/seconds_linear_solve"][()]))
    # rectangular duct, w = h: Q = (w^4 dp / 12 mu L)(1 - 192/pi^5 sum tanh(k pi / 2)/k^5)
    s = sum(np.tanh(k * np.pi / 2) / k ** 5 for k in range(1, 40, 2))
    q_ex = W ** 4 * (P_IN - P_OUT) / (12 * MU * L) * (1 - 192 / np.pi ** 5 * s)
    return dict(nodes=nodes, cpu=med([r[0] for r in runs]), wall=med([r[1] for r in runs]), tool_wall=tool_wall,
                peak=peak, q=q, q_ex=q_ex, its=its, method=method, t_asm=t_asm, t_lin=t_lin, reps=reps,
                summary=runs[-1][3].strip().splitlines()[-1])


print("3D duct 10 mm x 1 mm x 1 mm, box-mesh hexahedra 4n x n x n, no-slip sides, 1 Pa drop, --linear-solver auto "
      "(fracfsi only)")
hdr3 = ("n", "nodes", "DOFs", "CPU s", "wall s", "runs", "peak MiB", "assembly wall s", "linear wall s", "Q error",
        "linear solver: iterations per Newton step")
print(" | ".join(hdr3))
sizes = [] if "3d" not in PARTS else [13] if QUICK else [13, 29]
if sizes and not QUICK and os.environ.get("BENCH_FLUID_BIG", "1") == "1":
    sizes.append(49)
if sizes and os.environ.get("BENCH_FLUID_3D"):
    sizes = [int(k) for k in os.environ["BENCH_FLUID_3D"].split()]
timeout = float(os.environ.get("BENCH_FLUID_TIMEOUT", "900"))
if sizes:
    md += ["", "| " + " | ".join(hdr3) + " |", "|" + "---|" * len(hdr3)]
for n in sizes:
    nodes = (4 * n + 1) * (n + 1) ** 2
    reps = REPEAT if nodes < 2e5 else 1
    try:
        r = fracfsi_3d(n, reps, timeout)
    except (TimeoutError, RuntimeError) as e:
        msg = str(e).strip().splitlines()
        print(f"{n} | {nodes} | {4 * nodes} | did not finish: {msg[0]} | " + " / ".join(msg[-3:]))
        md.append(f"| {n} | {nodes} | {4 * nodes} | did not finish ({msg[0].split(': ')[-1]}) | | | | | | | |")
        rows.append(dict(case=f"3d_duct_{nodes}", nodes=nodes, note="did not finish: " + msg[0]))
        continue
    line = [str(n), str(nodes), str(4 * nodes), f"{r['cpu']:.3g}", f"{r['wall']:.3g}", str(r["reps"]),
            f"{r['peak']:.0f}", f"{r['t_asm']:.3g}", f"{r['t_lin']:.3g}",
            f"{100 * (r['q'] - r['q_ex']) / r['q_ex']:+.2f}%", f"{r['method']} {r['its']}"]
    print(" | ".join(line))
    md.append("| " + " | ".join(line) + " |")
    LOG.write(f"fracfsi summary: {r['summary']}\n")
    rows.append(dict(case=f"3d_duct_{nodes}", nodes=nodes, fracfsi_dofs=4 * nodes, fracfsi_cpu_s=r["cpu"],
                     fracfsi_wall_s=r["wall"], fracfsi_tool_wall_s=r["tool_wall"], fracfsi_peak_mib=r["peak"],
                     fracfsi_q_outlet=r["q"], exact_q=r["q_ex"], seconds_assembly=r["t_asm"],
                     seconds_linear_solve=r["t_lin"], linear=f"{r['method']} {r['its']}", runs=r["reps"]))
    sys.stdout.flush()

keys = []
for r in rows:
    keys += [k for k in r if k not in keys]
with open(os.path.join(RESULTS, "fluid.csv"), "w") as f:
    f.write(",".join(keys) + "\n")
    for r in rows:
        f.write(",".join(str(r.get(k, "")).replace(",", ";") for k in keys) + "\n")
with open(os.path.join(RESULTS, "fluid_table.md"), "w") as f:
    f.write("\n".join(md) + "\n")
print("wrote", os.path.join(RESULTS, "fluid.csv"), "and fluid_table.md")

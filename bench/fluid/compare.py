"""Driver of bench/fluid (see run.sh). Medians of 3 runs (BENCH_QUICK=1: 1 run, small sizes).
Writes RESULTS/fluid.csv and prints a table with fracfsi/FEniCSx ratios."""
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
REPEAT = 1 if QUICK else 3
L, W, RHO, MU, DP = 0.01, 0.001, 1000.0, 1e-3, 1.0


def run(cmd):
    t0 = time.perf_counter()
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode:
        raise RuntimeError(f"{' '.join(cmd)}\n{p.stderr}")
    return time.perf_counter() - t0, p.stdout


def fracfsi_2d(nx, ny):
    mesh, out = os.path.join(TMP, f"ch_{nx}.h5"), os.path.join(TMP, f"ch_{nx}_out.h5")
    run([f"{BIN}/box-mesh", "--size", f"{L},{W}", "--cells", f"{nx},{ny}", "-o", mesh, "--quiet"])
    times = [run([f"{BIN}/solve-fluid", mesh, "-o", out, "--density", str(RHO), "--viscosity", str(MU),
                  "--no-slip", "bottom,top", "--pressure", f"left={DP}", "--pressure", "right=0", "--quiet"])[0]
             for _ in range(REPEAT)]
    with h5py.File(out) as f:
        q = float(np.ravel(f["results/flow_rate/right"][()])[0])
        xy = f["mesh/points"][:, :2]
        u = f["fields/velocity"][:]
        mem = float(f.attrs["peak_rss_bytes"])
    return statistics.median(times), 3 * len(xy), q, xy, u, mem


def fenicsx_2d(nx, ny):
    res = []
    for _ in range(REPEAT):
        t, out = run(["/usr/bin/python3", os.path.join(HERE, "fenicsx_channel.py"), str(L), str(W), str(nx), str(ny),
                      str(RHO), str(MU), str(DP)])
        res.append((t, json.loads(out.strip().splitlines()[-1])))
    d = res[-1][1]
    return statistics.median(t for t, _ in res), d["dofs"], d["flow_rate"], np.array(d["xy"]), np.array(d["u"])


def nodal_rel_l2(xy_a, u_a, xy_b, u_b):
    key = lambda xy: [tuple(np.round(p / (W / 1e4)).astype(int)) for p in xy]
    idx = {k: i for i, k in enumerate(key(xy_b))}
    perm = np.array([idx[k] for k in key(xy_a)])
    diff = u_a - u_b[perm]
    return float(np.sqrt((diff ** 2).sum() / (u_b[perm] ** 2).sum()))


def fracfsi_3d(n):
    # duct L x W x W with n cells across: (8n+1)(n+1)^2 nodes
    mesh, out = os.path.join(TMP, f"duct_{n}.h5"), os.path.join(TMP, f"duct_{n}_out.h5")
    run([f"{BIN}/box-mesh", "--size", f"{L},{W},{W}", "--cells", f"{4 * n},{n},{n}", "-o", mesh, "--quiet"])
    reps = 1 if n > 20 else REPEAT
    times = [run([f"{BIN}/solve-fluid", mesh, "-o", out, "--density", str(RHO), "--viscosity", str(MU),
                  "--no-slip", "bottom,top,front,back", "--pressure", f"left={DP}", "--pressure", "right=0",
                  "--quiet"])[0] for _ in range(reps)]
    with h5py.File(out) as f:
        nodes = f["mesh/points"].shape[0]
        q = float(np.ravel(f["results/flow_rate/right"][()])[0])
        its = f["results/linear_iterations"][:].astype(int).tolist()
        method = f["results/linear_iterations"].attrs.get("method", "")
        mem = float(f.attrs["peak_rss_bytes"])
    # rectangular duct, w = h: Q = (w^4 dp / 12 mu L)(1 - 192/pi^5 sum tanh(k pi / 2)/k^5)
    s = sum(np.tanh(k * np.pi / 2) / k ** 5 for k in range(1, 40, 2))
    q_ex = W ** 4 * DP / (12 * MU * L) * (1 - 192 / np.pi ** 5 * s)
    return statistics.median(times), nodes, q, q_ex, its, method, mem


rows = []
print("2D channel 10 mm x 1 mm, water, 1 Pa (cubic law Q = %.4e m^2/s)" % (W ** 3 * DP / (12 * MU * L)))
print(f"{'cells':>10} {'fracfsi s':>10} {'FEniCSx s':>10} {'ratio':>6} {'dofs fr/fx':>14} {'Q fracfsi':>11} "
      f"{'Q FEniCSx':>11} {'rel L2 diff':>11}")
for ny in ([10] if QUICK else [10, 20, 40]):
    nx = 10 * ny
    tf, df, qf, xyf, uf, mem = fracfsi_2d(nx, ny)
    tx, dx, qx, xyx, ux = fenicsx_2d(nx, ny)
    rel = nodal_rel_l2(xyf, uf, xyx, ux)
    print(f"{nx:>5}x{ny:<4} {tf:>10.2f} {tx:>10.2f} {tf / tx:>6.2f} {df:>6}/{dx:<7} {qf:>11.4e} {qx:>11.4e} {rel:>11.2e}")
    rows.append(dict(case=f"2d_{nx}x{ny}", fracfsi_s=tf, fenicsx_s=tx, ratio=tf / tx, fracfsi_dofs=df, fenicsx_dofs=dx,
                     fracfsi_q=qf, fenicsx_q=qx, rel_l2=rel, fracfsi_peak_mib=mem / 2 ** 20))
print("3D duct 10 mm x 1 mm x 1 mm, no-slip walls (fracfsi only)")
print(f"{'nodes':>8} {'s':>8} {'peak MiB':>9} {'Q error':>8} {'linear solver (iterations per Newton step)'}")
sizes = [13] if QUICK else [13, 29]
if os.environ.get("BENCH_FLUID_BIG") == "1":
    sizes.append(49)
for n in sizes:
    t, nodes, q, qe, its, method, mem = fracfsi_3d(n)
    print(f"{nodes:>8} {t:>8.1f} {mem / 2 ** 20:>9.0f} {100 * (q - qe) / qe:>7.2f}% {method} {its}")
    rows.append(dict(case=f"3d_{nodes}", fracfsi_s=t, fracfsi_dofs=4 * nodes, fracfsi_q=q, exact_q=qe,
                     fracfsi_peak_mib=mem / 2 ** 20, linear=f"{method} {its}"))
keys = sorted({k for r in rows for k in r})
with open(os.path.join(RESULTS, "fluid.csv"), "w") as f:
    f.write(",".join(keys) + "\n")
    for r in rows:
        f.write(",".join(str(r.get(k, "")) for k in keys) + "\n")
print("wrote", os.path.join(RESULTS, "fluid.csv"))

#!/usr/bin/python3
"""bench/fluid/cut_memory.py: memory per active node of the cut-cell fluid (--coupling cut, docs/fluid.md
"Cut cells", "Memory"): solve-fluid on given fluid / solid meshes (the rough3 study scene: its solid and
the fluid box refined by the cut), Stokes, a pressure drop along x, no-slip on the other sides.

    /usr/bin/python3 bench/fluid/cut_memory.py BUILD RESULTS SOLID FLUID [FLUID ...]

Writes RESULTS/cut_memory.csv (one row per fluid mesh and linear-solver kind): nodes, nodes with
unknowns (the active, connected ones), unknowns, peak RSS (the tool's own getrusage figure, in the
output's provenance), KB per active node, CPU and wall seconds, the outlet flow rate.
Environment: BENCH_CUT_KINDS (default "gmres-bilu0"), BENCH_CUT_MEM_KB (ulimit -v of each run, default
9000000: a run that does not fit fails instead of taking the machine down).
"""
import os
import re
import resource
import subprocess
import sys
import time

import h5py

build, results, solid = sys.argv[1], sys.argv[2], sys.argv[3]
fluids = sys.argv[4:]
kinds = os.environ.get("BENCH_CUT_KINDS", "gmres-bilu0").split()
limit_kb = int(os.environ.get("BENCH_CUT_MEM_KB", "9000000"))
os.makedirs(results, exist_ok=True)


def limit():
    resource.setrlimit(resource.RLIMIT_AS, (limit_kb * 1024, limit_kb * 1024))


rows = []
for fluid in fluids:
    for kind in kinds:
        out = os.path.join(results, f"cut_memory_{os.path.basename(fluid)}_{kind}.h5")
        cmd = [f"{build}/bin/solve-fluid", fluid, "--solid", solid, "--coupling", "cut", "--pressure", "left=0.1",
               "--pressure", "right=0", "--no-slip", "top,bottom,front,back", "--stokes", "--viscosity", "1e-3",
               "--density", "1000", "--linear-solver", kind, "-o", out]
        t0, cpu0 = time.time(), resource.getrusage(resource.RUSAGE_CHILDREN).ru_utime
        p = subprocess.Popen(cmd, preexec_fn=limit, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        text = p.communicate()[0]
        wall = time.time() - t0
        if p.returncode != 0:
            rows.append(f"{fluid},{kind},,,,,,,,,failed (exit {p.returncode})")
            continue
        with h5py.File(out) as f:
            peak = float(f.attrs["peak_rss_bytes"])
            nodes = f["mesh/points"].shape[0]
            q = float(f["results/flow_rate/right"][0])
            dec = " ".join(str(d) for d in f.attrs["model_decisions"])
        m = re.search(r"the system has (\d+) unknowns on (\d+) nodes", dec)
        unknowns, active = int(m.group(1)), int(m.group(2))
        cpu = resource.getrusage(resource.RUSAGE_CHILDREN).ru_utime - cpu0
        rows.append(f"{fluid},{kind},{nodes},{active},{unknowns},{peak / 2 ** 20:.0f},{peak / 1024 / active:.1f},"
                    f"{cpu:.1f},{wall:.1f},{q:.6e},")
with open(os.path.join(results, "cut_memory.csv"), "w") as f:
    f.write("fluid,kind,nodes,active_nodes,unknowns,peak_mib,kb_per_active_node,cpu_s,wall_s,flow_rate_right,note\n")
    f.write("\n".join(rows) + "\n")
print("\n".join(rows))

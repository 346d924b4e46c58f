#!/usr/bin/python3
"""Start-up of fracfsi's small tools against `h5dump --version` (bench/startup/run.sh).

For each command: the median over --runs runs of the wall time (time.perf_counter around spawn and
wait), of the CPU time and of the peak resident set (ru_utime + ru_stime and ru_maxrss of the child,
from os.wait4), and the number of shared libraries the dynamic loader maps (`ldd`). On a loaded
machine the wall time grows for h5dump too: the ratio and the CPU time say more then. Prints a table with the ratios against h5dump and writes a
CSV; exits 1 when a fracfsi tool is over the target of issue 15 (30 ms, 20 MiB)."""
import argparse
import csv
import os
import shutil
import statistics
import subprocess
import sys
import time

TOOLS = ["fracfsi-info", "box-mesh", "mesh-convert", "xdmf-series"]
TARGET_S, TARGET_MIB = 0.030, 20.0


def once(argv):
    """(wall seconds, peak RSS MiB, CPU seconds) of one run; stdout/stderr discarded, exit code 0."""
    t0 = time.perf_counter()
    pid = os.posix_spawn(argv[0], argv, os.environ,
                         file_actions=[(os.POSIX_SPAWN_OPEN, 1, os.devnull, os.O_WRONLY, 0),
                                       (os.POSIX_SPAWN_OPEN, 2, os.devnull, os.O_WRONLY, 0)])
    _, status, usage = os.wait4(pid, 0)
    dt = time.perf_counter() - t0
    if os.waitstatus_to_exitcode(status) != 0:
        sys.exit(f"{' '.join(argv)}: exit {os.waitstatus_to_exitcode(status)}")
    return dt, usage.ru_maxrss / 1024.0, usage.ru_utime + usage.ru_stime


def shared_libs(exe):
    out = subprocess.run(["ldd", exe], capture_output=True, text=True).stdout
    return sum(1 for line in out.splitlines() if "=>" in line or line.strip().startswith("/"))


def measure(name, argv, runs):
    once(argv)  # warm the page cache
    samples = [once(argv) for _ in range(runs)]
    return dict(command=name, wall_ms=1e3 * statistics.median(s[0] for s in samples),
                rss_mib=statistics.median(s[1] for s in samples), cpu_ms=1e3 * statistics.median(s[2] for s in samples),
                shared_libs=shared_libs(argv[0]))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--bin", default="build/bin")
    ap.add_argument("--runs", type=int, default=9)
    ap.add_argument("--csv")
    a = ap.parse_args()
    h5dump = shutil.which("h5dump")
    rows = []
    if h5dump:
        rows.append(measure("h5dump --version", [h5dump, "--version"], a.runs))
    for t in TOOLS:
        exe = os.path.join(a.bin, t)
        if not os.access(exe, os.X_OK):
            sys.exit(f"{exe} not built")
        rows.append(measure(f"{t} --version", [exe, "--version"], a.runs))
    ref = rows[0] if h5dump else None
    print(f"start-up, median of {a.runs} runs (target for the fracfsi tools: <= {1e3 * TARGET_S:.0f} ms, "
          f"<= {TARGET_MIB:.0f} MiB)")
    print(f"{'command':28} {'wall ms':>8} {'x h5dump':>9} {'CPU ms':>7} {'RSS MiB':>8} {'x h5dump':>9} {'libs':>5}")
    over = []
    for r in rows:
        rt = r["wall_ms"] / ref["wall_ms"] if ref else float("nan")
        rm = r["rss_mib"] / ref["rss_mib"] if ref else float("nan")
        r.update(wall_ratio=rt, rss_ratio=rm)
        flag = ""
        if r is not ref and (r["wall_ms"] > 1e3 * TARGET_S or r["rss_mib"] > TARGET_MIB):
            flag = "  OVER TARGET"
            over.append(r["command"])
        print(f"{r['command']:28} {r['wall_ms']:8.1f} {rt:9.2f} {r['cpu_ms']:7.1f} {r['rss_mib']:8.1f} {rm:9.2f} "
              f"{r['shared_libs']:5d}{flag}")
    if a.csv:
        os.makedirs(os.path.dirname(os.path.abspath(a.csv)), exist_ok=True)
        with open(a.csv, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=list(rows[0]))
            w.writeheader()
            w.writerows(rows)
    if over:
        print("startup: over target: " + ", ".join(over), file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())

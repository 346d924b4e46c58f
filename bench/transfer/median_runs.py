#!/usr/bin/env python3
"""Median over several bench/transfer runs (the figures of docs/benchmarks.md).

usage: median_runs.py RESULTS_DIR [RESULTS_DIR ...]

Reads RESULTS_DIR/transfer.csv of each run (fracfsi rows; each row already the median of its
repetitions), prints per size the median CPU time, pairs/s and peak RSS over the runs, and the
scaling exponents (report.fit: log time against log intersecting pairs) per run and on the medians.
"""
import csv
import os
import statistics
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from report import fit  # noqa: E402


def main(argv):
    if len(argv) < 2:
        print(__doc__.strip().splitlines()[2], file=sys.stderr)
        return 2
    runs = []
    for d in argv[1:]:
        path = os.path.join(d, "transfer.csv")
        try:
            with open(path, newline="") as f:
                rows = [r for r in csv.DictReader(f)
                        if r["tool"] == "fracfsi" and r["variant"] == "l2" and r["geometry"] == "cross"]
        except OSError as e:
            print("median_runs: cannot read %s: %s" % (path, e.strerror), file=sys.stderr)
            return 2
        runs.append({(int(r["dim"]), int(r["n"])): r for r in rows})
    keys = sorted(set.intersection(*(set(r) for r in runs)))
    print("%3s %9s %12s %14s %10s %8s  per run CPU s" % ("dim", "dst", "pairs", "median CPU s", "pairs/s", "MiB"))
    for k in keys:
        cpu = [float(r[k]["cpu_s"]) for r in runs]
        pairs = int(runs[0][k]["intersecting_pairs"])
        rss = statistics.median(float(r[k]["rss_peak_mib"]) for r in runs)
        t = statistics.median(cpu)
        print("%3d %9s %12d %14.4g %10.3g %8.0f  %s" % (k[0], runs[0][k]["dst_cells"], pairs, t, pairs / t, rss,
                                                  " / ".join("%.4g" % c for c in cpu)))
    for dim in (2, 3):
        for label, ge in (("all sizes", False), (">= 1e4 dst cells", True)):
            ks = [k for k in keys if k[0] == dim and (not ge or int(runs[0][k]["dst_cells"]) >= 10000)]
            xs = [int(runs[0][k]["intersecting_pairs"]) for k in ks]
            per = [fit(xs, [float(r[k]["cpu_s"]) for k in ks]) for r in runs]
            med = fit(xs, [statistics.median(float(r[k]["cpu_s"]) for r in runs) for k in ks])
            if med is None:
                continue
            print("%dD exponent, %s: %.3f on the medians (per run %s)" %
                  (dim, label, med, " / ".join("%.3f" % p for p in per if p is not None)))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))

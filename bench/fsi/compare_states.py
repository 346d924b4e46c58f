#!/usr/bin/python3
"""Largest relative difference between two fsi-step state files over every numeric dataset they share
(fields, fluid fields, results), each relative to that dataset's max |value|; timings
(*seconds*) and results/coupling/reuse/* are skipped. Prints one line per dataset above --show and the
maximum; exit 1 if it exceeds --tolerance.
  compare_states.py A.h5 B.h5 [--tolerance 1e-12]"""
import argparse
import sys

import h5py
import numpy as np


def datasets(f):
    out = {}

    def visit(name, obj):
        if isinstance(obj, h5py.Dataset) and obj.dtype.kind in "fiu" and "seconds" not in name and "/reuse/" not in name:
            out[name] = obj[()]
    f.visititems(visit)
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("a")
    ap.add_argument("b")
    ap.add_argument("--tolerance", type=float, default=1e-12)
    ap.add_argument("--show", type=float, default=1e-15)
    args = ap.parse_args()
    with h5py.File(args.a, "r") as fa, h5py.File(args.b, "r") as fb:
        da, db = datasets(fa), datasets(fb)
    worst, where = 0.0, ""
    for k in sorted(set(da) & set(db)):
        a, b = np.asarray(da[k], float), np.asarray(db[k], float)
        if a.shape != b.shape:
            print("%s: shapes %s and %s" % (k, a.shape, b.shape))
            worst, where = np.inf, k
            continue
        scale = max(np.abs(a).max() if a.size else 0.0, np.abs(b).max() if b.size else 0.0)
        d = np.abs(a - b).max() / scale if a.size and scale > 0 else 0.0
        if d > args.show:
            print("%s: %.3e" % (k, d))
        if d > worst:
            worst, where = d, k
    print("max relative difference %.3e (%s) over %d datasets" % (worst, where or "-", len(set(da) & set(db))))
    sys.exit(0 if worst <= args.tolerance else 1)


if __name__ == "__main__":
    main()

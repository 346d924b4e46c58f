#!/usr/bin/python3
"""DFG 2D-2 (Schaefer & Turek 1996, Re 100) from solve-fluid's force history: c_D(t), c_L(t) of
/results/force_history/<region> and /results/step_times, then over the last full periods of c_L
  c_D,max, c_L,max (sample maxima refined by the parabola through the three samples around each),
  St = D f / U_mean with f = 1 / (mean distance of the upward zero crossings of c_L - mean(c_L),
  each crossing interpolated linearly between its two samples).
c_D = 2 F_x / (rho U_mean^2 D), c_L = 2 F_y / (rho U_mean^2 D) (data/reference/dfg2d2.json "setup").

  scripts/dfg_coefficients.py RUN.h5 [RUN2.h5 ...] [--periods 3] [--region cylinder] [--json OUT.json]

Several files are the pieces of one run restarted with --initial, in time order (a step repeated
at the same time is taken once, from the later file). Prints one JSON object."""
import argparse
import json
import os
import sys

import numpy as np

SRC = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
REFERENCE = os.path.join(SRC, "data", "reference", "dfg2d2.json")


def read_history(paths, region="cylinder"):
    """(t, F) of the concatenated force histories: t [n], F [n x dim]."""
    import h5py

    ts, fs = [], []
    for p in paths:
        with h5py.File(p, "r") as f:
            t = f["results/step_times"][:]
            F = f["results/force_history/" + region][:]
        if ts:  # drop steps that the earlier pieces already hold past this piece's start
            keep = [i for i, (tt, ff) in enumerate(zip(ts, fs)) if tt < t[0] - 1e-12 * max(1.0, abs(t[0]))]
            ts, fs = [ts[i] for i in keep], [fs[i] for i in keep]
        ts.extend(t.tolist())
        fs.extend(list(F))
    return np.array(ts), np.array(fs)


def coefficients(F, setup):
    """(c_D, c_L) series of the force rows F [n x dim] (N per unit depth in 2D)."""
    scale = 0.5 * setup["density"] * setup["u_mean"] ** 2 * setup["cylinder_diameter"]
    return F[:, 0] / scale, F[:, 1] / scale


def upward_crossings(t, y):
    """Times where y crosses 0 upwards, linearly interpolated."""
    i = np.nonzero((y[:-1] < 0) & (y[1:] >= 0))[0]
    return t[i] - y[i] * (t[i + 1] - t[i]) / (y[i + 1] - y[i])


def refined_max(t, y):
    """Largest value of y, refined by the parabola through its sample and the two neighbours."""
    k = int(np.argmax(y))
    if k == 0 or k == len(y) - 1:
        return float(y[k])
    a, b, c = y[k - 1], y[k], y[k + 1]
    den = a - 2 * b + c
    if den >= 0:  # not a strict local maximum of the parabola
        return float(b)
    s = 0.5 * (a - c) / den  # vertex offset in samples (uniform steps)
    return float(b - 0.25 * (a - c) * s)


def periodic_values(t, cd, cl, periods=3, diameter=0.1, u_mean=1.0):
    """c_D,max, c_L,max, St over the last `periods` full periods of c_L (between upward crossings)."""
    z = upward_crossings(t, cl - np.mean(cl[len(cl) // 2:]))
    if len(z) < periods + 1:
        raise ValueError(f"only {max(len(z) - 1, 0)} full periods of c_L in t = [{t[0]:g}, {t[-1]:g}], "
                         f"{periods} asked")
    z = z[-(periods + 1):]
    window = (t >= z[0]) & (t <= z[-1])
    idx = np.nonzero(window)[0]
    sl = slice(max(idx[0] - 1, 0), min(idx[-1] + 2, len(t)))
    f = periods / (z[-1] - z[0])
    per = np.diff(z)
    return {
        "c_D_max": refined_max(t[sl], cd[sl]),
        "c_L_max": refined_max(t[sl], cl[sl]),
        "c_L_min": -refined_max(t[sl], -cl[sl]),
        "strouhal": diameter * f / u_mean,
        "frequency": f,
        "periods": periods,
        "period_spread": float((per.max() - per.min()) / per.mean()),
        "window": [float(z[0]), float(z[-1])],
    }


def widened(interval, fraction=0.05):
    """Each end moved outwards by `fraction` of its value (issue 18, acceptance 4)."""
    lo, hi = interval
    return lo - fraction * abs(lo), hi + fraction * abs(hi)


def assess(values, ref):
    """Per coefficient: value, published interval, widened interval, inside, error to the interval."""
    out = {}
    for key, iv in ref["published_intervals"].items():
        v = values[key]
        lo, hi = widened(iv)
        out[key] = {"value": v, "published": iv, "widened": [lo, hi], "inside_widened": bool(lo <= v <= hi),
                    "off_published": 0.0 if iv[0] <= v <= iv[1] else (v - iv[0] if v < iv[0] else v - iv[1])}
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--periods", type=int, default=3)
    ap.add_argument("--region", default="cylinder")
    ap.add_argument("--json", help="also write the result here")
    a = ap.parse_args(argv)
    ref = json.load(open(REFERENCE))
    s = ref["setup"]
    t, F = read_history(a.runs, a.region)
    cd, cl = coefficients(F, s)
    try:
        v = periodic_values(t, cd, cl, a.periods, s["cylinder_diameter"], s["u_mean"])
    except ValueError as e:
        print(f"dfg_coefficients: {e}", file=sys.stderr)
        return 1
    res = {"steps": int(len(t)), "t_end": float(t[-1]), **v, "assessment": assess(v, ref)}
    text = json.dumps(res, indent=1)
    print(text)
    if a.json:
        open(a.json, "w").write(text + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())

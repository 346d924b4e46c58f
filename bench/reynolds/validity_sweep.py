#!/usr/bin/python3
"""Where does the Reynolds equation (local cubic law) hold?  Navier-Stokes (solve-fluid, Q1-Q1
SUPG/PSPG) in a 2D wavy channel against the lubrication flow; measures the thresholds of
solve-reynolds' model decision (docs/reynolds.md, "Validity").

Channel: walls y = +-a(x)/2, a(x) = a0 (1 - eps cos(2 pi x / lam)) over N wavelengths, between two
straight entrance segments of aperture a0 (1 - eps) and length a0 (the joins are C1: a' = 0 there).
Body-fitted Q1 mesh: box-mesh's rectangle [0, L] x [-1/2, 1/2] with y scaled by a(x).
--pressure left=DP --pressure right=0 --no-slip top,bottom.

The resistance of one periodic wavelength, free of the ends: R_lam = (DP2/Q(N2) - DP1/Q(N1)) / (N2 - N1)
(N = 3 and 1; Q the flow per unit depth, m^2/s; DP1/DP2 the ratio of the channels' Reynolds
resistances, so that both carry the same flow to the lubrication error: with inertia R depends on Q), on two meshes (h, h/2) and Richardson-extrapolated (order 2; the
change is reported as the discretisation error). Lubrication (the 2D Reynolds equation, what
solve-reynolds gives on this aperture field): R_R = 12 mu int_0^lam dx / a^3
= 12 mu lam (2 + eps^2) / (2 a0^3 (1 - eps^2)^(5/2)).  Error: Q_NS / Q_R - 1 = R_R / R_lam - 1.
Second-order lubrication theory (derived for this symmetric channel from the stream-function
expansion in delta = a0/lam, as in Kitanidis & Dykaar 1997, Transp. Porous Media 26:89-98, and
Zimmerman, Kumar & Bodvarsson 1991, Int. J. Rock Mech. Min. Sci. 28:325-331):
-dp/dx = 12 mu Q / a^3 [1 - (a a'' - 14 a'^2) / 40], so per period
R_2 = 12 mu int (1/a^3 + (3/10) a'^2 / a^3) dx: Q_NS / Q_R - 1 = -0.3 <a'^2/a^3> / <1/a^3> + O(delta^4).

Figures as solve-reynolds' reynolds_validity defines them: rms aperture slope s = rms |a'| =
sqrt(2) pi eps a0 / lam; correlation length of the field 2 pi sigma_a / s = lam; reduced Reynolds
number max rho |q| a / (mu lam) = rho Q_R a_max / (mu lam) (from the Reynolds flow, what the tool sees).

Sweeps: (i) Stokes (--flow stokes), eps in {0.2, 0.5, 0.8} x a0/lam in {0.05, 0.1, 0.2, 0.3, 0.5, 0.7, 1};
(ii) the same eps at a0/lam = 0.05 (s = 0.044 ... 0.18) and eps = 0.5 at a0/lam = 0.2,
Navier-Stokes (steady), DP raised so that Re a/lambda spans 1e-2 ... 30; the inertial part
Q_NS(Re) / Q_NS(Stokes) - 1 is the error inertia adds.  Writes OUT/validity_stokes.csv, OUT/validity_inertia.csv, OUT/validity.png.

usage: validity_sweep.py [--bin BUILD/bin] [--out DIR] [--quick] [--sweeps stokes,inertia] [--replot]
"""
import argparse
import csv
import math
import os
import subprocess
import sys
import tempfile

import h5py
import numpy as np

A0, MU, RHO = 1e-3, 1e-3, 1000.0  # m, Pa s, kg/m^3
TARGET = 0.10                     # |Q_NS/Q_R - 1| the decision promises (docs/reynolds.md)


def aperture(x, eps, lam, n_wave):
    """a(x) of the channel: entrance a0(1-eps) on [0, A0], N wavelengths, exit segment."""
    s = np.clip(x - A0, 0.0, n_wave * lam)
    return A0 * (1.0 - eps * np.cos(2 * math.pi * s / lam))


def make_mesh(path, eps, lam, n_wave, ny, bindir):
    """Body-fitted Q1 mesh: ny cells across, cells of length 2 a0 / ny along (aspect <= 2 at a0)."""
    length = n_wave * lam + 2 * A0
    nx = int(math.ceil(length / (2 * A0 / ny)))
    subprocess.run([os.path.join(bindir, "box-mesh"), "--quiet", "--size", f"{length!r},1", "--origin", "0,-0.5",
                    "--cells", f"{nx},{ny}", "-o", path], check=True, stdout=subprocess.DEVNULL)
    with h5py.File(path, "r+") as f:
        p = f["mesh/points"][:]
        p[:, 1] *= aperture(p[:, 0], eps, lam, n_wave)
        f["mesh/points"][...] = p
    return nx * ny


def flow_rate(mesh, out, dp, stokes, bindir):
    cmd = [os.path.join(bindir, "solve-fluid"), mesh, "-o", out, "--quiet", "--viscosity", repr(MU),
           "--density", repr(RHO), "--pressure", f"left={dp!r}", "--pressure", "right=0", "--no-slip", "top,bottom",
           "--flow", "stokes" if stokes else "navier-stokes", "--tolerance", "1e-10"]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    with h5py.File(out, "r") as f:
        return -float(f["results/flow_rate/left"][()].ravel()[0])  # outward at the inlet: negative


def reynolds_resistance(eps, lam):
    """12 mu int_0^lam dx / a^3 (harmonic mean of a^3; docs/reynolds.md's test_sinusoidal_aperture)."""
    return 12 * MU * lam * (2 + eps ** 2) / (2 * A0 ** 3 * (1 - eps ** 2) ** 2.5)


def second_order_error(eps, lam):
    """-0.3 <a'^2/a^3> / <1/a^3> of the second-order lubrication theory (module docstring)."""
    t = np.linspace(0, 1, 4001)[:-1]
    a = 1 - eps * np.cos(2 * math.pi * t)
    da = 2 * math.pi * eps * np.sin(2 * math.pi * t) * A0 / lam  # da/dx, 1
    return -0.3 * np.mean(da ** 2 / a ** 3) / np.mean(1 / a ** 3)


def period_resistance(eps, lam, ny, dp, stokes, bindir, tmp, waves=(1, 3)):
    """R_lam = (DP2/Q(N2) - DP1/Q(N1)) / (N2 - N1) on the mesh of ny cells across; with the cells and Q(N2).
    DP2 = dp; DP1 scaled by the channels' Reynolds resistances, so that both carry (nearly) the same
    flow: with inertia the resistance depends on Q, and the difference is one wavelength's at that Q."""
    r, cells = [], 0
    for n in waves:
        mesh, out = os.path.join(tmp, f"m{n}.h5"), os.path.join(tmp, f"f{n}.h5")
        cells += make_mesh(mesh, eps, lam, n, ny, bindir)
        dpn = dp * channel_reynolds_flow(eps, lam, waves[1], 1.0) / channel_reynolds_flow(eps, lam, n, 1.0)
        q = flow_rate(mesh, out, dpn, stokes, bindir)
        r.append((dpn / q, q))
    return (r[1][0] - r[0][0]) / (waves[1] - waves[0]), cells, r[1][1]


def measure(eps, lam, ny, dp, stokes, bindir, tmp):
    """One point: R on ny and 2 ny cells across, extrapolated; the figures of reynolds_validity."""
    c0 = os.times()
    rc, cells_c, _ = period_resistance(eps, lam, ny, dp, stokes, bindir, tmp)
    rf, cells_f, q = period_resistance(eps, lam, 2 * ny, dp, stokes, bindir, tmp)
    rx = rf + (rf - rc) / 3
    rr = reynolds_resistance(eps, lam)
    c1 = os.times()
    slope = math.sqrt(2) * math.pi * eps * A0 / lam
    return dict(eps=eps, a0_over_lambda=A0 / lam, lambda_m=lam, dp_pa=dp, cells_fine=cells_f,
                ratio_coarse=rr / rc, ratio_fine=rr / rf, ratio=rr / rx, error=rr / rx - 1,
                discretisation=abs(rr / rx - rr / rf), slope=slope, theory=second_order_error(eps, lam),
                q_ns_fine=q, cpu_s=(c1.children_user + c1.children_system) - (c0.children_user + c0.children_system))


def channel_reynolds_flow(eps, lam, n_wave, dp):
    """Q_R of the whole channel (entrance segments included) for the Reynolds number the tool sees."""
    r = reynolds_resistance(eps, lam) * n_wave + 2 * 12 * MU * A0 / (A0 * (1 - eps)) ** 3
    return dp / r


def first_crossing(x, err, target):
    """x where |err| first reaches target (log-log interpolation between the bracketing points)."""
    for i in range(1, len(x)):
        if abs(err[i]) >= target > abs(err[i - 1]):
            lx = np.interp(math.log(target), [math.log(abs(err[i - 1])), math.log(abs(err[i]))],
                           [math.log(x[i - 1]), math.log(x[i])])
            return math.exp(lx)
    return float("nan")


def write_csv(path, rows):
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in r.items()})


def read_csv(path):
    with open(path) as f:
        return [{k: float(v) for k, v in r.items()} for r in csv.DictReader(f)]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--bin", default="build/bin")
    ap.add_argument("--out", default="build/bench/results")
    ap.add_argument("--ny", type=int, default=16, help="cells across the coarse mesh (the fine: 2 NY)")
    ap.add_argument("--quick", action="store_true", help="a few points only")
    ap.add_argument("--replot", action="store_true", help="only redraw OUT/validity.png from the CSV files")
    ap.add_argument("--sweeps", default="stokes,inertia", help="which sweeps to run (the other read from OUT's CSV)")
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    if args.replot:
        stokes, inertia = read_csv(os.path.join(args.out, "validity_stokes.csv")), \
            read_csv(os.path.join(args.out, "validity_inertia.csv"))
        eps_list = sorted({r["eps"] for r in stokes})
        series = sorted({(r["eps"], r["a0_over_lambda"]) for r in inertia}, key=lambda k: (k[1], k[0]))
        plot(args.out, stokes, inertia, eps_list, series)
        return 0
    tmp = tempfile.mkdtemp(prefix="validity_", dir=args.out)
    eps_list, delta_list = ([0.5], [0.1, 0.3]) if args.quick else ([0.2, 0.5, 0.8], [0.05, 0.1, 0.2, 0.3, 0.5, 0.7, 1.0])
    stokes = [] if "stokes" in args.sweeps else read_csv(os.path.join(args.out, "validity_stokes.csv"))
    for eps in eps_list if "stokes" in args.sweeps else []:
        for delta in delta_list:
            m = measure(eps, A0 / delta, args.ny, 1e-6, True, args.bin, tmp)
            stokes.append(m)
            print(f"stokes eps {eps} a0/lam {delta}: slope {m['slope']:.4g} Q_NS/Q_R-1 {m['error']:+.4e} "
                  f"(theory {m['theory']:+.4e}, discretisation {m['discretisation']:.1e}, {m['cpu_s']:.1f} s CPU)",
                  flush=True)
    if "stokes" in args.sweeps:
        write_csv(os.path.join(args.out, "validity_stokes.csv"), stokes)

    series = [(0.5, 0.05)] if args.quick else [(0.2, 0.05), (0.5, 0.05), (0.8, 0.05), (0.5, 0.2)]
    targets = [1e-2, 1, 10] if args.quick else [1e-2, 0.1, 1, 3, 10, 15, 20, 30]
    inertia = []
    for eps, delta in series if "inertia" in args.sweeps else []:
        lam = A0 / delta
        ref = measure(eps, lam, args.ny, 1e-6, True, args.bin, tmp)
        q_unit = channel_reynolds_flow(eps, lam, 3, 1.0)  # Q_R per Pa on the N = 3 channel
        for t in targets:
            dp = t * MU * lam / (RHO * A0 * (1 + eps)) / q_unit  # Re a_max / lam = t under the Reynolds flow
            try:
                m = measure(eps, lam, args.ny, dp, False, args.bin, tmp)
            except subprocess.CalledProcessError as e:
                print(f"navier-stokes eps {eps} a0/lam {delta} Re a/lam {t}: solve-fluid failed ({e.returncode})",
                      flush=True)
                break
            m["reduced_reynolds"] = t
            m["reynolds"] = t * lam / (A0 * (1 + eps))
            m["inertial_error"] = m["ratio"] / ref["ratio"] - 1
            inertia.append(m)
            print(f"navier-stokes eps {eps} a0/lam {delta} Re a/lam {t:g} (Re {m['reynolds']:.3g}): Q_NS/Q_R-1 "
                  f"{m['error']:+.4e} (inertial part {m['inertial_error']:+.4e}, discretisation "
                  f"{m['discretisation']:.1e}, {m['cpu_s']:.1f} s CPU)", flush=True)
    if "inertia" in args.sweeps:
        write_csv(os.path.join(args.out, "validity_inertia.csv"), inertia)
    else:
        inertia = read_csv(os.path.join(args.out, "validity_inertia.csv"))

    # Thresholds: where each mechanism's flow error first reaches 5 % and 10 %, per series.
    for target in (0.05, TARGET):
        for e in eps_list:
            rows = sorted([r for r in stokes if r["eps"] == e], key=lambda r: r["slope"])
            rs = first_crossing([r["slope"] for r in rows], [r["error"] for r in rows], target)
            print(f"|error| = {target:g}, Stokes, eps {e}: rms slope {rs:.3g}")
        for e, d in series:
            rows = [r for r in inertia if r["eps"] == e and math.isclose(r["a0_over_lambda"], d)]
            ri = first_crossing([r["reduced_reynolds"] for r in rows], [r["inertial_error"] for r in rows], target)
            print(f"|error| = {target:g}, inertial part, eps {e}, a0/lam {d}: Re a/lambda {ri:.3g}")
    plot(args.out, stokes, inertia, eps_list, series)
    for f in os.listdir(tmp):
        os.remove(os.path.join(tmp, f))
    os.rmdir(tmp)


def decorate(axis, xlabel, ylabel, title):
    """The 5 % (per mechanism) and 10 % (the decision's) lines, labels, legend."""
    for y, ls in ((0.05, "--"), (TARGET, ":")):
        axis.axhline(y, color="k", lw=0.8, ls=ls)
        axis.annotate(f"{y:.0%}", (0.01, y), xycoords=("axes fraction", "data"), va="bottom", fontsize=7)
    axis.set_xlabel(xlabel)
    axis.set_ylabel(ylabel)
    axis.set_title(title, fontsize=10)
    axis.legend(fontsize=7, loc="lower right")


def plot(out, stokes, inertia, eps_list, series):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.3))
    for e, mk in zip(eps_list, "osd^"):
        rows = sorted([r for r in stokes if r["eps"] == e], key=lambda r: r["slope"])
        s = [r["slope"] for r in rows]
        ax[0].loglog(s, [abs(r["error"]) for r in rows], mk + "-", label=f"Navier-Stokes (Stokes), eps = {e}")
        ax[0].loglog(s, [abs(r["theory"]) for r in rows], mk + ":", color="grey", mfc="none",
                     label=f"2nd-order lubrication, eps = {e}")
    decorate(ax[0], "rms aperture slope |da/dx| (1)", "|Q_NS / Q_Reynolds - 1| (1)", "(i) Stokes: aperture slope")
    if inertia:
        for (e, d), mk in zip(series, "osd^"):
            rows = [r for r in inertia if r["eps"] == e and math.isclose(r["a0_over_lambda"], d)]
            x = [r["reduced_reynolds"] for r in rows]
            ax[1].loglog(x, [max(abs(r["inertial_error"]), 1e-12) for r in rows], mk + "-",
                         label=f"inertial part, eps = {e}, a0/lambda = {d}")
    decorate(ax[1], "reduced Reynolds number Re a / lambda (1)", "|Q_NS(Re) / Q_NS(Stokes) - 1| (1)",
             "(ii) steady Navier-Stokes: inertia")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "validity.png"), dpi=120)


if __name__ == "__main__":
    sys.exit(main())

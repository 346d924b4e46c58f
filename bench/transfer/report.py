#!/usr/bin/env python3
"""Table, scaling fits, goals and peer ratios of bench/transfer (called by run.sh).

usage: report.py transfer.csv summary.csv [--sweep2d N] [--sweep3d N]

Times are process CPU seconds (median of the repetitions). Fit: least squares of log(time)
against log(intersecting pairs) for fracfsi (log(destination cells) for deal.II, which has no
cell pairs), over all sizes and over the sizes with >= 1e4 destination cells.
"""
import csv
import math
import sys

GOAL_EXPONENT = 1.1
GOAL_PAIRS_PER_S = 3.0e5


def fit(xs, ys):
    """slope of log y vs log x (None with fewer than 2 points)"""
    if len(xs) < 2:
        return None
    lx = [math.log(x) for x in xs]
    ly = [math.log(y) for y in ys]
    mx, my = sum(lx) / len(lx), sum(ly) / len(ly)
    sxx = sum((a - mx) ** 2 for a in lx)
    return sum((a - mx) * (b - my) for a, b in zip(lx, ly)) / sxx if sxx > 0 else None


def fmt_e(v):
    return "%.1e" % v


def main(argv):
    src, out = argv[1], argv[2]
    sweep = {2: None, 3: None}
    for i, a in enumerate(argv):
        if a == "--sweep2d":
            sweep[2] = int(argv[i + 1])
        if a == "--sweep3d":
            sweep[3] = int(argv[i + 1])
    rows = list(csv.DictReader(open(src)))
    for r in rows:
        for k in ("dim", "n", "src_cells", "dst_cells", "reps", "candidate_pairs", "intersecting_pairs", "qpoints"):
            r[k] = int(r[k] or 0)
        for k in ("cpu_s", "wall_s", "cpu_min_s", "search_s", "intersection_s", "assembly_s", "pairs_per_s",
                  "overlap", "overlap_exact", "overlap_rel_err", "moment", "rss_setup_mib", "rss_peak_mib"):
            r[k] = float(r[k])

    def get(tool, dim, n, variant, geometry="cross"):
        for r in rows:
            if (r["tool"], r["dim"], r["n"], r["variant"], r["geometry"]) == (tool, dim, n, variant, geometry):
                return r
        return None

    summary = []
    ok = True
    print()
    print("Transfer assembly (CPU seconds, median; fracfsi: exact intersections, L2 multiplier; "
          "deal.II 9.4: create_coupling_mass_matrix, QGaussSimplex(2))")
    hdr = ("dim", "dst cells", "src cells", "fracfsi s", "pairs", "pairs/s", "ovl err", "RSS MiB",
           "deal.II s", "ovl err", "moment err", "RSS MiB", "time x", "RSS x")
    print(" ".join("%10s" % h for h in hdr))
    fits = {}
    for dim in (2, 3):
        fr = sorted((r for r in rows if r["tool"] == "fracfsi" and r["dim"] == dim and r["variant"] == "l2"
                     and r["geometry"] == "cross"), key=lambda r: r["n"])
        sizes = [r["n"] for r in fr]
        for f in fr:
            d = get("dealii", dim, f["n"], "q2")
            line = [str(dim), str(f["dst_cells"]), str(f["src_cells"]), "%.3g" % f["cpu_s"],
                    str(f["intersecting_pairs"]), "%.3g" % f["pairs_per_s"], fmt_e(f["overlap_rel_err"]),
                    "%.0f" % f["rss_peak_mib"]]
            srow = {"dim": dim, "n": f["n"], "dst_cells": f["dst_cells"], "src_cells": f["src_cells"],
                    "fracfsi_cpu_s": f["cpu_s"], "fracfsi_wall_s": f["wall_s"],
                    "intersecting_pairs": f["intersecting_pairs"], "candidate_pairs": f["candidate_pairs"],
                    "pairs_per_s": f["pairs_per_s"], "fracfsi_overlap_rel_err": f["overlap_rel_err"],
                    "fracfsi_rss_peak_mib": f["rss_peak_mib"], "fracfsi_rss_setup_mib": f["rss_setup_mib"]}
            if d:
                merr = (d["moment"] - f["moment"]) / f["moment"]
                line += ["%.3g" % d["cpu_s"], fmt_e(d["overlap_rel_err"]), fmt_e(merr), "%.0f" % d["rss_peak_mib"],
                         "%.2f" % (d["cpu_s"] / f["cpu_s"]), "%.2f" % (d["rss_peak_mib"] / f["rss_peak_mib"])]
                srow.update({"dealii_cpu_s": d["cpu_s"], "dealii_wall_s": d["wall_s"],
                             "dealii_overlap_rel_err": d["overlap_rel_err"], "dealii_moment_rel_err": merr,
                             "dealii_rss_peak_mib": d["rss_peak_mib"], "dealii_rss_setup_mib": d["rss_setup_mib"],
                             "time_ratio_dealii_over_fracfsi": d["cpu_s"] / f["cpu_s"],
                             "rss_ratio_dealii_over_fracfsi": d["rss_peak_mib"] / f["rss_peak_mib"]})
            else:
                line += ["-"] * 6
            print(" ".join("%10s" % c for c in line))
            summary.append(srow)
        big = [f for f in fr if f["dst_cells"] >= 10000]
        e_all = fit([f["intersecting_pairs"] for f in fr], [f["cpu_s"] for f in fr])
        e_big = fit([f["intersecting_pairs"] for f in big], [f["cpu_s"] for f in big])
        ds = [get("dealii", dim, n, "q2") for n in sizes]
        ds = [d for d in ds if d]
        d_all = fit([d["dst_cells"] for d in ds], [d["cpu_s"] for d in ds])
        d_big = fit([d["dst_cells"] for d in ds if d["dst_cells"] >= 10000],
                    [d["cpu_s"] for d in ds if d["dst_cells"] >= 10000])
        fits[dim] = (e_all, e_big, d_all, d_big, fr)

    print()
    for dim in (2, 3):
        e_all, e_big, d_all, d_big, fr = fits[dim]
        if not fr:
            continue
        f = lambda v: "n/a" if v is None else "%.3f" % v
        print("%dD scaling exponent, fracfsi time vs pairs: %s (all %d sizes), %s (>= 1e4 dst cells); "
              "deal.II time vs dst cells: %s / %s" % (dim, f(e_all), len(fr), f(e_big), f(d_all), f(d_big)))
        e = e_big if e_big is not None else e_all
        if e is not None:
            met = e <= GOAL_EXPONENT
            ok &= met
            print("   goal exponent <= %.1f: %s (%.3f)" % (GOAL_EXPONENT, "met" if met else "MISSED", e))
        if dim == 3:
            top = fr[-1]
            met = top["pairs_per_s"] >= GOAL_PAIRS_PER_S
            ok &= met
            ti = top["intersection_s"]
            print("   goal >= %.0f tet-hex intersections/s (one core, whole assembly, %d dst cells): %s (%.0f/s; "
                  "intersection phase alone, library wall-clock split: %.0f candidate pairs/s, %.0f intersecting pairs/s)"
                  % (GOAL_PAIRS_PER_S, top["dst_cells"], "met" if met else "MISSED", top["pairs_per_s"],
                     top["candidate_pairs"] / ti if ti > 0 else 0, top["intersecting_pairs"] / ti if ti > 0 else 0))
        for s in summary:
            if s["dim"] == dim:
                s["fit_exponent_all"] = e_all
                s["fit_exponent_ge1e4"] = e_big

    # Equal effort: deal.II quadrature sweep against fracfsi at one size.
    for dim in (2, 3):
        n = sweep[dim]
        f = get("fracfsi", dim, n, "l2") if n else None
        if not f:
            continue
        print()
        print("%dD, %d dst cells: fracfsi vs deal.II quadrature degrees (cross = box through the top face; "
              "inside = fully immersed)" % (dim, f["dst_cells"]))
        print("%28s %10s %10s %12s %12s %10s %10s" % ("variant", "CPU s", "x fracfsi", "overlap err", "moment err",
                                                      "qpoints", "RSS MiB"))
        cand = []
        for tool, var, geo in [("fracfsi", "l2", "cross"), ("fracfsi", "dual", "cross"), ("fracfsi", "l2", "inside"),
                               ("dealii", "q1", "cross"), ("dealii", "q2", "cross"), ("dealii", "q3", "cross"),
                               ("dealii", "q4", "cross"), ("dealii", "q2", "inside")]:
            r = get(tool, dim, n, var, geo)
            if not r:
                continue
            ref = get("fracfsi", dim, n, "l2", geo)
            merr = (r["moment"] - ref["moment"]) / ref["moment"] if ref else float("nan")
            name = "%s %s %s" % ("deal.II" if tool == "dealii" else "fracfsi", var, geo)
            print("%28s %10.3g %10.2f %12s %12s %10s %10.0f" % (
                name, r["cpu_s"], r["cpu_s"] / f["cpu_s"], fmt_e(r["overlap_rel_err"]),
                "(ref)" if tool == "fracfsi" and var == "l2" else fmt_e(merr),
                str(r["qpoints"]) if tool == "dealii" else "-", r["rss_peak_mib"]))
            if tool == "dealii" and geo == "cross":
                cand.append(r)
        if cand:
            eq = min(cand, key=lambda r: abs(math.log(r["cpu_s"] / f["cpu_s"])))
            print("   equal effort: deal.II %s takes %.2fx fracfsi's time; overlap error %s vs fracfsi %s"
                  % (eq["variant"], eq["cpu_s"] / f["cpu_s"], fmt_e(eq["overlap_rel_err"]),
                     fmt_e(f["overlap_rel_err"])))

    keys = []
    for s in summary:
        for k in s:
            if k not in keys:
                keys.append(k)
    with open(out, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=keys)
        w.writeheader()
        for s in summary:
            w.writerow(s)
    print()
    print("goals: %s; raw rows %s, summary %s" % ("all met" if ok else "NOT all met", src, out))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))

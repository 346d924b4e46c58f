#!/usr/bin/python3
"""make tradeoff (issue 8 point 2, issue 20 point 3): the speed-accuracy trade of the flow models
(column model: reynolds, navier-stokes volume (COUPLING), navier-stokes cut) on four scenes, one
factor at a time around a base setting of each:

  benchmark2d  the 2D benchmark, CI geometry, against its body-fitted run     (benchmark2d.py)
  benchmark3d  the 3D benchmark, CI size, against the extrapolated body-fitted (benchmark3d.py)
  channel      the FD Poiseuille channel, against the cubic law                (channel.py)
  rough3       the rough scene's CI size, against the finest run of the sweep  (rough3.py)

    bench/tradeoff/run.py BUILD_DIR [OUT_DIR]
      -> OUT/tradeoff.csv, OUT/pareto.png (one panel per scene), OUT/recommended.md, and the
         measured section of docs/tradeoff.md (full sweep only)
    TRADEOFF_QUICK=1: a few runs per scene (smoke test; docs/tradeoff.md is left alone).
    TRADEOFF_RESUME=1: keep OUT and skip the runs whose outputs exist (docs/tradeoff.md is left
    alone); by default OUT is removed first, so that every figure comes from this build."""
import csv
import os
import shutil
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import benchmark2d  # noqa: E402
import benchmark3d  # noqa: E402
import channel  # noqa: E402
import rough3  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
MODULES = [("benchmark2d", benchmark2d), ("benchmark3d", benchmark3d), ("channel", channel), ("rough3", rough3)]
SCENES = [("benchmark2d", benchmark2d.BASE, "2D benchmark (CI geometry), vs body-fitted"),
          ("benchmark3d", benchmark3d.BASE, "3D benchmark (CI size), vs body-fitted extrapolated"),
          ("channel-aligned", channel.BASE, "FD Poiseuille channel, walls on grid lines, vs cubic law"),
          ("channel-offgrid", {**channel.BASE, "geometry": "offgrid"}, "FD Poiseuille channel, walls off grid lines, vs cubic law"),
          ("rough3", rough3.BASE, "rough3 CI, vs the finest run")]
GOALS = (0.01, 0.05, 0.20)
BEGIN, END = "<!-- tradeoff:begin (written by bench/tradeoff/run.py) -->", "<!-- tradeoff:end -->"


def replace(path, text):
    """Writes text under a temporary name and renames it into place."""
    with open(path + ".tmp", "w") as f:
        f.write(text)
    os.replace(path + ".tmp", path)


def pareto(rows):
    front, best = [], float("inf")
    for r in sorted(rows, key=lambda r: r["wall_s"]):
        if r["error"] < best:
            front.append(r)
            best = r["error"]
    return front


def candidates(rows):
    """The runs a recommendation may name: not the reference of its own errors, and not PSPG inside the
    solid (`solid_stabilization fluid`: a mass flux through the rock, docs/pipelines.md; where it
    comes close, two errors cancel)."""
    return [r for r in rows if not r["label"].startswith("reference") and "olid_stabilization=fluid" not in r["knobs"]
            and "SOLID_STABILIZATION=fluid" not in r["knobs"]]


TIE = 1.5  # runs within 50 % of the fastest time tie (the shared machine's noise)


def factors(r):
    return 0 if r["label"] == "base" else r["label"].count(", ") + 1


def recommended(rows):
    """Per scene and goal: the cheapest run whose error is at most the goal, or None; among runs
    within TIE of the fastest, the one that changes the fewest factors of the base, then the fastest."""
    out = []
    for scene, _, _ in SCENES:
        rs = candidates([r for r in rows if r["scene"] == scene])
        for g in GOALS:
            ok = [r for r in rs if r["error"] <= g]
            fast = min((r["wall_s"] for r in ok), default=0)
            tied = [r for r in ok if r["wall_s"] <= TIE * fast]
            out.append((scene, g, min(tied, key=lambda r: (factors(r), r["wall_s"])) if ok else None))
    return out


def plot(rows, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(3, 2, figsize=(12, 14), constrained_layout=True)
    models = sorted({r["model"] for r in rows})
    colours = dict(zip(models, ("tab:blue", "tab:orange", "tab:green", "tab:purple", "tab:brown", "tab:gray")))
    for ax in axes.ravel()[len(SCENES):]:
        ax.set_visible(False)
    for ax, (scene, _, title) in zip(axes.ravel(), SCENES):
        rs = [r for r in rows if r["scene"] == scene and not r["label"].startswith("reference")]
        if not rs:
            continue
        for m in models:  # every run, coloured by model
            mr = [r for r in rs if r["model"] == m]
            if mr:
                ax.loglog([r["wall_s"] for r in mr], [max(r["error"], 1e-6) for r in mr], "o", color=colours[m],
                          alpha=0.6, label=m)
        fr = pareto(candidates(rs))
        ax.loglog([r["wall_s"] for r in fr], [max(r["error"], 1e-6) for r in fr], "k-", mfc="none", marker="o")
        ts = [r["wall_s"] for r in rs]
        mid = (min(ts) * max(ts)) ** 0.5
        for r in fr:  # the front's settings (the model is the colour), kept inside the panel
            right = r["wall_s"] > mid
            a = ax.annotate(r["label"], (r["wall_s"], max(r["error"], 1e-6)), fontsize=7, xytext=(-4 if right else 4, 4),
                            textcoords="offset points", ha="right" if right else "left")
            a.set_in_layout(False)
        for g in GOALS:
            ax.axhline(g, color="tab:red", lw=0.6, ls="--")
        ax.legend(fontsize=7, loc="best")
        ax.set_xlabel("wall time of the model's chain (s)")
        ax.set_ylabel("relative error")
        ax.set_title(title, fontsize=10)
        ax.grid(alpha=0.3, which="both")
    fig.savefig(path + ".tmp.png", dpi=110)
    os.replace(path + ".tmp.png", path)


def pct(x):
    return "%.3g %%" % (100 * x)


def tables(rows, total_s):
    rec = ["| scene | accuracy | model | cheapest setting | error | time (s) | peak MiB | nodes |",
           "|---|---|---|---|---|---|---|---|"]
    for scene, g, r in recommended(rows):
        rec.append("| %s | %g %% | %s |" % (scene, 100 * g, "not reached | | | | | " if r is None else
                                            "%s | %s | %s | %.2f | %.0f | %d" % (r["model"], r["label"], pct(r["error"]), r["wall_s"],
                                                                             r["peak_mib"], r["nodes"])))
    out = ["%s; %d runs, %.0f s (%.1f min) of sweep wall time on this machine (load %.1f at the end)." % (
        time.strftime("%Y-%m-%d"), len(rows), total_s, total_s / 60, os.getloadavg()[0]), "",
        "### Recommended settings (the cheapest run reaching each accuracy; within 50 % of the fastest, the "
        "one closest to the base)", ""] + rec
    for scene, base, title in SCENES:
        rs = [r for r in rows if r["scene"] == scene]
        out += ["", "### %s" % title, "", "Error: %s. Base: %s." % (
            rs[0]["error_measure"] if rs else "", ", ".join("%s %s" % kv for kv in base.items() if kv[1])), "",
            "| model | setting | error | secondary | nodes | time (s) | peak MiB |", "|---|---|---|---|---|---|---|"]
        ok = candidates(rs)
        for r in rs:
            sec = pct(r["secondary_error"]) if r["secondary_error"] != "" else ""
            name = r["label"] + ("" if r in ok or r["label"].startswith("reference") else " (never recommended)")
            out.append("| %s | %s | %s | %s | %d | %.2f | %.0f |" % (r["model"], name, pct(r["error"]), sec, r["nodes"], r["wall_s"],
                                                                 r["peak_mib"]))
    return "\n".join(rec) + "\n", "\n".join(out) + "\n"


def update_docs(text):
    path = os.path.join(ROOT, "docs", "tradeoff.md")
    doc = open(path).read()
    if BEGIN not in doc or END not in doc:
        sys.exit("tradeoff: docs/tradeoff.md has no %s ... %s section" % (BEGIN, END))
    head, rest = doc.split(BEGIN, 1)
    replace(path, head + BEGIN + "\n" + text + END + rest.split(END, 1)[1])


def main(argv):
    if not argv or argv[0] in ("-h", "--help"):
        print(__doc__)
        return 0 if argv else 2
    build = os.path.abspath(argv[0])
    bin_dir = os.path.join(build, "bin")
    if not os.path.isfile(os.path.join(bin_dir, "solve-fluid")):
        print("tradeoff: %s: no bin/solve-fluid (build first)" % build, file=sys.stderr)
        return 2
    out = os.path.abspath(argv[1] if len(argv) > 1 else os.path.join(build, "bench", "tradeoff"))
    quick = os.environ.get("TRADEOFF_QUICK") == "1"
    resume = os.environ.get("TRADEOFF_RESUME") == "1"
    if not resume and os.path.isdir(out):
        shutil.rmtree(out)
    os.makedirs(out, exist_ok=True)
    t0, rows = time.time(), []
    for scene, mod in MODULES:
        t = time.time()
        rs = mod.rows(bin_dir, os.path.join(out, scene), quick)
        print("tradeoff: %s: %d runs, %.0f s" % (scene, len(rs), time.time() - t), flush=True)
        rows += rs
    total = time.time() - t0
    if not rows:
        print("tradeoff: no run succeeded", file=sys.stderr)
        return 1
    with open(os.path.join(out, "tradeoff.csv.tmp"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
    os.replace(os.path.join(out, "tradeoff.csv.tmp"), os.path.join(out, "tradeoff.csv"))
    plot(rows, os.path.join(out, "pareto.png"))
    rec, full = tables(rows, total)
    replace(os.path.join(out, "recommended.md"), full)
    docs = not quick and not resume
    if docs:
        update_docs(full)
    print(rec, end="")
    for r in rows:
        print("%-12s %-28s %-50s err %8.3f %%  %7d nodes  %7.2f s  %5.0f MiB" % (
            r["scene"], r["model"][:28], r["label"][:50], 100 * r["error"], r["nodes"], r["wall_s"], r["peak_mib"]))
    print("tradeoff: %d runs in %.0f s (%.1f min); %s%s" % (len(rows), total, total / 60, out,
                                                         "; docs/tradeoff.md updated" if docs else ""))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

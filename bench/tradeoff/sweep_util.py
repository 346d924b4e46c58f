"""Shared by the bench/tradeoff scenes: tool runs with a one-line failure, the cost recorded in an
output's provenance (wall_time_s, peak_rss_bytes), and the rows every scene returns."""
import os
import subprocess
import sys

import h5py


def tool(cmd, cwd=None):
    """Runs cmd; on failure prints one line (the tool's last stderr line) and returns False."""
    r = subprocess.run([str(c) for c in cmd], cwd=cwd, capture_output=True, text=True)
    if r.returncode != 0:
        lines = r.stderr.strip().splitlines() or ["exit %d" % r.returncode]
        last = ([l for l in lines if not l.startswith("make")] or lines)[-1]  # the tool's line, not make's
        print("tradeoff: %s failed (exit %d): %s" % (os.path.basename(str(cmd[0])), r.returncode, last), file=sys.stderr)
        return False
    return True


def cost(paths):
    """(summed wall s, largest peak MiB) of the tools that wrote these HDF5 files."""
    t, m = 0.0, 0.0
    for p in paths:
        with h5py.File(p, "r") as f:
            t += float(f.attrs["wall_time_s"])
            m = max(m, float(f.attrs["peak_rss_bytes"]) / 2**20)
    return t, m


def fd_model(coupling):
    """The model column of a Navier-Stokes (fictitious-domain) run: its coupling kind."""
    return "navier-stokes cut" if coupling == "cut" else "navier-stokes volume (%s)" % coupling


def row(scene, label, knobs, error, measure, wall_s, peak_mib, nodes, secondary=None, model=None):
    """One CSV row: model (reynolds, navier-stokes volume (COUPLING), navier-stokes cut), error the
    relative error of `measure`; knobs the settings as k=v;k=v; nodes: fluid nodes (Reynolds: surface)."""
    return {"scene": scene, "model": model, "label": label, "knobs": ";".join("%s=%s" % kv for kv in knobs.items()),
            "error": error, "error_measure": measure, "secondary_error": "" if secondary is None else secondary,
            "nodes": nodes, "wall_s": wall_s, "peak_mib": peak_mib}


def label(cfg, base):
    """The factors that differ from the base setting, or 'base'."""
    return ", ".join("%s %s" % (k.replace("_", " "), v) for k, v in cfg.items() if base.get(k) != v) or "base"


def tag(cfg):
    """A directory name for one setting."""
    return "_".join("%s-%s" % (k, str(v).replace(" ", "").replace("--", "").replace(",", "x"))
                    for k, v in sorted(cfg.items()) if v != "") or "base"

"""The rough intersection scene of `make tradeoff` (pipelines/rough3.mk, CI size): the unloaded step
and STEPS load steps to CLOSURE, one fsi-step each. Error: the largest relative difference from the
finest run of the sweep (REFERENCE) in the flow rate of every step and in the last step's mean
aperture. The fractures and the solid are made once (shared/), the fluid mesh once per resolution;
each setting's directory hard-links them, so make only runs the fsi-steps.

Model reynolds (one row, quick too): MODEL=reynolds of the pipeline at the same loads (a contact solve
and solve-reynolds per step on the same fractures and solid), its flow rate of every step against the
same finest Navier-Stokes run; cost: the contact solves and the Reynolds solves."""
import os
import sys

import h5py

from sweep_util import cost, fd_model, label, row, tag, tool

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
from rough3_report import step_record  # noqa: E402

STEPS, CLOSURE = 1, 2e-4  # loads 0 and 0.2 mm: flow open at both (the CI's 0.4 mm closes it)
BASE = {"FLUID_CELLS": "16,8,8", "LEVELS": "1", "TOLERANCE": "1e-9", "COUPLING": "penalty", "PENALTY": "1e-8",
        "THRESHOLD": "0.5", "FLOW": "--stokes"}
REFERENCE = {"LEVELS": "2", "FLOW": "--stokes --linear-solver gmres-bilu0"}  # UMFPACK: "matrix singular" at level 2


def sweep(quick=False):
    if quick:
        return [{}, {"LEVELS": "0"}]
    return [REFERENCE, {}, {"LEVELS": "0"}, {"TOLERANCE": "1e-3"}, {"THRESHOLD": "0.3"}, {"PENALTY": "1e-4"},
            {"FLOW": "--flow navier-stokes"}, {"FLOW": "--stokes --linear-solver gmres-bilu0"},
            {"FLOW": "--stokes --relaxation aitken"}, {"FLOW": "--stokes --model-contact none"},
            {"FLOW": "--stokes --model-solid rigid"}, {"THRESHOLD": "0.1"},
            {**REFERENCE, "THRESHOLD": "0.3"}]


def make(bin_dir, d, targets, cfg):
    return tool(["make", "-s", "-f", os.path.join(ROOT, "pipelines/rough3.mk"), "SIZE=ci", "OUT=" + d, "BIN=" + bin_dir,
                 "STEPS=%d" % STEPS, "CLOSURE=%g" % CLOSURE] + ["%s=%s" % kv for kv in cfg.items()]
                + [os.path.join(d, t) for t in targets], cwd=ROOT)


def link(src_dir, dst_dir, names):
    os.makedirs(dst_dir, exist_ok=True)
    for n in names:
        if not os.path.exists(os.path.join(dst_dir, n)):
            os.link(os.path.join(src_dir, n), os.path.join(dst_dir, n))


SOLID = ["fracture_main.h5", "fracture_upper.h5", "fracture_lower.h5", "solid.h5"]


def run(bin_dir, out, cfg):
    shared = os.path.join(out, "shared")
    if not os.path.exists(os.path.join(shared, "solid.h5")) and not make(bin_dir, shared, ["solid.h5"], cfg):
        return None
    mesh = os.path.join(out, "mesh_%s_L%s" % (cfg["FLUID_CELLS"].replace(",", "x"), cfg["LEVELS"]))
    link(shared, mesh, SOLID)
    if not os.path.exists(os.path.join(mesh, "fluid.h5")) and not make(bin_dir, mesh, ["fluid.h5"], cfg):
        return None
    d = os.path.join(out, tag(cfg))
    link(mesh, d, SOLID + ["fluid_box.h5", "fluid.h5"])
    steps = ["step_%03d.h5" % n for n in range(STEPS + 1)]
    if not os.path.exists(os.path.join(d, steps[-1])) and not make(bin_dir, d, steps, cfg):
        return None
    recs = [step_record(os.path.join(d, s)) for s in steps]
    with h5py.File(os.path.join(d, "fluid.h5"), "r") as f:
        nodes = int(f["mesh/points"].shape[0])
    wall, mib = cost([os.path.join(d, p) for p in ["fluid.h5"] + steps])
    return {"cfg": cfg, "records": recs, "wall": wall, "mib": mib, "nodes": nodes}


def reynolds_run(bin_dir, out, cfg):
    """MODEL=reynolds on the shared fractures and solid: the flow rate (m^3/s) of every load step."""
    shared, d = os.path.join(out, "shared"), os.path.join(out, "reynolds")
    if not os.path.exists(os.path.join(shared, "solid.h5")) and not make(bin_dir, shared, ["solid.h5"], cfg):
        return None
    link(shared, d, SOLID)
    files = ["contact_%03d.h5" % n for n in range(STEPS + 1)] + ["reynolds_%03d.h5" % n for n in range(STEPS + 1)]
    if not os.path.exists(os.path.join(d, files[-1])) and not make(bin_dir, d, files, {**cfg, "MODEL": "reynolds"}):
        return None
    flows = []
    for n in range(STEPS + 1):
        with h5py.File(os.path.join(d, "reynolds_%03d.h5" % n), "r") as f:
            flows.append(float(f["results/flow"][0]))
            nodes = int(f["mesh/points"].shape[0])
    wall, mib = cost([os.path.join(d, p) for p in files])
    return {"flows": flows, "wall": wall, "mib": mib, "nodes": nodes}


def rows(bin_dir, out, quick=False):
    runs = [r for r in (run(bin_dir, out, {**BASE, **c}) for c in sweep(quick)) if r]
    rey = reynolds_run(bin_dir, out, BASE)
    ref = next((r for r in runs if r["cfg"] == {**BASE, **REFERENCE}), runs[0] if quick and runs else None)
    if ref is None:
        print("tradeoff: rough3: the reference run failed; no errors", file=sys.stderr)
        return []
    out_rows = []
    for r in runs:
        eq = max(abs(a["flow_rate_m3_s"] / b["flow_rate_m3_s"] - 1) for a, b in zip(r["records"], ref["records"]))
        # the mean aperture is measured on the contact pairs: none without contact (--model-contact none, rigid)
        ea = abs(r["records"][-1]["mean_aperture_m"] / ref["records"][-1]["mean_aperture_m"] - 1) \
            if r["records"][-1]["planes"] else None
        knobs = dict(r["cfg"])
        knobs["coupling_iterations"] = "/".join(str(x["coupling_iterations"]) for x in r["records"])
        knobs["flow_rates"] = "/".join("%.4g" % x["flow_rate_m3_s"] for x in r["records"])
        lab = "reference: " + label(r["cfg"], BASE) if r is ref else label(r["cfg"], BASE)
        out_rows.append(row("rough3", lab, knobs, max(eq, ea or 0.0),
                            "max |Q/Q_ref - 1| over the steps and |mean aperture/ref - 1| (ref: LEVELS 2)",
                            r["wall"], r["mib"], r["nodes"], secondary=ea, model=fd_model(r["cfg"]["COUPLING"])))
    if rey:
        eq = max(abs(q / b["flow_rate_m3_s"] - 1) for q, b in zip(rey["flows"], ref["records"]))
        out_rows.append(row("rough3", "Reynolds (grids minus the contact closure)",
                            {"MODEL": "reynolds", "flow_rates": "/".join("%.4g" % q for q in rey["flows"])}, eq,
                            "max |Q/Q_ref - 1| over the steps (ref: the finest Navier-Stokes run)", rey["wall"],
                            rey["mib"], rey["nodes"], model="reynolds"))
    return out_rows

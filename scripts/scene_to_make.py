#!/usr/bin/python3
"""A fracfsi scene file (TOML, docs/scene-file.md) -> the make variables of its pipeline.

  scene_to_make.py SCENE.toml [--pipeline rough3|benchmark2d|benchmark3d] [-o OUT.mk]
  scene_to_make.py SCENE.toml --fsi-step-args [--load L]   # fsi-step's options for one load step
  scene_to_make.py SCENE.toml --check                      # validate only

The output is a makefile fragment: plain `VAR := value` lines (variables given on the make command
line still win), and for the variables that the pipelines set unconditionally (SOLID_BC, CONTACT,
FLUID_BC, FD_NO_SLIP, ...) an `override` guarded by `$(origin VAR)`, so that the command line wins
there too. pipelines/rough3.mk includes it when SCENE=FILE.toml is given; for the other pipelines
put it first: `make -f scene.mk -f pipelines/benchmark2d.mk`.

Python 3.11 (tomllib); errors are one line naming the file, section and key, exit 2."""
import argparse
import os
import sys
import tomllib

PIPELINES = ("rough3", "benchmark2d", "benchmark3d")
MODELS = {"solid": ("auto", "elastic", "rigid"), "contact": ("auto", "none"),
          "fluid": ("auto", "stokes", "navier-stokes")}
# The schema: section -> key -> type ("num", "int", "str", "list", "nums", "table", "bool").
SCHEMA = {
    "scene": {"name": "str", "pipeline": "str", "description": "str", "dim": "int"},
    "geometry": {"kind": "str", "box": "nums", "aperture": "num", "intersection_x": "num", "branch_angles": "nums",
                 "fracture": "table"},
    "geometry.fracture": {"size": "nums", "grid": "nums", "roughness_std": "num", "transition_length": "num",
                          "mismatch_length": "num", "fractal_dimension": "num", "anisotropy": "num", "seed": "int"},
    "materials": {"solid": "table", "fluid": "table"},
    "materials.solid": {"young": "num", "poisson": "num"},
    "materials.fluid": {"density": "num", "viscosity": "num"},
    "solid": {"model": "str", "rigid_below": "num", "displace": "table", "traction": "table"},
    "contact": {"model": "str", "pairs": "list", "search_distance": "num"},
    "fluid": {"model": "str", "stokes_below": "num", "channel_width": "num", "no_slip": "list", "free_slip": "list",
              "pressure": "table", "velocity": "table", "linear_solver": "str"},
    "coupling": {"kind": "str", "relative_penalty": "num", "threshold": "num", "solid_stabilization": "str",
                 "solid_reaction_penalty": "num", "indicator": "str", "tolerance": "num", "max_iterations": "int",
                 "penalty": "num", "indicator_threshold": "num"},  # the last two: old keys (OLD_KEYS)
    "load": {"steps": "int", "closure": "num", "time_step": "num", "displace": "table"},
    "resolution": {"h_fracture": "num", "h_far": "num", "h_fluid": "num", "fluid_cells": "nums", "levels": "int",
                   "refine_threshold": "num"},
    "make": None,  # the pipeline's own variables, passed through
}
# Old keys, kept for one release (docs/scene-file.md): (section, old, new); read as the new key.
OLD_KEYS = [("coupling", "penalty", "relative_penalty"), ("coupling", "indicator_threshold", "threshold")]
# Variables the pipelines assign with `=` (not `?=`): the scene's value needs an override.
FORCED = {"SOLID_BC", "CONTACT", "FLUID_BC", "FD_NO_SLIP", "BF_NO_SLIP"}


class SceneError(Exception):
    pass


def fmt(v):
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, float):
        return "%.10g" % v
    return str(v)


def csv(values):
    return ",".join(fmt(v) for v in values)


def check_types(path, table, section):
    spec = SCHEMA[section]
    if spec is None:
        for k, v in table.items():
            if isinstance(v, (dict, list)):
                raise SceneError("%s: [%s] %s: expected a number or a string" % (path, section, k))
        return
    for k, v in table.items():
        if k not in spec:
            raise SceneError("%s: [%s] unknown key '%s' (known: %s)" % (path, section, k, ", ".join(sorted(spec))))
        t = spec[k]
        ok = {"num": isinstance(v, (int, float)) and not isinstance(v, bool),
              "int": isinstance(v, int) and not isinstance(v, bool),
              "str": isinstance(v, str),
              "list": isinstance(v, list) and all(isinstance(x, str) for x in v),
              "nums": isinstance(v, list) and all(isinstance(x, (int, float)) for x in v),
              "table": isinstance(v, dict)}[t]
        if not ok:
            raise SceneError("%s: [%s] %s: expected %s" % (path, section, k, {
                "num": "a number", "int": "an integer", "str": "a string", "list": "a list of strings",
                "nums": "a list of numbers", "table": "a table"}[t]))
        sub = section + "." + k
        if t == "table" and sub in SCHEMA:
            check_types(path, v, sub)


def load(path):
    try:
        with open(path, "rb") as f:
            scene = tomllib.load(f)
    except FileNotFoundError:
        raise SceneError("%s: no such file" % path)
    except tomllib.TOMLDecodeError as e:
        raise SceneError("%s: not valid TOML: %s" % (path, e))
    for sec, table in scene.items():
        if sec not in SCHEMA:
            raise SceneError("%s: unknown section [%s] (known: %s)" % (path, sec, ", ".join(
                s for s in SCHEMA if "." not in s)))
        if not isinstance(table, dict):
            raise SceneError("%s: '%s' must be a section [%s]" % (path, sec, sec))
        check_types(path, table, sec)
    s = scene.get("scene", {})
    if "name" not in s or "pipeline" not in s:
        raise SceneError("%s: [scene] needs name and pipeline" % path)
    if s["pipeline"] not in PIPELINES:
        raise SceneError("%s: [scene] pipeline: expected %s, got '%s'" % (path, " or ".join(PIPELINES), s["pipeline"]))
    dim = s.get("dim", 2 if s["pipeline"] == "benchmark2d" else 3)
    if dim not in (2, 3):
        raise SceneError("%s: [scene] dim: expected 2 or 3" % path)
    for sec, key in (("solid", "model"), ("contact", "model"), ("fluid", "model")):
        m = scene.get(sec, {}).get(key)
        if m is not None and m not in MODELS[sec]:
            raise SceneError("%s: [%s] model: expected %s, got '%s'" % (path, sec, " | ".join(MODELS[sec]), m))
    for sec in ("solid.displace", "solid.traction", "load.displace", "fluid.velocity"):
        a, b = sec.split(".")
        for name, v in scene.get(a, {}).get(b, {}).items():
            free_ok = sec != "solid.traction" and sec != "fluid.velocity"
            if not isinstance(v, list) or len(v) != dim or not all(
                    (isinstance(x, (int, float)) and not isinstance(x, bool)) or (free_ok and x == "free") for x in v):
                raise SceneError("%s: [%s] %s: expected %d numbers%s" % (path, sec, name, dim,
                                                                          " or \"free\"" if free_ok else ""))
    for name, v in scene.get("fluid", {}).get("pressure", {}).items():
        if not isinstance(v, (int, float)) or isinstance(v, bool):
            raise SceneError("%s: [fluid.pressure] %s: expected a number (Pa)" % (path, name))
    for p in scene.get("contact", {}).get("pairs", []):
        if p.count(":") != 1 or not all(p.split(":")):
            raise SceneError("%s: [contact] pairs: expected MORTAR:NONMORTAR, got '%s'" % (path, p))
    for sec, old, new in OLD_KEYS:
        t = scene.get(sec, {})
        if old in t:
            if new in t:
                raise SceneError("%s: [%s] has both %s and its old name %s" % (path, sec, new, old))
            sys.stderr.write("scene_to_make.py: %s: [%s] %s is deprecated, use %s\n" % (path, sec, old, new))
            t[new] = t.pop(old)
    scene["scene"]["dim"] = dim
    return scene


def get(scene, dotted, default=None):
    t = scene
    for k in dotted.split("."):
        if not isinstance(t, dict) or k not in t:
            return default
        t = t[k]
    return t


def solid_bc(scene):
    return " ".join("--displace %s=%s" % (n, csv(v)) for n, v in get(scene, "solid.displace", {}).items()) + \
        "".join(" --traction %s=%s" % (n, csv(v)) for n, v in get(scene, "solid.traction", {}).items())


def contact_opts(scene):
    return " ".join("--contact " + p for p in get(scene, "contact.pairs", []))


def fluid_bc(scene):
    out = ["--pressure %s=%s" % (n, fmt(v)) for n, v in get(scene, "fluid.pressure", {}).items()]
    out += ["--velocity %s=%s" % (n, csv(v)) for n, v in get(scene, "fluid.velocity", {}).items()]
    if get(scene, "fluid.no_slip"):
        out.append("--no-slip " + ",".join(get(scene, "fluid.no_slip")))
    if get(scene, "fluid.free_slip"):
        out.append("--free-slip " + ",".join(get(scene, "fluid.free_slip")))
    return " ".join(out)


def model_opts(scene, solid=True):
    """The model decisions' flags (app/model_decisions.hpp); the width of the Reynolds estimate is the
    scene's channel width or aperture."""
    out = ["--flow " + get(scene, "fluid.model", "auto")]
    if get(scene, "fluid.stokes_below") is not None:
        out.append("--stokes-below " + fmt(get(scene, "fluid.stokes_below")))
    w = get(scene, "fluid.channel_width", get(scene, "geometry.aperture"))
    if w is not None:
        out.append("--channel-width " + fmt(w))
    if solid:
        out.append("--model-solid " + get(scene, "solid.model", "auto"))
        if get(scene, "solid.rigid_below") is not None:
            out.append("--rigid-below " + fmt(get(scene, "solid.rigid_below")))
        out.append("--model-contact " + get(scene, "contact.model", "auto"))
    return " ".join(out)


def variables(scene, pipeline):
    """[(VAR, value)] for `pipeline`."""
    v = []

    def put(var, dotted, conv=fmt):
        x = get(scene, dotted)
        if x is not None:
            v.append((var, conv(x)))

    # the same variable from the same key in every pipeline
    for var, dotted in (("APERTURE", "geometry.aperture"),
                        ("H_FRACTURE", "resolution.h_fracture"),
                        ("H_FAR", "resolution.h_far"),
                        ("LEVELS", "resolution.levels"),
                        ("REFINE_THRESHOLD", "resolution.refine_threshold"),
                        ("DENSITY", "materials.fluid.density"),
                        ("VISCOSITY", "materials.fluid.viscosity"),
                        ("COUPLING", "coupling.kind"),
                        ("PENALTY", "coupling.relative_penalty"),
                        ("SOLID_STABILIZATION", "coupling.solid_stabilization")):
        put(var, dotted)
    if pipeline == "rough3":
        put("SURFACE", "geometry.fracture.size", csv)
        put("GRID", "geometry.fracture.grid", csv)
        put("SIGMA", "geometry.fracture.roughness_std")
        put("TRANSITION", "geometry.fracture.transition_length")
        put("MISMATCH", "geometry.fracture.mismatch_length")
        put("FRACTAL", "geometry.fracture.fractal_dimension")
        put("ANISOTROPY", "geometry.fracture.anisotropy")
        put("SEED", "geometry.fracture.seed")
        put("BOX", "geometry.box", csv)
        put("FLUID_CELLS", "resolution.fluid_cells", csv)
        put("STEPS", "load.steps")
        put("CLOSURE", "load.closure")
        put("YOUNG", "materials.solid.young")
        put("POISSON", "materials.solid.poisson")
        put("THRESHOLD", "coupling.threshold")
        put("TOLERANCE", "coupling.tolerance")
        put("MAX_ITERATIONS", "coupling.max_iterations")
        p = get(scene, "fluid.pressure", {})
        if "left" in p:
            v.append(("DP", fmt(p["left"] - p.get("right", 0))))
        # rough3.mk loads top and bottom in z (step n: -/+ CLOSURE n / STEPS); anything else it cannot run.
        ld = get(scene, "load.displace")
        if ld is not None and ld != {"top": ["free", "free", -1], "bottom": ["free", "free", 1]}:
            raise SceneError("[load.displace]: pipelines/rough3.mk loads top = [\"free\", \"free\", -1] and "
                             "bottom = [\"free\", \"free\", 1] only")
        v.append(("FLOW", model_opts(scene)))
        if get(scene, "solid.displace") is not None:
            v.append(("SOLID_BC", solid_bc(scene)))
        if get(scene, "contact.pairs") is not None:
            v.append(("CONTACT", contact_opts(scene)))
        if get(scene, "fluid.pressure") is not None or get(scene, "fluid.no_slip") is not None:
            bc = fluid_bc(scene)
            if set(p) == {"left", "right"} and p["right"] == 0:  # keep DP a variable: make ... DP=1 applies
                bc = bc.replace("--pressure left=%s " % fmt(p["left"]), "--pressure left=$(DP) ", 1)
            v.append(("FLUID_BC", bc))
    else:  # benchmark2d, benchmark3d (pipelines/benchmark-common.mk)
        box = get(scene, "geometry.box")
        if box is not None:
            names = ("LENGTH", "HEIGHT") if len(box) == 2 else ("LENGTH", "WIDTH", "HEIGHT")
            v += [(n, fmt(x)) for n, x in zip(names, box)]
        put("XI", "geometry.intersection_x")
        ang = get(scene, "geometry.branch_angles")
        if ang is not None:
            v += [("ANGLE_UP", fmt(ang[0])), ("ANGLE_LOW", fmt(ang[1]))]
        put("H_FLUID", "resolution.h_fluid")
        put("COARSE_CELLS", "resolution.fluid_cells", csv)
        put("COUPLING_THRESHOLD", "coupling.threshold")
        put("INDICATOR", "coupling.indicator")
        put("LINEAR_SOLVER", "fluid.linear_solver")
        p = get(scene, "fluid.pressure", {})
        if "left" in p:
            v.append(("P_IN", fmt(p["left"])))
        if "right" in p:
            v.append(("P_OUT", fmt(p["right"])))
        if get(scene, "fluid.no_slip") is not None:
            v.append(("FD_NO_SLIP", ",".join(get(scene, "fluid.no_slip"))))
        # the flow model's flags for solve-fluid, for a pipeline that passes $(FLOW_MODEL) on
        v.append(("FLOW_MODEL", model_opts(scene, solid=False)))
    for k, x in get(scene, "make", {}).items():
        v.append((k, fmt(x)))
    return v


def makefile(scene, path, pipeline):
    lines = ["# Generated by scripts/scene_to_make.py from %s (docs/scene-file.md): do not edit." % path,
             "# Variables on the make command line override every value here.",
             "SCENE_NAME := " + scene["scene"]["name"],
             "SCENE_FILE := " + path]
    for var, val in variables(scene, pipeline):
        if var in FORCED:
            op = "=" if "$(" in val else ":="
            lines += ["ifneq ($(origin %s),command line)" % var, "override %s %s %s" % (var, op, val), "endif"]
        else:
            lines.append("%s := %s" % (var, val))
    return "\n".join(lines) + "\n"


def fsi_step_args(scene, load_value):
    """fsi-step's options for one load step of the scene (the tools take the scene through these)."""
    a = [solid_bc(scene), contact_opts(scene), fluid_bc(scene), model_opts(scene)]
    for n, f in get(scene, "load.displace", {}).items():
        a.append("--displace %s=%s" % (n, csv("free" if x == "free" else x * load_value for x in f)))
    for opt, key in (("--young", "materials.solid.young"), ("--poisson", "materials.solid.poisson"),
                     ("--density", "materials.fluid.density"), ("--viscosity", "materials.fluid.viscosity"),
                     ("--coupling", "coupling.kind"), ("--relative-penalty", "coupling.relative_penalty"),
                     ("--coupling-threshold", "coupling.threshold"),
                     ("--solid-stabilization", "coupling.solid_stabilization"),
                     ("--solid-reaction-penalty", "coupling.solid_reaction_penalty"),
                     ("--tolerance", "coupling.tolerance"), ("--max-iterations", "coupling.max_iterations"),
                     ("--time-step", "load.time_step"), ("--contact-search-distance", "contact.search_distance")):
        x = get(scene, key)
        if x is not None:
            a.append("%s %s" % (opt, fmt(x)))
    a.append("--load " + fmt(load_value))
    return " ".join(x for x in a if x)


def main(argv=None):
    ap = argparse.ArgumentParser(prog="scene_to_make.py", description=__doc__.split("\n")[0])
    ap.add_argument("scene", help="scene file (TOML)")
    ap.add_argument("--pipeline", choices=PIPELINES, help="default: [scene] pipeline")
    ap.add_argument("-o", "--output", help="write the makefile fragment here (default: stdout)")
    ap.add_argument("--fsi-step-args", action="store_true", help="print fsi-step's options for one load step")
    ap.add_argument("--load", type=float, default=0.0, help="with --fsi-step-args: the step's load (default 0)")
    ap.add_argument("--check", action="store_true", help="validate only")
    a = ap.parse_args(argv)
    try:
        scene = load(a.scene)
        pipeline = a.pipeline or scene["scene"]["pipeline"]
        if a.check:
            variables(scene, pipeline)
            print("scene_to_make.py: %s: valid (%s, pipeline %s)" % (a.scene, scene["scene"]["name"], pipeline))
            return 0
        if a.fsi_step_args:
            print(fsi_step_args(scene, a.load))
            return 0
        text = makefile(scene, a.scene, pipeline)
    except SceneError as e:
        msg = str(e)
        if not msg.startswith(a.scene):
            msg = a.scene + ": " + msg
        print("scene_to_make.py: error: " + msg, file=sys.stderr)
        return 2
    if a.output:
        tmp = "%s.tmp%d" % (a.output, os.getpid())
        with open(tmp, "w") as f:
            f.write(text)
        os.replace(tmp, a.output)
    else:
        sys.stdout.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())

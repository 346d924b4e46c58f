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

Python 3.11 (tomllib); errors are one line naming the file, section and key, exit 2. The file is
validated by fsi-step --scene-file F --check (the one schema, lib/app/scene_file.cpp), found by --bin,
$FRACFSI_BIN or build/bin."""
import argparse
import os
import subprocess
import sys
import tomllib

PIPELINES = ("rough3", "benchmark2d", "benchmark3d")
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


def fsi_step_binary(bin_dir):
    """fsi-step of the build: --bin DIR, else $FRACFSI_BIN, else build/bin beside this script's checkout."""
    for d in (bin_dir, os.environ.get("FRACFSI_BIN"),
              os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "build", "bin")):
        if d and os.access(os.path.join(d, "fsi-step"), os.X_OK):
            return os.path.join(d, "fsi-step")
    raise SceneError("cannot validate: no fsi-step found (give --bin BUILD/bin or set FRACFSI_BIN)")


def validate(path, bin_dir):
    """The one validator of scene files is fsi-step's (lib/app/scene_file.cpp): fsi-step --scene-file F --check."""
    r = subprocess.run([fsi_step_binary(bin_dir), "--scene-file", path, "--check"], capture_output=True, text=True)
    if r.returncode != 0:
        lines = [l for l in r.stderr.splitlines() if l.strip()]
        msg = lines[-1] if lines else "fsi-step --check exited %d" % r.returncode
        for prefix in ("fsi-step: error: ", "fsi-step: failed: "):
            if msg.startswith(prefix):
                msg = msg[len(prefix):]
        raise SceneError(msg)


def load(path, bin_dir=None):
    try:
        with open(path, "rb") as f:
            scene = tomllib.load(f)
    except FileNotFoundError:
        raise SceneError("%s: no such file" % path)
    except tomllib.TOMLDecodeError as e:
        raise SceneError("%s: not valid TOML: %s" % (path, e))
    validate(path, bin_dir)
    s = scene["scene"]
    dim = s.get("dim", 2 if s["pipeline"] == "benchmark2d" else 3)
    for sec, old, new in OLD_KEYS:
        t = scene.get(sec, {})
        if old in t:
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
    ap.add_argument("--check", action="store_true", help="validate only (fsi-step --scene-file F --check)")
    ap.add_argument("--bin", help="the build's bin directory with fsi-step (default: $FRACFSI_BIN, else build/bin)")
    a = ap.parse_args(argv)
    try:
        scene = load(a.scene, a.bin)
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

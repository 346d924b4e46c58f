#!/usr/bin/python3
"""Scene files (docs/scene-file.md): scripts/scene_to_make.py on the bundled scenes, the rough3
pipeline's SCENE= include (make -n: the commands carry the scene's values, the command line still
overrides), schema errors, and fsi-step --scene (the same run as the explicit options; options on
the command line win; [load.displace] times --load).

Env: FRACFSI_BIN, FRACFSI_SOURCE, FRACFSI_TMP."""
import os
import sys
import unittest

import h5py

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
import fracfsi_test  # noqa: E402
from fracfsi_test import check, decisions, finish, scratch, sh  # noqa: E402

BIN = os.path.abspath(fracfsi_test.BIN)
SRC = os.path.abspath(fracfsi_test.SRC)
tmp = scratch("scene_file")
PY = "/usr/bin/python3"
S2M = os.path.join(SRC, "scripts", "scene_to_make.py")


def write(name, text):
    with open(tmp(name), "w") as f:
        f.write(text)
    return tmp(name)


def test_scene_to_make():
    print("--- scene_to_make.py")
    for scene in ("rough3-ci", "benchmark2d-ci"):
        r = sh([PY, S2M, os.path.join(SRC, "data", "scenes", scene + ".toml"), "--check"])
        check("valid" in r.stdout, "data/scenes/%s.toml is valid" % scene)
    mk = sh([PY, S2M, os.path.join(SRC, "data", "scenes", "rough3-ci.toml")]).stdout
    for line in ("APERTURE := 0.0006", "STEPS := 2", "FLUID_CELLS := 16,8,8", "DP := 0.1",
                 "FLOW := --flow auto --stokes-below 1 --channel-width 0.0006 --model-solid auto",
                 "ifneq ($(origin CONTACT),command line)", "override FLUID_BC = --pressure left=$(DP) --pressure right=0"):
        check(line in mk, "rough3 fragment: " + line)
    mk = sh([PY, S2M, os.path.join(SRC, "data", "scenes", "benchmark2d-ci.toml")]).stdout
    for line in ("LENGTH := 0.01", "APERTURE := 0.0003", "P_IN := 1", "COARSE_CELLS := 50,25", "X_MAIN := 0.005",
                 "override FD_NO_SLIP := top,bottom"):
        check(line in mk, "benchmark2d fragment: " + line)
    args = sh([PY, S2M, os.path.join(SRC, "data", "scenes", "rough3-ci.toml"), "--fsi-step-args", "--load", "2e-4"]).stdout
    check("--displace top=free,free,-0.0002 --displace bottom=free,free,0.0002" in args and "--load 0.0002" in args,
          "--fsi-step-args --load 2e-4: the loaded sides displaced by 2e-4")
    # Schema errors: one line naming the file, section and key; exit 2.
    bad = {
        "unknown_key.toml": ('[scene]\nname = "x"\npipeline = "rough3"\n[fluid]\nmodle = "auto"\n', "[fluid] unknown key 'modle'"),
        "unknown_section.toml": ('[scene]\nname = "x"\npipeline = "rough3"\n[fluids]\n', "unknown section [fluids]"),
        "bad_pipeline.toml": ('[scene]\nname = "x"\npipeline = "rough4"\n', "pipeline: expected"),
        "bad_model.toml": ('[scene]\nname = "x"\npipeline = "rough3"\n[solid]\nmodel = "soft"\n', "[solid] model: expected"),
        "bad_type.toml": ('[scene]\nname = "x"\npipeline = "rough3"\n[load]\nsteps = "two"\n', "[load] steps: expected an integer"),
        "bad_vector.toml": ('[scene]\nname = "x"\npipeline = "rough3"\n[solid.displace]\nleft = [0, 0]\n',
                            "[solid.displace] left: expected 3 numbers"),
        "bad_load.toml": ('[scene]\nname = "x"\npipeline = "rough3"\n[load.displace]\nleft = ["free", "free", -1]\n',
                          "pipelines/rough3.mk loads top"),
        "bad_toml.toml": ('[scene\nname = "x"\n', "not valid TOML"),
    }
    for name, (text, msg) in bad.items():
        r = sh([PY, S2M, write(name, text)], expect=2)
        check(msg in r.stderr and r.stderr.count("\n") == 1 and name in r.stderr, "%s: exit 2, '%s'" % (name, msg))


def test_rough3_include():
    print("--- pipelines/rough3.mk SCENE=")
    base = ["make", "-n", "-f", "pipelines/rough3.mk", "SCENE=data/scenes/rough3-ci.toml", "BIN=/bin", "OUT=" + tmp("r3")]
    r = sh(base, cwd=SRC)
    fsi = [l for l in r.stdout.splitlines() if "/bin/fsi-step" in l]
    check(len(fsi) == 3, "the scene's 2 load steps: 3 fsi-step runs (%d)" % len(fsi))
    check(all("--flow auto --stokes-below 1 --channel-width 0.0006 --model-solid auto" in l and
              "--contact wedge_upper_fracture:top_body_fracture_branch" in l and "--pressure left=0.1" in l for l in fsi),
          "fsi-step takes the scene's models, contact pairs and pressures")
    check("--grid 25,13" in r.stdout and "--cells 16,8,8" in r.stdout, "synth-fracture and box-mesh take the scene's sizes")
    r = sh(base + ["STEPS=3", "DP=5", "CONTACT=", "FLOW=--flow navier-stokes"], cwd=SRC)
    fsi = [l for l in r.stdout.splitlines() if "/bin/fsi-step" in l]
    check(len(fsi) == 4 and all("--pressure left=5 " in l and "--contact" not in l and "--flow navier-stokes" in l
                                 for l in fsi), "make STEPS=3 DP=5 CONTACT= FLOW=...: the command line overrides")
    r = sh(["make", "-n", "-f", "pipelines/rough3.mk", "SCENE=" + tmp("unknown_key.toml"), "BIN=/bin", "OUT=" + tmp("r3")],
           cwd=SRC, expect=2)
    check("not a valid rough3 scene file" in r.stderr, "a bad scene stops make with the script's message")


def test_fsi_step_scene():
    print("--- fsi-step --scene")
    h = sh([os.path.join(BIN, "fsi-step"), "--help"]).stdout
    if "not in this build" in h:  # CMake did not find toml11: the build has no --scene
        raise unittest.SkipTest("fsi-step --scene: built without libtoml11-dev")
    sh([os.path.join(BIN, "box-mesh"), "--quiet", "--size", "0.01,0.005", "--cells", "40,20", "-o", tmp("fluid.h5")])
    sh([os.path.join(BIN, "box-mesh"), "--quiet", "--size", "0.004,0.0005", "--origin", "0.003,0.00225", "--cells", "24,4",
        "--simplex", "-o", tmp("plate.h5")])
    scene = write("plate.toml", """[scene]
name = "plate"
pipeline = "benchmark2d"
dim = 2
[materials.solid]
young = 1e10
poisson = 0.3
[solid.displace]
left = [0, 0]
[fluid]
free_slip = ["top", "bottom"]
[fluid.pressure]
left = 1e-4
right = 0
[coupling]
kind = "penalty"
penalty = 1e-10
""")
    loaded = write("plate_load.toml", open(scene).read() + "[load.displace]\nright = [1, \"free\"]\n")
    sh([PY, S2M, scene, "--check"])
    fsi = [os.path.join(BIN, "fsi-step"), tmp("plate.h5"), "--fluid-mesh", tmp("fluid.h5"), "--quiet"]
    explicit = ["--displace", "left=0,0", "--young", "1e10", "--poisson", "0.3", "--free-slip", "top,bottom",
                "--pressure", "left=1e-4", "--pressure", "right=0", "--coupling", "penalty", "--penalty", "1e-10"]
    sh(fsi + explicit + ["-o", tmp("explicit.h5")])
    sh(fsi + ["--scene", scene, "-o", tmp("scene.h5")])
    with h5py.File(tmp("explicit.h5"), "r") as a, h5py.File(tmp("scene.h5"), "r") as b:
        qa, qb = a["fluid/results/flow_rate/right"][0], b["fluid/results/flow_rate/right"][0]
        cmd, inputs = b.attrs["command"], list(b.attrs["inputs"])
    inputs = [x.decode() if isinstance(x, bytes) else x for x in inputs]
    check(qa == qb, "--scene gives the run of the explicit options (Q %.10g, %.10g)" % (qa, qb))
    check(decisions(tmp("scene.h5")) == decisions(tmp("explicit.h5")), "and the same model decisions (rigid, Stokes)")
    check("--displace=left=0,0" in cmd and scene in inputs, "the expanded command and the scene file in the provenance")
    # The command line wins: a scalar (--flow, --penalty) and a repeatable one on the same boundary.
    sh(fsi + ["--scene", scene, "--flow", "navier-stokes", "--pressure", "left=2e-4", "-o", tmp("over.h5")])
    d = decisions(tmp("over.h5"))
    check(d["flow"].startswith("Navier-Stokes (forced by --flow navier-stokes") and "dp = 0.0002 Pa" in d["flow"],
          "--flow and --pressure on the command line override the scene's")
    sh(fsi + ["--scene", scene, "--stokes", "-o", tmp("stokes.h5")])
    check(decisions(tmp("stokes.h5"))["flow"].startswith("Stokes (forced by --stokes"), "--stokes replaces the scene's --flow")
    # [load.displace] x --load: the plate's right end moved by the load: elastic (auto), u_x = load there.
    sh([PY, S2M, loaded, "--check"])
    sh(fsi + ["--scene", loaded, "--load", "1e-6", "--flow", "stokes", "-o", tmp("load.h5")])
    with h5py.File(tmp("load.h5"), "r") as f:
        u = f["fields/displacement"][:]
        x = f["mesh/points"][:, 0]
    d = decisions(tmp("load.h5"))
    check(d["solid"].startswith("elastic (auto: not held at zero") and abs(u[x > 0.007 - 1e-9, 0].mean() - 1e-6) < 1e-12,
          "[load.displace] right = [1, free] with --load 1e-6: the right end moves by 1e-6, elastic (auto)")
    # Bad scene files: exit 2, one line naming the file.
    r = sh(fsi + ["--scene", tmp("nope.toml"), "-o", tmp("x.h5")], expect=2)
    check("nope.toml" in r.stderr and r.stderr.count("\n") == 1, "missing scene file: exit 2 naming it")
    # its own copy: unittest runs this before test_scene_to_make, which writes the other bad files
    bad_toml = write("bad_toml_fsi.toml", '[scene\nname = "x"\n')
    r = sh(fsi + ["--scene", bad_toml, "-o", tmp("x.h5")], expect=2)
    check("bad_toml_fsi.toml: not valid TOML" in r.stderr and r.stderr.count("\n") == 1, "bad TOML: exit 2, one line")
    bad = write("bad_value.toml", '[scene]\nname = "x"\npipeline = "rough3"\n[fluid.pressure]\nleft = "high"\n')
    r = sh(fsi + ["--scene", bad, "-o", tmp("x.h5")], expect=2)
    check("[fluid.pressure] left" in r.stderr and "expected a number" in r.stderr, "a string pressure: exit 2 naming the key")


class SceneFile(unittest.TestCase):
    def test_scene_file(self):
        test_scene_to_make()
        test_rough3_include()
        finish()

    def test_fsi_step_scene(self):  # reported as skipped without toml11
        test_fsi_step_scene()
        finish()


if __name__ == "__main__":
    fracfsi_test.main()  # exit 77 (skipped) when every test was skipped

#!/usr/bin/python3
"""Bad outputs, fsi-step states and scene files through the tools (issue 16, points 2, 6, 7, 9).

Rows of the table-driven suite (tests/cli/bad_input_table.py): every case exits 2 with one line
naming the option, file or dataset, and leaves nothing behind (an existing result unchanged).

* Outputs: all of a tool's outputs are checked before any work (lib/io/output_file.hpp OutputSet):
  solve-fluid's -o and --solid-output, surf2solid's -o and --fluid-mesh, fsi-step's output and its
  .unconverged.h5, the single output of every other tool; no name that overwrites a sidecar.
* fsi-step states crafted with h5py from a real state file (lib/fsi/fsi_state.hpp): missing
  datasets, a negative step, a 3-column displacement in 2D, an unconverged state.
* Scene files (one validator, lib/app/scene_file.cpp): unknown keys with a suggestion, a missing
  [scene], out-of-range values; fsi-step --scene-file F --check and scripts/scene_to_make.py --check.

Env: FRACFSI_BIN, FRACFSI_SOURCE, FRACFSI_TMP."""

import filecmp
import os
import shutil
import subprocess
import sys
import unittest

import h5py
import numpy as np

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import cli_common as cc  # noqa: E402
from bad_input_table import Case, make_suite  # noqa: E402

# The smallest coupled step of tests/fsi/test_fsi_step.py (a plate in a channel, Stokes): ~0.2 s.
STEP = ["--displace", "left=0,0", "--young", "1e6", "--poisson", "0.3", "--pressure", "left=1", "--pressure",
        "right=0", "--free-slip", "top,bottom", "--stokes", "--coupling", "penalty", "--relative-penalty", "1e-10",
        "--quiet"]


def _run_ok(tool, *args, cwd, code=0):
    r = cc.run(tool, *args, cwd=cwd)
    if r.rc != code:
        raise RuntimeError(r.describe())
    return r


def _box(d):
    _run_ok("box-mesh", "--quiet", "--size", "0.01,0.005", "--cells", "20,10", "-o", "fluid.h5", cwd=d)
    return os.path.join(d, "fluid.h5")


def _plate(d):
    _run_ok("box-mesh", "--quiet", "--size", "0.004,0.0005", "--origin", "0.003,0.00225", "--cells", "12,2",
            "--simplex", "-o", "plate.h5", cwd=d)
    return os.path.join(d, "plate.h5")


def _state(d):
    _run_ok("fsi-step", "plate.h5", "--fluid-mesh", "fluid.h5", "-o", "s1.h5", *STEP, cwd=d)
    return os.path.join(d, "s1.h5")


def _unconverged(d):
    _run_ok("fsi-step", "plate.h5", "--fluid-mesh", "fluid.h5", "-o", "u.h5", "--max-iterations", "1", *STEP,
            cwd=d, code=1)
    return os.path.join(d, "u.unconverged.h5")


FIXTURES = {"fluid": _box, "plate": _plate, "state": _state, "unconverged": _unconverged}  # in this order


def existing(name="existing.h5"):
    """before(): an earlier result that a failed run must leave unchanged (checked by after())."""
    def before(work, fx):
        shutil.copy(fx["fluid"], os.path.join(work, name))
        shutil.copy(fx["fluid"], os.path.join(work, name + ".orig"))
    return before


def unchanged(name="existing.h5"):
    def after(test, work, r):
        test.assertTrue(filecmp.cmp(os.path.join(work, name), os.path.join(work, name + ".orig"), shallow=False),
                        "%s was changed by a failed run\n%s" % (name, r.describe()))
    return after


def mkdirs(*names, sibling=None):
    def before(work, fx):
        for n in names:
            os.makedirs(os.path.join(work, n))
        if sibling:
            shutil.copy(fx["fluid"], os.path.join(work, sibling))
    return before


def crafted(edit, name="bad.h5", source="state"):
    """before(): a copy of a real state file (fixture `source`) as {work}/NAME, edited with h5py."""
    def before(work, fx):
        path = os.path.join(work, name)
        shutil.copy(fx[source], path)
        with h5py.File(path, "r+") as f:
            edit(f)
    return before


def _set_step(f):
    f["state"].attrs["step"] = -7


def _three_columns(f):
    u = f["fields/displacement"][:]
    attrs = dict(f["fields/displacement"].attrs)
    del f["fields/displacement"]
    d = f.create_dataset("fields/displacement", data=np.hstack([u, np.zeros((u.shape[0], 1))]))
    for k, v in attrs.items():
        d.attrs[k] = v


def _not_converged(f):
    f["state"].attrs["converged"] = 0


def scene(text, name="scene.toml"):
    def before(work, fx):
        with open(os.path.join(work, name), "w") as f:
            f.write(text)
    return before


SCENE_HEAD = '[scene]\nname = "x"\npipeline = "benchmark2d"\n'

CASES = [
    # -- outputs: all declared and checked before any work ---------------------------------------
    Case("solve-fluid solid-output in a missing directory", "solve-fluid",
         ["{fx:fluid}", "-o", "existing.h5", "--solid", "{fx:plate}", "--solid-output", "missingdir/s.h5", "--quiet"],
         words=("--solid-output", "missingdir"), before=existing(), after=unchanged()),
    Case("solve-fluid solid-output without solid", "solve-fluid",
         ["{fx:fluid}", "-o", "existing.h5", "--solid-output", "s.h5", "--quiet"],
         words=("--solid-output", "--solid"), absent=("s.h5",), before=existing(), after=unchanged()),
    Case("solve-fluid solid-output equal to output", "solve-fluid",
         ["{fx:fluid}", "-o", "a.h5", "--solid", "{fx:plate}", "--solid-output", "a.h5", "--quiet"],
         words=("--solid-output", "--output", "a.h5"), absent=("a.h5",)),
    Case("solve-fluid solid-output equal to output through another path", "solve-fluid",
         ["{fx:fluid}", "-o", "a.h5", "--solid", "{fx:plate}", "--solid-output", "./sub/../a.h5", "--quiet"],
         words=("--solid-output", "same file"), before=mkdirs("sub")),
    Case("solve-fluid output is a directory", "solve-fluid", ["{fx:fluid}", "-o", "D", "--quiet"],
         words=("--output", "directory"), before=mkdirs("D")),
    Case("surf2solid output is a directory", "surf2solid",
         ["--scene", "benchmark2d", "-o", "D", "--fluid-mesh", "f.h5", "--quiet"],
         words=("--output", "D", "directory"), absent=("f.h5", "f.xdmf"), before=mkdirs("D")),
    Case("surf2solid fluid-mesh in a missing directory", "surf2solid",
         ["--scene", "benchmark2d", "-o", "s.h5", "--fluid-mesh", "nodir/f.h5", "--quiet"],
         words=("--fluid-mesh", "nodir"), absent=("s.h5",)),
    Case("surf2solid fluid-mesh is a directory", "surf2solid",
         ["--scene", "benchmark2d", "-o", "s.h5", "--fluid-mesh", "D", "--quiet"],
         words=("--fluid-mesh", "directory"), absent=("s.h5",), before=mkdirs("D")),
    Case("box-mesh output overwrites a sibling's boundaries sidecar", "box-mesh",
         ["--size", "1,1", "--cells", "2,2", "-o", "out/x_boundaries.h5"],
         words=("--output", "out/x_boundaries.h5", "out/x.h5", "sidecar"), absent=("out/x_boundaries.*",),
         before=mkdirs("out", sibling="out/x.h5")),
    Case("box-mesh output overwrites a sibling's fluid sidecar", "box-mesh",
         ["--size", "1,1", "--cells", "2,2", "-o", "x_fluid.h5"],
         words=("--output", "x_fluid.h5", "x.h5", "sidecar"), before=mkdirs(sibling="x.h5")),
    Case("box-mesh output in a missing directory", "box-mesh", ["--size", "1,1", "--cells", "2,2", "-o", "no/x.h5"],
         words=("--output", "no/x.h5", "does not exist")),
    Case("mesh-convert output is a directory", "mesh-convert", ["{fx:fluid}", "-o", "D"],
         words=("--output", "directory"), before=mkdirs("D")),
    Case("synth-fracture output in a missing directory", "synth-fracture",
         ["--size", "1,1", "--grid", "5,5", "-o", "no/f.h5"], words=("--output", "does not exist")),
    Case("solve-contact output in a missing directory", "solve-contact",
         ["{fx:plate}", "-o", "no/c.h5", "--displace", "left=0,0"], words=("--output", "does not exist")),
    Case("assemble-transfer output is a directory", "assemble-transfer", ["{fx:plate}", "{fx:fluid}", "-o", "D"],
         words=("--output", "directory"), before=mkdirs("D")),
    Case("refine-by-indicator output in a missing directory", "refine-by-indicator",
         ["{fx:fluid}", "{fx:plate}", "-o", "no/r.h5"], words=("--output", "does not exist")),
    Case("fsi-step output in a missing directory", "fsi-step", ["{fx:state}", "-o", "no/s2.h5", *STEP],
         words=("--output", "no/s2.h5", "does not exist")),
    Case("fsi-step output is the sidecar of its unconverged name", "fsi-step",
         ["{fx:state}", "-o", "s2.xdmf", *STEP], words=("--output", "s2.xdmf")),
    Case("xdmf-series output in a missing directory", "xdmf-series", ["{fx:state}", "-o", "no/series.xdmf"],
         words=("--output", "no/series.xdmf", "does not exist")),
    Case("xdmf-series output is a directory", "xdmf-series", ["{fx:state}", "-o", "D.xdmf"],
         words=("--output", "D.xdmf", "directory"), before=mkdirs("D.xdmf")),
    # -- fsi-step states (lib/fsi/fsi_state.hpp) --------------------------------------------------
    Case("fsi-step state without fluid velocity", "fsi-step", ["bad.h5", "-o", "s2.h5", *STEP],
         words=("bad.h5", "/fluid/fields/velocity"), before=crafted(lambda f: f.__delitem__("fluid/fields/velocity")),
         absent=("s2*",)),
    Case("fsi-step state without displacement", "fsi-step", ["bad.h5", "-o", "s2.h5", *STEP],
         words=("bad.h5", "displacement"), before=crafted(lambda f: f.__delitem__("fields/displacement")),
         absent=("s2*",)),
    Case("fsi-step state without state group", "fsi-step", ["bad.h5", "-o", "s2.h5", *STEP],
         words=("bad.h5", "/state"), before=crafted(lambda f: f.__delitem__("state")), absent=("s2*",)),
    Case("fsi-step state with a negative step", "fsi-step", ["bad.h5", "-o", "s2.h5", *STEP],
         words=("bad.h5", "/state", "step", "-7"), before=crafted(_set_step), absent=("s2*",)),
    Case("fsi-step state with a 3-column displacement in 2D", "fsi-step", ["bad.h5", "-o", "s2.h5", *STEP],
         words=("bad.h5", "displacement", "3"), before=crafted(_three_columns), absent=("s2*",)),
    Case("fsi-step unconverged state file", "fsi-step", ["u.unconverged.h5", "-o", "s2.h5", *STEP],
         words=("u.unconverged.h5", "--accept-unconverged"),
         before=crafted(lambda f: None, name="u.unconverged.h5", source="unconverged"), absent=("s2*",)),
    Case("fsi-step state marked not converged", "fsi-step", ["bad.h5", "-o", "s2.h5", *STEP],
         words=("bad.h5", "converged", "--accept-unconverged"), before=crafted(_not_converged), absent=("s2*",)),
    # -- option values naming the mesh file --------------------------------------------------------
    Case("fsi-step traction on an unknown boundary", "fsi-step",
         ["{fx:state}", "-o", "s2.h5", *STEP, "--traction", "nosuch=1,0"],
         words=("s1.h5", "--traction", "nosuch", "known:")),
    Case("solve-contact traction on an unknown boundary", "solve-contact",
         ["{fx:plate}", "-o", "c.h5", "--displace", "left=0,0", "--traction", "nosuch=1,0"],
         words=("plate.h5", "--traction", "nosuch")),
    # -- scene files (lib/app/scene_file.cpp) -----------------------------------------------------
    Case("scene file with a typo key", "fsi-step", ["--scene-file", "scene.toml", "--check"],
         words=("scene.toml", "[materials.fluid]", "densty", "did you mean 'density'?", "line 5"),
         before=scene(SCENE_HEAD + "[materials.fluid]\ndensty = 5\n")),
    Case("scene file with a typo section", "fsi-step", ["--scene-file", "scene.toml", "--check"],
         words=("scene.toml", "[matrials]", "did you mean 'materials'?"),
         before=scene(SCENE_HEAD + "[matrials]\nx = 1\n")),
    Case("scene file without a scene section", "fsi-step", ["--scene-file", "scene.toml", "--check"],
         words=("scene.toml", "[scene]"), before=scene("[materials.fluid]\ndensity = 5\n")),
    Case("scene file with young beyond a double", "fsi-step", ["--scene-file", "scene.toml", "--check"],
         words=("scene.toml", "young", "line 5"), before=scene(SCENE_HEAD + "[materials.solid]\nyoung = 1e400\n")),
    Case("scene file with a negative density", "fsi-step", ["--scene-file", "scene.toml", "--check"],
         words=("scene.toml", "density", "-5"), before=scene(SCENE_HEAD + "[materials.fluid]\ndensity = -5\n")),
    Case("scene file with a zero viscosity", "fsi-step", ["--scene-file", "scene.toml", "--check"],
         words=("scene.toml", "viscosity"), before=scene(SCENE_HEAD + "[materials.fluid]\nviscosity = 0\n")),
    Case("scene file with poisson 0.5", "fsi-step", ["--scene-file", "scene.toml", "--check"],
         words=("scene.toml", "poisson", "(-1, 0.5)"), before=scene(SCENE_HEAD + "[materials.solid]\npoisson = 0.5\n")),
    Case("scene file with poisson -1", "fsi-step", ["--scene-file", "scene.toml", "--check"],
         words=("scene.toml", "poisson"), before=scene(SCENE_HEAD + "[materials.solid]\npoisson = -1\n")),
    Case("scene file typo key in a step run", "fsi-step", ["{fx:state}", "-o", "s2.h5", "--scene-file", "scene.toml"],
         words=("scene.toml", "densty", "density"), before=scene(SCENE_HEAD + "[materials.fluid]\ndensty = 5\n"),
         absent=("s2*",)),
    Case("check without a scene file", "fsi-step", ["{fx:state}", "-o", "s2.h5", "--check", *STEP],
         words=("--check", "--scene-file"), absent=("s2*",)),
]

BadOutputs = make_suite("BadOutputs", FIXTURES, CASES)


class GoodRuns(cc.ToolTestCase):
    """The counterparts that must pass: --accept-unconverged, a valid scene file, scene_to_make.py --check."""

    PREFIX = "bad_input_outputs_good"

    @classmethod
    def setUpClass(cls):
        super().setUpClass()
        d = cls.work
        for make in FIXTURES.values():
            make(d)

    def test_accept_unconverged(self):
        r = cc.run("fsi-step", "u.unconverged.h5", "-o", "s2.h5", "--accept-unconverged", *STEP, cwd=self.work)
        self.assert_exit(r, 0)
        with h5py.File(os.path.join(self.work, "s2.h5"), "r") as f:
            self.assertEqual(int(f["state"].attrs["step"]), 1, "the unconverged step is taken again: step 1")

    def test_valid_scene_check(self):
        for name in ("rough3-ci", "benchmark2d-ci"):
            path = os.path.join(cc.SOURCE, "data", "scenes", name + ".toml")
            r = cc.run("fsi-step", "--scene-file", path, "--check", cwd=self.work)
            self.assert_exit(r, 0)
            self.assertLessEqual(len(r.out.splitlines()), 1, r.describe())
            self.assertEqual(r.err, "", r.describe())

    def test_scene_to_make_uses_the_same_validator(self):
        path = os.path.join(self.work, "typo.toml")
        with open(path, "w") as f:
            f.write(SCENE_HEAD + "[materials.fluid]\ndensty = 5\n")
        s2m = os.path.join(cc.SOURCE, "scripts", "scene_to_make.py")
        for env_or_arg in (["--bin", cc.BIN], []):
            r = subprocess.run(["/usr/bin/python3", s2m, path, "--check"] + env_or_arg, capture_output=True, text=True,
                               env=dict(os.environ, FRACFSI_BIN=cc.BIN))
            self.assertEqual(r.returncode, 2, r.stderr)
            self.assertEqual(len(r.stderr.splitlines()), 1, r.stderr)
            self.assertIn("did you mean 'density'?", r.stderr, "the message of fsi-step's validator")
        r = subprocess.run(["/usr/bin/python3", s2m, path, "--check", "--bin", "/nonexistent"], capture_output=True,
                           text=True, env={k: v for k, v in os.environ.items() if k != "FRACFSI_BIN"}, cwd="/")
        # no fsi-step at --bin: falls back to build/bin beside the script, or says where to look
        self.assertEqual(r.returncode, 2, r.stderr)


if __name__ == "__main__":
    unittest.main(verbosity=2)

#!/usr/bin/python3
"""Bad input to solve-reynolds (tests/cli/bad_input_table.py): exit 2 with one line naming the file,
dataset or option, nothing left behind; a fracture closed everywhere is exit 1 naming the contact.

Env: FRACFSI_BIN, FRACFSI_SOURCE, FRACFSI_TMP."""

import os
import shutil
import sys
import unittest

import h5py

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "cli"))
import cli_common as cc  # noqa: E402
from bad_input_table import Case, make_suite  # noqa: E402

BC = ["--pressure", "xmin=1", "--pressure", "xmax=0"]
OUT = ["-o", "{work}/out.h5"]


def _grid(d):
    path = os.path.join(d, "grid.h5")
    r = cc.run("synth-fracture", "--grid", "17,17", "--size", "0.02,0.02", "-o", path, "--quiet")
    return path if r.rc == 0 else None


def _edited(name, edit):
    def make(d):
        src = _grid(d) if not os.path.exists(os.path.join(d, "grid.h5")) else os.path.join(d, "grid.h5")
        path = os.path.join(d, name)
        shutil.copy(src, path)
        with h5py.File(path, "r+") as f:
            edit(f)
        return path
    return make


def _box(d, *args):
    path = os.path.join(d, "box%d.h5" % len(args))
    r = cc.run("box-mesh", *args, "-o", path, "--quiet")
    return path if r.rc == 0 else None


def _negative(f):
    f["fields/aperture"][3] = -1e-4


def _closed(f):
    f["fields/aperture"][...] = 0


def _no_aperture(f):
    del f["fields/aperture"]


def _with_aperture(path):
    """A volume mesh carrying an aperture field (not a surface)."""
    with h5py.File(path, "r+") as f:
        ds = f.create_dataset("fields/aperture", data=[1e-4] * f["mesh/points"].shape[0])
        ds.attrs["location"] = "point"
        ds.attrs["units"] = "m"
    return path


def _state(d):
    """A 3D contact state without /results/contact_force: a box-mesh with the fields gap, displacement."""
    path = _box(d, "--size", "1,1,1", "--cells", "2,2,2", "--simplex")
    with h5py.File(path, "r+") as f:
        n = f["mesh/points"].shape[0]
        for name, cols in (("gap", 0), ("displacement", 3)):
            ds = f.create_dataset("fields/" + name, data=[[0.0] * cols] * n if cols else [1e-4] * n)
            ds.attrs["location"] = "point"
            ds.attrs["units"] = "m"
    return path


FIXTURES = {
    "grid": _grid,
    "negative": _edited("negative.h5", _negative),
    "closed": _edited("closed.h5", _closed),
    "noaperture": _edited("noaperture.h5", _no_aperture),
    "box3d": lambda d: _with_aperture(_box(d, "--size", "1,1,1", "--cells", "2,2,2")),
    "state": _state,
}

ABSENT = ("out.h5", "out.xdmf", "out_boundaries.xdmf")
CASES = [
    Case("missing input", "solve-reynolds", ["{work}/nope.h5", *OUT, *BC], words=("nope.h5",), absent=ABSENT),
    Case("no aperture field", "solve-reynolds", ["{fx:noaperture}", *OUT, *BC], words=("noaperture.h5", "aperture"),
         absent=ABSENT),
    Case("negative aperture", "solve-reynolds", ["{fx:negative}", *OUT, *BC], words=("negative.h5", "aperture"),
         absent=ABSENT),
    Case("volume mesh", "solve-reynolds", ["{fx:box3d}", *OUT, *BC], words=("box4.h5", "hexahedron"), absent=ABSENT),
    Case("unknown boundary", "solve-reynolds", ["{fx:grid}", *OUT, "--pressure", "inlet=1"],
         words=("grid.h5", "inlet"), absent=ABSENT),
    Case("unknown no-flow boundary", "solve-reynolds", ["{fx:grid}", *OUT, *BC, "--no-slip", "sides"],
         words=("sides",), absent=ABSENT),
    Case("no pressure", "solve-reynolds", ["{fx:grid}", *OUT], words=("--pressure",), absent=ABSENT),
    Case("malformed pressure", "solve-reynolds", ["{fx:grid}", *OUT, "--pressure", "xmin"], words=("--pressure",),
         absent=ABSENT),
    Case("pressure and no flow", "solve-reynolds", ["{fx:grid}", *OUT, *BC, "--no-slip", "xmin"],
         words=("--no-slip", "xmin"), absent=ABSENT),
    Case("negative closed aperture", "solve-reynolds", ["{fx:grid}", *OUT, *BC, "--closed-aperture", "-1"],
         words=("--closed-aperture",), absent=ABSENT),
    Case("unknown linear solver", "solve-reynolds", ["{fx:grid}", *OUT, *BC, "--linear-solver", "magic"],
         words=("--linear-solver", "magic"), absent=ABSENT),
    Case("viscosity not positive", "solve-reynolds", ["{fx:grid}", *OUT, *BC, "--viscosity", "0"],
         words=("--viscosity",), absent=ABSENT),
    Case("contact state without pairs", "solve-reynolds", ["{fx:state}", *OUT, *BC], words=("box5.h5", "--contact"),
         absent=ABSENT),
    Case("contact pair unknown", "solve-reynolds", ["{fx:state}", *OUT, *BC, "--contact", "a:nowhere"],
         words=("box5.h5", "nowhere"), absent=ABSENT),
    Case("contact pair malformed", "solve-reynolds", ["{fx:state}", *OUT, *BC, "--contact", "top"],
         words=("box5.h5", "MORTAR:NONMORTAR"), absent=ABSENT),
    Case("closed everywhere", "solve-reynolds", ["{fx:closed}", *OUT, *BC], exit=1, words=("contact",),
         absent=ABSENT),
]

BadReynoldsInput = make_suite("BadReynoldsInput", FIXTURES, CASES)

if __name__ == "__main__":
    unittest.main(verbosity=2)

#!/usr/bin/python3
"""The two auxiliary inputs of the DFG 2D-2 run (docs/fluid.md "DFG", bench/fluid/dfg2d2.sh):

  frame BOX.h5 OUT.h5 --window X0,X1,Y0,Y1
      the cells of the box mesh BOX whose centres lie outside the window: refine-by-indicator
      refines where this "solid" does not cover, i.e. the window (cylinder and near wake);
  rotation CYLINDER.h5 --omega W [--centre X,Y]
      adds the point field `rotation` = W e_z x (x - centre) to the solid mesh CYLINDER.h5
      (solve-fluid --solid-velocity rotation): a spinning cylinder that breaks the symmetry, so
      that the vortex street starts within a second of flow instead of several;
  drop-history STATE.h5 OUT.h5
      a copy of the solve-fluid output STATE without the field velocity_old: a restart from it
      with another --time-step takes a BDF1 first step instead of a history of the old step."""
import argparse
import sys

import h5py
import numpy as np


def frame(box, out, window):
    x0, x1, y0, y1 = window
    with h5py.File(box, "r") as src:
        x = src["mesh/points"][:]
        conn = src["mesh/cells/quadrilateral/connectivity"][:]
        region_dtype = src["mesh/cells/quadrilateral/region"].dtype
        dim = src["mesh"].attrs["dim"]
    c = x[conn].mean(axis=1)
    inside = (c[:, 0] > x0) & (c[:, 0] < x1) & (c[:, 1] > y0) & (c[:, 1] < y1)
    keep = conn[~inside]
    used = np.unique(keep)
    renumber = np.full(len(x), -1, dtype=conn.dtype)
    renumber[used] = np.arange(len(used), dtype=conn.dtype)
    with h5py.File(out, "w") as f:
        f.create_group("mesh").attrs["dim"] = dim
        f["mesh/points"] = x[used]
        f["mesh/cells/quadrilateral/connectivity"] = renumber[keep]
        f["mesh/cells/quadrilateral"].attrs["offset"] = 0
        f["mesh/cells/quadrilateral/region"] = np.zeros(len(keep), region_dtype)
        f["mesh/regions/frame"] = np.arange(len(keep), dtype=np.int64)
        f["mesh/regions"].attrs["names"] = np.array(["frame"], dtype=h5py.string_dtype())
    return int(inside.sum())


def rotation(cylinder, omega, centre):
    with h5py.File(cylinder, "r+") as f:
        x = f["mesh/points"][:]
        v = np.stack([-omega * (x[:, 1] - centre[1]), omega * (x[:, 0] - centre[0])], axis=1)
        if "fields/rotation" in f:
            del f["fields/rotation"]
        d = f.create_dataset("fields/rotation", data=v)
        d.attrs["components"] = 2
        d.attrs["location"] = "point"
        d.attrs["units"] = "m/s"


def drop_history(state, out):
    import shutil
    shutil.copyfile(state, out)
    with h5py.File(out, "r+") as f:
        if "fields/velocity_old" in f:
            del f["fields/velocity_old"]


def numbers(s, n):
    v = [float(t) for t in s.split(",")]
    if len(v) != n:
        raise argparse.ArgumentTypeError(f"expected {n} numbers, got '{s}'")
    return v


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="what", required=True)
    a = sub.add_parser("frame")
    a.add_argument("box")
    a.add_argument("out")
    a.add_argument("--window", type=lambda s: numbers(s, 4), required=True)
    b = sub.add_parser("rotation")
    b.add_argument("cylinder")
    b.add_argument("--omega", type=float, required=True)
    b.add_argument("--centre", type=lambda s: numbers(s, 2), default=[0.2, 0.2])
    c = sub.add_parser("drop-history")
    c.add_argument("state")
    c.add_argument("out")
    o = ap.parse_args(argv)
    if o.what == "frame":
        n = frame(o.box, o.out, o.window)
        print(f"frame: {n} cells of {o.box} inside the window left out -> {o.out}")
    elif o.what == "drop-history":
        drop_history(o.state, o.out)
        print(f"drop-history: {o.out} = {o.state} without velocity_old")
    else:
        rotation(o.cylinder, o.omega, o.centre)
        print(f"rotation: field 'rotation' (omega = {o.omega:g} rad/s) added to {o.cylinder}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

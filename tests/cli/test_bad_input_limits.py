"""Bad input against the limits of issue 16 (tests/cli/bad_input_table.py): memory estimates checked
before any large allocation (--max-memory, docs/cli.md "Memory"), writers that refuse what the
readers refuse, no silent clamping of numbers, the stiffness contrast and duplicate contact pairs
of solve-contact, a locked HDF5 input."""

import os
import shutil
import subprocess
import sys
import unittest

import h5py

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import cli_common as cc  # noqa: E402
from bad_input_table import Case, make_suite  # noqa: E402

SRC = os.environ.get("FRACFSI_SOURCE", os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def box(name, *args):
    def make(d):
        out = os.path.join(d, name)
        cc.run("box-mesh", *args, "-o", out, cwd=d)
        return out
    return make


def huge_points(d):
    """A small file whose /mesh/points declares 1e10 x 3 (chunked, nothing written)."""
    good = os.path.join(d, "huge_src.h5")
    cc.run("box-mesh", "--size", "1,1", "--cells", "2,2", "-o", good, cwd=d)
    out = os.path.join(d, "huge.h5")
    shutil.copy(good, out)
    with h5py.File(out, "r+") as f:
        del f["mesh/points"]
        f.create_dataset("mesh/points", shape=(10**10, 3), dtype="f8", chunks=(1024, 3))
    return out


def patch2d(d):
    out = os.path.join(d, "patch2d.msh")
    subprocess.run(["gmsh", "-2", "-format", "msh41", "-v", "1", "-setnumber", "h_lower", "0.1", "-setnumber",
                    "h_upper", "0.07", os.path.join(SRC, "data", "meshes", "contact", "patch2d.geo"), "-o", out],
                   check=True, stdout=subprocess.DEVNULL)
    return out


def square_msh(name, move=None, mirror=False):
    """A gmsh 2.2 file of the unit square, 3 x 3 nodes, 8 triangles of group 'domain': the centre
    node moved to `move` (move=(1.2, 0.6): two triangles inverted), or the whole mesh mirrored in x
    (every triangle clockwise)."""
    def make(d):
        nodes = {1 + i + 3 * j: [0.5 * i, 0.5 * j] for j in range(3) for i in range(3)}
        if move:
            nodes[5] = list(move)
        if mirror:
            for v in nodes.values():
                v[0] = -v[0]
        tris = []
        for j in range(2):
            for i in range(2):
                a = 1 + i + 3 * j
                tris += [(a, a + 1, a + 4), (a, a + 4, a + 3)]
        out = os.path.join(d, name)
        with open(out, "w") as f:
            f.write("$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$PhysicalNames\n1\n2 1 \"domain\"\n$EndPhysicalNames\n")
            f.write("$Nodes\n%d\n" % len(nodes) + "".join("%d %r %r 0\n" % (n, x, y) for n, (x, y) in nodes.items()))
            f.write("$EndNodes\n$Elements\n%d\n" % len(tris))
            f.write("".join("%d 2 2 1 1 %d %d %d\n" % (e + 1, *t) for e, t in enumerate(tris)) + "$EndElements\n")
        return out
    return make


def nan_load(d):
    """A box mesh with /state load = NaN (a step file whose time value is not a number)."""
    out = os.path.join(d, "nan_load.h5")
    cc.run("box-mesh", "--size", "1,1", "--cells", "2,2", "-o", out, cwd=d)
    with h5py.File(out, "r+") as f:
        f.require_group("state").attrs["load"] = float("nan")
    return out


FIXTURES = {
    "nan_load": nan_load,
    "tangled": square_msh("tangled.msh", move=(1.2, 0.6)),
    "mirrored": square_msh("mirrored.msh", mirror=True),
    "fluid": box("fluid.h5", "--size", "1,1", "--cells", "8,8"),
    "solid": box("solid.h5", "--size", "0.5,0.5", "--origin", "0.25,0.25", "--cells", "4,4", "--simplex"),
    "huge": huge_points,
    "patch": patch2d,
}

PATCH_BC = ["--displace", "bottom=free,0", "--displace", "left=0,free", "--displace", "top=free,-1e-4"]


def before_any_allocation(test, work, r):
    """Again with 1 GiB of address space: had the tool begun to build the 107 GiB mesh it would stop
    on bad_alloc (exit 1); exit 2 with the estimate shows the check comes before any work (no timing)."""
    import resource

    def limit():
        resource.setrlimit(resource.RLIMIT_AS, (1 << 30, 1 << 30))

    p = subprocess.run(r.argv, capture_output=True, text=True, cwd=work, timeout=60, preexec_fn=limit)
    test.assertEqual(p.returncode, 2, "the memory check must come before any allocation\n" + p.stderr)
    test.assertIn("memory", p.stderr)


def lock(work, fx):
    """A copy of the fluid mesh held open for writing (HDF5 file locking) while the case runs."""
    path = os.path.join(work, "locked.h5")
    shutil.copy(fx["fluid"], path)
    HeldOpen.handle = h5py.File(path, "r+")


def unlock(test, work, r):
    HeldOpen.handle.close()


class HeldOpen:
    handle = None


CASES = [
    # --- memory (point 1) ---
    Case("box-mesh 30000 x 30000 cells", "box-mesh", ["--size", "1,1", "--cells", "30000,30000", "-o", "{work}/b.h5"],
         words=("memory", "limit", "--cells", "--max-memory"), after=before_any_allocation),
    Case("box-mesh over --max-memory", "box-mesh",
         ["--size", "1,1", "--cells", "1000,1000", "--max-memory", "1M", "-o", "{work}/b.h5"],
         words=("memory", "1.0 MiB", "(--max-memory)")),
    Case("max-memory not a size", "box-mesh", ["--size", "1,1", "--cells", "2,2", "--max-memory", "lots", "-o",
                                               "{work}/b.h5"], words=("--max-memory", "lots")),
    Case("max-memory zero", "fracfsi-info", ["{fx:fluid}", "--max-memory", "0"], words=("--max-memory", "bytes")),
    Case("refine-by-indicator 20 levels", "refine-by-indicator",
         ["{fx:fluid}", "{fx:solid}", "--levels", "20", "--refine-threshold", "0.99", "--max-memory", "1G", "--quiet", "-o",
          "{work}/r.h5"], words=("--levels 20", "memory", "--max-memory")),
    Case("declared 1e10 x 3 points mesh-convert", "mesh-convert", ["{fx:huge}", "-o", "{work}/m.h5"],
         words=("huge.h5", "/mesh/points", "10000000000 x 3", "memory"), after=before_any_allocation),
    Case("declared 1e10 x 3 points fracfsi-info", "fracfsi-info", ["{fx:huge}"],
         words=("huge.h5", "/mesh/points", "memory")),
    # --- the gmsh reader: inverted cells (point 5) ---
    Case("tangled msh mesh-convert", "mesh-convert", ["{fx:tangled}", "-o", "{work}/m.h5"],
         words=("tangled.msh", "element", "overlaps", "tangled mesh (2 of 8 cells inverted")),
    Case("tangled msh fracfsi-info", "fracfsi-info", ["{fx:tangled}"], words=("tangled.msh", "tangled")),
    Case("mirrored msh accepted with a note", "fracfsi-info", ["{fx:mirrored}"], exit=0,
         words=("mirrored.msh: note:", "mirrored mesh")),
    # --- writers check what they write (point 8) ---
    Case("box-mesh tiny size", "box-mesh", ["--size", "1e-300,1e-300", "--cells", "2,2", "-o", "{work}/b.h5"],
         words=("b.h5", "not written", "degenerate")),
    Case("box-mesh huge size", "box-mesh", ["--size", "1e300,1e300", "--cells", "2,2", "-o", "{work}/b.h5"],
         words=("b.h5", "not written")),
    Case("synth-fracture tiny size", "synth-fracture",
         ["--size", "1e-300,1e-300", "--grid", "8,8", "--quiet", "-o", "{work}/f.h5"], words=("f.h5", "degenerate")),
    Case("xdmf-series NaN time", "xdmf-series", ["{fx:nan_load}", "-o", "{work}/s.xdmf", "--time", "load"],
         words=("nan_load.h5", "/state", "'load'", "finite")),
    # --- no silent clamping (point 9) ---
    Case("synth-fracture seed 1e23", "synth-fracture", ["--size", "1,1", "--grid", "8,8", "--seed", "1e23", "-o",
                                                        "{work}/f.h5"], words=("--seed",)),
    Case("synth-fracture seed beyond long", "synth-fracture",
         ["--size", "1,1", "--grid", "8,8", "--seed", "99999999999999999999999", "-o", "{work}/f.h5"],
         words=("--seed", "out of range")),
    # --- exit class and messages (point 9) ---
    Case("solve-fluid quadrature order -5", "solve-fluid", ["{fx:fluid}", "-o", "{work}/o.h5", "--quadrature-order",
                                                             "-5"], words=("--quadrature-order", "-5")),
    Case("solve-fluid tolerance -1", "solve-fluid", ["{fx:fluid}", "-o", "{work}/o.h5", "--tolerance", "-1"],
         words=("--tolerance", "> 0")),
    Case("solve-fluid linear tolerance -1", "solve-fluid", ["{fx:fluid}", "-o", "{work}/o.h5", "--linear-tolerance",
                                                             "-1"], words=("--linear-tolerance", "> 0")),
    Case("fsi-step tolerance -1", "fsi-step", ["{fx:solid}", "--fluid-mesh", "{fx:fluid}", "-o", "{work}/s.h5",
                                               "--tolerance", "-1"], words=("--tolerance",)),
    Case("fsi-step fluid tolerance -1", "fsi-step", ["{fx:solid}", "--fluid-mesh", "{fx:fluid}", "-o", "{work}/s.h5",
                                                     "--fluid-tolerance", "-1"], words=("--fluid-tolerance", "> 0")),
    Case("solve-contact linear solver foo", "solve-contact",
         ["{fx:patch}", "-o", "{work}/c.h5", "--contact", "lower_top:upper_bottom", "--linear-solver", "foo"] + PATCH_BC,
         words=("--linear-solver", "foo", "cholmod")),
    Case("solve-contact traction on a missing boundary", "solve-contact",
         ["{fx:patch}", "-o", "{work}/c.h5", "--contact", "lower_top:upper_bottom", "--traction", "nosuch=1,0"]
         + PATCH_BC, words=("patch2d.msh", "--traction", "nosuch")),
    # --- solve-contact (point 4) ---
    Case("stiffness contrast 1e16", "solve-contact",
         ["{fx:patch}", "-o", "{work}/c.h5", "--contact", "lower_top:upper_bottom", "--young", "lower=1e2",
          "--young", "upper=1e18"] + PATCH_BC, words=("--young", "1e+16", "contrast")),
    Case("contact pair twice", "solve-contact",
         ["{fx:patch}", "-o", "{work}/c.h5", "--contact", "lower_top:upper_bottom", "--contact",
          "lower_top:upper_bottom"] + PATCH_BC, words=("--contact", "lower_top:upper_bottom")),
    Case("contact pair reversed", "solve-contact",
         ["{fx:patch}", "-o", "{work}/c.h5", "--contact", "lower_top:upper_bottom", "--contact",
          "upper_bottom:lower_top"] + PATCH_BC, words=("--contact", "upper_bottom:lower_top")),
    # --- a locked input (point 9) ---
    Case("locked HDF5 input", "fracfsi-info", ["{work}/locked.h5"], words=("locked.h5", "locked",
                                                                          "HDF5_USE_FILE_LOCKING"),
         before=lock, after=unlock),
]

BadLimits = make_suite("BadLimits", FIXTURES, CASES)


class BadAlloc(cc.ToolTestCase):
    """A std::bad_alloc the estimate did not foresee (here: a virtual-memory ulimit below what the
    estimate against MemAvailable allows) is one line, exit 1, naming the stage."""
    PREFIX = "bad_alloc"

    def test_bad_alloc_names_the_stage(self):
        work = self.subdir("box")
        cmd = "ulimit -v 600000; exec %s --size 1,1 --cells 4000,4000 --quiet -o %s/b.h5" % (
            cc.tool_path("box-mesh"), work)
        r = subprocess.run(["bash", "-c", cmd], capture_output=True, text=True, timeout=120)
        self.assertEqual(r.returncode, 1, r.stderr)
        lines = r.stderr.strip().splitlines()
        self.assertEqual(len(lines), 1, r.stderr)
        for w in ("box-mesh: failed: out of memory", "last step: meshing the box of 4000,4000 cells", "--max-memory"):
            self.assertIn(w, lines[0])
        self.assertEqual(os.listdir(work), [])

if __name__ == "__main__":
    unittest.main()

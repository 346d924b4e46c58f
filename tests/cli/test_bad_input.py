"""Bad input to the mesh-reading tools (docs/cli.md, "Exit codes" and "Messages").

Every case crafts one bad file from a good box-mesh output (h5py/numpy) and runs both
`mesh-convert BAD -o OUT.h5` and `fracfsi-info BAD`. Each run must
  * exit 2,
  * print exactly one line on stderr, 'TOOL: error: ...', naming the file and, where it applies,
    the dataset (and saying what is wrong),
  * print no summary line,
  * leave nothing behind: no OUT.h5, OUT.xdmf, OUT_boundaries.xdmf, OUT.h5.tmp*, ... (the tools
    run in an empty directory that must stay empty).
"""

import os
import re
import shutil
import sys
import unittest

import h5py
import numpy as np

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import cli_common as cc  # noqa: E402

QUAD = "/mesh/cells/quadrilateral"
TRI = "/mesh/cells/triangle"
TET = "/mesh/cells/tetrahedron"
HEX = "/mesh/cells/hexahedron"
POINTS = "/mesh/points"


class BadInput(cc.ToolTestCase):
    PREFIX = "bad_input"

    # good meshes, made once: name -> box-mesh arguments
    GOOD = {
        "quad2d": ["--size", "1,1", "--cells", "3,2"],
        "tri2d": ["--size", "1,1", "--cells", "2,2", "--simplex"],
        "tri2d_1": ["--size", "1,1", "--cells", "1,1", "--simplex"],
        "tet3d": ["--size", "1,1,1", "--cells", "1,1,1", "--simplex"],
        "hex3d": ["--size", "1,1,1", "--cells", "2,1,1"],
    }

    @classmethod
    def setUpClass(cls):
        super().setUpClass()
        cls.good = {}
        gdir = os.path.join(cls.work, "good")
        os.makedirs(gdir)
        for name, args in cls.GOOD.items():
            path = os.path.join(gdir, name + ".h5")
            r = cc.run("box-mesh", *args, "-o", path, cwd=gdir)
            if r.rc != 0 or not os.path.isfile(path):
                cls._failed = True
                raise RuntimeError("box-mesh failed to make the good mesh %s\n%s" % (name, r.describe()))
            cls.good[name] = path

    # -- helpers ----------------------------------------------------------------------------------
    def case_dirs(self):
        """(input dir, empty output/working dir) for this test."""
        base = self.subdir(self._testMethodName)
        ind, outd = os.path.join(base, "in"), os.path.join(base, "out")
        os.makedirs(ind, exist_ok=True)
        os.makedirs(outd, exist_ok=True)
        return ind, outd

    def craft(self, good, edit, name="bad.h5"):
        """Copy the good mesh `good` and apply edit(h5py.File) to the copy; returns its path."""
        ind, _ = self.case_dirs()
        path = os.path.join(ind, name)
        shutil.copyfile(self.good[good], path)
        with h5py.File(path, "r+") as f:
            edit(f)
        return path

    def write_bytes(self, data, name):
        ind, _ = self.case_dirs()
        path = os.path.join(ind, name)
        with open(path, "wb") as f:
            f.write(data)
        return path

    def assert_rejected(self, bad, *names, what=None):
        """Both tools reject `bad` with exit 2 and one stderr line naming `bad`, each of `names` and
        matching the regex `what` (case-insensitive); nothing is left in the output directory."""
        _, outd = self.case_dirs()
        out = os.path.join(outd, "OUT.h5")
        runs = [("mesh-convert", [bad, "-o", out], outd), ("fracfsi-info", [bad], outd)]
        for (tool, _, _), r in zip(runs, cc.run_many(runs)):
            with self.subTest(tool=tool):
                line = self.assert_one_error_line(r, tool, bad, *names)
                if what:
                    self.assertRegex(line, re.compile(what, re.I), "error line must say what is wrong\n" + r.describe())
                self.assert_dir_empty(outd, r)

    @staticmethod
    def replace(f, ds, data):
        del f[ds]
        f[ds] = data

    # -- control ----------------------------------------------------------------------------------
    def test_good_meshes_are_accepted(self):
        """Control: the unmodified meshes pass both tools (so the rejections below are meaningful)."""
        for name, path in self.good.items():
            with self.subTest(mesh=name):
                _, outd = self.case_dirs()
                out = os.path.join(outd, name + ".h5")
                r = cc.run("mesh-convert", path, "-o", out, cwd=outd)
                self.assert_summary(r, "mesh-convert")
                self.assertTrue(os.path.isfile(out), r.describe())
                r = cc.run("fracfsi-info", path, cwd=outd)
                self.assert_summary(r, "fracfsi-info", only_line=False)

    # -- files ------------------------------------------------------------------------------------
    def test_missing_file_h5(self):
        ind, _ = self.case_dirs()
        self.assert_rejected(os.path.join(ind, "does_not_exist.h5"), what=r"missing|cannot open|no such")

    def test_missing_file_msh(self):
        ind, _ = self.case_dirs()
        self.assert_rejected(os.path.join(ind, "does_not_exist.msh"), what=r"missing|cannot open|no such")

    def test_not_hdf5_text_file(self):
        bad = self.write_bytes(b"points:\n0 0 0\n1 0 0\n0 1 0\ncells:\n0 1 2\n", "text.h5")
        self.assert_rejected(bad, what=r"not an hdf5")

    def test_not_hdf5_empty_file(self):
        bad = self.write_bytes(b"", "empty.h5")
        self.assert_rejected(bad, what=r"not an hdf5|empty")

    def test_truncated_file_first_half(self):
        with open(self.good["quad2d"], "rb") as f:
            data = f.read()
        bad = self.write_bytes(data[: len(data) // 2], "truncated.h5")
        self.assert_rejected(bad, what=r"truncated|corrupt")

    def test_truncated_file_signature_only(self):
        with open(self.good["quad2d"], "rb") as f:
            data = f.read()
        bad = self.write_bytes(data[:64], "truncated64.h5")
        self.assert_rejected(bad, what=r"truncated|corrupt")

    # -- datasets ---------------------------------------------------------------------------------
    def test_missing_dataset_points(self):
        bad = self.craft("quad2d", lambda f: f.__delitem__(POINTS))
        self.assert_rejected(bad, POINTS, what=r"missing")

    def test_missing_dataset_connectivity(self):
        bad = self.craft("quad2d", lambda f: f.__delitem__(QUAD + "/connectivity"))
        self.assert_rejected(bad, QUAD + "/connectivity", what=r"missing")

    def test_wrong_dtype_points_int64(self):
        bad = self.craft("quad2d", lambda f: self.replace(f, POINTS, f[POINTS][:].astype(np.int64)))
        self.assert_rejected(bad, POINTS, what=r"dtype")

    def test_wrong_dtype_connectivity_float(self):
        ds = QUAD + "/connectivity"
        bad = self.craft("quad2d", lambda f: self.replace(f, ds, f[ds][:].astype(np.float64)))
        self.assert_rejected(bad, ds, what=r"dtype")

    def test_wrong_shape_points_n_by_2(self):
        bad = self.craft("quad2d", lambda f: self.replace(f, POINTS, f[POINTS][:, :2].copy()))
        self.assert_rejected(bad, POINTS, what=r"shape")

    def test_wrong_shape_points_1d(self):
        bad = self.craft("quad2d", lambda f: self.replace(f, POINTS, f[POINTS][:].ravel()))
        self.assert_rejected(bad, POINTS, what=r"shape")

    def test_wrong_shape_connectivity_columns(self):
        ds = QUAD + "/connectivity"
        bad = self.craft("quad2d", lambda f: self.replace(f, ds, f[ds][:, :3].copy()))
        self.assert_rejected(bad, ds, what=r"shape")

    def test_wrong_shape_connectivity_extra_column(self):
        ds = TET + "/connectivity"
        bad = self.craft("tet3d", lambda f: self.replace(f, ds, np.hstack([f[ds][:], f[ds][:, :1]])))
        self.assert_rejected(bad, ds, what=r"shape")

    # -- values -----------------------------------------------------------------------------------
    def _set_point(self, good, row, col, value):
        def edit(f):
            p = f[POINTS][:]
            p[row, col] = value
            self.replace(f, POINTS, p)
        return self.craft(good, edit)

    def test_nan_coordinate(self):
        self.assert_rejected(self._set_point("quad2d", 3, 0, np.nan), POINTS, what=r"nan")

    def test_inf_coordinate(self):
        self.assert_rejected(self._set_point("quad2d", 4, 1, np.inf), POINTS, what=r"inf")

    def test_minus_inf_coordinate_3d(self):
        self.assert_rejected(self._set_point("hex3d", 2, 2, -np.inf), POINTS, what=r"inf")

    def _set_conn(self, good, block, row, col, value):
        ds = block + "/connectivity"

        def edit(f):
            c = f[ds][:]
            c[row, col] = value(f) if callable(value) else value
            self.replace(f, ds, c)
        return self.craft(good, edit)

    def test_connectivity_index_n(self):
        bad = self._set_conn("quad2d", QUAD, 2, 1, lambda f: f[POINTS].shape[0])
        self.assert_rejected(bad, QUAD, what=r"range")

    def test_connectivity_index_minus_one(self):
        bad = self._set_conn("quad2d", QUAD, 0, 3, -1)
        self.assert_rejected(bad, QUAD, what=r"range")

    def test_connectivity_index_huge(self):
        bad = self._set_conn("tet3d", TET, 0, 0, np.iinfo(np.int64).max)
        self.assert_rejected(bad, TET, what=r"range")

    def test_facet_connectivity_out_of_range(self):
        bad = self._set_conn("quad2d", "/mesh/facets/line", 0, 0, lambda f: f[POINTS].shape[0] + 7)
        self.assert_rejected(bad, "/mesh/facets/line", what=r"range")

    def test_region_cell_id_out_of_range(self):
        def edit(f):
            ids = f["/mesh/regions/domain"][:]
            ids[-1] = 10 ** 6
            self.replace(f, "/mesh/regions/domain", ids)
        self.assert_rejected(self.craft("quad2d", edit), "/mesh/regions/domain", what=r"range")

    # -- geometry ---------------------------------------------------------------------------------
    def _permute(self, good, block, row, perm):
        ds = block + "/connectivity"

        def edit(f):
            c = f[ds][:]
            c[row] = c[row][perm]
            self.replace(f, ds, c)
        return self.craft(good, edit)

    def test_inverted_quadrilateral(self):
        # 0 1 2 3 -> 0 3 2 1: the same square, clockwise
        self.assert_rejected(self._permute("quad2d", QUAD, 1, [0, 3, 2, 1]), QUAD, what=r"inverted")

    def test_inverted_triangle(self):
        self.assert_rejected(self._permute("tri2d", TRI, 2, [0, 2, 1]), TRI, what=r"inverted")

    def test_inverted_tetrahedron_negative_volume(self):
        self.assert_rejected(self._permute("tet3d", TET, 3, [0, 2, 1, 3]), TET, what=r"inverted")

    def test_inverted_hexahedron(self):
        # top and bottom layers exchanged: negative volume
        self.assert_rejected(self._permute("hex3d", HEX, 0, [4, 5, 6, 7, 0, 1, 2, 3]), HEX, what=r"inverted")

    def test_degenerate_triangle_repeated_node(self):
        self.assert_rejected(self._permute("tri2d", TRI, 0, [0, 1, 1]), TRI, what=r"degenerate")

    def test_degenerate_triangle_collinear_nodes(self):
        # move the third node of triangle 0 to the midpoint of its first two: zero area
        def edit(f):
            c = f[TRI + "/connectivity"][0]
            p = f[POINTS][:]
            p[c[2]] = 0.5 * (p[c[0]] + p[c[1]])
            self.replace(f, POINTS, p)
        self.assert_rejected(self.craft("tri2d_1", edit), TRI, what=r"degenerate")

    def test_degenerate_tetrahedron_flat(self):
        self.assert_rejected(self._permute("tet3d", TET, 0, [0, 1, 2, 2]), TET, what=r"degenerate")

    # -- names ----------------------------------------------------------------------------------
    # Region and boundary names are taken by assemble-transfer (--src-region, --dst-region,
    # --src-boundary, --dst-boundary); the error names the mesh file and the unknown name.
    def assert_unknown_name(self, named_file, unknown, *options):
        if not os.path.isfile(cc.tool_path("assemble-transfer")):
            self.skipTest("assemble-transfer is not built")
        _, outd = self.case_dirs()
        r = cc.run("assemble-transfer", self.good["quad2d"], self.good["tri2d"], *options,
                   "-o", os.path.join(outd, "OUT.h5"), cwd=outd)
        line = self.assert_one_error_line(r, "assemble-transfer", "'%s'" % unknown)
        self.assertRegex(line, r"unknown .*(region|boundary)", r.describe())
        self.assertIn(named_file + ": ", line, "the error must name the mesh file\n" + r.describe())
        self.assert_dir_empty(outd, r)

    def test_unknown_src_region(self):
        self.assert_unknown_name(self.good["quad2d"], "nosuch", "--src-region", "nosuch")

    def test_unknown_dst_region(self):
        self.assert_unknown_name(self.good["tri2d"], "nosuch", "--dst-region", "nosuch")

    def test_unknown_src_boundary(self):
        self.assert_unknown_name(self.good["quad2d"], "nosuch", "--src-boundary", "nosuch", "--dst-boundary", "bottom")

    def test_unknown_dst_boundary(self):
        self.assert_unknown_name(self.good["tri2d"], "nosuch", "--src-boundary", "top", "--dst-boundary", "nosuch")

    # -- gmsh -------------------------------------------------------------------------------------
    def test_msh_garbage_text(self):
        bad = self.write_bytes(b"this is not a gmsh file\n$Nodes\nbanana\n$EndNodes\n", "garbage.msh")
        self.assert_rejected(bad)

    def test_msh_garbage_binary(self):
        rng = np.random.default_rng(12345)
        bad = self.write_bytes(rng.integers(0, 256, 4096, dtype=np.uint8).tobytes(), "noise.msh")
        self.assert_rejected(bad)

    def test_msh_empty(self):
        self.assert_rejected(self.write_bytes(b"", "empty.msh"))

    def test_unknown_extension(self):
        bad = self.write_bytes(b"# vtk DataFile Version 2.0\n", "mesh.vtk")
        self.assert_rejected(bad, what=r"format")

    # -- output -----------------------------------------------------------------------------------
    def assert_names_output(self, r, tool, out):
        """The error names the output as given (-o), not an internal temporary file."""
        line = self.assert_one_error_line(r, tool, out + ": ")
        self.assertNotIn(".tmp", line, "the error must name the output, not its temporary file\n" + r.describe())

    def test_unwritable_output_path_mesh_convert(self):
        out = "/nonexistent/dir/out.h5"
        if os.path.exists("/nonexistent"):
            self.skipTest("/nonexistent exists on this machine")
        _, outd = self.case_dirs()
        r = cc.run("mesh-convert", self.good["quad2d"], "-o", out, cwd=outd)
        self.assert_names_output(r, "mesh-convert", out)
        self.assert_dir_empty(outd, r)
        self.assertFalse(os.path.exists("/nonexistent"))

    def test_unwritable_output_path_box_mesh(self):
        out = "/nonexistent/dir/out.h5"
        if os.path.exists("/nonexistent"):
            self.skipTest("/nonexistent exists on this machine")
        _, outd = self.case_dirs()
        r = cc.run("box-mesh", "--size", "1,1", "--cells", "2,2", "-o", out, cwd=outd)
        self.assert_names_output(r, "box-mesh", out)
        self.assert_dir_empty(outd, r)

    def test_output_named_like_its_own_sidecar(self):
        """-o out.xdmf would be overwritten by its XDMF sidecar (once the sidecar clobbered the open HDF5
        file, leaving a corrupt out.xdmf): exit 2 naming it, nothing written."""
        _, outd = self.case_dirs()
        calls = []
        for name in ("out.xdmf", "out_boundaries.xdmf"):
            out = os.path.join(outd, name)
            calls += [("mesh-convert", [self.good["quad2d"], "-o", out], outd),
                      ("box-mesh", ["--size", "1,1", "--cells", "2,2", "-o", out], outd)]
        for (tool, args, _), r in zip(calls, cc.run_many(calls)):
            with self.subTest(tool=tool, out=args[-1]):
                self.assert_names_output(r, tool, args[-1])
        self.assert_dir_empty(outd)

    def test_output_path_is_a_directory(self):
        """-o names an existing directory: exit 2 naming it, no temporary .h5 or sidecar left."""
        _, outd = self.case_dirs()
        out = os.path.join(outd, "OUT.h5")
        os.makedirs(out)
        r = cc.run("mesh-convert", self.good["quad2d"], "-o", out, cwd=outd)
        self.assert_names_output(r, "mesh-convert", out)
        self.assertEqual(sorted(os.listdir(outd)), ["OUT.h5"], "files left behind\n" + r.describe())
        self.assertEqual(os.listdir(out), [], r.describe())


if __name__ == "__main__":
    unittest.main(verbosity=2)

#!/usr/bin/python3
"""scripts/check_includes.py (docs/architecture.md): the tree passes; an upward #include, an edge that
lib/layers.txt does not declare and a lib header including the options layer each fail with exit 1,
naming FILE:LINE and the edge; an `allow` line lets a known edge pass only while it exists; --dot
draws the folder graph."""
import os
import shutil
import subprocess
import sys
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from fracfsi_test import SRC, tmp_path  # noqa: E402

SCRIPT = os.path.join(SRC, "scripts", "check_includes.py")


def check(root, *extra):
    return subprocess.run([sys.executable, SCRIPT, "--root", root, *extra], capture_output=True, text=True)


class CheckIncludes(unittest.TestCase):
    def setUp(self):
        """A copy of lib/layers.txt with a small lib/: base, mesh, fe and app folders."""
        self.root = tmp_path("check_includes")
        shutil.rmtree(self.root, ignore_errors=True)
        for d in ("base", "mesh", "fe", "app"):
            os.makedirs(os.path.join(self.root, "lib", d))
        os.makedirs(os.path.join(self.root, "tools"))
        with open(os.path.join(SRC, "lib", "layers.txt")) as f:
            table = [line for line in f if not line.startswith("allow ")]  # the tree's known edges
        self.write("lib/layers.txt", "".join(table))
        self.write("lib/base/error.hpp", "#pragma once\n")
        self.write("lib/mesh/mesh.hpp", '#pragma once\n#include "base/error.hpp"\n')
        self.write("lib/app/options.hpp", '#pragma once\n#include "mesh/mesh.hpp"\n')
        self.write("tools/box-mesh.cpp", '#include "app/options.hpp"\n#include "mesh/mesh.hpp"\n')

    def write(self, rel, text):
        with open(os.path.join(self.root, rel), "w") as f:
            f.write(text)

    def test_the_tree_passes(self):
        r = check(SRC)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertIn("0 error(s)", r.stdout)

    def test_a_clean_tree_passes(self):
        r = check(self.root)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)

    def test_upward_edge_fails(self):
        self.write("lib/base/error.hpp", '#pragma once\n\n#include "mesh/mesh.hpp"\n')
        r = check(self.root)
        self.assertEqual(r.returncode, 1, r.stdout)
        self.assertIn("lib/base/error.hpp:3: base -> mesh: upward", r.stdout)

    def test_undeclared_edge_fails(self):
        os.makedirs(os.path.join(self.root, "lib", "io"))
        self.write("lib/io/mesh_io.cpp", '#include "mesh/mesh.hpp"\n#include "fe/quadrature.hpp"\n')  # below, not used
        r = check(self.root)
        self.assertEqual(r.returncode, 1, r.stdout)
        self.assertIn("lib/io/mesh_io.cpp:2: io -> fe: not declared", r.stdout)
        self.assertNotIn("mesh_io.cpp:1", r.stdout)

    def test_lib_header_including_the_options_layer_fails(self):
        for folder in ("app", "cli"):
            with self.subTest(folder=folder):
                self.write("lib/mesh/mesh.hpp", f'#pragma once\n#include "{folder}/options.hpp"\n')
                if folder == "cli":
                    os.makedirs(os.path.join(self.root, "lib", "cli"), exist_ok=True)
                r = check(self.root)
                self.assertEqual(r.returncode, 1, r.stdout)
                self.assertIn(f"lib/mesh/mesh.hpp:2: mesh -> {folder}: a lib header includes the options layer",
                              r.stdout)

    def test_allow_line(self):
        self.write("lib/base/error.hpp", '#pragma once\n#include "mesh/mesh.hpp"\n')
        with open(os.path.join(self.root, "lib", "layers.txt"), "a") as f:
            f.write("allow base: mesh\n")
        r = check(self.root)
        self.assertEqual(r.returncode, 0, r.stdout)
        self.assertIn("known (allowed in lib/layers.txt): lib/base/error.hpp:2: base -> mesh: upward", r.stdout)
        self.write("lib/base/error.hpp", "#pragma once\n")  # the edge is gone: the allow line must go too
        r = check(self.root)
        self.assertEqual(r.returncode, 1, r.stdout)
        self.assertIn("allow base: mesh: no such #include any more", r.stdout)

    def test_dot(self):
        out = os.path.join(self.root, "layers.dot")
        r = check(self.root, "--dot", out)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        with open(out) as f:
            text = f.read()
        self.assertIn("digraph layers", text)
        self.assertIn('"mesh" -> "app"', text)  # drawn bottom-up: app includes mesh


if __name__ == "__main__":
    unittest.main()

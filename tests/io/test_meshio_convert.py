"""Meshes from other tools reach fracfsi through `meshio convert IN OUT.msh`.

Builds a VTU tetra mesh (with cell data, an unused point and inverted tets) with meshio and two
Abaqus .inp meshes by hand (2D CPS4 quads, 3D C3D8 hexes), converts each with the meshio CLI to
MSH 2.2 ASCII, 4.1 ASCII and 4.1 binary, and reads every result with fracfsi's gmsh reader: the
GoogleTest GmshReaderExternal.* of io_test_gmsh_reader with FRACFSI_MSH and the expected counts
in FRACFSI_EXPECT_* (see tests/io/test_gmsh_reader.cpp).
"""
import os
import subprocess
from pathlib import Path

import numpy as np
import meshio
import unittest

BIN = Path(os.environ.get("FRACFSI_BIN", "build/bin"))
GTEST = BIN.parent / "tests" / "io_test_gmsh_reader"
TMP = Path(os.environ.get("FRACFSI_TMP", "/tmp")) / "meshio_convert"
TMP.mkdir(parents=True, exist_ok=True)

# meshio convert -o FORMAT [--ascii]
FORMATS = {"v22": ["-o", "gmsh22", "--ascii"], "v41": ["-o", "gmsh", "--ascii"], "v41bin": ["-o", "gmsh"]}


def kuhn_cube_tets(n):
    """n^3 unit-cube cells on [0,1]^3, six tets each; every other tet listed inverted."""
    idx = lambda i, j, k: i + (n + 1) * (j + (n + 1) * k)
    pts = np.array([[i / n, j / n, k / n] for k in range(n + 1) for j in range(n + 1) for i in range(n + 1)])
    kuhn = [(0, 1, 2, 6), (0, 2, 3, 6), (0, 3, 7, 6), (0, 7, 4, 6), (0, 4, 5, 6), (0, 5, 1, 6)]
    tets = []
    for k in range(n):
        for j in range(n):
            for i in range(n):
                h = [idx(i, j, k), idx(i + 1, j, k), idx(i + 1, j + 1, k), idx(i, j + 1, k),
                     idx(i, j, k + 1), idx(i + 1, j, k + 1), idx(i + 1, j + 1, k + 1), idx(i, j + 1, k + 1)]
                for t in kuhn:
                    tets.append([h[a] for a in t])
    tets = np.array(tets)
    tets[::2, [1, 2]] = tets[::2, [2, 1]]  # the reader must reorient these
    return pts, tets


def write_vtu():
    pts, tets = kuhn_cube_tets(2)
    pts = np.vstack([pts, [[5.0, 5.0, 5.0]]])  # unused point: the reader drops it
    centre_x = pts[tets].mean(axis=1)[:, 0]
    plain = meshio.Mesh(pts, [("tetra", tets)], cell_data={"permeability": [1e-12 * (1 + centre_x)]})
    meshio.write(TMP / "tets.vtu", plain)
    # gmsh:physical survives VTU as integer cell data and becomes unnamed physical groups in MSH 2.2;
    # meshio's MSH 4.1 writer drops it (it writes no $Entities without point data gmsh:dim_tags), so
    # the 4.1 files have no physical groups: convert with `-o gmsh22` to keep them.
    phys = np.where(centre_x < 0.5, 1, 2).astype(np.int32)
    tagged = meshio.Mesh(pts, [("tetra", tets)],
                         cell_data={"gmsh:physical": [phys], "gmsh:geometrical": [np.ones_like(phys)]})
    meshio.write(TMP / "tets_tagged.vtu", tagged)
    n = len(tets)
    return [
        (TMP / "tets.vtu", dict(DIM=3, POINTS=27, CELLS=n, FACETS=0, MEASURE=1.0, REGIONS=f"domain={n}")),
        (TMP / "tets_tagged.vtu",
         dict(DIM=3, POINTS=27, CELLS=n, FACETS=0, MEASURE=1.0,
              REGIONS=f"region_1={int((phys == 1).sum())},region_2={int((phys == 2).sum())}",
              REGIONS_v41=f"domain={n}")),
    ]


def write_inp():
    quad = TMP / "quads.inp"
    lines = ["*HEADING", "fracfsi: 3x2 CPS4 quadrilaterals on [0,3]x[0,2]", "*NODE"]
    for j in range(3):
        for i in range(4):
            lines.append(f"{1 + i + 4 * j}, {float(i)}, {float(j)}")
    lines.append("*ELEMENT, TYPE=CPS4, ELSET=ROCK")
    e = 1
    for j in range(2):
        for i in range(3):
            a = 1 + i + 4 * j
            lines.append(f"{e}, {a}, {a + 1}, {a + 5}, {a + 4}")
            e += 1
    lines += ["*ELSET, ELSET=LEFT", "1, 4"]
    quad.write_text("\n".join(lines) + "\n")

    hexes = TMP / "hexes.inp"
    lines = ["*HEADING", "fracfsi: 2x1x1 C3D8 hexahedra on [0,2]x[0,1]x[0,1]", "*NODE"]
    for k in range(2):
        for j in range(2):
            for i in range(3):
                lines.append(f"{1 + i + 3 * j + 6 * k}, {float(i)}, {float(j)}, {float(k)}")
    lines.append("*ELEMENT, TYPE=C3D8, ELSET=ALL")
    for i in range(2):
        b = [1 + i, 2 + i, 5 + i, 4 + i]
        lines.append(f"{i + 1}, " + ", ".join(str(x) for x in b + [x + 6 for x in b]))
    hexes.write_text("\n".join(lines) + "\n")
    return [
        (quad, dict(DIM=2, POINTS=12, CELLS=6, FACETS=0, MEASURE=6.0, REGIONS="domain=6")),
        (hexes, dict(DIM=3, POINTS=12, CELLS=2, FACETS=0, MEASURE=2.0, REGIONS="domain=2")),
    ]


def main():
    if not GTEST.exists():
        print(f"FAIL: {GTEST} not built (build the target io_test_gmsh_reader)")
        return 1
    failures = 0
    for src, expect in write_vtu() + write_inp():
        for label, flags in FORMATS.items():
            out = TMP / f"{src.stem}_{src.suffix[1:]}_{label}.msh"
            conv = subprocess.run(["meshio", "convert", str(src), str(out)] + flags, capture_output=True, text=True)
            if conv.returncode != 0 or not out.exists():
                print(f"FAIL: meshio convert {src.name} -> {out.name}:\n{conv.stdout}{conv.stderr}")
                failures += 1
                continue
            head = out.read_bytes()[:40].split(b"\n")[1].decode(errors="replace")
            want = {k: v for k, v in expect.items() if "_" not in k}
            if label.startswith("v41") and "REGIONS_v41" in expect:
                want["REGIONS"] = expect["REGIONS_v41"]
            env = dict(os.environ, FRACFSI_MSH=str(out), **{f"FRACFSI_EXPECT_{k}": str(v) for k, v in want.items()})
            run = subprocess.run([str(GTEST), "--gtest_filter=GmshReaderExternal.*"], env=env,
                                 capture_output=True, text=True, timeout=120)
            ok = run.returncode == 0 and "[  PASSED  ] 1 test" in run.stdout and "SKIPPED" not in run.stdout
            print(f"{'ok  ' if ok else 'FAIL'}: {src.name} -> {out.name} (MSH '{head}') {want}")
            if not ok:
                print(run.stdout[-3000:], run.stderr[-2000:])
                failures += 1
    print(f"{failures} failure(s)")
    return 1 if failures else 0


class MeshioConvert(unittest.TestCase):
    def test_meshio_convert(self):
        self.assertEqual(main(), 0, "see the FAIL lines above")


if __name__ == "__main__":
    unittest.main()

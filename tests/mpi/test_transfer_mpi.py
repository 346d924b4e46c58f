"""assemble-transfer under `mpirun -n 2` (and 3) against the serial run (docs/scale.md, "Parallel
transfer assembly"): the element pairs are split over the ranks by the spatial search and the partial
B and D summed onto rank 0, so B, D, T (same datasets, shapes and sparsity) equal the serial ones to
round-off (1e-13 relative: only the summation order of rows on the partition boundary differs); the
distribution is recorded in /results/transfer. Cases: unstructured tets in a hex box (3D volume, dual
and the indicator T.1), triangles in a quad box (2D, dual and l2), the mortar operator of the 3D
contact patch. Skipped when built without PETSc."""
import functools
import os
import sys
import unittest

import h5py
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
import fracfsi_test  # noqa: E402
from fracfsi_test import PETSC, patch_mesh  # noqa: E402
from fracfsi_test import tmp_path as scratch  # noqa: E402

TMP = scratch("transfer_mpi")
os.makedirs(TMP, exist_ok=True)
run = functools.partial(fracfsi_test.mpi_run, timeout=600)
RTOL = 1e-13


def path(name):
    return os.path.join(TMP, name)


def read(f):
    """operators (data, indices, indptr, shape), fields and /results/transfer of an output"""
    with h5py.File(f) as h:
        ops = {n: (g["data"][()], g["indices"][()], g["indptr"][()], tuple(g.attrs["shape"]))
               for n, g in h["operators"].items()}
        fields = {n: d[()] for n, d in h["fields"].items()}
        res = {n: np.ravel(d[()]) for n, d in h["results/transfer"].items()}
    return ops, fields, res


@unittest.skipUnless(PETSC, "built without PETSc")
class TransferMpi(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.patch = patch_mesh(TMP)
        # fluid boxes cutting the solids at non-matching positions
        run("box-mesh", "--size", "0.8,0.9,0.7", "--origin", "0.13,0.07,0.21", "--cells", "9,10,8",
            "-o", path("hex3d.h5"), "--quiet")
        run("box-mesh", "--size", "1,1", "--cells", "12,10", "-o", path("quad2d.h5"), "--quiet")
        run("box-mesh", "--size", "0.63,0.71", "--origin", "0.19,0.11", "--cells", "9,8", "--simplex",
            "-o", path("tri2d.h5"), "--quiet")

    def compare(self, tag, args, ranks=2, fields=("covered",)):
        ser, par = path(f"{tag}_1.h5"), path(f"{tag}_{ranks}.h5")
        run("assemble-transfer", *args, "-o", ser, "--quiet")
        r = run("assemble-transfer", *args, "-o", par, "--quiet", ranks=ranks)
        self.assertEqual(r.stdout.count("assemble-transfer:"), 1)  # one summary line, from rank 0
        self.assertIn(f"rank 0 of {ranks}", r.stdout)
        (o1, f1, r1), (o2, f2, r2) = read(ser), read(par)
        self.assertEqual(sorted(o1), sorted(o2))
        worst = 0.0
        for name in o1:
            (d1, i1, p1, s1), (d2, i2, p2, s2) = o1[name], o2[name]
            self.assertEqual(s1, s2, name)
            np.testing.assert_array_equal(p1, p2, err_msg=f"{tag} {name} indptr")
            np.testing.assert_array_equal(i1, i2, err_msg=f"{tag} {name} indices")
            e = float(np.abs(d1 - d2).max() / np.abs(d1).max())
            worst = max(worst, e)
            self.assertLess(e, RTOL, f"{tag} {name}")
        for name in fields:
            e = float(np.abs(f1[name] - f2[name]).max() / max(np.abs(f1[name]).max(), 1e-300))
            self.assertLess(e, RTOL, f"{tag} field {name}")
        # the distribution: every rank had pairs, they add up to the serial count, balanced
        self.assertEqual(r1["ranks"][0], 1)
        self.assertEqual(r2["ranks"][0], ranks)
        per = r2["candidate_pairs_per_rank"]
        self.assertEqual(len(per), ranks)
        self.assertEqual(per.sum(), r1["candidate_pairs"][0])
        self.assertEqual(r2["candidate_pairs"][0], r1["candidate_pairs"][0])
        self.assertEqual(r2["intersecting_pairs"][0], r1["intersecting_pairs"][0])
        self.assertGreater(per.min(), 0.75 * per.max(), f"{tag}: pairs per rank {per}")
        self.assertEqual(len(r2["seconds_per_rank"]), ranks)
        self.assertGreaterEqual(r2["seconds"][0], r2["seconds_per_rank"].max())
        print(f"{tag}: {ranks} ranks: pairs per rank {per.astype(int).tolist()} of {int(r1['candidate_pairs'][0])}, "
              f"max rel. difference of B, D, T {worst:.1e}")
        return f1, f2

    def test_volume_tets_in_hexes_3d(self):
        f1, _ = self.compare("vol3d", [self.patch, path("hex3d.h5"), "--field", "ones"],
                             fields=("covered", "coverage", "indicator"))
        self.assertGreater(f1["covered"].sum(), 0)

    def test_volume_hexes_in_tets_3d_three_ranks(self):  # a non-power-of-two bisection
        self.compare("vol3d_rev", [path("hex3d.h5"), self.patch], ranks=3)

    def test_volume_2d_dual_and_l2(self):
        self.compare("vol2d", [path("tri2d.h5"), path("quad2d.h5")])
        self.compare("vol2d_l2", [path("tri2d.h5"), path("quad2d.h5"), "--multiplier", "l2", "--field", "ones"],
                     fields=("covered", "indicator"))

    def test_mortar_3d(self):
        self.compare("mortar3d", [self.patch, self.patch, "--src-boundary", "lower_top", "--dst-boundary",
                                  "upper_bottom"], fields=("gap", "normal", "nonmortar"))

    def test_bad_input_on_two_ranks(self):
        out = path("bad.h5")
        r = run("assemble-transfer", self.patch, self.patch, "--src-boundary", "lower_top", "--dst-boundary", "nope",
                "-o", out, ranks=2, expect=2)
        self.assertIn("nope", r.stderr)
        self.assertFalse(os.path.exists(out))


if __name__ == "__main__":
    fracfsi_test.main()  # exit 77 (skipped) when every test was skipped

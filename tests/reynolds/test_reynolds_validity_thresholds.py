#!/usr/bin/python3
"""The measured thresholds of solve-reynolds' model decision (docs/reynolds.md, "Validity").

1. On the tool's own discretisation (solve-fluid, Stokes, body-fitted Q1, 16 cells across): the
   wavy channel a = a0 (1 - eps cos(2 pi x/lam)), eps = 0.2 (the amplitude whose error is the largest
   at a given rms slope, bench/reynolds/validity_sweep.py), per periodic wavelength: at the default
   --aperture-slope-below the flow is within the per-mechanism target (5 %) of the lubrication flow,
   and more than half of it (the threshold is not needlessly strict); at 3 x that slope the error
   exceeds the decision's 10 %.
2. The decision on a sinusoidal aperture grid: applies below both thresholds, refused (exit 2, one
   line naming the file, nothing written) at 1.1 x the slope threshold and at 1.1 x the Re a/lambda
   threshold (the pressure drop raised), forced by --flow reynolds; the options move the thresholds.
The thresholds are read from solve-reynolds --help (the code's defaults), not repeated here.

Env: FRACFSI_BIN, FRACFSI_SOURCE, FRACFSI_TMP."""

import math
import os
import re
import sys
import unittest

import h5py
import numpy as np

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "cli"))
import cli_common as cc  # noqa: E402

sys.path.insert(0, os.path.join(cc.SOURCE, "bench", "reynolds"))
import validity_sweep as vs  # noqa: E402  (the channel mesh and the closed forms of the sweep)

TARGET = 0.05    # per mechanism (kReynoldsTargetError, lib/reynolds/reynolds_validity.hpp)
PROMISE = 0.10   # the decision's: both mechanisms together
EPS = 0.2


def default_of(help_text, option):
    m = re.search(r"--" + option + r" \S+\n.*?\(default: ([0-9.eE+-]+)\)", help_text, re.S)
    assert m, option + " not in --help"
    return float(m.group(1))


def scalar(f, name):
    return float(np.ravel(f[name][()])[0])


class ReynoldsValidityThresholds(cc.ToolTestCase):
    PREFIX = "reynolds"

    @classmethod
    def setUpClass(cls):
        super().setUpClass()
        r = cc.run("solve-reynolds", "--help")
        if r.rc != 0:
            cls._failed = True
            raise RuntimeError(r.describe())
        cls.slope_below = default_of(r.out, "aperture-slope-below")
        cls.re_below = default_of(r.out, "reduced-reynolds-below")

    def channel_error(self, slope):
        """Q_NS / Q_R - 1 of one periodic wavelength of the channel of rms slope `slope` (eps = 0.2)."""
        lam = math.sqrt(2) * math.pi * EPS * vs.A0 / slope
        r, _, _ = vs.period_resistance(EPS, lam, 16, 1e-6, True, cc.BIN, self.work)
        return vs.reynolds_resistance(EPS, lam) / r - 1

    def test_navier_stokes_at_the_slope_threshold(self):
        at = self.channel_error(self.slope_below)
        self.assertLess(abs(at), TARGET)
        self.assertGreater(abs(at), TARGET / 2)
        self.assertLess(at, 0)  # Navier-Stokes below the cubic law: the walls' inclination adds resistance
        beyond = self.channel_error(3 * self.slope_below)
        self.assertGreater(abs(beyond), PROMISE)

    def grid(self, name, slope):
        """synth-fracture's grid with a = a0 (1 - eps cos(2 pi x/lam)) along x (4 wavelengths), rms slope
        `slope`; no mismatch length, so lambda comes from the field."""
        lam = math.sqrt(2) * math.pi * EPS * vs.A0 / slope
        path = os.path.join(self.work, name)
        r = cc.run("synth-fracture", "--size", f"{4 * lam!r},{lam!r}", "--grid", "129,9", "--roughness-std", "0",
                   "--mean-aperture", repr(vs.A0), "-o", path, "--quiet")
        self.assert_exit(r, 0)
        with h5py.File(path, "r+") as f:
            x = f["mesh/points"][:, 0]
            f["fields/aperture"][...] = vs.A0 * (1 - EPS * np.cos(2 * math.pi * (x - x.min()) / lam))
            if "surface" in f and "mismatch_length" in f["surface"].attrs:
                del f["surface"].attrs["mismatch_length"]
        return path

    def solve(self, grid, out, dp, *extra):
        return cc.run("solve-reynolds", grid, "-o", os.path.join(self.work, out), "--pressure", f"xmin={dp!r}",
                      "--pressure", "xmax=0", "--no-slip", "ymin,ymax", *extra)

    def test_decision_below_and_above_the_thresholds(self):
        below = self.grid("below.h5", 0.9 * self.slope_below)
        r = self.solve(below, "below_flow.h5", 1e-3)
        self.assert_exit(r, 0)
        self.assertIn("reynolds: applies (auto:", r.err)
        self.assertIn("(measured: 5 % flow error each", r.err)
        with h5py.File(os.path.join(self.work, "below_flow.h5")) as f:
            s = scalar(f, "results/model/aperture_slope")
            self.assertAlmostEqual(s / (0.9 * self.slope_below), 1, delta=2e-3)  # the grid's P1 slope
            re1 = scalar(f, "results/model/reduced_reynolds") / 1e-3  # per Pa: linear in the pressure drop
        # Re a/lambda above its threshold on the same grid: refused; just below: applies.
        r = self.solve(below, "fast.h5", 1.1 * self.re_below / re1)
        self.assert_exit(r, 2)
        self.assertIn(below + ": the local cubic law does not hold here", r.err)
        self.assertFalse(os.path.exists(os.path.join(self.work, "fast.h5")))
        r = self.solve(below, "fast.h5", 0.9 * self.re_below / re1)
        self.assert_exit(r, 0)
        # The slope above its threshold: refused, nothing written; forced by --flow reynolds.
        above = self.grid("above.h5", 1.1 * self.slope_below)
        r = self.solve(above, "above_flow.h5", 1e-3)
        self.assert_exit(r, 2)
        last = r.err.strip().splitlines()[-1]  # the notes before it, the error one line
        self.assertTrue(last.startswith("solve-reynolds: error: " + above + ": the local cubic law does not hold here"),
                        last)
        self.assertFalse(os.path.exists(os.path.join(self.work, "above_flow.h5")))
        r = self.solve(above, "above_flow.h5", 1e-3, "--flow", "reynolds")
        self.assert_exit(r, 0)
        self.assertIn("reynolds: outside its validity (forced by --flow reynolds", r.err)
        # The options move the thresholds (and the decision says so).
        r = self.solve(above, "above_opt.h5", 1e-3, "--aperture-slope-below", repr(1.2 * self.slope_below))
        self.assert_exit(r, 0)
        self.assertIn("(--reduced-reynolds-below, --aperture-slope-below)", r.err)
        r = self.solve(below, "below_opt.h5", 1e-3, "--aperture-slope-below", repr(0.8 * self.slope_below))
        self.assert_exit(r, 2)
        r = self.solve(below, "bad.h5", 1e-3, "--reduced-reynolds-below", "-1")
        self.assert_exit(r, 2)
        self.assertIn("--reduced-reynolds-below", r.err)


if __name__ == "__main__":
    unittest.main()

"""DFG 2D-2 (Schaefer & Turek 1996, Re 100, periodic) with solve-fluid --coupling cut and BDF2
(issue 18, acceptance 4; docs/fluid.md "DFG"). c_D(t), c_L(t) come from solve-fluid's
/results/force_history/cylinder, the periodic values from scripts/dfg_coefficients.py.

Always (15 s CPU together):
  * the extraction script on a synthetic signal of known frequency and amplitudes, sampled at
    33 samples per period with the peaks between samples;
  * the force history of a transient run: one row per step at /results/step_times, its last row
    /results/force, and a run restarted with --initial continues the same history;
  * DFG 2D-1 (Re 20) stepped to its steady state with large BDF2 steps (D/h = 5): c_D(t) settles
    within 1e-3 of the steady solve's c_D on the same mesh (the rest is the dt in the SUPG/PSPG
    tau).
Opt-in, FRACFSI_DFG_UNSTEADY=1 (about 15 min CPU): the periodic run of docs/fluid.md
(bench/fluid/dfg2d2.sh), c_D,max, c_L,max and St inside the published intervals widened by 5 %."""
import importlib.util
import json
import os
import sys
import unittest

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from fracfsi_test import BIN, SRC, check, datasets, finish, main, run, scratch  # noqa: E402

REF = json.load(open(os.path.join(SRC, "data", "reference", "dfg2d2.json")))
CYLINDER = os.path.join(SRC, "data", "meshes", "dfg_cylinder.msh")
spec = importlib.util.spec_from_file_location("dfg_coefficients", os.path.join(SRC, "scripts", "dfg_coefficients.py"))
dfg = importlib.util.module_from_spec(spec)
spec.loader.exec_module(dfg)
path = scratch("cut_dfg2d2")
S = REF["setup"]
FLOW = ["--coupling", "cut", "--density", S["density"], "--viscosity", S["viscosity"], "--no-slip", "top,bottom",
        "--flow", "navier-stokes", "--linear-solver", "umfpack"]


def box(cells_per_diameter):
    """Uniform quad box of the DFG channel, h = D / cells_per_diameter."""
    (lx, ly), d = S["channel"], S["cylinder_diameter"]
    out = path(f"box{cells_per_diameter}.h5")
    if not os.path.exists(out):
        h = d / cells_per_diameter
        run("box-mesh", "--size", f"{lx},{ly}", "--cells", f"{round(lx / h)},{round(ly / h)}", "-o", out)
    return out


def force_history(out):
    t, hist, final = datasets(out, "results/step_times", "results/force_history/cylinder", "results/force/cylinder")
    return t, hist, final


class Extraction(unittest.TestCase):
    def test_synthetic_signal(self):
        """St, c_D,max, c_L,max of c_L = 1.003 sin(2 pi f t + 0.3) + 0.01, c_D = 3.1 + 0.09 sin(4 pi f t + 0.7)."""
        f, dt = 3.0123, 0.01  # 33.2 samples per period: the peaks fall between samples
        t = np.arange(0.0, 2.5, dt)
        cl = 1.003 * np.sin(2 * np.pi * f * t + 0.3) + 0.01
        cd = 3.1 + 0.09 * np.sin(4 * np.pi * f * t + 0.7)
        v = dfg.periodic_values(t, cd, cl, periods=3, diameter=0.1, u_mean=1.0)
        print(json.dumps(v))
        # Tolerances 10x the measured errors; the sample maxima alone are off by 1.9e-4 (c_L) and 4.4e-5
        # (c_D), crossings without interpolation give St off by 6e-3.
        check(abs(v["strouhal"] / (0.1 * f) - 1) < 1e-4, f"St {v['strouhal']:.6f} vs {0.1 * f:.6f} (1e-4)")
        check(abs(v["c_L_max"] - 1.013) < 2e-5, f"c_L,max {v['c_L_max']:.6f} vs 1.013 (2e-5)")
        check(abs(v["c_L_min"] + 0.993) < 2e-5, f"c_L,min {v['c_L_min']:.6f} vs -0.993 (2e-5)")
        check(abs(v["c_D_max"] - 3.19) < 2e-5, f"c_D,max {v['c_D_max']:.6f} vs 3.19 (2e-5)")
        check(v["period_spread"] < 1e-3, f"period spread {v['period_spread']:.2e}")
        with self.assertRaises(ValueError):  # fewer full periods than asked
            dfg.periodic_values(t[:60], cd[:60], cl[:60], periods=3)
        lo, hi = dfg.widened(REF["published_intervals"]["c_D_max"])
        check(abs(lo - 3.059) < 1e-12 and abs(hi - 3.402) < 1e-12, f"widened c_D,max interval [{lo}, {hi}]")
        finish()


class ForceHistory(unittest.TestCase):
    def test_history_and_restart(self):
        """Re 20, D/h = 5, dt = 0.05: 4 steps straight vs 2 + 2 through --initial."""
        mesh = box(5)
        run_ = lambda steps, out, *extra: run("solve-fluid", mesh, "--solid", CYLINDER, *FLOW, "--parabolic-inflow",
                                             "left=0.3", "--time-step", "0.05", "--steps", steps, "--tolerance",
                                             "1e-8", *extra, "-o", path(out))
        run_(4, "h4.h5")
        run_(2, "h2.h5")
        run_(2, "h2b.h5", "--initial", path("h2.h5"))
        t4, f4, last4 = force_history(path("h4.h5"))
        check(f4.shape == (4, 2), f"force_history shape {f4.shape} (steps x dim)")
        check(np.allclose(t4, 0.05 * np.arange(1, 5), rtol=0, atol=1e-12), f"step_times {t4}")
        check(np.array_equal(f4[-1], last4), f"last history row {f4[-1]} is /results/force {last4}")
        check(abs(f4[0, 0] - f4[-1, 0]) > 1e-3 * abs(f4[-1, 0]), "the force changes over the steps")
        t, f = dfg.read_history([path("h2.h5"), path("h2b.h5")])
        check(np.allclose(t, t4, rtol=0, atol=1e-12), f"restarted step_times {t}")
        err = float(np.abs(f - f4).max() / np.abs(f4).max())
        check(err < 1e-10, f"restarted history vs straight run: {err:.2e} (1e-10)")
        finish()

    def test_steps_settle_on_the_steady_drag(self):
        """Re 20, D/h = 5: BDF2 with dt = 1 s (about four flow-throughs in 10 steps) settles on the
        steady c_D. The fixed point differs from the steady solve only through the dt in the SUPG/PSPG
        tau (measured: 4.7e-4 of c_D at dt = 1 s, 5.4e-5 at dt = 10 s)."""
        mesh = box(5)
        common = ["--solid", CYLINDER, *FLOW, "--parabolic-inflow", "left=0.3", "--tolerance", "1e-6"]
        run("solve-fluid", mesh, *common, "-o", path("steady5.h5"))
        run("solve-fluid", mesh, *common, "--time-step", "1", "--steps", 10, "-o", path("bdf5.h5"))
        (fs,) = datasets(path("steady5.h5"), "results/force/cylinder")
        t, hist, _ = force_history(path("bdf5.h5"))
        cd, _ = dfg.coefficients(hist, {**S, "u_mean": 0.2})
        cd_steady = fs[0] / (0.5 * S["density"] * 0.2 ** 2 * S["cylinder_diameter"])
        print("c_D(t):", " ".join(f"{c:.5f}" for c in cd), f"steady {cd_steady:.5f}")
        check(abs(cd[-1] / cd[-2] - 1) < 1e-5, f"settled: c_D {cd[-2]:.6f} -> {cd[-1]:.6f} in the last step (1e-5)")
        check(abs(cd[-1] / cd_steady - 1) < 1e-3, f"c_D(t = {t[-1]:g}) = {cd[-1]:.6f} vs steady {cd_steady:.6f} (1e-3)")
        check(abs(cd[0] / cd_steady - 1) > 1e-2, f"c_D after the first step {cd[0]:.4f} is away from it")
        finish()


class Periodic(unittest.TestCase):
    @unittest.skipUnless(os.environ.get("FRACFSI_DFG_UNSTEADY") == "1",
                         "opt-in: FRACFSI_DFG_UNSTEADY=1 (the periodic run, about 15 min CPU)")
    def test_periodic_coefficients(self):
        """bench/fluid/dfg2d2.sh (docs/fluid.md "DFG"): 4.5 s of flow, the last 3 periods."""
        import subprocess
        work = path("periodic")
        subprocess.run(["bash", os.path.join(SRC, "bench", "fluid", "dfg2d2.sh"), BIN, work], check=True)
        res = json.load(open(os.path.join(work, "dfg2d2.json")))
        for key, a in res["assessment"].items():
            lo, hi = a["widened"]
            check(a["inside_widened"], f"{key} = {a['value']:.4f} in [{lo:.4f}, {hi:.4f}] (published {a['published']})")
        check(res["period_spread"] < 0.01, f"periodic: the last periods differ by {res['period_spread']:.2e} (1e-2)")
        finish()


if __name__ == "__main__":
    main()

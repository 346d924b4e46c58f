#!/usr/bin/python3
"""synth-fracture: spectral slope vs fractal dimension, standard deviation, coherence of the two
surfaces across the mismatch length, (an)isotropy, determinism, clipping, exit codes.

Env: FRACFSI_BIN (tools), FRACFSI_TMP (scratch). Prints the measured figures."""
import os
import subprocess
import sys
import unittest

import h5py
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from fracfsi_test import check, finish  # noqa: E402

BIN = os.environ.get("FRACFSI_BIN", "build/bin")
TMP = os.path.join(os.environ.get("FRACFSI_TMP", "/tmp"), "geometry_synth")
os.makedirs(TMP, exist_ok=True)


def synth(name, *args):
    out = os.path.join(TMP, name + ".h5")
    cmd = [os.path.join(BIN, "synth-fracture"), "--quiet", "-o", out] + list(args)
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        raise AssertionError("synth-fracture failed: %s\n%s" % (" ".join(cmd), r.stderr))
    return out


def load(path):
    with h5py.File(path, "r") as f:
        pts = f["mesh/points"][:]
        up, lo, ap = f["fields/upper"][:], f["fields/lower"][:], f["fields/aperture"][:]
        res = {k: f["results"][k][()] for k in f["results"]}
        attrs = dict(f["surface"].attrs)
    nx, ny = (int(v) for v in attrs["grid"])
    dx, dy = (float(v) for v in attrs["spacing"])
    # node i + nx j  ->  array [j, i]
    assert np.allclose(pts[: nx, 0], np.arange(nx) * dx) and np.allclose(pts[::nx, 1], np.arange(ny) * dy)
    return dict(upper=up.reshape(ny, nx), lower=lo.reshape(ny, nx), aperture=ap.reshape(ny, nx),
                nx=nx, ny=ny, dx=dx, dy=dy, res=res, attrs=attrs)


def spectra(s):
    """DFT of the periodic samples: |F|^2 of each surface and the cross spectrum, with the frequencies."""
    fu = np.fft.fft2(s["upper"] - s["upper"].mean())
    fl = np.fft.fft2(s["lower"] - s["lower"].mean())
    qx = np.fft.fftfreq(s["nx"], d=s["dx"])
    qy = np.fft.fftfreq(s["ny"], d=s["dy"])
    QX, QY = np.meshgrid(qx, qy)
    valid = np.ones_like(QX, dtype=bool)
    valid[0, 0] = False
    if s["nx"] % 2 == 0:
        valid[:, s["nx"] // 2] = False   # Nyquist column is left empty by the synthesis
    if s["ny"] % 2 == 0:
        valid[s["ny"] // 2, :] = False
    return fu, fl, QX, QY, valid


def radial_psd_slope(s, which="upper"):
    fu, fl, QX, QY, valid = spectra(s)
    P = np.abs(fu if which == "upper" else fl) ** 2
    q = np.hypot(QX, QY)
    qmin = 4.0 / (s["nx"] * s["dx"])          # skip the few longest modes
    qmax = 0.8 * 0.5 / max(s["dx"], s["dy"])  # inside the Nyquist circle (full annuli)
    edges = np.geomspace(qmin, qmax, 31)
    qc, pc = [], []
    for a, b in zip(edges[:-1], edges[1:]):
        m = valid & (q >= a) & (q < b)
        if m.sum() >= 4:
            qc.append(np.sqrt(a * b))
            pc.append(P[m].mean())
    slope, _ = np.polyfit(np.log(qc), np.log(pc), 1)
    return slope


def coherence_by_wavelength(s, nbins=40):
    fu, fl, QX, QY, valid = spectra(s)
    q = np.hypot(QX, QY)
    lam = np.where(q > 0, 1.0 / np.where(q > 0, q, 1), np.inf)
    qmax = 0.5 / max(s["dx"], s["dy"])
    edges = np.geomspace(1.0 / qmax, s["nx"] * s["dx"] / 2, nbins + 1)
    out = []
    for a, b in zip(edges[:-1], edges[1:]):
        m = valid & (lam >= a) & (lam < b)
        if m.sum() < 8:
            continue
        cross = np.sum(fu[m] * np.conj(fl[m]))
        coh = np.abs(cross) ** 2 / (np.sum(np.abs(fu[m]) ** 2) * np.sum(np.abs(fl[m]) ** 2))
        out.append((np.sqrt(a * b), coh, int(m.sum())))
    return out


def directional_ratio(s, beta, R):
    """Compensated PSD P q^beta near the qy axis over that near the qx axis, measured / expected."""
    fu, _, QX, QY, valid = spectra(s)
    P = np.abs(fu) ** 2
    q = np.hypot(QX, QY)
    theta = np.arctan2(np.abs(QY), np.abs(QX))
    band = valid & (q > 4.0 / (s["nx"] * s["dx"])) & (q < 0.4 / max(s["dx"], s["dy"]))
    sx = band & (theta < np.radians(10))
    sy = band & (theta > np.radians(80))
    model = (R ** 2 * np.cos(theta) ** 2 + np.sin(theta) ** 2) ** (-beta / 2)
    meas = (P * q ** beta)[sy].mean() / (P * q ** beta)[sx].mean()
    expect = model[sy].mean() / model[sx].mean()
    return meas, expect


def main():
    # 1. Slope of the radially averaged PSD -> fractal dimension, for three dimensions.
    sigma = 1e-3
    for D in (2.2, 2.5, 2.8):
        s = load(synth("iso_D%.1f" % D, "--size", "0.1,0.1", "--grid", "256,256", "--fractal-dimension", str(D),
                       "--roughness-std", str(sigma), "--mismatch-length", "0.01", "--transition-length", "0.005",
                       "--mean-aperture", "5e-4", "--seed", "7"))
        for which in ("upper", "lower"):
            slope = radial_psd_slope(s, which)
            D_fit = (8 + slope) / 2
            check(abs(D_fit - D) <= 0.05, "D=%.1f %s: PSD slope %.4f -> fitted D %.4f (|err| %.4f <= 0.05)"
                  % (D, which, slope, D_fit, abs(D_fit - D)))
        for which in ("upper", "lower"):
            err = abs(np.std(s[which]) - sigma) / sigma
            check(err <= 0.02, "D=%.1f %s: std %.6e m, relative error %.2e <= 2%%" % (D, which, np.std(s[which]), err))

    # 2. Coherence of the two surfaces across the mismatch length (LM = 10 mm, LT = 5 mm).
    s = load(os.path.join(TMP, "iso_D2.5.h5"))
    coh = coherence_by_wavelength(s)
    above = [c for lam, c, n in coh if lam >= 0.02]
    below = [c for lam, c, n in coh if lam <= 0.004]
    check(len(above) >= 2 and min(above) > 0.99,
          "coherence at wavelengths >= 2 LM: min %.6f (> 0.99, %d bins)" % (min(above), len(above)))
    check(len(below) >= 5 and np.mean(below) < 0.05 and max(below) < 0.15,
          "coherence at wavelengths <= 0.4 LM: mean %.4f (< 0.05), max %.4f (< 0.15), %d bins"
          % (np.mean(below), max(below), len(below)))
    trans = [(lam, c) for lam, c, n in coh if 0.0075 < lam < 0.0125]
    print("     coherence in the transition band:", ", ".join("%.1f mm: %.2f" % (1e3 * l, c) for l, c in trans))
    check(all(0.0 <= c <= 1.0 + 1e-12 for _, c, _ in coh), "coherence within [0, 1]")

    # 3. Isotropy at ratio 1, anisotropy when asked (R = 2: P(0,q)/P(q,0) = R^(8-2D)).
    beta = 8 - 2 * 2.5
    meas, expect = directional_ratio(s, beta, 1.0)
    check(abs(meas / expect - 1) < 0.05, "R=1: directional PSD ratio y/x %.4f (expected %.4f, isotropic)" % (meas, expect))
    sa = load(synth("aniso", "--size", "0.1,0.1", "--grid", "256,256", "--anisotropy", "2", "--seed", "7",
                    "--roughness-std", str(sigma)))
    meas, expect = directional_ratio(sa, beta, 2.0)
    check(abs(meas / expect - 1) < 0.05 and meas > 4,
          "R=2: directional PSD ratio y/x %.4f (expected %.4f, R^(8-2D) = %.1f on the axes)" % (meas, expect, 2 ** beta))
    check(abs(np.std(sa["upper"]) - sigma) / sigma < 0.02, "R=2: std %.6e m" % np.std(sa["upper"]))

    # 4. Determinism: same seed -> identical dataset bytes; another seed -> other surfaces.
    args = ["--size", "0.05,0.03", "--grid", "100,61", "--seed", "42", "--mean-aperture", "2e-4"]
    a, b = synth("det_a", *args), synth("det_b", *args)
    with h5py.File(a, "r") as fa, h5py.File(b, "r") as fb:
        names = []
        fa.visit(lambda n: names.append(n) if isinstance(fa[n], h5py.Dataset) else None)
        same = all(fa[n][()].tobytes() == fb[n][()].tobytes() for n in names)
    check(same and len(names) > 5, "same seed: %d datasets byte-identical" % len(names))
    c = load(synth("det_c", *(args[:-3] + ["43", "--mean-aperture", "2e-4"])))
    check(not np.array_equal(c["upper"], load(a)["upper"]), "another seed gives another surface")
    # the same --seed with another --lower-seed shares the upper surface
    d = load(synth("det_d", *(args + ["--lower-seed", "99"])))
    check(np.array_equal(d["upper"], load(a)["upper"]) and not np.array_equal(d["lower"], load(a)["lower"]),
          "--lower-seed changes only the lower surface")

    # 5. Clipping: aperture = max(upper - lower, 0); contact fraction and mean aperture as reported.
    t = load(a)
    gap = t["upper"] - t["lower"]
    check(np.array_equal(t["aperture"], np.maximum(gap, 0)), "aperture = max(upper - lower, 0)")
    cf = np.mean(gap <= 0)
    check(abs(t["res"]["contact_fraction"] - cf) < 1e-12 and cf > 0,
          "contact fraction %.4f reported %.4f" % (cf, t["res"]["contact_fraction"]))
    check(abs(t["res"]["mean_aperture"] - t["aperture"].mean()) < 1e-15, "mean aperture %.4e m" % t["aperture"].mean())
    check(abs(gap.mean() - 2e-4) < 1e-12, "unclipped mean separation = --mean-aperture")
    check(os.path.exists(a[:-3] + ".xdmf"), "XDMF sidecar written")

    # 6. Bad input: exit 2 with one line naming the option.
    r = subprocess.run([os.path.join(BIN, "synth-fracture"), "--fractal-dimension", "3.5", "-o", os.path.join(TMP, "x.h5")],
                       capture_output=True, text=True)
    check(r.returncode == 2 and "fractal-dimension" in r.stderr and len(r.stderr.strip().splitlines()) == 1,
          "bad --fractal-dimension: exit %d, '%s'" % (r.returncode, r.stderr.strip()))

    finish()
    print("all synth-fracture checks passed")


class SynthFracture(unittest.TestCase):
    def test_synth_fracture(self):
        main()


if __name__ == "__main__":
    unittest.main()

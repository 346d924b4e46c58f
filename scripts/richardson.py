"""Richardson extrapolation and the grid convergence index of three grids.

The procedure of Celik, Ghia, Roache, Freitas, Coleman & Raad (2008), "Procedure for estimation and
reporting of uncertainty due to discretization in CFD applications", J. Fluids Eng. 130, 078001
(eqs. 1-10), which is Roache's GCI (Roache 1994, J. Fluids Eng. 116:405-413) with safety factor
Fs = 1.25 for three grids, generalised to non-constant refinement ratios by a fixed-point iteration
for the observed order p.

    gci3(h, f) -> dict     h: three representative cell sizes, f: the three solutions (any order)
"""
import math

SAFETY_FACTOR = 1.25  # Celik et al. 2008 (three or more grids)


def observed_order(r21, r32, e21, e32, iterations=200, tol=1e-12):
    """p of eqs. 3a-3c: p = |ln|e32/e21| + q(p)| / ln r21, q(p) = ln((r21^p - s)/(r32^p - s)),
    s = sign(e32/e21); a fixed-point iteration (q = 0 for a constant ratio). None if undefined."""
    if e21 == 0 or e32 == 0:
        return None
    s = math.copysign(1.0, e32 / e21)
    p = abs(math.log(abs(e32 / e21))) / math.log(r21)
    for _ in range(iterations):
        try:
            q = math.log((r21 ** p - s) / (r32 ** p - s))
        except (ValueError, ZeroDivisionError, OverflowError):
            return None
        p_new = abs(math.log(abs(e32 / e21)) + q) / math.log(r21)
        if abs(p_new - p) <= tol * max(1.0, p):
            return p_new
        p = p_new
    return p


def gci3(h, f):
    """Three-grid study of one quantity. Grids sorted fine (1) to coarse (3).

    Returns h, f (fine first), r21, r32, the convergence type by Celik's R = e21/e32 (monotone:
    0 < R < 1; oscillatory: R < 0; divergent: R >= 1), the observed order
    p, the extrapolated f_ext21 (eq. 4), the relative errors e_a21 and e_ext21 (eq. 5) and the fine
    grid's GCI21 = Fs e_a21 / (r21^p - 1) (eq. 6) with its band f1 (1 +- GCI21). Values that are not
    defined (a zero difference, a sequence that does not converge monotonically) are None."""
    pairs = sorted(zip(h, f))
    (h1, f1), (h2, f2), (h3, f3) = pairs
    r21, r32 = h2 / h1, h3 / h2
    e21, e32 = f2 - f1, f3 - f2
    out = {"h": [h1, h2, h3], "f": [f1, f2, f3], "r21": r21, "r32": r32, "safety_factor": SAFETY_FACTOR,
           "convergence": None, "observed_order": None, "extrapolated": None, "e_a21": None, "e_ext21": None,
           "gci21": None, "band": None}
    if e32 != 0:
        R = e21 / e32
        out["convergence"] = "monotone" if 0 < R < 1 else ("oscillatory" if R < 0 else "divergent")
    # Richardson extrapolation assumes the asymptotic range: monotone convergence only (Celik et al.
    # 2008: oscillatory or divergent sequences give no reliable order; reported as such, no band)
    if out["convergence"] != "monotone" or f1 == 0:
        return out
    p = observed_order(r21, r32, e21, e32)
    if p is None or not math.isfinite(p) or p <= 0:
        return out
    d = r21 ** p - 1.0
    f_ext = (r21 ** p * f1 - f2) / d
    e_a = abs(e21 / f1)
    gci = SAFETY_FACTOR * e_a / d
    out.update({"observed_order": p, "extrapolated": f_ext, "e_a21": e_a,
                "e_ext21": abs((f_ext - f1) / f_ext) if f_ext != 0 else None, "gci21": gci,
                "band": sorted([f1 * (1 - gci), f1 * (1 + gci)])})
    return out

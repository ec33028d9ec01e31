"""Grid convergence index (Roache; procedure of Celik et al., J. Fluids Eng. 130, 2008).

Three meshes, fine (1), medium (2), coarse (3), representative sizes
h = (A / N)^(1/2) in 2-D.  The apparent order p solves
    p = |ln|e32 / e21| + q(p)| / ln r21,  q(p) = ln((r21^p - s) / (r32^p - s)),  s = sign(e32 / e21)
with e21 = phi2 - phi1, e32 = phi3 - phi2.  Then the extrapolated value
phi_ext = (r21^p phi1 - phi2) / (r21^p - 1), the relative error e_a = |(phi1 - phi2) / phi1|
and GCI_fine = 1.25 e_a / (r21^p - 1).  Oscillatory convergence (s < 0) is flagged, and so
is divergence (|e21| > |e32|), which the absolute value in p would otherwise hide.
Used by the 2-D mesh study (cfd2d.gci_study) and the 3-D one (cfd3d.mesh_levels).
"""
from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass
class GCIResult:
    phi: tuple[float, float, float]      # fine, medium, coarse
    h: tuple[float, float, float]
    r21: float
    r32: float
    p: float
    phi_ext: float
    e_a21: float
    e_ext21: float
    gci_fine: float
    oscillatory: bool
    note: str = ""
    diverging: bool = False              # |e21| > |e32|: the finer step moves it more


def gci3(phi1: float, phi2: float, phi3: float, n1: int, n2: int, n3: int, area: float = 1.0,
         safety: float = 1.25) -> GCIResult:
    """GCI of a quantity on three grids with n1 > n2 > n3 cells (2-D)."""
    h1, h2, h3 = (math.sqrt(area / n) for n in (n1, n2, n3))
    return gci3_h(phi1, phi2, phi3, h1, h2, h3, safety)


def gci3_h(phi1: float, phi2: float, phi3: float, h1: float, h2: float, h3: float,
           safety: float = 1.25) -> GCIResult:
    """GCI of a quantity on three grids of representative cell sizes h1 < h2 < h3 (any
    dimension; e.g. the cell size at the wall where the grids differ)."""
    r21, r32 = h2 / h1, h3 / h2
    e21, e32 = phi2 - phi1, phi3 - phi2
    note = ""
    if e21 == 0.0 or e32 == 0.0:
        return GCIResult((phi1, phi2, phi3), (h1, h2, h3), r21, r32, math.nan, phi1, 0.0, 0.0, 0.0,
                         False, "identical values on two grids")
    s = math.copysign(1.0, e32 / e21)
    p = 2.0
    for _ in range(200):
        q = math.log((r21 ** p - s) / (r32 ** p - s)) if (r21 ** p - s) / (r32 ** p - s) > 0 else 0.0
        p_new = abs(math.log(abs(e32 / e21)) + q) / math.log(r21)
        if abs(p_new - p) < 1e-10:
            p = p_new
            break
        p = 0.5 * (p + p_new)
    if p > 8 or p < 0.3:
        note = f"apparent order {p:.2f} outside 0.3-8: the grids are not in the asymptotic range"
    rp = r21 ** p
    phi_ext = (rp * phi1 - phi2) / (rp - 1.0)
    e_a = abs((phi1 - phi2) / phi1) if phi1 != 0 else math.inf
    e_ext = abs((phi_ext - phi1) / phi_ext) if phi_ext != 0 else math.inf
    gci = safety * e_a / (rp - 1.0)
    diverging = abs(e21) > abs(e32)
    if diverging:
        note = "; ".join(n for n in (note, "diverging: the finer step changes it more than the coarser "
                                           "(not in the asymptotic range)") if n)
    return GCIResult((phi1, phi2, phi3), (h1, h2, h3), r21, r32, p, phi_ext, e_a, e_ext, gci, s < 0, note, diverging)

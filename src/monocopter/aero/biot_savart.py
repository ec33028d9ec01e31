"""Biot-Savart induced velocity of straight vortex segments (framework-free, numba).

No dependency on the rest of the package: plain float64 arrays in, arrays out.

A segment from a to b with circulation gamma (right-hand rule about a -> b)
induces at point p (Katz & Plotkin, Low-Speed Aerodynamics, eq. 10.115)

    v = gamma / (4 pi) * (r1 x r2) / |r1 x r2|^2 * r0 . (r1/|r1| - r2/|r2|),
    r0 = b - a, r1 = p - a, r2 = p - b.

It is singular on the segment's line; a viscous core regularises it by a factor
K(h) of the perpendicular distance h = |r1 x r2| / |r0|:

- CORE_NONE (0): K = 1 where |r1 x r2|^2 > eps |r0|^2 (else 0, the point is on the line);
- CORE_VATISTAS (1), n = 2:  K = h^2 / sqrt(rc^4 + h^4)
  (Vatistas, Kozel & Mih 1991; Bagai & Leishman 1993), so that
  v = gamma/(4 pi) (r1 x r2) r0.(...) / (|r0|^2 sqrt(rc^4 + h^4)) - no division by h;
- CORE_LAMB_OSEEN (2): K = 1 - exp(-1.25643 h^2 / rc^2)  (Lamb-Oseen; rc is the
  radius of peak swirl velocity).

rc is per segment, so core growth with wake age (wake.py) is the caller's choice.
All lengths in one consistent unit (m), gamma in m^2/s, velocity in m/s.
"""
from __future__ import annotations

import time

import numba
import numpy as np
from numba import njit, prange

CORE_NONE = 0
CORE_VATISTAS = 1
CORE_LAMB_OSEEN = 2
CORE_MODELS = {"none": CORE_NONE, "vatistas": CORE_VATISTAS, "lamb_oseen": CORE_LAMB_OSEEN}
LAMB_OSEEN_ALPHA = 1.25643  # rc^2 = 4 alpha nu t puts the Lamb-Oseen peak swirl at rc

_INV_4PI = 1.0 / (4.0 * np.pi)


@njit(inline="always", fastmath=True)
def _geometry(x, y, z, ax, ay, az, r0x, r0y, r0z, tiny):
    r1x = x - ax
    r1y = y - ay
    r1z = z - az
    # r2 = p - b = r1 - r0 (exactly 0 when p is the end node b: the same rounded difference)
    r2x = r1x - r0x
    r2y = r1y - r0y
    r2z = r1z - r0z
    cx = r1y * r2z - r1z * r2y
    cy = r1z * r2x - r1x * r2z
    cz = r1x * r2y - r1y * r2x
    c2 = cx * cx + cy * cy + cz * cz
    n1 = np.sqrt(r1x * r1x + r1y * r1y + r1z * r1z) + tiny
    n2 = np.sqrt(r2x * r2x + r2y * r2y + r2z * r2z) + tiny
    dot = (r0x * r1x + r0y * r1y + r0z * r1z) / n1 - (r0x * r2x + r0y * r2y + r0z * r2z) / n2
    return cx, cy, cz, c2, dot


@njit(inline="always", fastmath=True)
def _point_velocity(x, y, z, ax, ay, az, r0x, r0y, r0z, gamma, q1, q2, model, tiny, lo_alpha):
    """Velocity at one point (x, y, z) induced by all segments, times 4 pi.  q1, q2: the per-segment
    core terms of _segment_terms.  One inner loop per core model so that each vectorises."""
    n = ax.shape[0]
    ux = tiny - tiny
    uy = tiny - tiny
    uz = tiny - tiny
    if model == 1:
        for j in range(n):
            cx, cy, cz, c2, dot = _geometry(x, y, z, ax[j], ay[j], az[j], r0x[j], r0y[j], r0z[j], tiny)
            # h^2 = c2/r02, so K/c2 = 1/(r02 sqrt(rc^4 + h^4)) = 1/sqrt(r02^2 rc^4 + c2^2);
            # q1 = r02^2 rc^4 + tiny
            f = gamma[j] * dot / np.sqrt(q1[j] + c2 * c2)
            ux += f * cx
            uy += f * cy
            uz += f * cz
    elif model == 2:
        for j in range(n):
            cx, cy, cz, c2, dot = _geometry(x, y, z, ax[j], ay[j], az[j], r0x[j], r0y[j], r0z[j], tiny)
            h2 = c2 / q1[j]               # q1 = r02 + tiny, q2 = rc^2 + tiny
            f = gamma[j] * dot * (1 - np.exp(-lo_alpha * h2 / q2[j])) / (c2 + tiny)
            ux += f * cx
            uy += f * cy
            uz += f * cz
    else:
        for j in range(n):
            cx, cy, cz, c2, dot = _geometry(x, y, z, ax[j], ay[j], az[j], r0x[j], r0y[j], r0z[j], tiny)
            f = gamma[j] * dot / c2 if c2 > q1[j] else tiny - tiny   # q1 = line_eps r02
            ux += f * cx
            uy += f * cy
            uz += f * cz
    return ux, uy, uz


@njit(cache=True)
def _segment_terms(a, b, gamma, rc, origin, model, tiny, line_eps, proto):
    """Structure-of-arrays segment data in the kernel precision (proto's dtype), coordinates relative
    to origin: start (3, N), r0 = end - start (3, N), gamma, and the point-independent core terms
    q1, q2 (see _point_velocity), so the inner loop does not recompute them for every point."""
    n = a.shape[0]
    s = np.empty((3, n), proto.dtype)
    r0 = np.empty((3, n), proto.dtype)
    g = np.empty(n, proto.dtype)
    q1 = np.empty(n, proto.dtype)
    q2 = np.empty(n, proto.dtype)
    e = np.empty(3, proto.dtype)
    rcj = np.empty(1, proto.dtype)
    for j in range(n):
        for k in range(3):
            s[k, j] = a[j, k] - origin[k]
            e[k] = b[j, k] - origin[k]
            r0[k, j] = e[k] - s[k, j]
        g[j] = gamma[j]
        r02 = r0[0, j] * r0[0, j] + r0[1, j] * r0[1, j] + r0[2, j] * r0[2, j]
        rcj[0] = rc[j]            # the core radius in the kernel precision
        rc2 = rcj[0] * rcj[0]
        if model == 1:
            q1[j] = r02 * r02 * rc2 * rc2 + tiny
            q2[j] = 0
        elif model == 2:
            q1[j] = r02 + tiny
            q2[j] = rc2 + tiny
        else:
            q1[j] = line_eps * r02
            q2[j] = 0
    return s, r0, g, q1, q2


@njit(parallel=True, fastmath=True, cache=True)
def _induced(px, py, pz, ax, ay, az, r0x, r0y, r0z, gamma, q1, q2, model, tiny, lo_alpha, out):
    """Core loop on structure-of-arrays input (all float32 or all float64, so that the arithmetic
    stays in one precision; segments from _segment_terms); out (M, 3) float64 is overwritten.
    tiny and lo_alpha are passed in the input precision.  Points in parallel."""
    for i in prange(px.shape[0]):
        ux, uy, uz = _point_velocity(px[i], py[i], pz[i], ax, ay, az, r0x, r0y, r0z, gamma, q1, q2, model, tiny,
                                     lo_alpha)
        out[i, 0] = ux * _INV_4PI
        out[i, 1] = uy * _INV_4PI
        out[i, 2] = uz * _INV_4PI


SERIAL_MAX_POINTS = 64   # fewer points than this: one thread (a parallel launch costs ~10-50 us)
# Small calls run the same parallel kernel on ONE thread: a separate non-parallel @njit copy of the loop
# measured ~7x slower per evaluation (6 ns vs 0.8 ns, float32 Vatistas: its inner loop does not vectorise).


class _ThreadChooser:
    """Thread count for large calls: all of numba's threads or one, whichever has been faster lately
    (wall time per segment-point evaluation, averaged; the other is retried every EXPLORE calls).
    On an idle machine all threads win; when the cores are busy with other processes every parallel
    region waits for its slowest thread and one thread can be several times faster.  The same kernel
    runs either way and each point's sum runs on one thread, so results do not depend on the choice."""

    EXPLORE = 25

    def __init__(self):
        self.cost = {}      # threads -> seconds per evaluation
        self.seen = set()   # options called once (the first call may compile: not timed)
        self.calls = 0

    def pick(self, available: int) -> int:
        """Threads for the next call, 1 or `available` (numba's current setting, so that a caller's
        numba.set_num_threads is respected as the maximum)."""
        if available <= 1:
            return 1
        self.calls += 1
        options = (available, 1)
        for k in options:
            if k not in self.cost:
                return k
        best = min(options, key=self.cost.get)
        if self.calls % self.EXPLORE == 0:
            return options[1] if best == options[0] else options[0]
        return best

    def record(self, threads, seconds, evaluations):
        if threads not in self.seen:
            self.seen.add(threads)
            return
        c = seconds / max(evaluations, 1)
        old = self.cost.get(threads)
        self.cost[threads] = c if old is None else 0.5 * (old + c)


_choosers: dict[tuple, _ThreadChooser] = {}   # per (core model, precision)

_TINY = {np.float64: 1e-300, np.float32: 1e-30}
_PROTO = {np.float64: np.zeros(0, np.float64), np.float32: np.zeros(0, np.float32)}


@njit(cache=True)
def _point_terms(pts, origin, proto):
    """Points (M, 3) relative to origin as (3, M) in the kernel precision (proto's dtype)."""
    m = pts.shape[0]
    p = np.empty((3, m), proto.dtype)
    for i in range(m):
        for k in range(3):
            p[k, i] = pts[i, k] - origin[k]
    return p


def _per_segment(x, n):
    """x as a contiguous float64 (n,) array (a scalar is broadcast)."""
    if isinstance(x, np.ndarray) and x.shape == (n,) and x.dtype == np.float64 and x.flags.c_contiguous:
        return x
    return np.ascontiguousarray(np.broadcast_to(np.asarray(x, dtype=np.float64), (n,)))


def induced_velocity(points, seg_start, seg_end, gamma, core_radius, core_model="vatistas", precision="float64"):
    """Velocity [m/s] induced at points (M, 3) by segments seg_start -> seg_end (N, 3).

    gamma (N,) [m^2/s] circulation of each segment (right-hand rule about start -> end),
    core_radius (N,) or scalar [m], core_model "none" | "vatistas" | "lamb_oseen"
    (or its integer code).  precision "float64" or "float32" (about 3.5x faster on AVX-512,
    relative error ~1e-6; coordinates are taken relative to the first point before the cast, so
    far-away frames lose nothing).  Returns (M, 3) float64 in the frame of the inputs.
    """
    dtype = {"float64": np.float64, "float32": np.float32}[precision]
    pts = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    a = np.asarray(seg_start, dtype=np.float64).reshape(-1, 3)
    b = np.asarray(seg_end, dtype=np.float64).reshape(-1, 3)
    n = a.shape[0]
    out = np.zeros((pts.shape[0], 3))
    if pts.shape[0] == 0 or n == 0:
        return out
    origin = pts[0].copy() if dtype is np.float32 else np.zeros(3)
    g = _per_segment(gamma, n)
    rc = _per_segment(core_radius, n)
    model = CORE_MODELS[core_model] if isinstance(core_model, str) else int(core_model)
    tiny = dtype(_TINY[dtype])
    proto = _PROTO[dtype]
    p = _point_terms(pts, origin, proto)
    s, r0, g, q1, q2 = _segment_terms(a, b, g, rc, origin, model, tiny, dtype(1e-20 if dtype is np.float64 else 1e-12),
                                      proto)
    big = pts.shape[0] >= SERIAL_MAX_POINTS
    chooser = _choosers.setdefault((model, precision), _ThreadChooser()) if big else None
    previous = numba.get_num_threads()
    threads = chooser.pick(previous) if big else 1
    numba.set_num_threads(threads)
    t0 = time.perf_counter()
    _induced(p[0], p[1], p[2], s[0], s[1], s[2], r0[0], r0[1], r0[2], g, q1, q2, model, tiny, dtype(LAMB_OSEEN_ALPHA),
             out)
    if big:
        chooser.record(threads, time.perf_counter() - t0, pts.shape[0] * n)
    numba.set_num_threads(previous)
    return out

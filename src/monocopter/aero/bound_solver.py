"""The free wake's bound-circulation solve compiled with numba, for lifting elements whose
section model is one section table (tables/evaluator.py).

It is AeroModel._solve_bound_python (model.py) operation for operation - the same chord-Newton
iteration, finite-difference Jacobian, refresh rule, backtracking, lagged post-stall elements and
best-iterate fallback - in one compiled call per step instead of ~10 numpy-heavy Python calls
(each residual cost ~40 us of per-call overhead for 16 elements).  Results agree with the Python
iteration to round-off (tests/test_aero_bound_solver.py).

Units and frames as in model.py: velocities [m/s] in body axes, circulation [m^2/s], nu [m^2/s].
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from ..tables.evaluator import evaluate_into


@njit(cache=True)
def lifting_gamma(w, e_chord, e_normal, chord, delta, nu, data, alpha0, h, flap_axis, logre_axis):
    """Bound circulation 0.5 |W_s| c cl [m^2/s] of elements with air velocity w (n, 3) [m/s], body
    axes (model.AeroModel._lifting_gamma for one table).  Returns (gamma (n,))."""
    n = w.shape[0]
    speed = np.empty(n)
    alpha = np.empty(n)
    re = np.empty(n)
    for i in range(n):
        u = w[i, 0] * e_chord[i, 0] + w[i, 1] * e_chord[i, 1] + w[i, 2] * e_chord[i, 2]
        wz = w[i, 0] * e_normal[i, 0] + w[i, 1] * e_normal[i, 1] + w[i, 2] * e_normal[i, 2]
        speed[i] = math.hypot(u, wz)
        alpha[i] = math.atan2(wz, u)
        re[i] = speed[i] * chord[i] / nu
    cl = np.empty(n)
    cd = np.empty(n)
    cm = np.empty(n)
    evaluate_into(alpha, delta, re, data, alpha0, h, flap_axis, logre_axis, cl, cd, cm)
    out = np.empty(n)
    for i in range(n):
        out[i] = 0.5 * speed[i] * chord[i] * cl[i]
    return out


@njit(cache=True)
def _residual(G, w0, A_mat, active, e_chord, e_normal, chord, delta, nu, data, alpha0, h, flap_axis, logre_axis):
    nl = G.shape[0]
    vl = (A_mat @ G).reshape(nl, 3)
    gl = lifting_gamma(w0 + vl, e_chord, e_normal, chord, delta, nu, data, alpha0, h, flap_axis, logre_axis)
    f = np.empty(nl)
    for i in range(nl):
        f[i] = (gl[i] if active[i] else 0.0) - G[i]
    return f, vl, gl


@njit(cache=True)
def _newton_matrix(vl, gl, w0, A_ll, active, e_chord, e_normal, chord, delta, nu, data, alpha0, h, flap_axis,
                   logre_axis):
    """I - dGamma/dGamma (nl, nl) with the 3 velocity-derivative columns by forward differences."""
    nl = gl.shape[0]
    w = w0 + vl
    step = np.empty(nl)
    for i in range(nl):
        step[i] = 1e-6 * (math.sqrt(w[i, 0] ** 2 + w[i, 1] ** 2 + w[i, 2] ** 2) + 1e-3)
    D = np.empty((nl, 3))
    for k in range(3):
        wp = w.copy()
        for i in range(nl):
            wp[i, k] += step[i]
        gp = lifting_gamma(wp, e_chord, e_normal, chord, delta, nu, data, alpha0, h, flap_axis, logre_axis)
        for i in range(nl):
            D[i, k] = ((gp[i] - gl[i]) if active[i] else 0.0) / step[i]
    M = np.empty((nl, nl))
    for e in range(nl):
        for j in range(nl):
            s = D[e, 0] * A_ll[e, j, 0] + D[e, 1] * A_ll[e, j, 1] + D[e, 2] * A_ll[e, j, 2]
            M[e, j] = (1.0 if e == j else 0.0) - s
    return M


@njit(cache=True)
def _inverse_on(M, it):
    m = it.shape[0]
    S = np.empty((m, m))
    for a in range(m):
        for b in range(m):
            S[a, b] = M[it[a], it[b]]
    return np.ascontiguousarray(np.linalg.inv(S))


@njit(cache=True)
def _max_abs_on(f, it):
    err = 0.0
    for a in range(it.shape[0]):
        v = abs(f[it[a]])
        if v > err:
            err = v
    return err


@njit(cache=True)
def solve_bound_table(G0, w0, A_mat, A_ll, active, e_chord, e_normal, chord, delta, nu, data, alpha0, h,
                      flap_axis, logre_axis, tol, max_iter):
    """Gamma = 0.5 |W_s| c cl(W), W = w0 + A Gamma, for the lifting elements (model.AeroModel._solve_bound).

    G0 (nl,) start [m^2/s] (zero where not active); w0 (nl, 3) [m/s] air velocity without the bound
    rings; A_mat (3 nl, nl) and A_ll (nl, nl, 3) the bound rings' influence at the lifting elements;
    delta (nl,) flap [rad] per element.  Returns (Gamma (nl,), residual [m^2/s], lagged (nl,) bool)."""
    nl = G0.shape[0]
    G = G0.copy()
    f, vb, sl = _residual(G, w0, A_mat, active, e_chord, e_normal, chord, delta, nu, data, alpha0, h,
                          flap_axis, logre_axis)
    M = _newton_matrix(vb, sl, w0, A_ll, active, e_chord, e_normal, chord, delta, nu, data, alpha0, h,
                       flap_axis, logre_axis)
    lag = np.zeros(nl, np.bool_)
    n_it = 0
    for i in range(nl):
        lag[i] = active[i] and M[i, i] < 0.5
        if active[i] and not lag[i]:
            n_it += 1
    it = np.empty(n_it, np.int64)
    c = 0
    for i in range(nl):
        if active[i] and not lag[i]:
            it[c] = i
            c += 1
    Minv = _inverse_on(M, it) if n_it else np.zeros((0, 0))  # C order in both branches
    last = np.inf
    best_err = np.inf
    best_G, best_sl = G, sl
    f_new, sl_new = f, sl
    for _ in range(max_iter):
        err = _max_abs_on(f, it)
        if err < best_err:
            best_err, best_G, best_sl = err, G, sl
        gmax = 0.0
        for i in range(nl):
            gmax = max(gmax, abs(G[i]))
        if err <= tol * max(gmax, 1e-12):
            break
        if err > 0.1 * last:   # the chord matrix is refreshed when an iteration contracts by less than 10x
            Minv = _inverse_on(_newton_matrix(vb, sl, w0, A_ll, active, e_chord, e_normal, chord, delta, nu, data,
                                              alpha0, h, flap_axis, logre_axis), it)
        last = err
        fi = np.empty(n_it)
        for a in range(n_it):
            fi[a] = f[it[a]]
        di = Minv @ fi
        dG = np.zeros(nl)
        for a in range(n_it):
            dG[it[a]] = di[a]
        step = 1.0
        for _ in range(4):  # backtracking on the residual
            f_new, vb_new, sl_new = _residual(G + step * dG, w0, A_mat, active, e_chord, e_normal, chord, delta,
                                              nu, data, alpha0, h, flap_axis, logre_axis)
            if _max_abs_on(f_new, it) < err:
                break
            step *= 0.5
        # as in the Python iteration: after four failed trials the step taken is half the last trial's
        G, f, vb, sl = G + step * dG, f_new, vb_new, sl_new
    err = _max_abs_on(f, it)
    if err > best_err:
        err, G, sl = best_err, best_G, best_sl
    G = G.copy()
    for i in range(nl):
        if lag[i]:
            G[i] = sl[i]
    return G, err, lag


@njit(cache=True)
def solve_bound_step(w0_b, lifting, gamma_prev, min_speed_fraction, A, A_mat, A_ll, e_chord, e_normal, chord, delta,
                     nu, data, alpha0, h, flap_axis, logre_axis, tol, max_iter):
    """model.AeroModel._solve_bound in one call: the shedding (active) elements, solve_bound_table from
    the previous Gamma, and the bound rings' velocity at all elements.  w0_b (n, 3) [m/s] air velocity
    without the bound rings at all elements; A (n, nl, 3) the bound-ring influence; e_chord .. delta
    of the lifting elements.  Returns (W (n, 3), bound-ring velocity (n, 3), Gamma (nl,), residual,
    lagged (nl,), active (nl,))."""
    n, nl = w0_b.shape[0], lifting.shape[0]
    w0 = np.empty((nl, 3))
    u = np.empty(nl)
    speed = np.empty(nl)
    for i in range(nl):
        for k in range(3):
            w0[i, k] = w0_b[lifting[i], k]
        u[i] = w0[i, 0] * e_chord[i, 0] + w0[i, 1] * e_chord[i, 1] + w0[i, 2] * e_chord[i, 2]
        wz = w0[i, 0] * e_normal[i, 0] + w0[i, 1] * e_normal[i, 1] + w0[i, 2] * e_normal[i, 2]
        speed[i] = math.hypot(u[i], wz)
    # reversed-flow or nearly resting elements carry no bound vortex (model.py)
    limit = min_speed_fraction * max(speed.max(), 1e-12)
    active = np.empty(nl, np.bool_)
    G0 = np.empty(nl)
    for i in range(nl):
        active[i] = u[i] > 0 and speed[i] > limit
        G0[i] = gamma_prev[i] if active[i] else 0.0
    G, err, lag = solve_bound_table(G0, w0, A_mat, A_ll, active, e_chord, e_normal, chord, delta, nu, data, alpha0,
                                    h, flap_axis, logre_axis, tol, max_iter)
    vb = np.zeros((n, 3))
    for i in range(n):
        for j in range(nl):
            for k in range(3):
                vb[i, k] += A[i, j, k] * G[j]
    return w0_b + vb, vb, G, err, lag, active

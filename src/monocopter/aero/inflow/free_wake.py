"""Inflow 'free_wake': free vortex rings shed from the lifting lines (wake.py), with the bound
circulation solved each step against the wake's induced velocity (bound_solver.py).

Each lifting element carries a bound vortex ring (quarter chord -> trailing edge); the wake
lives in the inertial frame and moves with the local flow (wake plus bound rings plus wind),
or with a prescribed velocity.  The wake has state: step() gives the loads at time t with the
wake at t and then advances the wake to t + dt; loads() evaluates without changing it.  A
flight holds these loads over its step.
"""
from __future__ import annotations

import numpy as np
from numba import njit

from ..biot_savart import induced_velocity
from ..bound_solver import solve_bound_step
from ..wake import FreeWake, WakeSettings

NAME = "free_wake"


@njit(cache=True)
def bound_ring_segments(qc_i, te_i, left, right, gamma, rc_min, position_i, C_ib, v_cm_b, omega_b, dt):
    """The bound rings with nonzero circulation as segments (start, end, gamma, core radius), in the
    order qc edge, outboard, te edge, inboard (all elements per side); each core is
    max(rc_min, half the distance the segment's midpoint travels in dt) [m]: a bound vortex
    sweeping past a wake node in one step is sampled, not resolved, and an unsmoothed sample kicks
    the node at random (blade-vortex interaction).  The smoothing vanishes as dt -> 0."""
    nl = left.shape[0]
    nz = 0
    for e in range(nl):
        if gamma[e] != 0:
            nz += 1
    n = 4 * nz
    a = np.empty((n, 3))
    b = np.empty((n, 3))
    g = np.empty(n)
    rc = np.empty(n)
    c = 0
    for side in range(4):
        for e in range(nl):
            if gamma[e] == 0:
                continue
            for k in range(3):
                if side == 0:
                    a[c, k], b[c, k] = qc_i[left[e], k], qc_i[right[e], k]
                elif side == 1:
                    a[c, k], b[c, k] = qc_i[right[e], k], te_i[right[e], k]
                elif side == 2:
                    a[c, k], b[c, k] = te_i[right[e], k], te_i[left[e], k]
                else:
                    a[c, k], b[c, k] = te_i[left[e], k], qc_i[left[e], k]
            m = np.empty(3)
            for j in range(3):
                m[j] = 0.0
                for k in range(3):
                    m[j] += 0.5 * (a[c, k] + b[c, k] - 2 * position_i[k]) * C_ib[k, j]
            vx = v_cm_b[0] + (omega_b[1] * m[2] - omega_b[2] * m[1])
            vy = v_cm_b[1] + (omega_b[2] * m[0] - omega_b[0] * m[2])
            vz = v_cm_b[2] + (omega_b[0] * m[1] - omega_b[1] * m[0])
            g[c] = gamma[e]
            rc[c] = max(rc_min, 0.5 * np.sqrt(vx * vx + vy * vy + vz * vz) * dt)
            c += 1
    return a, b, g, rc


def rotation_about(axis_unit, angle):
    """Rodrigues rotation matrix by angle [rad] about a unit axis."""
    k = np.asarray(axis_unit, float)
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + np.sin(angle) * K + (1 - np.cos(angle)) * (K @ K)


class FreeWakeInflow:
    """The free wake of one AeroModel (its elements, section bank and air)."""

    def __init__(self, core, settings: WakeSettings | None = None):
        self.core = core
        els = core.elements
        if np.any(els.axisymmetric[els.lifting]):
            raise ValueError("free_wake: lifting elements cannot be disc-like (axisymmetric)")
        self.settings = settings or WakeSettings()
        self.wake = FreeWake(els, self.settings, core.nu)
        self.lift_index = np.ascontiguousarray(els.lifting, dtype=np.int64)
        nl = len(self.lift_index)
        self.t = 0.0
        self.position_i = np.zeros(3)
        self.C_ib = np.eye(3)
        self.gamma = np.zeros(nl)
        self.bound_residual = 0.0
        self.shedding = np.ones(nl, bool)
        self.lagged = np.zeros(nl, bool)
        self.A = self._bound_influence()
        self.A_ll = np.ascontiguousarray(self.A[self.lift_index])
        self.A_mat = np.ascontiguousarray(self.A_ll.transpose(0, 2, 1).reshape(3 * nl, nl))

    def _bound_influence(self):
        """A (n, n_lifting, 3): velocity at each element's control point per unit bound circulation
        of each lifting element's ring (body frame, constant: the rings move with the body)."""
        els, w = self.core.elements, self.wake
        nl = len(self.lift_index)
        A = np.zeros((els.n, nl, 3))
        z3 = np.zeros(3)
        for j in range(nl):
            unit = np.zeros(nl)
            unit[j] = 1.0
            a, b, g, rc = bound_ring_segments(els.nodes_qc_b, els.nodes_te_b, w.left, w.right, unit,
                                              float(w.rc_bound), z3, np.eye(3), z3, z3, 0.0)
            A[:, j] = induced_velocity(els.r_b, a, b, g, rc, self.settings.core_model)
        return A

    def _solve_bound(self, w0_b, flap, gamma_prev):
        """(W (n, 3), bound-ring velocity (n, 3), Gamma) for air velocity w0_b without the rings."""
        c = self.core
        w, vb, G, err, lagged, shedding = solve_bound_step(
            np.ascontiguousarray(w0_b, dtype=float), c.geom, c.bank, self.lift_index, float(flap), float(c.nu),
            np.ascontiguousarray(gamma_prev, dtype=float), float(self.settings.min_speed_fraction), self.A,
            self.A_mat, self.A_ll, 1e-8, 60)   # at most 60 Newton steps: on a table with several Re
        # (linear in ln Re between nodes, a kink at each) 15 stopped some tip elements 4 % short
        self.bound_residual, self.lagged, self.shedding = float(err), lagged, shedding
        return w, vb, G

    def _wake_velocity_b(self, position_i, C_ib, te_i):
        """Velocity induced by the shed wake (without the bound rings) at the elements, body frame;
        and the wake's segments."""
        els, sp = self.core.elements, self.settings
        seg = self.wake.segments(self.t, te_i, drop_zero=True)
        v = induced_velocity(position_i + els.r_b @ C_ib.T, *seg, sp.core_model, sp.precision) @ C_ib
        return v, seg

    def loads(self, v_cm_b, omega_b, flap, wind_b=None, position_i=None, C_ib=None):
        """Loads with the current wake (at time self.t, i.e. t + dt of the last step), seen from the
        pose predicted for that time by the last step unless position_i [m] and C_ib are given;
        nothing changes."""
        c = self.core
        pos = self.position_i if position_i is None else np.asarray(position_i, float)
        C = self.C_ib if C_ib is None else np.asarray(C_ib, float)
        te_i = pos + c.elements.nodes_te_b @ C.T
        v_w, _ = self._wake_velocity_b(pos, C, te_i)
        w0 = c.kinematic_air_velocity(v_cm_b, omega_b, wind_b)
        saved = (self.bound_residual, self.lagged, self.shedding)
        _, vb, _ = self._solve_bound(w0 + v_w, flap, self.gamma)
        self.bound_residual, self.lagged, self.shedding = saved
        return c.detail_loads(v_cm_b, omega_b, flap, wind_b, v_w + vb)

    def step(self, t, dt, position_i, C_ib, v_cm_b, omega_b, flap, wind_i=None):
        """Loads at time t [s] with the wake at t, then the wake advanced to t + dt [s]."""
        c, wk, sp = self.core, self.wake, self.settings
        els = c.elements
        position_i = np.asarray(position_i, float)
        C_ib = np.asarray(C_ib, float)
        v_cm_b = np.asarray(v_cm_b, float)
        omega_b = np.asarray(omega_b, float)
        wind = np.zeros(3) if wind_i is None else np.asarray(wind_i, float)
        wind_b = C_ib.T @ wind
        self.t = float(t)
        te_i = position_i + els.nodes_te_b @ C_ib.T
        v_w, seg = self._wake_velocity_b(position_i, C_ib, te_i)
        w0 = c.kinematic_air_velocity(v_cm_b, omega_b, wind_b)
        _, vb, G = self._solve_bound(w0 + v_w, flap, self.gamma)
        self.gamma = G
        out = c.detail_loads(v_cm_b, omega_b, flap, wind_b, v_w + vb)
        free = wk.free_points(te_i)
        rate = float(np.linalg.norm(omega_b))
        # pose at t + dt (constant rates over the step): for the corrector, and so that loads() without
        # a pose sees the wake and the body at the same time; the next step() overrides it
        pos_next = position_i + dt * (C_ib @ v_cm_b)
        C_next = C_ib @ rotation_about(omega_b / rate, rate * dt) if rate > 0 else C_ib
        if sp.convection == "free":
            n_t = wk.n_moving_targets()
            v_free = wk.with_far_velocity(self._free_velocity(free[:n_t], seg, position_i, C_ib, te_i, G, v_cm_b,
                                                              omega_b, dt) + wind)
            if sp.integration == "heun":
                # corrector: the velocity at the predicted points, the wake and the blades at t + dt
                # (the bound circulation held at G), averaged with the predictor's
                te_next = pos_next + els.nodes_te_b @ C_next.T
                p = wk.predicted(float(t), float(dt), te_i, G, v_free)
                seg_p = p.segments(float(t) + float(dt), te_next, drop_zero=True)
                moved = p.free_points(te_next)[wk.n_nodes:]          # this wake's free points, moved
                v_p = self._free_velocity(moved[:n_t], seg_p, pos_next, C_next, te_next, G, v_cm_b, omega_b,
                                          dt) + wind
                v_free = 0.5 * (v_free + wk.with_far_velocity(v_p))
        else:
            v_free = np.broadcast_to(wind + sp.prescribed_velocity_i, free.shape)
        speed = float(np.linalg.norm(C_ib @ v_cm_b - wind))
        wk.advance(float(t), float(dt), te_i, G, v_free, rate, speed)
        self.t = float(t) + float(dt)
        self.position_i, self.C_ib = pos_next, C_next
        return out

    def _free_velocity(self, points, seg, position_i, C_ib, te_i, G, v_cm_b, omega_b, dt):
        """Velocity [m/s] induced at the wake's free points by the wake segments seg and the bound rings
        of circulation G at the pose (position_i, C_ib), in one kernel call (inertial, without wind)."""
        els, wk, sp = self.core.elements, self.wake, self.settings
        qc_i = position_i + els.nodes_qc_b @ C_ib.T
        ba, bb, bg, brc = bound_ring_segments(qc_i, te_i, wk.left, wk.right, np.asarray(G, float),
                                              max(float(wk.rc_bound), float(wk.rc0)), position_i, C_ib,
                                              v_cm_b, omega_b, float(dt))
        a, b, g, rc = (np.concatenate([x, y]) for x, y in zip(seg, (ba, bb, bg, brc)))
        return induced_velocity(points, a, b, g, rc, sp.core_model, sp.precision)

    def reset(self):
        """Forget the wake and the bound circulation (impulsive start)."""
        self.wake.reset()
        self.gamma[:] = 0.0
        self.t = 0.0

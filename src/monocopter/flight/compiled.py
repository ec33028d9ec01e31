"""The flight step compiled with numba: one RK4 step of the 16-state flight equations for a
held command, with the compiled blade elements (fast_aero.py), the propeller, the flap
actuator and the flap's morphing terms.  It is the same model as Simulation.rhs (Python,
used for the free wake and for any other aerodynamic model); tests/test_scenarios.py
checks the two agree.  Used by Simulation when the aerodynamic model is a
FastBladeElementAero.
"""
from __future__ import annotations

import numba as nb
import numpy as np

from .fast_aero import uniform_inflow_loads


@nb.njit(cache=True)
def _cross(a, b):
    return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])


@nb.njit(cache=True)
def _skew(a):
    S = np.zeros((3, 3))
    S[0, 1], S[0, 2], S[1, 0], S[1, 2], S[2, 0], S[2, 1] = -a[2], a[1], a[2], -a[0], -a[1], a[0]
    return S


@nb.njit(cache=True)
def _quat_matrix(q):
    n = np.sqrt(q[0] ** 2 + q[1] ** 2 + q[2] ** 2 + q[3] ** 2)
    w, x, y, z = q[0] / n, q[1] / n, q[2] / n, q[3] / n
    C = np.empty((3, 3))
    C[0, 0], C[0, 1], C[0, 2] = 1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)
    C[1, 0], C[1, 1], C[1, 2] = 2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)
    C[2, 0], C[2, 1], C[2, 2] = 2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)
    return C


@nb.njit(cache=True)
def _parallel(m, r):
    P = -m * np.outer(r, r)
    rr = r @ r
    for i in range(3):
        P[i, i] += m * rr
    return P


@nb.njit(cache=True)
def flight_rhs(y, flap_cmd, prop_cmd, body, J, J_inv, g_i, prop, part, part_J, act, wind_i,
               r_b, e_c, e_s, e_n, chord, area, section, flap_gain, axisym, lifting, rho, nu, table, grid,
               disc_area, guess):
    """(dy/dt (16,), aero force_b, aero moment_b, [inflow, slope]) -- see Simulation.rhs for the
    model; guess = [inflow, slope] warm start of the inflow solve (fast_aero.uniform_inflow_loads).

    body = [mass]; prop = [px, py, pz, ax, ay, az, spin, k_T, k_Q, I_r, has_prop];
    part = [m_p, hx, hy, hz, ax, ay, az, cx, cy, cz, has_part]; part_J = flap inertia about its CM;
    act = [omega_n, zeta, motor_tau, max_flap]."""
    q = y[6:10]
    v = y[3:6]
    om = y[10:13]
    C = _quat_matrix(q)
    d = y[13]
    wind_b = C.T @ wind_i
    Fa, Ma, vi, sl = uniform_inflow_loads(v, om, d, wind_b, r_b, e_c, e_s, e_n, chord, area, section, flap_gain,
                                          axisym, lifting, rho, nu, table, grid, disc_area, guess[0], guess[1])
    dy = rigid_rhs(y, flap_cmd, prop_cmd, Fa, Ma, body, J, J_inv, g_i, prop, part, part_J, act)
    return dy, Fa, Ma, np.array([vi, sl])


@nb.njit(cache=True)
def rigid_rhs(y, flap_cmd, prop_cmd, Fa, Ma, body, J, J_inv, g_i, prop, part, part_J, act):
    """dy/dt (16,) for given aerodynamic force Fa [N] and moment Ma [N m about the CM] (body axes):
    rigid body, propeller, flap actuator and motor, the flap's morphing terms (Simulation.rhs;
    parameters as in flight_rhs)."""
    m = body[0]
    q = y[6:10]
    v = y[3:6]
    om = y[10:13]
    C = _quat_matrix(q)
    d, dd, w = y[13], y[14], y[15]
    cmd = min(max(flap_cmd, -act[3]), act[3])
    ddd = act[0] * act[0] * (cmd - d) - 2.0 * act[1] * act[0] * dd
    wdot = (prop_cmd - w) / act[2]
    F = Fa.copy()
    M = Ma.copy()
    if prop[10] > 0:
        pos = prop[0:3]
        ax = prop[3:6]
        Fp = prop[7] * w * abs(w) * ax
        F += Fp
        M += _cross(pos, Fp) - prop[6] * prop[8] * w * abs(w) * ax
        h = prop[6] * prop[9] * w * ax
        hdot = prop[6] * prop[9] * wdot * ax
        M -= _cross(om, h) + hdot
    g_b = C.T @ g_i
    dy = np.empty(16)
    moving = part[10] > 0 and (d != 0.0 or dd != 0.0 or ddd != 0.0)
    if not moving:
        vdot = F / m + g_b - _cross(om, v)
        wd = J_inv @ (M - _cross(om, J @ om))
    else:
        mp = part[0]
        hinge = part[1:4]
        a = part[4:7]
        c0 = part[7:10]
        K = _skew(a)
        R = np.eye(3) + np.sin(d) * K + (1.0 - np.cos(d)) * (K @ K)
        c = R @ c0
        wr = dd * a
        wrd = ddd * a
        rp = hinge + c
        vp = _cross(wr, c)
        ap = _cross(wrd, c) + _cross(wr, _cross(wr, c))
        Jc = R @ part_J @ R.T
        W = _skew(wr)
        Jc_dot = W @ Jc - Jc @ W
        r0 = hinge + c0
        Jm = J - (part_J + _parallel(mp, r0)) + (Jc + _parallel(mp, rp))
        Jm = 0.5 * (Jm + Jm.T)
        J_dot = Jc_dot - mp * (np.outer(vp, rp) + np.outer(rp, vp))
        rv = 2.0 * mp * (rp @ vp)
        for i in range(3):
            J_dot[i, i] += rv
        h_rel = mp * _cross(rp, vp) + Jc @ wr
        h_rate = mp * _cross(rp, ap) + Jc_dot @ wr + Jc @ wrd
        r = mp * (rp - r0) / m
        rd = mp * vp / m
        rdd = mp * ap / m
        rhs_f = F + m * g_b - m * _cross(om, v) - m * rdd - 2.0 * m * _cross(om, rd) - m * _cross(om, _cross(om, r))
        rhs_m = (M + m * _cross(r, g_b) - _cross(om, Jm @ om) - J_dot @ om - m * _cross(r, _cross(om, v))
                 - _cross(om, h_rel) - h_rate)
        S = _skew(r)
        A = np.zeros((6, 6))
        for i in range(3):
            A[i, i] = m
            for j in range(3):
                A[i, 3 + j] = -m * S[i, j]
                A[3 + i, j] = m * S[i, j]
                A[3 + i, 3 + j] = Jm[i, j]
        b = np.empty(6)
        b[:3] = rhs_f
        b[3:] = rhs_m
        sol = np.linalg.solve(A, b)
        vdot = sol[:3]
        wd = sol[3:]
    dy[0:3] = C @ v
    dy[3:6] = vdot
    # dq/dt = 1/2 q * (0, omega)
    dy[6] = 0.5 * (-q[1] * om[0] - q[2] * om[1] - q[3] * om[2])
    dy[7] = 0.5 * (q[0] * om[0] + q[2] * om[2] - q[3] * om[1])
    dy[8] = 0.5 * (q[0] * om[1] - q[1] * om[2] + q[3] * om[0])
    dy[9] = 0.5 * (q[0] * om[2] + q[1] * om[1] - q[2] * om[0])
    dy[10:13] = wd
    dy[13] = dd
    dy[14] = ddd
    dy[15] = wdot
    return dy


@nb.njit(cache=True)
def _end_of_step(yn, act):
    """After an RK4 step: the flap's hard stop (act[3] the deflection limit) and the
    attitude quaternion back to unit length."""
    if act[3] > 0 and abs(yn[13]) > act[3]:
        yn[13] = act[3] if yn[13] > 0 else -act[3]
        yn[14] = 0.0
    n = np.sqrt(yn[6] ** 2 + yn[7] ** 2 + yn[8] ** 2 + yn[9] ** 2)
    if n > 0 and np.isfinite(n):
        yn[6:10] = yn[6:10] / n
    return yn


@nb.njit(cache=True)
def rk4_flight_step(y, dt, flap_cmd, prop_cmd, body, J, J_inv, g_i, prop, part, part_J, act, wind_i,
                    r_b, e_c, e_s, e_n, chord, area, section, flap_gain, axisym, lifting, rho, nu, table, grid,
                    disc_area, guess):
    """One RK4 step; returns (y_new, aero force and moment at the step start, [inflow, slope])."""
    k1, F1, M1, vi = flight_rhs(y, flap_cmd, prop_cmd, body, J, J_inv, g_i, prop, part, part_J, act, wind_i,
                                r_b, e_c, e_s, e_n, chord, area, section, flap_gain, axisym, lifting, rho, nu,
                                table, grid, disc_area, guess)
    k2, _, _, _ = flight_rhs(y + 0.5 * dt * k1, flap_cmd, prop_cmd, body, J, J_inv, g_i, prop, part, part_J, act,
                             wind_i, r_b, e_c, e_s, e_n, chord, area, section, flap_gain, axisym, lifting, rho, nu,
                             table, grid, disc_area, vi)
    k3, _, _, _ = flight_rhs(y + 0.5 * dt * k2, flap_cmd, prop_cmd, body, J, J_inv, g_i, prop, part, part_J, act,
                             wind_i, r_b, e_c, e_s, e_n, chord, area, section, flap_gain, axisym, lifting, rho, nu,
                             table, grid, disc_area, vi)
    k4, _, _, _ = flight_rhs(y + dt * k3, flap_cmd, prop_cmd, body, J, J_inv, g_i, prop, part, part_J, act,
                             wind_i, r_b, e_c, e_s, e_n, chord, area, section, flap_gain, axisym, lifting, rho, nu,
                             table, grid, disc_area, vi)
    yn = _end_of_step(y + (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4), act)
    return yn, F1, M1, vi


@nb.njit(cache=True)
def rk4_held_step(y, dt, flap_cmd, prop_cmd, Fa, Ma, body, J, J_inv, g_i, prop, part, part_J, act):
    """One RK4 step with the aerodynamic loads Fa, Ma held over the step (the free wake's flight
    loop, Simulation.run); flap hard stop and quaternion normalisation as in rk4_flight_step."""
    k1 = rigid_rhs(y, flap_cmd, prop_cmd, Fa, Ma, body, J, J_inv, g_i, prop, part, part_J, act)
    k2 = rigid_rhs(y + 0.5 * dt * k1, flap_cmd, prop_cmd, Fa, Ma, body, J, J_inv, g_i, prop, part, part_J, act)
    k3 = rigid_rhs(y + 0.5 * dt * k2, flap_cmd, prop_cmd, Fa, Ma, body, J, J_inv, g_i, prop, part, part_J, act)
    k4 = rigid_rhs(y + dt * k3, flap_cmd, prop_cmd, Fa, Ma, body, J, J_inv, g_i, prop, part, part_J, act)
    yn = _end_of_step(y + (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4), act)
    return yn


class CompiledFlight:
    """Packs a Simulation's parameters for rk4_flight_step."""

    def __init__(self, sim):
        a = sim.aero
        s = sim.s
        self.body = np.array([sim.params.mass])
        self.J = np.ascontiguousarray(sim.params.inertia)
        self.J_inv = np.ascontiguousarray(sim.params.inertia_inv)
        self.g_i = np.asarray(sim.params.gravity_i, float)
        p = sim.prop
        self.prop = np.zeros(11) if p is None else np.array(
            [*p.position_b, *p.axis_b, p.spin, p.k_thrust, p.k_torque, p.rotor_inertia, 1.0])
        part = sim.part
        self.part = np.zeros(11) if part is None else np.array(
            [part.mass, *part.hinge_b, *part.axis_b, *part.cm_offset_b, 1.0])
        self.part_J = np.zeros((3, 3)) if part is None else np.ascontiguousarray(part.inertia_cm_b)
        self.act = np.array([2 * np.pi * s.actuator_frequency, s.actuator_damping, s.motor_time_constant, sim.max_flap])
        self.wind_i = np.zeros(3) if s.wind_i is None else np.asarray(s.wind_i, float)
        self.aero = a
        self.v = np.array([a._v, a._slope]) if hasattr(a, "_slope") else np.zeros(2)

    def segment(self, y, t, dt, n, kind, ctrl, max_rate, max_speed):
        """run_segment with this flight's parameters: (y, t, rows (k, 31), status)."""
        a = self.aero
        rows = np.empty((n, 31))
        y, t, k, status, vi = run_segment(y, t, dt, n, kind, np.asarray(ctrl, float), self.body, self.J,
                                          self.J_inv, self.g_i, self.prop, self.part, self.part_J, self.act,
                                          self.wind_i, *a._geom, a._lifting, a.rho, a.nu, a._table, a._grid,
                                          a.disc_area, self.v, max_rate, max_speed, rows)
        if np.isfinite(vi[0]):
            self.v = vi
        return y, t, rows[:k], status

    def step_held(self, y, dt, flap_cmd, prop_cmd, Fa, Ma):
        """rk4_held_step with this flight's parameters (aerodynamic loads Fa [N], Ma [N m] held)."""
        return rk4_held_step(y, dt, float(flap_cmd), float(prop_cmd), np.asarray(Fa, float), np.asarray(Ma, float),
                             self.body, self.J, self.J_inv, self.g_i, self.prop, self.part, self.part_J, self.act)

    def step(self, y, dt, flap_cmd, prop_cmd):
        a = self.aero
        yn, F, M, vi = rk4_flight_step(y, dt, float(flap_cmd), float(prop_cmd), self.body, self.J, self.J_inv,
                                       self.g_i, self.prop, self.part, self.part_J, self.act, self.wind_i,
                                       *a._geom, a._lifting, a.rho, a.nu, a._table, a._grid, a.disc_area, self.v)
        if np.isfinite(vi[0]):
            self.v = vi
        return yn, F, M


@nb.njit(cache=True)
def history_row(t, y, flap_cmd, Fa, Ma):
    """One history row in simulation.COLUMNS order (see simulation.History)."""
    C = _quat_matrix(y[6:10])
    om = y[10:13]
    v_i = C @ y[3:6]
    om_i = C @ om
    rate = np.sqrt(om @ om)
    coning = 0.0
    feather = 0.0
    tilt = 0.0
    if rate > 0:
        coning = np.arcsin(min(max(om[1] / rate, -1.0), 1.0))
        feather = np.arctan2(-om[0] / rate, om[2] / rate)
        tilt = np.degrees(np.arccos(min(max(om_i[2] / rate, -1.0), 1.0)))
    phase = np.arctan2(-C[1, 0], -C[0, 0]) % (2.0 * np.pi)
    row = np.empty(31)
    row[0] = t
    row[1:4] = y[0:3]
    row[4:7] = v_i
    row[7:10] = om
    row[10:13] = om_i
    row[13:17] = y[6:10]
    row[17] = rate * 30.0 / np.pi
    row[18] = np.degrees(coning)
    row[19] = np.degrees(feather)
    row[20] = tilt
    row[21] = np.degrees(phase)
    row[22] = np.degrees(y[13])
    row[23] = np.degrees(flap_cmd)
    row[24] = y[15] * 30.0 / np.pi
    row[25:28] = Fa
    row[28:31] = Ma
    return row


@nb.njit(cache=True)
def attitude_matrix(q):
    """C_ib of a (not necessarily unit) quaternion."""
    return _quat_matrix(q)


@nb.njit(cache=True)
def _in_window(psi, start, end):
    two_pi = 2.0 * np.pi
    width = (end - start) % two_pi
    return (psi - start) % two_pi <= width


@nb.njit(cache=True)
def run_segment(y, t, dt, n, kind, ctrl, body, J, J_inv, g_i, prop, part, part_J, act, wind_i,
                r_b, e_c, e_s, e_n, chord, area, section, flap_gain, axisym, lifting, rho, nu, table, grid,
                disc_area, guess, max_rate, max_speed, rows):
    """n RK4 steps with a controller evaluated in compiled code (kind 0: constant, ctrl =
    [flap, prop_speed]; kind 1: cyclic, ctrl = [start, end, amplitude, collective, engage,
    release, prop_speed], controllers.CyclicControl).  Writes one history row per step into
    rows; stops early on a non-finite or runaway state.  Returns (y, t, steps done, status
    0 ok / 1 non-finite / 2 rate / 3 speed, inflow)."""
    vi = guess.copy()
    for k in range(n):
        if kind == 0:
            flap, w_cmd = ctrl[0], ctrl[1]
        else:
            w_cmd = ctrl[6]
            flap = 0.0
            if ctrl[4] <= t < ctrl[5]:
                C = _quat_matrix(y[6:10])
                psi = np.arctan2(-C[1, 0], -C[0, 0]) % (2.0 * np.pi)
                flap = ctrl[3] + (ctrl[2] if _in_window(psi, ctrl[0], ctrl[1]) else 0.0)
        y, F, M, v_new = rk4_flight_step(y, dt, flap, w_cmd, body, J, J_inv, g_i, prop, part, part_J, act, wind_i,
                                         r_b, e_c, e_s, e_n, chord, area, section, flap_gain, axisym, lifting, rho,
                                         nu, table, grid, disc_area, vi)
        if np.isfinite(v_new[0]):
            vi = v_new
        t = t + dt
        rows[k] = history_row(t, y, flap, F, M)
        status = 0
        finite = True
        for i in range(y.shape[0]):
            if not np.isfinite(y[i]):
                finite = False
        if not finite:
            status = 1
        elif y[10] ** 2 + y[11] ** 2 + y[12] ** 2 > max_rate ** 2:
            status = 2
        elif y[3] ** 2 + y[4] ** 2 + y[5] ** 2 > max_speed ** 2:
            status = 3
        if status != 0:
            return y, t, k + 1, status, vi
    return y, t, n, 0, vi

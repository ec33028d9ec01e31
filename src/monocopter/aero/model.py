"""The aerodynamic model: blade elements + inflow (none, quasi-steady momentum, or free wake).

    model = AeroModel(vehicle, inflow="free_wake")
    loads = model.step(t, dt, position_i, C_ib, v_cm_b, omega_b, flap)   # advances the wake
    loads = model.loads(v_cm_b, omega_b, flap)                           # no state change

Frames and signs (docs/aero.md): v_cm_b [m/s] is the CM velocity relative to
the ground in body axes, omega_b [rad/s] the body rates, C_ib the body ->
inertial rotation (x_i = position_i + C_ib r_b), flap [rad] positive trailing
edge down, wind [m/s] the undisturbed air velocity.  Element i sees the air
velocity W_i = wind + v_ind(r_i) - (v_cm + omega x r_i) (its velocity relative
to the air is -W_i, seed eq. 14).  Forces [N] and moments [N m] are about the
CM in body axes.  The wake lives in the inertial frame.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit

from ..sections.analytic import analytic_section, disc_plate
from ..sections.base import SectionModel
from ..vehicle.model import Air, Vehicle
from .biot_savart import induced_velocity
from .elements import (ElementSet, SectionLoads, cross, section_groups, section_loads, subset_elements,
                       vehicle_elements)
from .wake import FreeWake, WakeSettings

INFLOWS = ("none", "quasi_steady", "free_wake")


@dataclass
class AeroLoads:
    force_b: np.ndarray       # (3,) [N] about/at the CM, body frame
    moment_b: np.ndarray      # (3,) [N m] about the CM, body frame
    alpha: np.ndarray         # (n,) [rad] local angle of attack per element
    re: np.ndarray            # (n,) chord Reynolds number
    speed: np.ndarray         # (n,) [m/s] section-plane relative air speed
    air_velocity_b: np.ndarray  # (n, 3) [m/s] W_i, air velocity relative to the element (incl. induced)
    induced_b: np.ndarray     # (n, 3) [m/s] induced air velocity at the element
    cl: np.ndarray
    cd: np.ndarray
    cm: np.ndarray
    gamma: np.ndarray         # (n,) [m^2/s] bound circulation
    dF_b: np.ndarray          # (n, 3) [N] element forces
    r_b: np.ndarray           # (n, 3) [m] element force reference points (body, from the CM)


def default_section_models(els: ElementSet, vehicle: Vehicle | None) -> dict[str, SectionModel]:
    """The shipped CFD table of each section where tables/ has one (tables.registry), else the
    analytic model (sections/analytic.py); the disc as a circular plate.

    A table that exists but fails its checks raises TableError: never a silent fallback.
    """
    from ..tables.registry import section_model

    frac = vehicle.wing.flap.chord_fraction if vehicle is not None and vehicle.wing.flap is not None else 0.0
    out = {}
    for name in els.section_names:
        if name == "disc":
            cd = vehicle.disc.drag_coefficient if vehicle is not None and vehicle.disc is not None else 1.17
            out[name] = disc_plate(cd)
        else:
            table = section_model(name)
            out[name] = table if table is not None else analytic_section(name, frac)
    return out


@njit(cache=True)
def _wake_and_bound_segments(sa, sb, sg, src, qc_i, te_i, left, right, gamma, rc_bound, rc0, position_i, C_ib,
                             v_cm_b, omega_b, dt):
    """The segments the free points see: the wake's (sa, sb, sg, src) followed by the bound rings'
    with nonzero circulation (FreeWake.bound_segments order: qc edge, outboard, te edge, inboard),
    each bound core max(rc_bound, rc0, half the distance its midpoint travels in dt) [m]."""
    nw = sa.shape[0]
    nl = left.shape[0]
    nz = 0
    for e in range(nl):
        if gamma[e] != 0:
            nz += 1
    n = nw + 4 * nz
    a = np.empty((n, 3))
    b = np.empty((n, 3))
    g = np.empty(n)
    rc = np.empty(n)
    a[:nw] = sa
    b[:nw] = sb
    g[:nw] = sg
    rc[:nw] = src
    c = nw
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
            travel = np.sqrt(vx * vx + vy * vy + vz * vz)
            g[c] = gamma[e]
            rc[c] = max(max(rc_bound, rc0), 0.5 * travel * dt)
            c += 1
    return a, b, g, rc


def rotation_about(axis_unit, angle):
    """Rodrigues rotation matrix by angle [rad] about a unit axis."""
    k = np.asarray(axis_unit, float)
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + np.sin(angle) * K + (1 - np.cos(angle)) * (K @ K)


class AeroModel:
    """Blade-element aerodynamics with a selectable inflow model (module doc)."""

    def __init__(self, vehicle: Vehicle | ElementSet, section_models: dict[str, SectionModel] | None = None,
                 inflow: str = "quasi_steady", wake_settings: WakeSettings | None = None,
                 n_elements: int = 16, spacing: str = "uniform", air: Air | None = None,
                 tip_loss: bool = True, include_disc: bool = True):
        if inflow not in INFLOWS:
            raise ValueError(f"inflow must be one of {INFLOWS}, not {inflow!r}")
        if isinstance(vehicle, Vehicle):
            self.vehicle = vehicle
            self.elements = vehicle_elements(vehicle, n_elements, spacing, include_disc)
            self.air = air or vehicle.air
        else:
            self.vehicle = None
            self.elements = vehicle
            self.air = air or Air()
        els = self.elements
        models = default_section_models(els, self.vehicle)
        models.update(section_models or {})
        missing = [n for n in els.section_names if n not in models]
        if missing:
            raise ValueError(f"no section model for {missing}")
        self.section_models = [models[n] for n in els.section_names]
        self.inflow = inflow
        self.tip_loss = tip_loss
        self.rho, self.nu = self.air.density, self.air.kinematic_viscosity
        self.lifting = els.lifting
        self.settings = wake_settings or WakeSettings()
        self.wake = FreeWake(els, self.settings, self.nu) if inflow == "free_wake" else None
        self.t = 0.0
        self.position_i = np.zeros(3)
        self.C_ib = np.eye(3)
        self._gamma = np.zeros(len(self.lifting))
        self._v_qs = np.zeros(len(self.lifting))
        self.bound_residual = 0.0
        self.shedding = np.ones(len(self.lifting), bool)
        self.lagged = np.zeros(len(self.lifting), bool)
        self.bound_influence_b = self._bound_influence() if self.wake is not None else None
        self._lifting_sets: dict[int, tuple] = {}
        self._bound_ll_matrix = None
        # the bound-circulation iteration in one compiled call (bound_solver.py) when the lifting
        # elements use one section table; False forces the numpy iteration (same results to round-off)
        self.compiled_bound = True
        self._bound_args = None
        self._bound_geometry = None
        self._groups = None

    # ---- helpers ------------------------------------------------------------------------------
    def _bound_influence(self):
        """A (n, n_lifting, 3): velocity at each element's control point per unit bound circulation
        of each lifting element's bound ring (body frame, constant: the rings move with the body)."""
        els, w = self.elements, self.wake
        A = np.zeros((els.n, len(self.lifting), 3))
        unit = np.zeros(len(self.lifting))
        for j in range(len(self.lifting)):
            unit[:] = 0.0
            unit[j] = 1.0
            a, b, g, rc = w.bound_segments(els.nodes_qc_b, els.nodes_te_b, unit)
            keep = g != 0
            A[:, j] = induced_velocity(els.r_b, a[keep], b[keep], g[keep], rc[keep], self.settings.core_model)
        return A

    def _sections(self, w_b, flap) -> SectionLoads:
        if self._groups is None:
            self._groups = section_groups(self.elements, self.section_models)
        return section_loads(self.elements, w_b, flap, self.section_models, self.rho, self.nu, self._groups)

    def _lifting_gamma(self, w_ll, flap, copies: int = 1):
        """Bound circulation 0.5 |W_s| c cl [m^2/s] of the lifting elements only, for `copies` stacked
        velocity sets w_ll (copies * n_lifting, 3) [m/s] body frame (the Newton iteration's residual and
        finite differences in one call).  The arithmetic is that of section_loads (alpha, Re, flap,
        cl), without the forces it does not need."""
        sub = self._lifting_sets.get(copies)
        if sub is None:
            idx = np.tile(self.lifting, copies)
            els = subset_elements(self.elements, idx)
            groups = [(self.section_models[k], np.flatnonzero(els.section == k)) for k in range(len(self.section_models))]
            groups = [(m, ix) for m, ix in groups if len(ix)]
            sub = self._lifting_sets[copies] = (els, groups)
        els, groups = sub
        f = np.asarray(flap, float)
        if f.ndim:
            f = np.tile(np.broadcast_to(f, (self.elements.n,))[self.lifting], copies)
        if np.any(els.axisymmetric):
            return section_loads(els, w_ll, f, self.section_models, self.rho, self.nu).gamma
        u = np.einsum("ij,ij->i", w_ll, els.e_chord)
        wz = np.einsum("ij,ij->i", w_ll, els.e_normal)
        speed = np.hypot(u, wz)
        alpha = np.arctan2(wz, u)
        re = speed * els.chord / self.nu
        delta = els.flap_gain * f
        if len(groups) == 1:
            cl = groups[0][0].coefficients(alpha, delta, re)[0]
        else:
            cl = np.empty(els.n)
            for model, ix in groups:
                cl[ix] = model.coefficients(alpha[ix], delta[ix], re[ix])[0]
        return 0.5 * speed * els.chord * cl

    def _pack(self, sl: SectionLoads, w_b, v_ind_b) -> AeroLoads:
        force = sl.force_b.sum(axis=0)
        moment = (cross(sl.ref_b, sl.force_b) + sl.moment_b).sum(axis=0)
        return AeroLoads(force, moment, sl.alpha, sl.re, sl.speed, w_b, v_ind_b, sl.cl, sl.cd, sl.cm,
                         sl.gamma, sl.force_b, sl.ref_b)

    def _kinematic_air_velocity(self, v_cm_b, omega_b, wind_b):
        """Air velocity relative to each element without induction: wind - (v_cm + omega x r)."""
        w = -(np.asarray(v_cm_b, float) + cross(np.asarray(omega_b, float)[None, :], self.elements.r_b))
        if wind_b is not None:
            w = w + np.asarray(wind_b, float)
        return w

    # ---- inflow models --------------------------------------------------------------------------
    def _solve_bound(self, w0_b, flap, tol=1e-8, max_iter=15):
        """Solve Gamma = 0.5 |W_s| c cl(W) with W = w0 + A Gamma (free wake) by a chord-Newton
        iteration (Jacobian from finite differences at the start, refreshed if convergence stalls).

        Post-stall elements (dcl/dalpha < 0) can make the problem non-unique and Newton cycle; the
        iteration is then stopped after max_iter and the iterate with the smallest residual kept
        (self.bound_residual [m^2/s] records it).
        Returns (W (n, 3), velocity induced by the bound rings (n, 3), Gamma of the lifting elements)."""
        A = self.bound_influence_b
        ll = self.lifting
        els = self.elements
        # Elements in reversed flow (trailing edge first, near the spin axis of a monocopter) or
        # nearly at rest carry their 2-D load but no bound vortex: their 'trailing edge' wake would
        # be shed ahead of them and run over at once.  Their rings get zero strength, so the
        # vortex lattice stays closed.
        table = self._bound_table() if self.compiled_bound else None
        if table is not None:
            w, vb, G, err, self.lagged, self.shedding = self._solve_bound_compiled(w0_b, flap, table, tol, max_iter)
            self.bound_residual = float(err)
            self._gamma = G
            return w, vb, G
        u = np.sum(w0_b[ll] * els.e_chord[ll], axis=1)
        speed = np.hypot(u, np.sum(w0_b[ll] * els.e_normal[ll], axis=1))
        active = (u > 0) & (speed > self.settings.min_speed_fraction * max(speed.max(), 1e-12))
        self.shedding = active
        G = np.where(active, self._gamma, 0.0)

        G, err = self._iterate_bound_python(w0_b, flap, G, active, tol, max_iter)
        vb = np.einsum("ijk,j->ik", A, G)
        self.bound_residual = float(err)
        self._gamma = G
        return w0_b + vb, vb, G

    def _bound_table(self):
        """(data, alpha0, h, flap_axis, logre_axis) of the lifting elements' section table if they all
        use one TableSectionModel and none is disc-like, else None (the numpy iteration runs)."""
        if self._bound_args is None:
            from ..tables.evaluator import TableSectionModel
            ll = self.lifting
            models = {id(self.section_models[k]): self.section_models[k] for k in np.unique(self.elements.section[ll])}
            m = next(iter(models.values())) if len(models) == 1 else None
            ok = isinstance(m, TableSectionModel) and not np.any(self.elements.axisymmetric[ll])
            self._bound_args = (m.data, m.alpha0, m.h, m.flap_axis, m.logre_axis) if ok else False
        return self._bound_args or None

    def _solve_bound_compiled(self, w0_b, flap, table, tol, max_iter):
        """_solve_bound in one numba call (bound_solver.solve_bound_step, the same operations as the
        numpy path).  Returns (W, bound-ring velocity, Gamma, residual, lagged, shedding)."""
        from .bound_solver import solve_bound_step
        ll, els = self.lifting, self.elements
        if self._bound_ll_matrix is None:
            nl = len(ll)
            self._bound_ll_matrix = np.ascontiguousarray(self.bound_influence_b[ll].transpose(0, 2, 1).reshape(3 * nl, nl))
        if self._bound_geometry is None:
            self._bound_geometry = tuple(np.ascontiguousarray(x) for x in (
                self.bound_influence_b, self.bound_influence_b[ll], els.e_chord[ll], els.e_normal[ll], els.chord[ll],
                els.flap_gain[ll]))
        A, A_ll, ec, en, chord, gain = self._bound_geometry
        f = np.asarray(flap, float)
        if f.ndim:
            f = np.broadcast_to(f, (els.n,))[ll]
        delta = np.ascontiguousarray(np.broadcast_to(gain * f, (len(ll),)), dtype=float)
        return solve_bound_step(np.ascontiguousarray(w0_b, dtype=float), ll, np.ascontiguousarray(self._gamma, dtype=float),
                                float(self.settings.min_speed_fraction), A, self._bound_ll_matrix, A_ll, ec, en, chord,
                                delta, float(self.nu), *table, float(tol), int(max_iter))

    def _iterate_bound_python(self, w0_b, flap, G, active, tol, max_iter):
        """The chord-Newton iteration of _solve_bound in numpy (any section models); the reference
        of the compiled one (bound_solver.py).  Returns (Gamma (n_lifting,), residual [m^2/s])."""
        A = self.bound_influence_b
        ll = self.lifting
        nl = len(ll)
        A_ll = A[ll]
        # the iteration needs the bound rings' velocity at the lifting elements only: one (3 nl, nl)
        # matrix product per residual; all elements' velocity once, from the final Gamma
        if self._bound_ll_matrix is None:
            self._bound_ll_matrix = np.ascontiguousarray(A_ll.transpose(0, 2, 1).reshape(3 * nl, nl))
        A_mat = self._bound_ll_matrix
        w0_ll = w0_b[ll]

        def residual(G):
            vl = (A_mat @ G).reshape(nl, 3)
            gl = self._lifting_gamma(w0_ll + vl, flap)
            return np.where(active, gl, 0.0) - G, vl, gl

        def newton_matrix(vl, gl):
            w = w0_ll + vl
            h = 1e-6 * (np.linalg.norm(w, axis=1) + 1e-3)
            wp = np.tile(w, (3, 1))
            for k in range(3):
                wp[k * nl:(k + 1) * nl, k] += h
            gp = self._lifting_gamma(wp, flap, 3).reshape(3, nl)
            D = (np.where(active, gp - gl, 0.0) / h).T
            return np.eye(nl) - np.einsum("ek,ejk->ej", D, A_ll)

        f, vb, sl = residual(G)
        M = newton_matrix(vb, sl)
        # Post-stall elements (cl falling with alpha) whose self-coupling makes the problem near-singular
        # or non-unique are not iterated: their Gamma is updated once, explicitly, from the final
        # velocities (a lag within the step) - plain Newton cycles on them.
        lag = active & (np.diag(M) < 0.5)
        it = np.flatnonzero(active & ~lag)
        self.lagged = lag
        Minv = np.linalg.inv(M[np.ix_(it, it)]) if len(it) else np.zeros((0, 0))
        last = np.inf
        best = (np.inf, G, vb, sl)
        for _ in range(max_iter):
            err = np.abs(f[it]).max() if len(it) else 0.0
            if err < best[0]:
                best = (err, G, vb, sl)
            if err <= tol * max(np.abs(G).max(), 1e-12):
                break
            if err > 0.1 * last:   # refreshed when the chord iteration contracts by less than 10x per step
                Minv = np.linalg.inv(newton_matrix(vb, sl)[np.ix_(it, it)])
            last = err
            dG = np.zeros_like(G)
            dG[it] = Minv @ f[it]
            step = 1.0
            for _ in range(4):  # backtracking on the residual
                f_new, vb_new, sl_new = residual(G + step * dG)
                if np.abs(f_new[it]).max() < err:
                    break
                step *= 0.5
            G, f, vb, sl = G + step * dG, f_new, vb_new, sl_new
        err = np.abs(f[it]).max() if len(it) else 0.0
        if err > best[0]:
            err, G, vb, sl = best
        if np.any(lag):
            G = G.copy()
            G[lag] = sl[lag]
        return G, err

    def _quasi_steady(self, v_cm_b, omega_b, flap, wind_b, n_iter=40):
        """Annular momentum (BEMT) inflow per lifting element, Glauert's formula for edgewise flow.

        Thrust dT_i = dF_i . n (n = Omega/|Omega|) of element i balances the momentum flux of its
        annulus shared by n_blades lifting lines: dT = 4 pi rho r dr F v sqrt(U_e^2 + (V_c + v)^2) / B,
        v along -n, F Prandtl's tip loss; solved by bisection per element.  Disc-like elements get
        no induced velocity.  Returns the induced velocity (n, 3) [m/s] body frame."""
        els = self.elements
        v_ind = np.zeros((els.n, 3))
        omega = np.asarray(omega_b, float)
        rate = np.linalg.norm(omega)
        ll = self.lifting
        if rate < 1e-9 or len(ll) == 0:
            return v_ind
        n_hat = omega / rate
        w0 = self._kinematic_air_velocity(v_cm_b, omega_b, wind_b)
        U = -np.asarray(v_cm_b, float) + (np.asarray(wind_b, float) if wind_b is not None else 0.0)
        u_ax = U @ n_hat
        v_c = -u_ax                                     # climb speed along n
        u_e = np.linalg.norm(U - u_ax * n_hat)
        r = els.r_b[ll]
        r_perp = r - np.outer(r @ n_hat, n_hat)
        rad = np.linalg.norm(r_perp, axis=1)
        r_hat = r_perp / np.maximum(rad, 1e-12)[:, None]
        dr = els.width[ll] * np.maximum(np.abs(np.sum(els.e_span[ll] * r_hat, axis=1)), 0.3)
        r_tip = np.max(rad + 0.5 * dr)
        B = els.n_blades
        k_mom = 4.0 * np.pi * self.rho * rad * dr / B

        def f(v):
            w = w0.copy()
            w[ll] -= v[:, None] * n_hat
            thrust = self._sections(w, flap).force_b[ll] @ n_hat
            ax = v_c + v
            F = 1.0
            if self.tip_loss:
                sin_phi = np.maximum(np.abs(ax) / np.hypot(ax, rate * rad), 1e-3)
                F = 2.0 / np.pi * np.arccos(np.exp(-0.5 * B * (r_tip - rad) / (np.maximum(rad, 1e-9) * sin_phi)))
                F = np.maximum(F, 1e-3)
            return thrust - k_mom * F * v * np.sqrt(u_e ** 2 + ax ** 2)

        vmax = rate * r_tip + np.linalg.norm(U) + 1.0
        # Newton from the last solution (the usual case in a time loop: a few evaluations), with
        # a derivative by finite differences; bisection on [-vmax, vmax] where it does not converge.
        v = np.clip(self._v_qs[:len(ll)] if len(self._v_qs) >= len(ll) else np.zeros(len(ll)), -vmax, vmax)
        fv = f(v)
        h = 1e-7 * vmax
        for _ in range(8):
            if np.abs(fv).max() <= 1e-10 * (np.abs(k_mom).max() * vmax ** 2 + 1e-30):
                break
            slope = (f(v + h) - fv) / h
            step = np.where(slope < 0, -fv / np.where(slope < 0, slope, -1.0), 0.0)
            v = np.clip(v + step, -vmax, vmax)
            fv = f(v)
        bad = np.abs(fv) > 1e-8 * (np.abs(k_mom).max() * vmax ** 2 + 1e-30)
        if np.any(bad):
            lo = np.full(len(ll), -vmax)
            hi = np.full(len(ll), vmax)
            ok = (f(lo) > 0) & (f(hi) < 0)
            for _ in range(n_iter):
                mid = 0.5 * (lo + hi)
                pos = f(mid) > 0
                lo = np.where(pos, mid, lo)
                hi = np.where(pos, hi, mid)
            v = np.where(bad, np.where(ok, 0.5 * (lo + hi), 0.0), v)
        self._v_qs = v
        v_ind[ll] = -v[:, None] * n_hat
        return v_ind

    # ---- public API -----------------------------------------------------------------------------
    def _wake_segments(self, te_i):
        """The shed wake's net segments at time self.t without those of zero circulation (trailed
        between equal rings, non-shedding elements: they induce exactly nothing)."""
        return self.wake.segments(self.t, te_i, drop_zero=True)

    def _free_wake_velocity(self, position_i, C_ib, wind_i, extra_points_i=None):
        """Wake-induced velocity (without the bound rings) at the elements (body frame) and at
        extra points (inertial); the segments, for reuse."""
        els = self.elements
        te_i = position_i + els.nodes_te_b @ C_ib.T
        seg = self._wake_segments(te_i)
        pts = position_i + els.r_b @ C_ib.T
        if extra_points_i is not None:
            pts = np.concatenate([pts, extra_points_i])
        v = induced_velocity(pts, seg[0], seg[1], seg[2], seg[3], self.settings.core_model, self.settings.precision)
        return v[:els.n] @ C_ib, v[els.n:], te_i

    def loads(self, v_cm_b, omega_b, flap, wind_b=None, position_i=None, C_ib=None) -> AeroLoads:
        """Loads at a rigid-body state without changing any state.

        Free wake: the current wake (at time self.t, i.e. t + dt of the last step()), seen from the
        pose predicted for that time by the last step() unless position_i [m] and C_ib are given.  Quasi-steady: momentum inflow.  None: no induced velocity."""
        w0 = self._kinematic_air_velocity(v_cm_b, omega_b, wind_b)
        if self.inflow == "none":
            v_ind = np.zeros_like(w0)
            return self._pack(self._sections(w0, flap), w0, v_ind)
        if self.inflow == "quasi_steady":
            v_ind = self._quasi_steady(v_cm_b, omega_b, flap, wind_b)
            w = w0 + v_ind
            return self._pack(self._sections(w, flap), w, v_ind)
        pos = self.position_i if position_i is None else np.asarray(position_i, float)
        C = self.C_ib if C_ib is None else np.asarray(C_ib, float)
        v_w_b, _, _ = self._free_wake_velocity(pos, C, None)
        saved = self._gamma.copy()
        w, vb, _ = self._solve_bound(w0 + v_w_b, flap)
        self._gamma = saved
        return self._pack(self._sections(w, flap), w, v_w_b + vb)

    def step(self, t, dt, position_i, C_ib, v_cm_b, omega_b, flap, wind_i=None) -> AeroLoads:
        """Loads at time t [s] for the given state, then advance the wake to t + dt [s].

        position_i [m]: CM position, inertial; C_ib: body -> inertial rotation; wind_i [m/s]
        uniform wind, inertial.  The returned loads are those at time t (with the wake at t)."""
        position_i = np.asarray(position_i, float)
        C_ib = np.asarray(C_ib, float)
        wind_b = None if wind_i is None else C_ib.T @ np.asarray(wind_i, float)
        self.position_i, self.C_ib, self.t = position_i, C_ib, float(t)
        if self.inflow != "free_wake":
            return self.loads(v_cm_b, omega_b, flap, wind_b)
        els, wk = self.elements, self.wake
        w0 = self._kinematic_air_velocity(v_cm_b, omega_b, wind_b)
        te_i = position_i + els.nodes_te_b @ C_ib.T
        seg = self._wake_segments(te_i)
        sp = self.settings
        # the elements see the wake now; the wake's own points see it with the bound rings once
        # their circulation is solved, in one kernel call over all free points
        v_w_b = induced_velocity(position_i + els.r_b @ C_ib.T, *seg, sp.core_model, sp.precision) @ C_ib
        w, vb, G = self._solve_bound(w0 + v_w_b, flap)
        out = self._pack(self._sections(w, flap), w, v_w_b + vb)
        wind = np.zeros(3) if wind_i is None else np.asarray(wind_i, float)
        free = wk.free_points(te_i)
        if sp.convection == "free":
            qc_i = position_i + els.nodes_qc_b @ C_ib.T
            # The wake sees the bound rings with a core no smaller than the wake's own and than half
            # the distance the segment travels in one step: a bound vortex sweeping past a wake node
            # in one step is sampled, not resolved, and an unsmoothed sample kicks the node at random
            # (blade-vortex interaction of multi-bladed rotors).  The smoothing vanishes as dt -> 0.
            a, b, g, rc = _wake_and_bound_segments(*seg, qc_i, te_i, wk.left, wk.right, np.asarray(G, float),
                                                   float(wk.rc_bound), float(wk.rc0), position_i, C_ib,
                                                   np.asarray(v_cm_b, float), np.asarray(omega_b, float), float(dt))
            v_free = induced_velocity(free, a, b, g, rc, sp.core_model, sp.precision) + wind
        else:
            v_free = np.broadcast_to(wind + sp.prescribed_velocity_i, free.shape)
        wk.advance(float(t), float(dt), te_i, G, v_free, float(np.linalg.norm(omega_b)))
        self.t = float(t) + float(dt)
        # predicted pose at t + dt (constant rates over the step), so that loads() without a pose
        # sees the wake and the body at the same time; the next step() overrides it
        rate = float(np.linalg.norm(omega_b))
        self.position_i = position_i + dt * (C_ib @ np.asarray(v_cm_b, float))
        if rate > 0:
            self.C_ib = C_ib @ rotation_about(np.asarray(omega_b, float) / rate, rate * dt)
        return out

    def reset(self):
        """Forget the wake and warm starts (impulsive start)."""
        if self.wake is not None:
            self.wake.reset()
        self._gamma[:] = 0.0
        self.t = 0.0


def run_prescribed(model: AeroModel, omega_b, t_end: float, dt: float, v_cm_i=(0.0, 0.0, 0.0), flap=0.0,
                   wind_i=None, C_ib0=None, position0_i=(0.0, 0.0, 0.0)):
    """Prescribed motion: constant body rates omega_b [rad/s] and CM velocity v_cm_i [m/s] (inertial)
    from t = 0 to t_end [s] in steps dt [s].  C_ib0 defaults to a frame whose z is along omega (so the
    rotor disc is horizontal).  Returns (times (k,), list of AeroLoads at those times)."""
    from ..frames import body_to_wind, coning_feather
    omega_b = np.asarray(omega_b, float)
    rate, coning, feather = coning_feather(omega_b)
    # body_to_wind gives C_wb (body -> wind components): with the inertial frame = the wind frame
    # at t = 0, C_ib(0) = C_wb and Omega points along inertial +z
    C0 = body_to_wind(coning, feather) if C_ib0 is None else np.asarray(C_ib0, float)
    axis = omega_b / rate if rate > 0 else np.array([0.0, 0.0, 1.0])
    v_cm_i = np.asarray(v_cm_i, float)
    n = int(round(t_end / dt))
    times, out = np.arange(n) * dt, []
    for k in range(n):
        t = times[k]
        C_ib = C0 @ rotation_about(axis, rate * t)
        pos = np.asarray(position0_i, float) + v_cm_i * t
        out.append(model.step(t, dt, pos, C_ib, C_ib.T @ v_cm_i, omega_b, flap, wind_i))
    return times, out

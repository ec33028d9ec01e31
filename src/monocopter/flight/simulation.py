"""The simulation loop: it owns time.  Rigid body (dynamics/), aerodynamics, propeller,
flap actuator and controller, integrated by fixed-step RK4 with the step tied to the
rotation (steps_per_rev steps per revolution at the initial rate).

Flight state (16,) = rigid-body 13-state (dynamics/rigid_body.py) + [flap delta [rad],
d(delta)/dt [rad/s], propeller speed w [rad/s]].  The flap follows its command through a
second-order actuator (natural frequency, damping; clipped at the vehicle's limit), the
propeller speed through a first-order motor lag; both give the rates the morphing terms
(flap mass) and dh_prop/dt need.  The controller is sampled once per step (zero-order hold).

Aerodynamics: models with inflow 'quasi_steady' or 'none' are evaluated at every RK4
stage; a free wake is advanced once per step by model.step() and its loads are held over
the step's stages (the wake moves on the flight's clock, never on its own).

Guards: a non-finite state or a runaway (|Omega| or |v| beyond the limits) raises
SimulationError; the history recorded so far is attached to the exception (.history).
"""
from __future__ import annotations

import sys
import time
from dataclasses import dataclass, field

import numpy as np

from ..dynamics.morphing import flap_part
from ..dynamics.quaternion import quat_to_matrix
from ..dynamics.rigid_body import BodyParameters, State, state_derivative
from ..errors import SimulationError
from ..vehicle import mass_properties
from .compiled import attitude_matrix, history_row
from .controllers import Context, rotation_phase
from .propulsion import PropellerModel

N_STATE = 16
I_FLAP, I_FLAP_RATE, I_PROP = 13, 14, 15


@dataclass
class SimulationSettings:
    duration: float = 10.0            # [s]
    steps_per_rev: int = 36
    actuator_frequency: float = 40.0  # [Hz] flap actuator natural frequency
    actuator_damping: float = 0.7
    motor_time_constant: float = 0.02  # [s]
    record_every: int = 1
    max_rate: float = 2000.0          # [rad/s] runaway guard on |Omega|
    max_speed: float = 100.0          # [m/s] runaway guard on |v|
    morphing: bool = True             # include the flap's moving mass (eqs. 4-13)
    wind_i: np.ndarray | None = None  # [m/s] uniform wind, inertial
    progress: bool = False
    compiled: bool = True             # use the numba step (compiled.py) when the aero model allows it
    segments: bool = True             # and run whole segments in numba for controllers that allow it


COLUMNS = ["t", "x", "y", "z", "vx", "vy", "vz", "p", "q", "r", "wx_i", "wy_i", "wz_i",
           "q0", "q1", "q2", "q3", "rpm", "coning_deg", "feather_deg", "tilt_deg", "phase_deg",
           "flap_deg", "flap_cmd_deg", "prop_rpm", "Fx_b", "Fy_b", "Fz_b", "Mx_b", "My_b", "Mz_b"]


@dataclass
class History:
    """Time history, one row per recorded step (COLUMNS; SI units, angles in degrees where
    the name says so; x, y, z, vx.. inertial (z up), p, q, r body rates, w*_i inertial rates)."""
    columns: list = field(default_factory=lambda: list(COLUMNS))
    rows: list = field(default_factory=list)
    meta: dict = field(default_factory=dict)

    def array(self) -> np.ndarray:
        return np.array(self.rows, float).reshape(-1, len(self.columns))

    def __getitem__(self, name: str) -> np.ndarray:
        return self.array()[:, self.columns.index(name)]

    def to_csv(self, path) -> None:
        header = ",".join(self.columns)
        np.savetxt(path, self.array(), delimiter=",", header=header, comments="", fmt="%.9g")


class Simulation:
    """One flight: vehicle, aerodynamic model, controller and initial state."""

    def __init__(self, vehicle, aero, controller, y0_rigid: np.ndarray, prop_speed0: float,
                 trim_prop_speed: float, settings: SimulationSettings | None = None, flap0: float = 0.0):
        self.vehicle = vehicle
        self.s = settings or SimulationSettings()
        self.mp = mass_properties(vehicle)
        self.params = BodyParameters(self.mp.mass, self.mp.inertia)
        self.prop = PropellerModel.from_vehicle(vehicle, self.mp)
        self.part = flap_part(vehicle, self.mp) if self.s.morphing else None
        self.aero = aero
        self.controller = controller
        self.trim_prop_speed = trim_prop_speed
        self.max_flap = vehicle.wing.flap.max_deflection if vehicle.wing.flap is not None else 0.0
        self.free_wake = getattr(aero, "inflow", "") == "free_wake"
        y = np.zeros(N_STATE)
        y[:13] = y0_rigid
        y[I_FLAP] = flap0
        y[I_PROP] = prop_speed0
        self.y = y
        self.t = 0.0
        rate0 = float(np.linalg.norm(y0_rigid[State.W]))
        self.dt = 2.0 * np.pi / (max(rate0, 1.0) * self.s.steps_per_rev)
        self.history = History(meta={"dt_s": self.dt, "steps_per_rev": self.s.steps_per_rev})
        self._cmd = (flap0, prop_speed0)
        self._held_loads = None
        self._last_loads = (np.zeros(3), np.zeros(3))

    # ---------------------------------------------------------------- model pieces
    def _flap_accel(self, y, cmd):
        wn = 2.0 * np.pi * self.s.actuator_frequency
        d, dd = y[I_FLAP], y[I_FLAP_RATE]
        return wn * wn * (cmd - d) - 2.0 * self.s.actuator_damping * wn * dd

    def _aero_loads(self, t, y, C, flap):
        if self._held_loads is not None:
            return self._held_loads
        wind_b = None if self.s.wind_i is None else C.T @ self.s.wind_i
        L = self.aero.loads(y[State.V], y[State.W], flap, wind_b)
        return np.asarray(L.force_b, float), np.asarray(L.moment_b, float)

    def rhs(self, t, y):
        flap_cmd, prop_cmd = self._cmd
        cmd = float(np.clip(flap_cmd, -self.max_flap, self.max_flap))
        q = y[State.Q]
        C = quat_to_matrix(q / np.sqrt(q @ q))
        d, dd = y[I_FLAP], y[I_FLAP_RATE]
        ddd = self._flap_accel(y, cmd)
        w = y[I_PROP]
        wdot = (prop_cmd - w) / self.s.motor_time_constant
        Fa, Ma = self._aero_loads(t, y, C, d)
        F, M = Fa.copy(), Ma.copy()
        h = hdot = None
        if self.prop is not None:
            Fp, Mp, h, hdot = self.prop.loads(w, wdot)
            F += Fp
            M += Mp
        morph = None
        if self.part is not None and (d != 0.0 or dd != 0.0 or ddd != 0.0):
            morph = self.part.morphing_state(self.mp.mass, self.mp.inertia, d, dd, ddd)
        dy = np.empty(N_STATE)
        dy[:13] = state_derivative(y[:13], self.params, F, M, h, hdot, morph)
        dy[I_FLAP] = dd
        dy[I_FLAP_RATE] = ddd
        dy[I_PROP] = wdot
        self._last_loads = (Fa, Ma)
        return dy

    # ---------------------------------------------------------------- recording and guards
    def _context(self, t, y) -> Context:
        C = attitude_matrix(y[State.Q])
        return Context(t=t, r_i=y[State.R].copy(), v_i=C @ y[State.V], C_ib=C, omega_b=y[State.W].copy(),
                       psi=rotation_phase(C), trim_prop_speed=self.trim_prop_speed, max_flap=self.max_flap)

    def _record(self, t, y):
        Fa, Ma = self._last_loads
        self.history.rows.append(history_row(float(t), y, float(self._cmd[0]), np.asarray(Fa, float),
                                             np.asarray(Ma, float)))

    def _check(self, t, y):
        w, v = y[State.W], y[State.V]
        if np.isfinite(y).all() and w @ w <= self.s.max_rate ** 2 and v @ v <= self.s.max_speed ** 2:
            return
        problem = None
        if not np.all(np.isfinite(y)):
            bad = [n for n, ok in zip(["x", "y", "z", "u", "v", "w", "q0", "q1", "q2", "q3", "p", "q", "r",
                                       "flap", "flap_rate", "prop_speed"], np.isfinite(y)) if not ok]
            problem = f"non-finite state ({', '.join(bad)})"
        elif np.linalg.norm(y[State.W]) > self.s.max_rate:
            problem = f"runaway rotation |Omega| = {np.linalg.norm(y[State.W]):.3g} rad/s > {self.s.max_rate:g}"
        elif np.linalg.norm(y[State.V]) > self.s.max_speed:
            problem = f"runaway speed |v| = {np.linalg.norm(y[State.V]):.3g} m/s > {self.s.max_speed:g}"
        if problem:
            err = SimulationError(f"flight stopped at t = {t:.4f} s: {problem}; "
                                  f"{len(self.history.rows)} recorded steps kept")
            err.history = self.history
            raise err

    # ---------------------------------------------------------------- loop
    def _compiled(self):
        """The numba step (compiled.py) when the aerodynamics are the compiled blade elements."""
        if not self.s.compiled:
            return None
        from .fast_aero import FastBladeElementAero
        if not isinstance(self.aero, FastBladeElementAero):
            return None
        if getattr(self, "_compiled_flight", None) is None:
            from .compiled import CompiledFlight
            self._compiled_flight = CompiledFlight(self)
        return self._compiled_flight

    def _held_stepper(self):
        """The compiled RK4 step with held aerodynamic loads (compiled.rk4_held_step) for the free
        wake's loop: the same equations as rhs() (tests/test_scenarios.py)."""
        if not self.s.compiled:
            return None
        if getattr(self, "_held_flight", None) is None:
            from .compiled import CompiledFlight
            self._held_flight = CompiledFlight(self)
        return self._held_flight

    def _run_segments(self, compiled, spec, n, bar):
        """The whole loop in compiled code (controllers with compiled_spec), in chunks for the
        progress bar; same steps, commands and rows as the per-step loop."""
        kind, ctrl = spec
        chunk = max(1, n // 50)
        done = 0
        while done < n:
            m = min(chunk, n - done)
            y, t, rows, status = compiled.segment(self.y, self.t, self.dt, m, kind, ctrl,
                                                  self.s.max_rate, self.s.max_speed)
            self.y, self.t = y, t
            for j in range(len(rows)):
                k = done + j
                if (k + 1) % self.s.record_every == 0 or k == n - 1 or (status and j == len(rows) - 1):
                    self.history.rows.append(rows[j])
            done += len(rows)
            if len(rows):
                self._cmd = (rows[-1][23] * np.pi / 180.0, self._cmd[1])
            if status:
                self._check(self.t, self.y)
            if bar is not None:
                bar.update(done)

    def run(self, duration: float | None = None) -> History:
        T = self.s.duration if duration is None else duration
        n = int(np.ceil(T / self.dt - 1e-9))
        dt = self.dt
        wall0 = time.perf_counter()
        bar = _Progress(n) if self.s.progress else None
        self._cmd = self.controller.command(self._context(self.t, self.y))
        if not self.history.rows:
            self.rhs(self.t, self.y)  # fills the loads of the first record
            self._record(self.t, self.y)
        compiled = self._compiled()
        spec = getattr(self.controller, "compiled_spec", None) if compiled is not None else None
        n_total = n
        if spec is not None and self.s.segments:
            self._run_segments(compiled, spec(self.trim_prop_speed), n, bar)
            n = 0
        held = self._held_stepper() if self.free_wake else None
        for k in range(n):
            t, y = self.t, self.y
            self._cmd = self.controller.command(self._context(t, y))
            if compiled is not None:
                y, Fa, Ma = compiled.step(y, dt, self._cmd[0], self._cmd[1])
                self.t, self.y = t + dt, y
                self._last_loads = (Fa, Ma)
                self._check(self.t, y)
                if (k + 1) % self.s.record_every == 0 or k == n - 1:
                    self._record(self.t, y)
                if bar is not None:
                    bar.update(k + 1)
                continue
            if self.free_wake:
                C = quat_to_matrix(y[State.Q] / np.linalg.norm(y[State.Q]))
                L = self.aero.step(t, dt, y[State.R], C, y[State.V], y[State.W], y[I_FLAP], self.s.wind_i)
                self._held_loads = (np.asarray(L.force_b, float), np.asarray(L.moment_b, float))
                if held is not None:   # the loads are held over the step: the rigid-body RK4 compiled
                    y = held.step_held(y, dt, self._cmd[0], self._cmd[1], *self._held_loads)
                    self.t, self.y = t + dt, y
                    self._check(self.t, y)
                    if (k + 1) % self.s.record_every == 0 or k == n - 1:
                        self._last_loads = self._held_loads
                        self._record(self.t, y)
                    if bar is not None:
                        bar.update(k + 1)
                    continue
            k1 = self.rhs(t, y)
            loads1 = self._last_loads
            k2 = self.rhs(t + 0.5 * dt, y + 0.5 * dt * k1)
            k3 = self.rhs(t + 0.5 * dt, y + 0.5 * dt * k2)
            k4 = self.rhs(t + dt, y + dt * k3)
            y = y + (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
            lim = self.max_flap
            if lim > 0 and abs(y[I_FLAP]) > lim:   # hard stop of the flap
                y[I_FLAP] = np.sign(y[I_FLAP]) * lim
                y[I_FLAP_RATE] = 0.0
            y[State.Q] /= np.linalg.norm(y[State.Q]) if np.all(np.isfinite(y[State.Q])) else 1.0
            self.t, self.y = t + dt, y
            self._check(self.t, y)
            if (k + 1) % self.s.record_every == 0 or k == n - 1:
                self._last_loads = loads1 if self._held_loads is None else self._held_loads
                self._record(self.t, y)
            if bar is not None:
                bar.update(k + 1)
        if bar is not None:
            bar.close()
        wall = time.perf_counter() - wall0
        self.history.meta.update({"wall_s": wall, "simulated_s": n_total * dt,
                                  "realtime_factor": n_total * dt / wall if wall > 0 else float("inf")})
        return self.history


class _Progress:
    """A text progress bar on stderr (updates at most 50 times)."""

    def __init__(self, n: int, width: int = 40):
        self.n, self.width, self.last = max(n, 1), width, -1
        self.t0 = time.perf_counter()

    def update(self, k: int):
        frac = k / self.n
        tick = int(frac * 50)
        if tick == self.last:
            return
        self.last = tick
        fill = int(frac * self.width)
        el = time.perf_counter() - self.t0
        eta = el / frac - el if frac > 0 else 0.0
        sys.stderr.write(f"\r[{'#' * fill}{'.' * (self.width - fill)}] {100 * frac:5.1f}%  "
                         f"elapsed {el:6.1f} s  eta {eta:6.1f} s")
        sys.stderr.flush()

    def close(self):
        sys.stderr.write("\n")
        sys.stderr.flush()

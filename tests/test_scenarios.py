"""Flights (flight/): the inflow, the one flight loop, guards, user scenario files,
the CLI, and the seed's free-flight results (gust, cyclic) as tests."""
import json

import numpy as np
import pytest

from monocopter.cli import main
from monocopter.errors import InputError, SimulationError
from monocopter.aero.factory import make_aero
from monocopter.flight.controllers import in_window, rotation_phase
from monocopter.flight.reference_vehicle import REFERENCE_VEHICLE_YAML, reference_section_models, reference_vehicle
from monocopter.flight.scenarios import load_scenario, run_scenario
from monocopter.flight.trim import trim_hover
from monocopter.frames import omega_body, rot_z


@pytest.fixture(scope="module")
def setup():
    v = reference_vehicle()      # frozen samarai-v0 and its section table (flight/reference_vehicle.py, docs/dynamics.md)
    aero = make_aero(v, "uniform_momentum", reference_section_models())
    return v, aero, trim_hover(v, aero)


def test_uniform_momentum_inflow_satisfies_momentum(setup):
    """The flights' default inflow: one induced velocity v along -Omega_hat over the wing, with the
    wing's thrust = 2 rho A v^2 in hover (A the disc of the lifting elements)."""
    v, aero, tr = setup
    L = aero.loads(np.zeros(3), tr.omega_b, 0.0)
    n = tr.omega_b / np.linalg.norm(tr.omega_b)
    lift = aero.elements.lifting
    v_i = -L.induced_b @ n
    assert np.allclose(v_i, v_i[0], rtol=0, atol=1e-12) and v_i[0] > 0      # uniform, downwards
    T = L.dF_b[lift].sum(axis=0) @ n
    assert T > 0
    assert T == pytest.approx(2 * v.air.density * aero.params.disc_area * v_i[0] ** 2, rel=1e-6)


def test_rotation_phase_definition():
    # wing span (+y_b) at azimuth -45 deg: the leading edge (-x_b) points at +45 deg
    C = rot_z(np.radians(-45.0) - np.pi / 2)   # maps y_b to azimuth -45 deg
    assert np.degrees(rotation_phase(C)) == pytest.approx(45.0)
    assert in_window(np.radians(45.0), 0.0, np.pi / 2)
    assert not in_window(np.radians(135.0), 0.0, np.pi / 2)
    assert in_window(np.radians(5.0), np.radians(350.0), np.radians(20.0))


def test_nan_state_stops_with_clear_message_and_keeps_history(setup):
    """A state gone non-finite (here: planted after 0.2 s of hover) stops the flight with a message
    naming the bad components; the history up to the last finite step is kept."""
    from monocopter.flight.scenarios import build_simulation
    v, aero, tr = setup
    sim, _ = build_simulation(load_scenario("hover"), v, aero, duration=1.0, trim=tr)
    sim.run(0.2)
    n0 = len(sim.history.rows)
    sim.y[4] = np.nan
    with pytest.raises(SimulationError) as exc:
        sim.run(0.5)
    assert "non-finite state" in str(exc.value) and "v" in str(exc.value)
    hist = exc.value.history
    assert len(hist.rows) == n0 and np.all(np.isfinite(hist.array()))


def test_runaway_guard(setup):
    """A speed limit below what the gust flight reaches: the guard stops it and keeps the history."""
    from monocopter.flight.scenarios import build_simulation
    v, aero, tr = setup
    sim, _ = build_simulation(load_scenario("gust"), v, aero, duration=2.0, trim=tr)
    sim.s.max_speed = 0.3
    with pytest.raises(SimulationError) as exc:
        sim.run()
    assert "runaway speed" in str(exc.value)
    h = exc.value.history
    assert 10 < len(h.rows) < 1000 and np.hypot(h["vx"][-1], h["vy"][-1]) < 0.31


def test_user_scenario_files(tmp_path, setup):
    v, aero, tr = setup
    p = tmp_path / "mine.yaml"
    p.write_text("name: mine\nduration_s: 0.3\ncontrol:\n  type: schedule\n  time_s: [0, 0.1, 0.3]\n"
                 "  flap_deg: [0, 10, 10]\n  window_deg: [0, 180]\n")
    res = run_scenario(load_scenario(str(p)), v, aero=aero, trim=tr)
    f = res.history["flap_deg"]
    assert f.max() > 3.0 and f.min() > -1.0          # the actuator follows the windowed schedule
    p.write_text("name: hold\nduration_s: 0.3\ninitial: {position_m: [0, 0, 2]}\n"
                 "control: {type: altitude_hold, z_ref_m: 2.5, kp_deg_per_m: 20}\n")
    res = run_scenario(load_scenario(str(p)), v, aero=aero, trim=tr)
    assert res.history["flap_cmd_deg"][1] > 5.0       # below the reference: flap down, more lift
    p.write_text("name: bad\ncontrol: {type: cyclic, amplitude_deg: 90}\n")
    with pytest.raises(InputError, match="amplitude_deg"):
        load_scenario(str(p))
    p.write_text("name: bad\nduraton_s: 3\n")
    with pytest.raises(InputError, match="duraton_s"):
        load_scenario(str(p))


def test_cli_fly_writes_history_and_plots(tmp_path, capsys):
    out = tmp_path / "f"
    veh = tmp_path / "v0.yaml"
    veh.write_text(REFERENCE_VEHICLE_YAML)
    assert main(["fly", "hover", "--vehicle", str(veh), "--duration", "0.2", "--out", str(out), "--quiet"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["scenario"] == "hover" and summary["final"]["t"] == pytest.approx(0.2, abs=0.01)
    assert summary["simulated_s"] == pytest.approx(0.2, abs=0.01) and summary["realtime_factor"] > 0
    header = (out / "history.csv").read_text().splitlines()[0].split(",")
    assert {"t", "x", "y", "z", "p", "q", "r", "wx_i", "vx", "flap_deg"} <= set(header)
    for f in ("trajectory.png", "states.png", "summary.json"):
        assert (out / f).stat().st_size > 1000
    assert main(["fly", "nowhere.yaml", "--out", str(out)]) == 2


# ------------------------------------------------------------------ seed results (Figs. 11-15)

@pytest.fixture(scope="module")
def default_vehicle():
    """The shipped samarai.yaml (6 g wing at 15 deg incidence, 2 g keel ballast), its aero model
    (the shipped CFD table) and trim."""
    from monocopter.vehicle.loader import load_vehicle
    v = load_vehicle("samarai")
    aero = make_aero(v)
    return v, aero, trim_hover(v, aero)


GUST_DEFAULT_DURATION = 16.0


@pytest.fixture(scope="module")
def gust_default(default_vehicle):
    v, aero, tr = default_vehicle
    return run_scenario(load_scenario("gust"), v, aero=aero, trim=tr, duration=GUST_DEFAULT_DURATION).history


def test_gust_translates_in_y_sinks_and_curves_left(gust_default):
    """Seed Figs. 11-12, first second, on the shipped vehicle.  (samarai-v0 on the CFD table
    loses its spin in this gust, from 859 to 36 RPM in 6 s: docs/dynamics.md.)"""
    h = gust_default
    t = h["t"]
    early = t < 0.6
    assert h["y"][early][-1] > 0.1 and abs(h["x"][early][-1]) < h["y"][early][-1]   # pushed towards +y
    assert h["z"][early].min() < 1.0 - 0.005                                        # and it sinks
    # curving left: the horizontal velocity turns counter-clockwise seen from above
    i0, i1 = np.searchsorted(t, 0.3), np.searchsorted(t, 1.2)
    v0 = np.array([h["vx"][i0], h["vy"][i0]])
    v1 = np.array([h["vx"][i1], h["vy"][i1]])
    assert v0[0] * v1[1] - v0[1] * v1[0] > 0
    # the spin rate (body r) stays within 15 % while the vehicle translates (observed: +1.4 %)
    assert np.abs(h["r"] - h["r"][0]).max() < 0.15 * h["r"][0]


def test_gust_rights_itself_and_settles(gust_default, default_vehicle):
    """Seed Figs. 11-12 on the shipped vehicle: after the 10 deg tilt (no control, constant
    propeller speed) the tilt and the horizontal speed decay and the altitude settles.  The tilt
    decays at the rate of the linearised hover's least stable mode, the precession (docs/design.md:
    -0.041/s on the level-2 section table, uncalibrated): observed 2 s tilt envelope 5.45 deg at
    4-6 s to 3.64 deg at 14-16 s (-0.040/s), speed 0.35 -> 0.24 m/s, spin rate within 1 %."""
    h = gust_default
    t = h["t"]
    speed = np.hypot(h["vx"], h["vy"])
    windows = [(t > a) & (t <= a + 2.0) for a in np.arange(4.0, GUST_DEFAULT_DURATION - 1.99, 2.0)]
    tilt_env = [h["tilt_deg"][w].max() for w in windows]
    speed_env = [speed[w].max() for w in windows]
    assert np.all(np.diff(tilt_env) < 0) and np.all(np.diff(speed_env) < 0)   # steadily righting
    late = windows[-1]
    # the free flight's decay is the linear mode's: fit ln(envelope) against time
    from monocopter.flight.stability import hover_modes
    v, aero, tr = default_vehicle
    centres = np.arange(4.0, GUST_DEFAULT_DURATION - 1.99, 2.0) + 1.0
    rate = np.polyfit(centres, np.log(tilt_env), 1)[0]
    assert rate < 0 and rate == pytest.approx(hover_modes(v, aero, tr).max_growth_rate, rel=0.25)
    assert speed_env[-1] < 0.75 * speed_env[0]
    assert abs(h["vz"][late].mean()) < 0.05                                     # altitude settles
    assert np.abs(h["r"] - h["r"][0]).max() < 0.05 * h["r"][0]                  # no spin collapse
    # it curves left, as on samarai-v0: the horizontal velocity turns counter-clockwise
    i0, i1 = np.searchsorted(t, 0.3), np.searchsorted(t, 1.2)
    v0 = np.array([h["vx"][i0], h["vy"][i0]])
    v1 = np.array([h["vx"][i1], h["vy"][i1]])
    assert v0[0] * v1[1] - v0[1] * v1[0] > 0


def test_default_vehicle_hover_is_linearly_stable(default_vehicle):
    """Every eigenvalue of the shipped vehicle's hover (flight/stability.py) has a negative
    real part (observed: least stable -0.27/s); samarai-v0 (the tests' frozen vehicle) has an
    unstable precession mode (observed on the CFD table +1.62/s at an inertial frequency of
    -1.1 rad/s)."""
    from monocopter.flight.stability import hover_modes
    v, aero, tr = default_vehicle
    m = hover_modes(v, aero, tr)
    assert m.max_growth_rate < -0.01
    ref_v = reference_vehicle()
    ref = hover_modes(ref_v, make_aero(ref_v, "uniform_momentum", reference_section_models()))
    top = ref.eigenvalues[0]
    assert top.real > 0.5 and abs(ref.inertial_frequency(top)) < 3.0


def _samarai_variant(name, **changes):
    """The shipped samarai.yaml with some fields changed (dotted paths -> values)."""
    import yaml as _yaml
    from monocopter.paths import resolve_vehicle
    from monocopter.vehicle.loader import vehicle_from_dict
    with open(resolve_vehicle("samarai")) as fh:
        d = _yaml.safe_load(fh)
    for path, value in changes.items():
        *head, last = path.split(".")
        node = d
        for k in head:
            node = node[int(k)] if isinstance(node, list) else node[k]
        node[last] = value
    return vehicle_from_dict(d, name)


def test_previous_design_on_the_bubble_plateau_precesses_unstably():
    """Why the design changed when the CFD table shipped: the previous samarai.yaml (10 g wing at
    6.8 deg incidence, ballast 1 cm under the disc) trims on the table at 840 RPM with its outer
    sections at 2.3-3.4 deg, on the laminar-separation-bubble plateau of the NACA 4406 lift
    curve (2-5 deg, cl 0.42-0.53, lift slope 2/rad, a third of that near 0 deg), and its slow precession
    grows (observed +0.95/s at |Im| 86.5 rad/s, the spin rate 88 rad/s - a precession, not a
    wobble).  The shipped design works at 7-9 deg, on the steep branch above the bubble."""
    from monocopter.flight.stability import hover_modes
    v = _samarai_variant("previous-samarai", **{"wing.mass": 0.010, "wing.stations.twist_deg": [6.8] * 4,
                                                "point_masses.0.position": [0.0, -0.025, -0.010]})
    m = hover_modes(v)
    top = m.eigenvalues[0]
    assert top.real > 0.5
    assert abs(abs(top.imag) - m.spin_rate) < 0.1 * m.spin_rate      # a slow precession, not a wobble


@pytest.mark.xfail(strict=True, reason="on the CFD table a design past the lift peak does not wobble: with the "
                   "ballast 6 mm further forward (and a motor allowed 8000 rad/s, since the 6000 rad/s one cannot "
                   "hold it) the shipped vehicle trims at 472 RPM with its outer sections at 14.3-18.6 deg, past the "
                   "table's peak (cl 1.38 at 14 deg), and every mode is damped (least stable -0.19/s at 26 rad/s "
                   "body-frame, a damped nutation): the table's post-peak lift falls gently (1.38 -> 1.30 by "
                   "18 deg) and its drag slope is large, unlike the analytic section's stall (docs/dynamics.md)")
def test_design_past_the_lift_peak_wobbles():
    """The physics point of the analytic-section era: outer sections past the lift peak lose the
    feather motion's aerodynamic damping and the body's nutation grows (body-frame frequency
    far from the spin rate).  The variant trims past the table's peak (checked here, so the
    xfail is about the wobble, not about the trim)."""
    from monocopter.flight.stability import hover_modes
    v = _samarai_variant("past-peak-samarai", **{"point_masses.0.position": [-0.006, -0.025, -0.060],
                                                 "propeller.max_speed": 8000.0})
    aero = make_aero(v)
    tr = trim_hover(v, aero)
    L = aero.loads(tr.v_cm_b, tr.omega_b, 0.0)
    outer = aero.elements.r_b[:16, 1] > 0.09
    assert np.degrees(L.alpha[:16][outer]).min() > 14.0                  # past the peak at 14 deg
    m = hover_modes(v, aero, tr)
    top = m.eigenvalues[0]
    assert top.real > 0.5
    assert abs(abs(top.imag) - m.spin_rate) > 0.3 * m.spin_rate      # a wobble, not a slow precession


# The cyclic flight: phase window [0, 90] deg (wing sweeping through azimuths [-90, 0] deg).
CYCLIC_DURATION = 9.0


@pytest.fixture(scope="module")
def cyclic_flights(default_vehicle):
    """The shipped cyclic scenario on the shipped vehicle, and the same with the window turned
    by +90 deg (samarai-v0 on the CFD table has no stable hover to fly it from)."""
    v, aero, tr = default_vehicle
    out = {}
    for shift in (0.0, 90.0):
        sc = load_scenario("cyclic")
        sc.control = dict(sc.control)
        w = sc.control.get("window_deg", [0, 90])
        sc.control["window_deg"] = [w[0] + shift, w[1] + shift]
        sc.control["release_s"] = 100.0           # engaged to the end of this shortened run
        out[shift] = run_scenario(sc, v, aero=aero, trim=tr, duration=CYCLIC_DURATION).history
    return out


def _heading_deg(h, t0, t1):
    t = h["t"]
    i0, i1 = np.searchsorted(t, t0), np.searchsorted(t, t1)
    return np.degrees(np.arctan2(h["y"][i1] - h["y"][i0], h["x"][i1] - h["x"][i0])), i0, i1


def test_cyclic_flies_nearly_straight_after_the_transient(cyclic_flights):
    h = cyclic_flights[0.0]
    heading, i0, i1 = _heading_deg(h, 5.0, CYCLIC_DURATION)
    dist = np.hypot(h["x"][i1] - h["x"][i0], h["y"][i1] - h["y"][i0])
    assert dist > 0.5                                   # it goes somewhere
    # nearly straight: every 1 s leg within 40 deg of the mean heading
    for a in np.arange(5.0, CYCLIC_DURATION - 0.99, 1.0):
        leg, _, _ = _heading_deg(h, a, a + 1.0)
        assert abs((leg - heading + 180) % 360 - 180) < 40
    assert h["tilt_deg"][i0:i1].max() < 8.0


def test_cyclic_direction_follows_the_phase_window(cyclic_flights):
    """Turning the window by +90 deg turns the flight direction by +90 deg (the hover is
    axisymmetric about the vertical).  The direction itself is the gyroscopic one: the window
    flap adds lift where the span points during the window (phase centre psi_c, span azimuth
    psi_c - 90 deg); an upward force there is a moment along azimuth psi_c - 180 deg, and the
    spin axis (and with it the lift) tilts along the moment.  Observed -116 deg against the
    predicted -135 deg (the aerodynamic damping takes about 20 deg off the 90 deg lag)."""
    a, _, _ = _heading_deg(cyclic_flights[0.0], 5.0, CYCLIC_DURATION)
    b, _, _ = _heading_deg(cyclic_flights[90.0], 5.0, CYCLIC_DURATION)
    assert abs(((b - a) - 90.0 + 180) % 360 - 180) < 30
    w = load_scenario("cyclic").control["window_deg"]
    gyroscopic = 0.5 * (w[0] + w[1]) - 180.0
    assert abs((a - gyroscopic + 180) % 360 - 180) < 45


@pytest.mark.xfail(strict=True, reason="the seed's cyclic goes to (-1, 1, 0), azimuth 135 deg; the shipped "
                   "vehicle goes to -116 deg (109 deg away), close to the gyroscopic -135 deg its window "
                   "implies in our phase convention (docs/dynamics.md 'Rotation phase')")
def test_cyclic_direction_matches_the_seed(cyclic_flights):
    a, _, _ = _heading_deg(cyclic_flights[0.0], 5.0, CYCLIC_DURATION)
    assert abs((a - 135.0 + 180) % 360 - 180) < 90


def test_cyclic_returns_to_hover_after_release(default_vehicle):
    """Seed Figs. 13-15 on the shipped vehicle with the shipped cyclic.yaml (+10 deg flap in the
    window [0, 90] deg, -2.5 deg collective to hold altitude), engaged 1-10 s, then released.
    Observed: 0.3 m/s at about 1 deg tilt while engaged, mean vz 0.01 m/s; after release the
    speed and tilt decay (speed below 0.08 m/s and tilt about 1 deg from 14 s), the spin within
    1.1 %."""
    v, aero, tr = default_vehicle
    sc = load_scenario("cyclic")
    duration = 22.0
    h = run_scenario(sc, v, aero=aero, trim=tr, duration=duration).history
    t = h["t"]
    speed = np.hypot(h["vx"], h["vy"])
    heading, i0, i1 = _heading_deg(h, 5.0, sc.control["release_s"])
    # the cyclic moves it: 0.98 m from 5 s to the release on the level-2 section table (over 1 m on
    # level 0); without it the hover drifts by millimetres
    assert np.hypot(h["x"][i1] - h["x"][i0], h["y"][i1] - h["y"][i0]) > 0.8
    engaged = (t > 2.0) & (t < sc.control["release_s"])
    assert abs(h["vz"][engaged].mean()) < 0.05                                  # the collective holds altitude
    windows = [(t > a) & (t <= a + 2.0) for a in np.arange(sc.control["release_s"] + 2.0, duration - 1.99, 2.0)]
    tilt_env = [h["tilt_deg"][w].max() for w in windows]
    speed_env = [speed[w].max() for w in windows]
    assert np.all(np.diff(tilt_env) < 0) and np.all(np.diff(speed_env) < 0)   # returning to hover
    assert tilt_env[-1] < 2.0 and speed_env[-1] < 0.15
    assert abs(h["vz"][windows[-1]].mean()) < 0.05
    assert np.abs(h["r"] - h["r"][0]).max() < 0.05 * h["r"][0]


class _PerStep:
    """A controller without a compiled form: the loop then goes one step at a time."""
    def __init__(self, inner):
        self.inner = inner

    def command(self, ctx):
        return self.inner.command(ctx)


def test_compiled_segments_equal_the_per_step_loop(setup):
    """One loop, two ways through it: a cyclic flight run in compiled segments (the controller's
    compiled form) and one step at a time (its Python command()) give the same history, the
    flap (and its moving mass) active."""
    from monocopter.flight.scenarios import build_simulation
    v, aero, tr = setup
    out = []
    for per_step in (False, True):
        sc = load_scenario("cyclic")
        sc.control = dict(sc.control, engage_s=0.05)
        sim, _ = build_simulation(sc, v, make_aero(v, "uniform_momentum", reference_section_models()), duration=0.4,
                                  trim=tr)
        if per_step:
            sim.controller = _PerStep(sim.controller)
        out.append(sim.run().array())
    a, b = out
    assert a.shape == b.shape and np.abs(a[:, 22]).max() > 5.0      # the flap did move
    from monocopter.flight.simulation import COLUMNS
    rel = np.abs(a - b).max(axis=0) / np.maximum(np.abs(a).max(axis=0), 1e-3)
    tilt = COLUMNS.index("tilt_deg")          # arccos near zero tilt amplifies round-off: checked looser
    assert np.delete(rel, tilt).max() < 1e-9 and rel[tilt] < 1e-6


def test_free_wake_flight_runs_on_the_flight_clock(setup):
    """A short gust with the free vortex-ring wake (aero.model.AeroModel): the wake is first
    grown in hover (t < 0), the tilt applied at t = 0, and the wake advanced by the flight
    loop once per step on the flight's clock; the lift stays near the quasi-steady one."""
    v, aero_qs, tr = setup
    sc = load_scenario("gust")
    sc.inflow = "free_wake"
    sc.wake_warmup_turns = 0.5                        # 18 steps of hover before t = 0
    step = 2 * np.pi / tr.rate / 36
    res = run_scenario(sc, v, aero=make_aero(v, "free_wake", reference_section_models()), trim=tr, duration=8 * step)
    h = res.history
    t = h["t"]
    # the step follows the current rate (stepper.step_size): about 18 + 8 steps, each 2 pi / (36 |Omega|)
    # of the rate at its start, stretched by at most 1 % or shortened to land on t = 0 and the end
    assert 1 + 18 + 8 <= len(h.rows) <= 1 + 19 + 9 and np.all(np.isfinite(h.array()))
    assert t[0] == pytest.approx(-18 * step) and np.abs(t).min() < 1e-9
    ideal = 2 * np.pi / (36 * h["rpm"][:-1] * np.pi / 30)
    assert np.all(np.diff(t) <= 1.0101 * ideal) and np.median(np.diff(t) / ideal) == pytest.approx(1.0, abs=0.01)
    i0 = int(np.argmin(np.abs(t)))
    # the hover is trimmed with quasi-steady inflow, so under the young wake it drifts a little
    assert h["tilt_deg"][i0 - 1] < 2.0 and h["tilt_deg"][i0 + 1] == pytest.approx(10.0, abs=2.0)
    assert res.simulation.aero.t == pytest.approx(t[-1], abs=1e-9)      # wake clock = flight clock
    lift = h["Fz_b"][-1]
    assert 0.0 < lift < 2.0 * aero_qs.loads(tr.v_cm_b, tr.omega_b, 0.0).force_b[2]


class _ScaledSection:
    """A stand-in for a shipped table: any object with coefficients(alpha, flap, re)."""
    name = "naca4406"

    def __init__(self, inner, k):
        self.inner, self.k = inner, k

    def coefficients(self, alpha, flap, re):
        cl, cd, cm = self.inner.coefficients(alpha, flap, re)
        return self.k * cl, self.k * cd, self.k * cm


def test_flights_use_the_given_section_models(setup):
    """make_aero takes the section models (default: the shipped tables); the wing's loads scale
    with them, the disc's do not."""
    from monocopter.aero.factory import section_model_sources
    from monocopter.sections.analytic import analytic_section
    v = setup[0]
    frac = v.wing.flap.chord_fraction
    base = make_aero(v, "none", {"naca4406": analytic_section("naca4406", frac)})
    half = make_aero(v, "none", {"naca4406": _ScaledSection(analytic_section("naca4406", frac), 0.5)})
    nodisc = make_aero(v, "none", {"naca4406": _ScaledSection(analytic_section("naca4406", frac), 0.0)})
    om = omega_body(87.0, 0.01, 0.1)
    F0 = base.loads(np.zeros(3), om, 0.0).force_b
    Fh = half.loads(np.zeros(3), om, 0.0).force_b
    Fd = nodisc.loads(np.zeros(3), om, 0.0).force_b       # the disc alone
    assert np.allclose(Fh - Fd, 0.5 * (F0 - Fd), rtol=1e-3, atol=1e-7)
    assert section_model_sources(make_aero(v)) == {"naca4406": "table", "disc": "analytic"}
    assert section_model_sources(base)["naca4406"] == "analytic"

"""The calibration (monocopter.calibrate): the fit recovers known factors from synthetic CFD made
with them, the GP's std grows off the calibrated states and says so, bad input is one line."""
from __future__ import annotations

import json
import math
import warnings

import numpy as np
import pandas as pd
import pytest

from monocopter.aero.factory import make_aero
from monocopter.calibrate.apply import load_residual, outside_states
from monocopter.calibrate.correction import CorrectedModels, Correction
from monocopter.calibrate.fit import corrected_loads, fit, fit_correction
from monocopter.calibrate.record import read_record, write_record
from monocopter.calibrate.residual_gp import ResidualGP
from monocopter.calibrate.states import States, table_states
from monocopter.cfd3d.force_table import COLUMNS, write_table
from monocopter.errors import InputError, TableError
from monocopter.validate.compare import model_wind_loads
from monocopter.vehicle import load_vehicle, vehicle_fingerprint

INFLOW = "none"                         # the cheapest quasi-steady model; the fit is the same code
TRUE = Correction(cl_factor=0.72, cd_factor=1.35, alpha_shift_deg=1.5)
STATES = [("rpm", 300, 5), ("rpm", 600, 5), ("rpm", 1000, 5), ("rpm", 1400, 5),
          ("feather", 600, -10), ("feather", 600, 0), ("feather", 600, 12), ("feather", 600, 20)]


@pytest.fixture(scope="module")
def vehicle():
    return load_vehicle("samarai")


@pytest.fixture(scope="module")
def models(vehicle):
    return CorrectedModels(vehicle, INFLOW)


@pytest.fixture(scope="module")
def synthetic_table(tmp_path_factory, vehicle, models):
    """A CFD table whose loads are the model's with the TRUE factors."""
    rows = []
    for k, (sweep, rpm, feather) in enumerate(STATES):
        row = {c: "" for c in COLUMNS}
        row.update(sweep=sweep, case=f"{sweep}-{k:02d}", vehicle=vehicle.name, rpm=float(rpm), coning_deg=0.0,
                   feather_deg=float(feather), status="ok", mesh="synthetic", solver="model")
        wind = model_wind_loads(lambda v, vc, w: models.totals(TRUE, vc, w), vehicle, pd.Series(row))
        row.update({c: float(x) for c, x in zip(("Fx_N", "Fy_N", "Fz_N", "Mx_Nm", "My_Nm", "Mz_Nm"), wind)})
        rows.append(row)
    path = tmp_path_factory.mktemp("cfd") / "cfd3d_synthetic.csv"
    prov = {"fidelity": "synthetic", "cases": [{"case": r["case"], "status": "ok"} for r in rows],
            "vehicles": {vehicle.name: vehicle_fingerprint(vehicle.source)}}
    write_table(rows, prov, path)
    return path


@pytest.fixture(scope="module")
def record(synthetic_table, vehicle):
    return fit(synthetic_table, vehicle, INFLOW, crossval=False)


def test_fit_recovers_known_factors(record):
    """With the physical priors (MAP): the truth within 2 posterior std, every parameter excited by
    these states (both sweeps) pinned far tighter than its prior, the corrected model matching."""
    c = record["correction"]
    for p, want in TRUE.as_dict().items():
        assert abs(c[p] - want) < 2 * c["std"][p] + 1e-9, (p, c[p], c["std"][p])
        assert c["std"][p] < 0.2 * c["prior"]["std"][p], p
    assert c["cl_factor"] == pytest.approx(TRUE.cl_factor, abs=5e-3)
    # the uncorrected model is far off, the corrected one matches the synthetic CFD
    rows = record["evaluation"]
    assert max(abs(r["Fz_before_relerr"]) for r in rows) > 0.1
    assert max(abs(r[f"{l}_correction_relerr"]) for r in rows for l in ("Fz", "Fx", "Mz", "Mx")) < 1e-2


FLAT = (np.array([1.0, 1.0, 0.0, 0.5]), np.full(4, 1e3))          # priors too wide to matter


def _synthetic_states(models, synthetic_table, vehicle, truth, mask=None):
    from monocopter.cfd3d.force_table import read_table
    df, _ = read_table(synthetic_table)
    states = table_states(df, vehicle.name)
    if mask is not None:
        states = states.subset(mask)
    return States(states.frame, states.x, corrected_loads(models, truth, states), states.scale, states.u_cfd)


def test_fit_recovers_factors_from_other_start(models, synthetic_table, vehicle):
    """Another truth with a stall delay, straight through fit_correction with flat priors (not a
    lucky start at the prior mean): the high-feather states identify it exactly."""
    truth = Correction(0.8, 0.7, -2.0, 0.45)
    states = _synthetic_states(models, synthetic_table, vehicle, truth)
    got = fit_correction(models, states, *FLAT)
    c = got.correction
    assert c.cl_factor == pytest.approx(0.8, abs=2e-3) and c.cd_factor == pytest.approx(0.7, abs=2e-3)
    assert c.alpha_shift_deg == pytest.approx(-2.0, abs=1e-2)
    assert c.stall_delay == pytest.approx(0.45, abs=5e-3)
    assert got.cost < 1e-6


def test_a_parameter_the_states_do_not_excite_keeps_its_prior_width(models, synthetic_table, vehicle):
    """Trained on the RPM sweep alone (one feather, 5 deg, where no element is stalled), the
    stall delay is hardly constrained: it stays near its prior mean with nearly its prior std,
    while the sweep's loads are fitted; with both sweeps the stall delay is pinned too."""
    from monocopter.calibrate.correction import PARAMETERS, prior
    truth = Correction(0.8, 0.7, -1.0, 0.45)
    mu, sd = prior(vehicle)
    f = PARAMETERS.index("stall_delay")
    rpm = np.array([s == "rpm" for s, _, _ in STATES])
    one = fit_correction(models, _synthetic_states(models, synthetic_table, vehicle, truth, rpm))
    std = np.sqrt(np.diag(one.covariance))
    # with no inflow the root elements sit past the lift line at 5 deg and pull it towards the
    # truth (0.45): on the level-0 table weakly (0.27 of the prior's 0.30), on the level-2 table,
    # whose lift curve bends earlier, more (0.135); both sweeps together pin it far tighter
    both = fit_correction(models, _synthetic_states(models, synthetic_table, vehicle, truth))
    assert std[f] > 3 * np.sqrt(both.covariance[f, f])
    # what one feather does fix is the lift there (k_cl and d_alpha trade along it), and it is fitted
    fitted = corrected_loads(models, one.correction, _synthetic_states(models, synthetic_table, vehicle, truth, rpm))
    want = _synthetic_states(models, synthetic_table, vehicle, truth, rpm)
    assert np.max(np.abs((fitted - want.cfd) / want.scale)) < 0.02
    assert np.sqrt(both.covariance[f, f]) < 0.2 * sd[f]
    assert both.correction.stall_delay == pytest.approx(0.45, abs=0.05)


def test_a_parameter_held_at_a_bound_keeps_its_prior_variance():
    """least_squares returns a zero Jacobian column for a parameter at an active bound: the
    covariance keeps the prior variance there and inverts the rest without it (no LinAlgError)."""
    from monocopter.calibrate.fit import laplace_covariance
    rng = np.random.default_rng(1)
    sd = np.array([0.5, 0.5, 2.0, 0.3])
    data = rng.normal(size=(12, 4))
    full = np.vstack([data, np.diag(1 / sd)])
    assert laplace_covariance(full, sd) == pytest.approx(np.linalg.inv(full.T @ full), rel=1e-12)
    held = full.copy()
    held[:, 3] = 0.0
    cov = laplace_covariance(held, sd)
    assert cov[3, 3] == pytest.approx(sd[3] ** 2) and np.all(cov[3, :3] == 0) and np.all(cov[:3, 3] == 0)
    assert cov[:3, :3] == pytest.approx(np.linalg.inv(held[:, :3].T @ held[:, :3]), rel=1e-12)


def test_stall_delay_raises_the_lift_past_stall_only():
    """The augmentation leaves the attached lift line and pulls the stalled lift towards it."""
    from monocopter.calibrate.correction import stall_delay
    from monocopter.tables.registry import section_model
    t = section_model("naca4406", required=True)
    alpha = t.alpha0 + t.h * np.arange(t.data.shape[2])
    data = t.data.copy()
    stall_delay(data, alpha, 0.5)
    deg = np.degrees(alpha)
    j = list(np.degrees(t.flap_axis)).index(0.0)
    cl0, cl1 = t.data[0, j, :, 0], data[0, j, :, 0]
    attached = (deg > -2) & (deg < 6)
    at20 = np.argmin(np.abs(deg - 20))
    # the table has stalled there; the rotating wing less (+0.17 at the level-2 table's lowest Re)
    assert cl1[at20] > cl0[at20] + 0.15
    # near its own lift line (attached flow) the table moves far less
    assert np.max(np.abs(cl1 - cl0)[attached]) < 0.3 * (cl1[at20] - cl0[at20])
    far = np.abs(deg) > 60
    assert np.all(cl1[far] == cl0[far]) and np.all(data[..., 2:] == t.data[..., 2:])
    # the stored slopes are the values' derivative (the Hermite evaluation relies on it)
    num = np.gradient(cl1, alpha)
    smooth = (deg > 15) & (deg < 45)
    assert np.max(np.abs(num - data[0, j, :, 1])[smooth]) < 0.05 * np.max(np.abs(data[0, j, smooth, 1])) + 0.05


def test_record_provenance_and_round_trip(record, synthetic_table, tmp_path):
    import hashlib
    assert record["cfd_table"]["sha256"] == hashlib.sha256(synthetic_table.read_bytes()).hexdigest()
    assert record["inflow"] == INFLOW
    assert [s["case"] for s in record["training_states"]] == [f"{s}-{k:02d}" for k, (s, _, _) in enumerate(STATES)]
    assert set(record["section_models"]) >= {"disc"}
    for load, k in record["gp"]["kernels"].items():
        assert "RBF" in k["kernel"] and len(k["theta"]) > 0
    out = write_record(record, tmp_path / "calibration" / "samarai.json")
    back = read_record(out)
    assert back["correction"]["cl_factor"] == pytest.approx(record["correction"]["cl_factor"], rel=1e-12)
    assert not list(out.parent.glob(".*.tmp"))          # written by rename, nothing left over


def _grid_gp():
    rpm, feather = np.meshgrid([400.0, 700.0, 1000.0, 1300.0], [-10.0, 0.0, 10.0, 20.0])
    x = np.stack([rpm.ravel(), np.zeros(rpm.size), feather.ravel()], axis=1)
    q = (x[:, 0] / 1000.0) ** 2
    resid = np.stack([q * (0.02 + 0.01 * np.sin(x[:, 2] / 15)), q * 0.005 * x[:, 2] / 10,
                      q * 1e-3 * np.cos(x[:, 0] / 800), q * 2e-3 * (1 + x[:, 2] / 40)], axis=1)
    return x, resid, ResidualGP.fit(x, resid)


def test_gp_std_grows_off_the_calibrated_states():
    x, resid, gp = _grid_gp()
    mean_t, std_t, out_t = gp.predict(x)
    assert out_t == [""] * len(x)
    assert np.max(np.abs(mean_t - resid) / np.abs(resid).max(axis=0)) < 0.05     # it learned the residual
    far = np.array([[3000.0, 0.0, 5.0], [800.0, 0.0, 60.0], [800.0, 15.0, 5.0]])  # rpm, feather, coning
    mean_f, std_f, out_f = gp.predict(far)
    assert all(out_f) and "rpm 3000" in out_f[0] and "feather_deg 60" in out_f[1] and "coning_deg 15" in out_f[2]
    # std relative to the load scale (rpm/1000)^2: far states at least 3x the training states' worst
    rel_t = std_t / ((x[:, :1] / 1000) ** 2)
    rel_f = std_f / ((far[:, :1] / 1000) ** 2)
    assert np.all(rel_f > 3 * rel_t.max(axis=0))
    # moving away step by step, the std grows monotonically
    steps = np.array([[1300.0 + d, 0.0, 20.0] for d in (0, 300, 800, 1500, 3000)])
    rel = gp.predict(steps)[1][:, 0] / (steps[:, 0] / 1000) ** 2
    assert np.all(np.diff(rel) > 0)


def test_gp_length_scale_is_not_shorter_than_the_states_spacing():
    """A residual that flips sign from state to state (10 deg apart) is noise to the GP, not a
    1-deg wiggle: the feather length scale stays at or above the spacing, so the mean between
    the states does not swing beyond the residual's own range."""
    feather = np.arange(-40.0, 21.0, 10.0)
    x = np.stack([np.full(feather.size, 600.0), np.zeros(feather.size), feather], axis=1)
    resid = np.outer(0.36 * np.array([1, -1, 1, -1, 1, -1, 1], float), [1.0, 0.5, 0.1, 0.2])
    gp = ResidualGP.fit(x, resid)
    for g in gp.gps:
        ls = g.kernel_.k1.k2.length_scale
        assert ls[2] >= 1.0 - 1e-9 and ls[0] == pytest.approx(1.0) and ls[1] == pytest.approx(1.0)
    mid = np.stack([np.full(6, 600.0), np.zeros(6), feather[:-1] + 5.0], axis=1)
    mean = gp.predict(mid)[0]
    assert np.all(np.abs(mean) <= np.abs(resid).max(axis=0) + 1e-12)


def test_gp_from_record_predicts_the_same():
    x, _, gp = _grid_gp()
    back = ResidualGP.from_record(json.loads(json.dumps(gp.record())))
    probe = np.array([[550.0, 0.0, 3.0], [2000.0, 5.0, 30.0]])
    m1, s1, _ = gp.predict(probe)
    m2, s2, _ = back.predict(probe)
    np.testing.assert_allclose(m2, m1, rtol=1e-9, atol=1e-15)
    np.testing.assert_allclose(s2, s1, rtol=1e-9, atol=1e-15)


def test_calibrated_model_matches_cfd_and_names_the_box(record, vehicle, synthetic_table):
    """make_aero(calibration=record): corrected sections in the one bank + the GP mean; it
    reproduces the synthetic CFD, and states off the training ones are named."""
    from monocopter.cfd3d.force_table import read_table
    aero = make_aero(vehicle, INFLOW, calibration=record)
    plain = make_aero(vehicle, INFLOW)
    df, _ = read_table(synthetic_table)
    row = df.iloc[2]
    want = row[["Fx_N", "Fy_N", "Fz_N", "Mx_Nm", "My_Nm", "Mz_Nm"]].to_numpy(float)
    got = model_wind_loads(lambda v, vc, w: aero.totals(vc, w, 0.0), vehicle, row)
    before = model_wind_loads(lambda v, vc, w: plain.totals(vc, w, 0.0), vehicle, row)
    assert abs(before[2] / want[2] - 1) > 0.05                      # the uncalibrated model is off
    assert got[2] == pytest.approx(want[2], rel=3e-3) and got[5] == pytest.approx(want[5], rel=3e-3)
    assert outside_states(record, [300, 1400], [0, 0], [-10, 12]) == ""
    assert "rpm 2500 outside" in outside_states(record, [600, 2500], [0, 0], [5, 5])


def test_compiled_residual_is_the_gp_mean():
    """aero/load_residual.py's compiled mean equals scikit-learn's predict at and off the
    training states, turned into body axes with the state's wind frame."""
    from monocopter.aero.load_residual import NO_RESIDUAL, add_residual, residual_wind
    from monocopter.calibrate.states import LOAD_INDEX
    from monocopter.frames import body_to_wind, omega_body
    x, _, gp = _grid_gp()
    res = load_residual(gp)
    probe = np.array([[550.0, 0.0, 3.0], [1300.0, 0.0, 20.0], [2000.0, 5.0, 30.0], [150.0, -4.0, -25.0]])
    mean, _, _ = gp.predict(probe)
    for xi, m in zip(probe, mean):
        om = omega_body(xi[0] * math.pi / 30, math.radians(xi[1]), math.radians(xi[2]))
        d = residual_wind(res, om)
        np.testing.assert_allclose(d[list(LOAD_INDEX)], m, rtol=1e-10, atol=1e-14)
        assert d[1] == 0.0 and d[4] == 0.0
        F, M = add_residual(res, om, np.zeros(3), np.ones(3))
        C = body_to_wind(math.radians(xi[1]), math.radians(xi[2]))
        np.testing.assert_allclose(C @ F, d[:3], atol=1e-14)
        np.testing.assert_allclose(C @ M, np.ones(3) @ C.T + d[3:], atol=1e-14)
        F0, M0 = add_residual(NO_RESIDUAL, om, np.ones(3), np.ones(3))
        assert np.all(F0 == 1.0) and np.all(M0 == 1.0)


@pytest.mark.parametrize("edit, field", [
    (lambda r: r.pop("gp"), "'gp'"),
    (lambda r: r["correction"].update(cl_factor=7.0), "'correction.cl_factor'"),
    (lambda r: r.update(format="other"), "'format'"),
    (lambda r: r["correction"].update(covariance=[[1.0, 0.0], [0.0, 1.0]]), "'correction.covariance'"),
    (lambda r: r["correction"].update(covariance=(-np.eye(4)).tolist()), "'correction.covariance'"),
])
def test_bad_record_is_one_line(record, tmp_path, edit, field):
    rec = json.loads(json.dumps(record))
    edit(rec)
    p = tmp_path / "bad.json"
    p.write_text(json.dumps(rec))
    with pytest.raises(InputError) as e:
        read_record(p)
    msg = str(e.value)
    assert "\n" not in msg and str(p) in msg and field in msg


def test_bad_json_and_missing_file(tmp_path):
    p = tmp_path / "x.json"
    p.write_text("{not json")
    with pytest.raises(InputError, match="not readable JSON"):
        read_record(p)
    with pytest.raises(InputError, match="no such calibration file"):
        read_record(tmp_path / "missing.json")


def test_fit_refuses_free_wake_and_thin_tables(synthetic_table, vehicle, tmp_path):
    with pytest.raises(InputError, match="quasi-steady"):
        fit(synthetic_table, vehicle, "free_wake")
    with pytest.raises(TableError, match="usable states"):
        fit(synthetic_table, vehicle, INFLOW, statuses=("unconverged",))


def test_cli_bad_table_is_one_line(tmp_path, capsys):
    from monocopter.cli import main
    assert main(["calibrate", "--table", str(tmp_path / "none.csv"), "--out", str(tmp_path / "o.json"),
                 "--inflow", INFLOW]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("monocopter calibrate: error:") and "\n" not in err and "none.csv" in err


def test_cross_validation_in_parallel_gives_the_serial_answer(synthetic_table, vehicle, models):
    """The splits are independent fits; forked workers must give exactly the serial records."""
    from monocopter.calibrate.crossval import cross_validate
    from monocopter.calibrate.fit import fit_states, load_training
    states = load_training(synthetic_table, vehicle, ("ok",))[0]
    states = states.subset(np.isin(states.cases, ["rpm-00", "rpm-02", "feather-04", "feather-07"]))  # 4 fits
    start = fit_states(models, states).fit
    serial = cross_validate(models, states, start=start, jobs=1)
    parallel = cross_validate(models, states, start=start, jobs=2)
    assert list(serial) == list(parallel) and len(serial) == 4 + 2
    assert sum("skipped" in v for v in serial.values()) == 2          # two-state sweeps: too few to train
    assert json.dumps(serial, sort_keys=True, default=str) == json.dumps(parallel, sort_keys=True, default=str)


def test_held_out_goal_is_judged_on_the_load_itself():
    """10 % of the load's own CFD value, else its stated uncertainty; the errors the report prints
    are relative to |F| or |M|, so a torque error of 3 % of |M| (Mz a third of |M|) is 9 % of Mz."""
    from monocopter.calibrate.crossval import goal_verdict, state_rows
    assert goal_verdict(0.09, 1.0, float("nan")) == "met: 10 %"
    assert goal_verdict(-0.2, 1.0, 0.25) == "met: u"
    assert goal_verdict(0.3, -1.0, 0.25) == "miss"
    assert goal_verdict(0.3, 1.0, float("nan")) == "miss, u unknown"
    # one state: |M| = 3 Mz; the calibrated Mz is off by 4 % of |M| = 12 % of Mz, u_Mz 1 % of |M|
    frame = pd.DataFrame({"case": ["s"], "sweep": ["rpm"], "status": ["ok"], "rpm": [600.0], "coning_deg": [0.0],
                          "feather_deg": [5.0]})
    cfd = np.array([[1.0, 0.2, -1.0, 2.8]])
    scale = np.array([[1.02, 1.02, 3.0, 3.0]])
    u_load = np.array([[0.25, 0.03, 0.01, np.nan]])
    st = States(frame, np.array([[600.0, 0.0, 5.0]]), cfd, scale, np.array([0.25]), u_load)
    cal = cfd + np.array([[0.2, 0.0, 0.12, 0.0]])
    pred = {"before": cfd, "correction": cal, "calibrated": cal, "std": np.zeros((1, 4)), "outside": [""]}
    (row,) = state_rows(st, pred, "loo", lambda c: "held-out")
    assert row["Mz_calibrated_relerr"] == pytest.approx(0.04)
    assert row["Mz_goal_err"] == pytest.approx(0.12) and row["Mz_goal_u"] == pytest.approx(0.03)
    assert row["Mz_goal"] == "miss"
    assert row["Fz_goal"] == "met: u" and row["Fz_goal_err"] == pytest.approx(0.2)
    assert row["Mx_u_rel"] == "unknown" and row["Mx_goal"] == "met: 10 %"
    from monocopter.calibrate.crossval import goal_summary
    counts, misses = goal_summary([row])
    assert counts == {"Fz": (1, 1), "Mz": (0, 1)}
    assert misses == ["s (+5 deg, 600 RPM) Mz +12.0 % of the CFD value (u 3.0 %)"]


def test_table_states_read_each_loads_uncertainty(tmp_path, vehicle):
    """u_Fz_rel .. u_Mx_rel of the table, in LOADS order; NaN where the table has none."""
    from monocopter.calibrate.states import LOADS
    row = {c: "" for c in COLUMNS}
    row.update(sweep="rpm", case="rpm-00", vehicle=vehicle.name, rpm=600.0, coning_deg=0.0, feather_deg=5.0,
               status="ok", mesh="synthetic", solver="model", Fx_N=0.1, Fy_N=0.0, Fz_N=1.0, Mx_Nm=0.3, My_Nm=0.0,
               Mz_Nm=-0.1)
    df = pd.DataFrame([row])
    assert np.isnan(table_states(df, vehicle.name).u_load).all()
    df = df.assign(u_Fz_rel=0.2, u_Fx_rel=0.03, u_Mz_rel=0.01, u_Mx_rel=0.05)
    st = table_states(df, vehicle.name)
    assert st.u_load.tolist() == [[0.2, 0.03, 0.01, 0.05]] and LOADS == ("Fz", "Fx", "Mz", "Mx")
    assert st.subset([True]).u_load.tolist() == [[0.2, 0.03, 0.01, 0.05]]

"""The calibration used by default (trim, fly, validate) and the uncertainty carried into the
trim band and the flight ensemble.

The records here are fitted to synthetic CFD made by the model itself with known factors
(tests/test_calibrate.py's approach), with the cheapest quasi-steady inflow ("none"), so the
tests run the same code as the shipped record at a fraction of the cost.
"""
from __future__ import annotations

import hashlib
import json
import math
import shutil

import numpy as np
import pandas as pd
import pytest

from monocopter.aero.factory import make_aero
from monocopter.calibrate.apply import calibration_path, vehicle_calibration
from monocopter.calibrate.correction import CorrectedModels, Correction
from monocopter.calibrate.fit import fit
from monocopter.calibrate.record import write_record
from monocopter.cfd3d.force_table import COLUMNS, write_table
from monocopter.cli import main
from monocopter.errors import InputError
from monocopter.paths import project_root
from monocopter.validate.compare import model_wind_loads
from monocopter.vehicle import load_vehicle, vehicle_fingerprint


def vehicle_mass(vehicle) -> float:
    from monocopter.vehicle.mass import mass_properties
    return mass_properties(vehicle).mass

INFLOW = "none"
TRUE = Correction(cl_factor=0.7, cd_factor=1.2, alpha_shift_deg=1.0)
STATES = [("rpm", 300, 5), ("rpm", 600, 5), ("rpm", 1000, 5), ("feather", 600, 0), ("feather", 600, 10)]


@pytest.fixture(scope="module")
def vehicle():
    return load_vehicle("samarai")


@pytest.fixture(scope="module")
def record(tmp_path_factory, vehicle):
    """A calibration of samarai (inflow none) fitted to synthetic CFD made with TRUE, plus a GP
    residual: the synthetic lift is 2 % above the corrected model, so the GP has work to do."""
    models = CorrectedModels(vehicle, INFLOW)
    rows = []
    for k, (sweep, rpm, feather) in enumerate(STATES):
        row = {c: "" for c in COLUMNS}
        row.update(sweep=sweep, case=f"{sweep}-{k:02d}", vehicle=vehicle.name, rpm=float(rpm), coning_deg=0.0,
                   feather_deg=float(feather), status="ok", mesh="synthetic", solver="model")
        wind = model_wind_loads(lambda v, vc, w: models.totals(TRUE, vc, w), vehicle, pd.Series(row))
        wind[2] *= 1.02
        row.update({c: float(x) for c, x in zip(("Fx_N", "Fy_N", "Fz_N", "Mx_Nm", "My_Nm", "Mz_Nm"), wind)})
        rows.append(row)
    path = tmp_path_factory.mktemp("cfd") / "cfd3d_synthetic.csv"
    prov = {"fidelity": "synthetic", "cases": [{"case": r["case"], "status": "ok"} for r in rows],
            "vehicles": {vehicle.name: vehicle_fingerprint(vehicle.source)}}
    write_table(rows, prov, path)
    return fit(path, vehicle, INFLOW, crossval=False)


@pytest.fixture
def tables_with(record, tmp_path, monkeypatch):
    """A tables folder holding the shipped section table and `record` as samarai's calibration."""
    src = project_root() / "tables"
    dst = tmp_path / "tables"
    dst.mkdir()
    for f in ("naca4406.json", "naca4406.grid.csv"):
        shutil.copy(src / f, dst / f)
    shutil.copytree(src / "sources", dst / "sources")
    monkeypatch.setenv("MONOCOPTER_TABLES", str(dst))
    write_record(record, dst / "calibration" / "samarai.json")
    return dst


def test_the_residual_conventions_are_the_calibrations():
    from monocopter.aero.load_residual import NO_RESIDUAL
    from monocopter.calibrate.residual_gp import FEATURE_SCALES, RPM_REF
    from monocopter.calibrate.states import LOAD_INDEX
    assert tuple(NO_RESIDUAL.load_index) == LOAD_INDEX
    assert tuple(NO_RESIDUAL.feature_scale) == FEATURE_SCALES and NO_RESIDUAL.rpm_ref[0] == RPM_REF


def test_vehicle_calibration_uses_the_file_or_says_why_not(tables_with, vehicle, tmp_path):
    cal = vehicle_calibration(vehicle, INFLOW)
    path = tables_with / "calibration" / "samarai.json"
    assert cal.used and cal.sha256 == hashlib.sha256(path.read_bytes()).hexdigest()
    assert calibration_path("samarai") == path
    assert "sha256" in cal.line() and cal.sha256[:12] in cal.line()
    other = vehicle_calibration(vehicle, "uniform_momentum")
    assert not other.used and "fitted for inflow 'none'" in other.note
    off = vehicle_calibration(vehicle, INFLOW, use=False)
    assert not off.used and "--no-calibration" in off.note
    # a changed vehicle definition is not silently calibrated with the old record
    import yaml
    d = yaml.safe_load(open(vehicle.source))
    d["description"] = "the same name, another definition"
    changed = tmp_path / "samarai.yaml"
    changed.write_text(yaml.safe_dump(d))
    stale = vehicle_calibration(load_vehicle(changed), INFLOW)
    assert not stale.used and "another definition" in stale.note
    path.write_text("{broken")
    with pytest.raises(InputError, match="not readable JSON"):
        vehicle_calibration(vehicle, INFLOW)
    path.unlink()
    assert "no calibration file" in vehicle_calibration(vehicle, INFLOW).note


def test_make_aero_refuses_a_record_of_another_inflow_or_the_free_wake(record, vehicle):
    with pytest.raises(InputError, match="fitted for 'none'"):
        make_aero(vehicle, "uniform_momentum", calibration=record)
    with pytest.raises(InputError, match="free wake"):
        make_aero(vehicle, "free_wake", calibration=record)


def test_trim_uses_the_calibration_by_default_and_says_which(tables_with, record, capsys):
    assert main(["trim", "--inflow", INFLOW, "--json"]) == 0
    cal = json.loads(capsys.readouterr().out)
    assert main(["trim", "--inflow", INFLOW, "--json", "--no-calibration"]) == 0
    plain = json.loads(capsys.readouterr().out)
    f = tables_with / "calibration" / "samarai.json"
    assert cal["calibration"]["used"] and cal["calibration"]["sha256"] == hashlib.sha256(f.read_bytes()).hexdigest()
    assert not plain["calibration"]["used"]
    # each is the trim of the model it names: the factory's calibrated one, the uncalibrated one
    from monocopter.flight.trim import trim_hover
    v = load_vehicle("samarai")
    assert cal["rpm"] == pytest.approx(trim_hover(v, make_aero(v, INFLOW, calibration=record)).rpm, rel=1e-9)
    assert plain["rpm"] == pytest.approx(trim_hover(v, make_aero(v, INFLOW)).rpm, rel=1e-9)
    # and the correction moves it well past solver noise (4.9 % on the level-2 section table,
    # where the synthetic TRUE factors partly cancel; the equalities above are what pin it)
    assert abs(cal["rpm"] / plain["rpm"] - 1) > 0.02
    assert main(["trim", "--inflow", INFLOW]) == 0
    assert f"sha256 {cal['calibration']['sha256'][:12]}" in capsys.readouterr().out


def test_uncalibrated_trim_is_the_published_one(capsys, monkeypatch):
    """--no-calibration keeps the model docs/dynamics.md documents: 466.3 RPM, feather +4.219 deg."""
    monkeypatch.delenv("MONOCOPTER_TABLES", raising=False)
    assert main(["trim", "--json", "--no-calibration"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["rpm"] == pytest.approx(466.3, abs=0.1) and out["feather_deg"] == pytest.approx(4.219, abs=0.002)
    assert out["calibration"]["used"] is False


def test_shipped_calibration_is_used_by_default_and_inside_its_box_but_coning(capsys, monkeypatch):
    monkeypatch.delenv("MONOCOPTER_TABLES", raising=False)
    assert main(["trim", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    shipped = project_root() / "tables" / "calibration" / "samarai.json"
    assert out["calibration"]["used"] and out["calibration"]["file"] == "tables/calibration/samarai.json"
    assert out["calibration"]["sha256"] == hashlib.sha256(shipped.read_bytes()).hexdigest()
    rec = json.loads(shipped.read_text())
    box = rec["gp"]["box"]
    assert box["rpm"][0] <= out["rpm"] <= box["rpm"][1] and box["feather_deg"][0] <= out["feather_deg"] <= box["feather_deg"][1]
    # the shipped CFD has no coning: the trim's coning is named as outside the box, not hidden
    assert ("coning_deg" in out["calibration"]["outside"]) == (out["coning_deg"] != 0.0)


def test_trim_band_is_zero_without_uncertainty_and_grows_with_it(record, vehicle):
    from monocopter.flight.trim import trim_hover
    from monocopter.flight.trim_uncertainty import trim_band
    nominal = trim_hover(vehicle, make_aero(vehicle, INFLOW, calibration=record))
    zero = trim_band(vehicle, INFLOW, record, nominal=nominal, scale=0.0)
    assert np.all(zero.half_width == 0.0) and len(zero.sources) == 10     # 4 parameter directions, 4 GP loads, cl, cd
    quarter = trim_band(vehicle, INFLOW, record, nominal=nominal, scale=0.25)
    half = trim_band(vehicle, INFLOW, record, nominal=nominal, scale=0.5)
    one = trim_band(vehicle, INFLOW, record, nominal=nominal, scale=1.0)
    assert np.all(np.isfinite(one.half_width)) and one.half_width[0] > 1.0        # RPM band, not a rounding error
    # linear in the std where the linearisation holds (at the full std the level-2 table's cl
    # offset of 0.124 bends the response by about 10 %: the band is a linearised one)
    ratio = half.half_width / quarter.half_width
    assert np.all((ratio > 1.8) & (ratio < 2.2)), ratio
    # the parts add in variance: parameters, GP and tables make up the whole
    par = trim_band(vehicle, INFLOW, record, nominal=nominal, gp=False, tables=False)
    gp = trim_band(vehicle, INFLOW, record, nominal=nominal, tables=False, parameters=False)
    tab = trim_band(vehicle, INFLOW, record, nominal=nominal, gp=False, parameters=False)
    np.testing.assert_allclose(par.std ** 2 + gp.std ** 2 + tab.std ** 2, one.std ** 2, rtol=1e-9)
    assert par.std[0] > 0 and [s.name for s in par.sources][0].startswith("correction parameters")
    # more lift (cl + 1 std) trims at a lower rotation rate
    cl = [s for s in one.sources if s.name == "section tables cl"][0]
    assert cl.std > 0 and cl.effect[0] < 0


def test_the_band_widens_off_the_calibrated_states_and_with_an_unconstrained_parameter(record, vehicle):
    """The same GP (hyperparameters, residuals) moved 3 RPM length scales from the trim: its std at the
    trim, and the band's GP part, grow.  A stall delay given back its prior width (as a
    training set that does not excite it leaves it) widens the parameters' part."""
    from monocopter.calibrate.correction import PARAMETERS
    from monocopter.flight.trim_uncertainty import gp_std_at, trim_band
    from monocopter.calibrate.residual_gp import ResidualGP, features
    from monocopter.flight.trim import trim_hover
    near = trim_band(vehicle, INFLOW, record, tables=False, parameters=False)
    gp = ResidualGP.from_record(record["gp"])
    shift = 3000.0 * max(float(g.kernel_.k1.k2.length_scale[0]) for g in gp.gps)   # 3 RPM length scales
    far_rec = json.loads(json.dumps(record))
    far_rec["gp"]["x_train"] = [[x[0] + shift, *x[1:]] for x in far_rec["gp"]["x_train"]]
    far = trim_band(vehicle, INFLOW, far_rec, tables=False, parameters=False)
    assert np.all(np.isfinite(far.half_width)) and far.half_width[0] > near.half_width[0]
    tr = trim_hover(vehicle, make_aero(vehicle, INFLOW, calibration=far_rec))
    x = [[tr.rpm, math.degrees(tr.coning), math.degrees(tr.feather)]]
    far_gp = ResidualGP.from_record(far_rec["gp"])
    assert "rpm" in far_gp.predict(x)[2][0]                                  # named outside the box
    # there the std has grown back to the GP's prior std, above its value near the states
    prior_sd = [math.sqrt(g.kernel_.diag(features(x))[0]) * sc * (tr.rpm / 1000) ** 2
                for g, sc in zip(far_gp.gps, far_gp.y_scale)]
    std_far, std_near = gp_std_at(far_rec, tr), gp_std_at(record, tr)
    assert np.all(std_far > 0.9 * np.array(prior_sd)) and np.all(std_far > std_near)
    f = PARAMETERS.index("stall_delay")
    par = trim_band(vehicle, INFLOW, record, gp=False, tables=False)
    loose = json.loads(json.dumps(record))
    cov = np.array(loose["correction"]["covariance"])
    cov[f, :] = cov[:, f] = 0.0
    cov[f, f] = loose["correction"]["prior"]["std"]["stall_delay"] ** 2
    loose["correction"]["covariance"] = cov.tolist()
    wide = trim_band(vehicle, INFLOW, loose, gp=False, tables=False)
    assert wide.half_width[0] > par.half_width[0]


def test_a_re_trim_that_fails_is_reported_with_its_reason(record, vehicle):
    """A GP std of five weights: no hover at -1 std nor at -1/8 std; the band is NaN
    and the source says why, instead of a number or a crash."""
    from monocopter.flight.trim import trim_hover
    from monocopter.flight.trim_uncertainty import trim_band
    nominal = trim_hover(vehicle, make_aero(vehicle, INFLOW, calibration=record))
    band = trim_band(vehicle, INFLOW, record, nominal=nominal, scale=1e4, tables=False, parameters=False)
    fz = [s for s in band.sources if s.name == "calibration GP Fz"][0]
    assert np.all(np.isnan(fz.effect)) and "% of the weight; no trim at -1 std nor within 1/8 std: no hover trim found" in fz.note
    assert np.all(np.isnan(band.half_width))
    d = band.to_dict()
    assert any(f.startswith("calibration GP Fz: ") and "no hover trim found" in f for f in d["failed"])


def test_a_source_past_the_trim_envelope_keeps_its_slope_and_is_flagged(record, vehicle):
    """A GP Fz std of 41 % of the weight: at -1 std the wing must lift 1.4 weights and the motor
    cannot hold that rate.  The source keeps its slope, taken over +-1/2 std (the same two
    re-trims as the whole step of a source half as wide), and the band says that it passes the
    trim envelope, instead of turning the whole band into NaN."""
    from monocopter.flight.trim import trim_hover
    from monocopter.flight.trim_uncertainty import trim_band
    nominal = trim_hover(vehicle, make_aero(vehicle, INFLOW, calibration=record))
    wide = trim_band(vehicle, INFLOW, record, nominal=nominal, scale=800, tables=False, parameters=False)
    half = trim_band(vehicle, INFLOW, record, nominal=nominal, scale=400, tables=False, parameters=False)
    fz = [s for s in wide.sources if s.name == "calibration GP Fz"][0]
    fz_half = [s for s in half.sources if s.name == "calibration GP Fz"][0]
    assert np.all(np.isfinite(fz.effect)) and "no trim at -1 std of 800 x this source" in fz.note
    assert "slope over +-0.5 std" in fz.note and "no trim" not in fz_half.note
    np.testing.assert_allclose(fz.effect, 2 * fz_half.effect, rtol=1e-9)
    assert np.all(np.isfinite(wide.half_width))
    d = wide.to_dict()
    assert "calibration GP Fz: no trim at -1 std of 800 x this source" in d["beyond_envelope"] and not d["failed"]
    assert not half.to_dict()["beyond_envelope"]


def test_a_zero_sample_flies_the_nominal_flight_and_the_spread_grows(record, vehicle):
    from monocopter.flight.ensemble import Sample, _fly, draw_samples, fly_ensemble, spread
    from monocopter.flight.scenarios import load_scenario, run_scenario
    from monocopter.flight.trim_uncertainty import table_std
    sc = load_scenario("gust")
    sc.inflow = INFLOW
    nominal = run_scenario(sc, vehicle, aero=make_aero(vehicle, INFLOW, calibration=record), duration=0.1)
    tr = nominal.trim
    guess = {"rate": tr.rate, "coning": tr.coning, "feather": tr.feather, "prop_speed": tr.prop_speed}
    same = _fly((sc, vehicle.source, record, Sample(0, np.zeros(4), 0.0, 0.0), 0.1, guess))
    for c in ("z", "tilt_deg", "rpm"):
        np.testing.assert_allclose(same[c], nominal.history[c], rtol=0, atol=1e-9)
    # the record's own parameters drawn with zero covariance are the nominal model too
    from monocopter.calibrate.record import record_correction
    mean = np.array(list(record_correction(record).as_dict().values()))
    z = draw_samples(2, np.zeros(4), {"cl": 0, "cd": 0}, correction=mean, covariance=np.zeros((4, 4)))
    assert all(np.all(s.correction == mean) and np.all(s.gp_offset == 0) for s in z)
    assert all(np.all(s.gp_offset == 0) and s.cl_offset == 0 for s in draw_samples(3, np.zeros(4), {"cl": 0, "cd": 0}))
    # a sample whose model cannot hover (a lift error of twice the weight) fails with its reason
    weight = 9.80665 * vehicle_mass(vehicle)
    bad = _fly((sc, vehicle.source, record, Sample(1, np.array([-2 * weight / (tr.rpm / 1000) ** 2, 0, 0, 0]), 0.0, 0.0),
                0.1, guess))
    assert bad["status"].startswith("failed: no hover trim found") and "t" not in bad
    runs = fly_ensemble(sc, vehicle, record, tr, 3, duration=0.1, workers=2)     # two processes
    assert [r["status"] for r in runs] == ["ok"] * 3
    assert len({r["cl_offset"] for r in runs}) == 3 and table_std(vehicle)["cl"] > 0
    cols, rows, used = spread(nominal.history, runs)
    width = rows[:, cols.index("rpm_p97.5")] - rows[:, cols.index("rpm_p2.5")]
    assert used == 3 and width[-1] > 1.0                         # the samples trim at different rates


def test_fly_ensemble_cli_writes_the_spread_and_the_calibration(tables_with, tmp_path, capsys):
    sc = tmp_path / "gust_none.yaml"
    sc.write_text((project_root() / "config" / "scenarios" / "gust.yaml").read_text()
                  .replace("inflow: uniform_momentum", "inflow: none"))
    out = tmp_path / "f"
    assert main(["fly", str(sc), "--duration", "0.05", "--out", str(out), "--quiet", "--ensemble", "2"]) == 0
    s = json.loads((out / "summary.json").read_text())
    f = tables_with / "calibration" / "samarai.json"
    assert s["calibration"]["used"] and s["calibration"]["sha256"] == hashlib.sha256(f.read_bytes()).hexdigest()
    assert s["ensemble"]["samples"] == 2 and s["ensemble"]["ok"] == 2
    head = (out / "ensemble.csv").read_text().splitlines()[0].split(",")
    assert head[0] == "t" and "tilt_deg_p97.5" in head and "z_nominal" in head
    assert (out / "ensemble.png").stat().st_size > 10_000
    capsys.readouterr()
    assert main(["fly", str(sc), "--out", str(out), "--ensemble", "-1"]) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and "ensemble" in err and "0 <= N <= 1000" in err


def test_report_shows_the_trim_band_and_the_ensemble(tmp_path):
    from monocopter.workflow_report import build_report, to_markdown
    band = {"inflow": "uniform_momentum",
            "calibration": {"used": True, "file": "tables/calibration/samarai.json", "sha256": "ab" * 32, "note": "used",
                            "outside": ""},
            "uncertainty": {"method": "linearised", "nominal": {"rpm": 574.4, "feather_deg": 6.11, "coning_deg": -0.14,
                                                                "prop_rpm": 53639.0},
                            "band95": {"rpm": 38.0, "feather_deg": 0.45, "coning_deg": 0.32, "prop_rpm": 4268.0},
                            "sources": [{"name": "section tables cl", "std": 0.11, "unit": "1", "note": "",
                                         "effect_1std": {"rpm": -19.1, "feather_deg": -0.16, "coning_deg": 0.16,
                                                         "prop_rpm": -1670.0}}]}}
    (tmp_path / "band.json").write_text(json.dumps(band))
    gust = tmp_path / "gust"
    gust.mkdir()
    final = {c: {"nominal": 1.0, "p2.5": 0.5, "p97.5": 1.5} for c in ("x", "y", "z", "tilt_deg", "rpm")}
    (gust / "summary.json").write_text(json.dumps({"calibration": band["calibration"], "ensemble": {
        "samples": 4, "ok": 4, "failed": [], "final": final, "max_band95": {c: 1.0 for c in final}}}))
    text = to_markdown(build_report("default", trim_band=tmp_path / "band.json", ensembles=[gust]), tmp_path)
    assert "| **Hover trim, flown model (95 % band)** | 574.4 +- 38.0 RPM, feather +6.11 +- 0.45 deg" in text
    assert "sha256 abababababab" in text
    assert "4 of 4 sampled flights ok; at the end tilt 0.5..1.5 deg (nominal 1.0)" in text
    assert "| section tables cl | 0.11 1 | -19.10 |" in text and "trim envelope" not in text
    # a source whose band edge has no trim is named in the summary
    band["uncertainty"]["beyond_envelope"] = ["correction parameters, direction 3: no trim at -1 std of 1 x this source"]
    (tmp_path / "band.json").write_text(json.dumps(band))
    text = to_markdown(build_report("default", trim_band=tmp_path / "band.json", ensembles=[gust]), tmp_path)
    assert ("; the band passes the trim envelope (correction parameters, direction 3: no trim at -1 std of 1 x "
            "this source)") in text


def test_report_tabulates_the_calibration_per_state(record, tmp_path):
    from monocopter.workflow_report import build_report, to_markdown
    rec = json.loads(json.dumps(record))
    # a held-out split as crossval writes it, one state predicted 12 % low in lift
    row = dict(rec["evaluation"][0], role="held-out", split="sweep:rpm->feather", Fz_calibrated_relerr=-0.12)
    rec["cross_validation"] = {"sweep:rpm->feather": {"correction": rec["correction"], "rows": [row]}}
    path = write_record(rec, tmp_path / "samarai.json")
    text = to_markdown(build_report("default", calibration=path), tmp_path)
    assert "## Calibration of the reduced-order model to the 3-D CFD" in text
    c = rec["correction"]
    assert f"| stall_delay | {c['prior']['mean']['stall_delay']:.3g} +- 0.3 | {c['stall_delay']:.3g} +- " in text
    assert f"| trained on | {len(STATES)} |" in text and "| held-out sweep rpm->feather | 1 |" in text
    before = 100 * row["Fz_before_relerr"]
    assert f"| {row['case']} | {row['rpm']:.0f} | {row['feather_deg']:+.0f} | unknown | {before:+.1f} / -12.0 |" in text


def test_a_calibration_that_does_not_describe_its_cfd_is_not_used(tables_with, record, vehicle):
    """A correction that leaves the model 98 % off its CFD (the quick table's) is not used by
    default: its GP would carry loads of the order of the weight; the note says why."""
    rec = json.loads(json.dumps(record))
    rec["correction"]["data_width"] = 0.98
    write_record(rec, tables_with / "calibration" / "samarai.json")
    cal = vehicle_calibration(vehicle, INFLOW)
    assert not cal.used and "model discrepancy 98 %" in cal.note and "not calibration data" in cal.note
    assert vehicle_calibration(vehicle, INFLOW).sha256 is not None           # the file was read, and named

"""monocopter stability: the hover modes in words, on a known stable/unstable design pair
(docs/dynamics.md, "Hover stability") and on both shipped vehicles."""
from __future__ import annotations

import json

import numpy as np
import pytest
import yaml

from monocopter.cli import main
from monocopter.flight.mode_shapes import describe
from monocopter.paths import resolve_vehicle


def _stability_json(capsys, *args):
    rc = main(["stability", "--json", *args])
    return rc, json.loads(capsys.readouterr().out)


def test_shipped_samarai_is_stable_with_a_slow_precession_least_damped(capsys, tmp_path):
    """docs/design.md: on the level-2 section table the shipped design trims at 466.3 RPM, feather
    +4.22 deg, propeller at 85 % of its limit, and its least stable eigenvalue is -0.041/s at
    46.15 rad/s body-frame (the Jacobian's inflow solved to 1e-13 m/s), the spin axis' precession
    (with the spin at Omega - 46.15 = 2.67 rad/s): stable by a small margin."""
    plot = tmp_path / "modes.png"
    rc, out = _stability_json(capsys, "--vehicle", "samarai", "--plot", str(plot))
    assert rc == 0 and out["hovers"]
    s = out["summary"]
    assert s["rpm"] == pytest.approx(466.3, abs=0.5)
    assert s["feather_deg"] == pytest.approx(4.22, abs=0.05)
    assert 1 - s["motor_margin"] == pytest.approx(0.85, abs=0.01)
    # shaft power k_Q w^3 at the trimmed propeller speed
    assert s["shaft_power_W"] == pytest.approx(6.0e-12 * s["prop_speed_rad_s"] ** 3, rel=1e-9)
    assert s["stable"] is True
    top = out["modes"][0]
    assert top["kind"] == "precession"
    assert top["growth_1_s"] == pytest.approx(-0.041, abs=0.005)
    assert top["eigenvalue"]["im"] == pytest.approx(46.15, abs=0.1)
    assert top["precession_rad_s"] == pytest.approx(out["trim"]["rate_rad_s"] - 46.15, abs=0.05)
    assert top["time_constant_s"] == pytest.approx(1 / -top["growth_1_s"], rel=1e-9)
    assert 20 < top["time_constant_s"] < 30
    assert "stable: least-damped mode is the precession" in out["verdict"]
    kinds = {m["kind"] for m in out["modes"]}
    assert "nutation" in kinds                      # the body's wobble, seen far from the spin rate
    assert all(m["growth_1_s"] < 0 for m in out["modes"])
    assert plot.stat().st_size > 10_000


def test_previous_design_on_the_bubble_plateau_is_unstable(capsys, tmp_path):
    """docs/dynamics.md: the previous samarai (10 g wing at 6.8 deg incidence, ballast 1 cm under
    the disc) trims at 761.6 RPM on the level-2 section table and its precession grows at +1.14/s
    (840 RPM and +0.95/s on the level-0 table)."""
    d = yaml.safe_load(resolve_vehicle("samarai").read_text())
    d["wing"]["mass"] = 0.010
    d["wing"]["stations"]["twist_deg"] = [6.8] * 4
    d["point_masses"][0]["position"] = [0.0, -0.025, -0.010]
    f = tmp_path / "previous.yaml"
    f.write_text(yaml.safe_dump(d))
    rc, out = _stability_json(capsys, "--vehicle", str(f))
    assert rc == 0 and out["summary"]["stable"] is False
    assert out["summary"]["rpm"] == pytest.approx(761.6, abs=3)
    top = out["modes"][0]
    assert top["kind"] == "precession" and top["growth_1_s"] == pytest.approx(1.14, abs=0.03)
    assert out["verdict"].startswith("UNSTABLE: least-damped mode is the precession (+1.1")


def test_text_output_names_every_mode(capsys):
    assert main(["stability"]) == 0
    text = capsys.readouterr().out
    assert "verdict   stable: least-damped mode is the precession (-0.0408/s, decays e-fold in 24.5 s)" in text
    assert "precesses with the spin at 2.67 rad/s" in text
    assert "nutation" in text and "heave" in text


def test_flat_wing_cannot_hover_and_says_why(capsys):
    """The CFD-validation vehicle has no propeller: it cannot hold its rotation rate."""
    rc, out = _stability_json(capsys, "--vehicle", "flat-wing")
    assert rc == 1 and out["hovers"] is False and out["modes"] == []
    assert "no propeller" in out["reason"]
    assert main(["stability", "--vehicle", "flat-wing"]) == 1
    assert capsys.readouterr().out.startswith("flat-wing cannot hover: no hover trim found")


def test_torque_free_nutation_is_named_and_neutral():
    """A torque-free body spinning about its major axis: the mode at Omega sqrt((Jz-Jx)(Jz-Jy)/(Jx Jy))
    (body frame) is the nutation, undamped."""
    from monocopter.flight.stability import body_rhs, modes_of
    J = np.diag([3.0e-4, 4.0e-5, 3.3e-4])
    rate = 60.0
    f = body_rhs(0.03, J, lambda v, om: (np.zeros(3), np.zeros(3)))
    m = modes_of(f, np.concatenate([np.zeros(3), [0.0, 0.0, rate], [0.0, 0.0, -9.80665]]))
    nut = rate * np.sqrt((J[2, 2] - J[0, 0]) * (J[2, 2] - J[1, 1]) / (J[0, 0] * J[1, 1]))
    modes = describe(m.jacobian, np.array([0.0, 0.0, rate]), rate, 0.2)
    wobble = [md for md in modes if md.kind == "nutation"]
    assert len(wobble) == 1
    assert wobble[0].body_freq_rad_s == pytest.approx(nut, rel=1e-6)
    assert abs(wobble[0].growth_1_s) < 1e-6 and abs(wobble[0].damping_ratio) < 1e-6
    assert all(sum(md.shares.values()) == pytest.approx(1.0) for md in modes)


def test_samarai_v0_precesses_with_the_spin(capsys, tmp_path):
    """docs/dynamics.md: samarai-v0 on the CFD table has a growing precession (+1.51/s on the level-2
    section table, +1.62/s on level 0; inertial frequency |Im| - Omega = -0.66 rad/s: the spin axis
    precesses in the direction of the spin).
    The sense comes from the eigenvector here, not from the sign of |Im| - Omega."""
    from monocopter.flight.reference_vehicle import reference_vehicle_dict
    f = tmp_path / "v0.yaml"
    f.write_text(yaml.safe_dump(reference_vehicle_dict()))
    rc, out = _stability_json(capsys, "--vehicle", str(f))
    top = out["modes"][0]
    assert rc == 0 and top["kind"] == "precession"
    assert top["growth_1_s"] == pytest.approx(1.51, abs=0.02)
    assert top["precession_rad_s"] == pytest.approx(out["trim"]["rate_rad_s"] - top["eigenvalue"]["im"], abs=1e-9)
    assert 0.5 < top["precession_rad_s"] < 0.8
    assert "precesses with the spin" in top["words"]

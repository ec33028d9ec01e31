"""Sweeps of a few alphas (flap limits, outer Re at the working angles) as increments over a full curve."""
import numpy as np
import pandas as pd
import pytest

from monocopter.cfd2d import polar as polar_format
from monocopter.tables import accuracy, fit as fitmod

FULL = np.arange(-8.0, 20.01, 2.0)
TAU = 0.6      # flap effectiveness


def truth(alpha, flap, re):
    """An attached section whose flap effect is a zero-lift-angle shift (constant in alpha) and
    whose Re effect scales the lift slope (linear in alpha): what the increment model assumes."""
    cl = 2 * np.pi * (re / 25000) ** 0.05 * (alpha + TAU * flap + 0.07)
    return cl, 0.02 * (re / 25000) ** -0.5 + 0.01 * cl ** 2, -0.1 - 0.5 * flap + 0 * alpha


def _polar(tmp_path, sweeps):
    """sweeps: [(re, flap_deg, alphas_deg)] of the analytic section."""
    rows = []
    for re, fl, alphas in sweeps:
        for a in alphas:
            cl, cd, cm = (float(v) for v in truth(np.radians(a), np.radians(fl), re))
            rows.append({"section": "naca4406", "re": re, "flap_deg": fl, "alpha_deg": a, "mesh_level": 2,
                         "status": "converged", "cl": cl, "cd": cd, "cm": cm, "cl_rms": 0.0, "cd_rms": 0.0,
                         "cm_rms": 0.0, "avg_window_s": 0.5, "shedding_hz": float("nan"), "solver": "analytic",
                         "iterations": 0, "case": f"re{re:g}_f{fl:g}_a{a:g}"})
    meta = {"section": "naca4406", "created": "analytic", "openfoam_version": None, "mesh": {},
            "settings": {}, "failed": []}
    csv, _ = polar_format.write_polar(pd.DataFrame(rows, columns=polar_format.COLUMNS),
                                      tmp_path / "polar.csv", meta)
    return fitmod.read_polar(csv)


PLAN = [(25000, 0, FULL), (25000, 30, [-4, 0, 4, 8]), (25000, -30, [-4, 0, 4, 8]),
        (12000, 0, [0, 4, 8]), (53000, 0, [0, 4, 8])]


def test_a_sparse_flap_sweep_is_its_base_plus_a_line_and_matches_a_linear_flap_effect(tmp_path):
    fit = fitmod.fit_polar(_polar(tmp_path, PLAN))
    assert not fit.extra["dropped"]
    assert np.allclose(np.degrees(fit.flap_axis), [-30, 0, 30]) and list(fit.re_axis) == [12000, 25000, 53000]
    width = np.radians(fit.settings.blend_width_deg)
    i, j = list(fit.re_axis).index(25000), 2
    c = fit.curves[(i, j)]
    assert isinstance(c, fitmod.IncrementCurve) and c.base is fit.curves[(i, 1)] and c.n_points == 4
    # the analytic flap effect on cl is a shift of the zero-lift angle: constant in alpha while attached,
    # so between the sweep's points (2 and 6 deg, not CFD points of this sweep) the curve is right
    a = np.radians([2.0, 6.0])
    want = truth(a, np.radians(30), 25000)
    assert np.allclose(c.value("cl", a, fit.cd90, width, fit.xcp_k), want[0], atol=0.01)
    assert np.allclose(c.value("cm", a, fit.cd90, width, fit.xcp_k), want[2], atol=0.003)
    # beyond the sweep's own points the increment is held, not extrapolated along its slope
    inc = lambda x: c.splines["cl"](x) - c.base.splines["cl"](x)  # noqa: E731
    assert inc(np.radians(16.0)) == pytest.approx(inc(np.radians(8.0)))
    assert inc(np.radians(-8.0)) == pytest.approx(inc(np.radians(-4.0)))
    assert c.splines["cl"](np.radians(16.0), 1) == pytest.approx(c.base.splines["cl"](np.radians(16.0), 1))


def test_the_corners_take_the_flap_increment_of_the_re_that_has_it(tmp_path):
    fit = fitmod.fit_polar(_polar(tmp_path, PLAN))
    hows = {(r, round(f)): how for r, f, how in fit.filled}
    assert set(hows) == {(12000, 30), (12000, -30), (53000, 30), (53000, -30)}
    assert hows[(12000, 30)] == "flap increment at Re 25000 over flap +0 deg"
    alpha = fitmod.alpha_grid(fit.settings)
    g = fitmod.grid_data(fit, alpha)
    # c(12k, 30) = c(12k, 0) + c(25k, 30) - c(25k, 0) at every grid node and slope
    assert np.allclose(g[0, 2], g[0, 1] + g[1, 2] - g[1, 1])
    assert np.all(np.isfinite(g))


def test_held_out_points_of_a_sparse_sweep_are_refitted_over_the_same_base(tmp_path):
    polar = _polar(tmp_path, PLAN)
    fit = fitmod.fit_polar(polar)
    loo = accuracy.leave_one_out(polar, fit)
    at = (loo["flap"] == np.radians(30)) & (loo["re"] == 25000)
    assert at.sum() == 4                      # every point of the 4-alpha sweep is held out in turn
    err = np.abs(loo["loo_cl"][at] - loo["cfd_cl"][at])
    # a constant flap effect: any straight line through the other three gets the fourth
    assert np.max(err) < 0.01
    at = loo["re"] == 12000
    assert at.sum() == 3


def test_too_few_points_or_no_base_is_dropped_not_guessed(tmp_path):
    fit = fitmod.fit_polar(_polar(tmp_path, [(25000, 0, FULL), (25000, 30, [0, 4]), (40000, 10, [0, 4, 8])]))
    assert {(r, round(f)) for r, f, _ in fit.extra["dropped"]} == {(25000, 30), (40000, 10)}
    assert list(fit.flap_axis) == [0.0]


def test_a_held_out_miss_counts_as_within_the_cfd_uncertainty_only_inside_its_u95():
    pred = {"region": np.array(["attached"] * 3 + ["stall"], dtype=object),
            "cfd_cl": np.array([0.5, 0.5, 0.5, 1.0]), "loo_cl": np.array([0.51, 0.56, 0.60, 1.3]),
            "u95_cl": np.array([0.001, 0.08, 0.05, 0.001]),
            "cfd_cd": np.full(4, 0.05), "loo_cd": np.array([0.05, 0.06, 0.05, 0.2]), "u95_cd": np.full(4, 0.001)}
    w = accuracy.misses_within_u95(pred)
    # cl: 0.06 and 0.10 miss the 0.03 target; only the first lies inside its 0.08; the stall point is not counted
    assert w["cl"] == {"misses": 2, "within_u95": 1}
    assert w["cd"] == {"misses": 1, "within_u95": 0}

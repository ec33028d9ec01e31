"""Section tables: fit accuracy, C1 blend, full-circle coverage, file checks, CLI.

Polars here are analytic (monocopter.tables.synthetic) written in the exact
monocopter-polar/1 CSV + sidecar format, so every held-out point has an exact
truth to compare with.
"""
from __future__ import annotations

import json
import shutil

import numpy as np
import pytest

from monocopter.errors import TableError
from monocopter.filehash import sha256_file
from monocopter.sections.base import SectionModel
from monocopter.tables import build, fit, format as fmt, highangle, accuracy, synthetic

RE = 4e4
FLAPS = (-20, -10, 0, 10, 20)


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    """A table built by the build CLI from an analytic polar with one failed row."""
    root = tmp_path_factory.mktemp("tbl")
    polar = synthetic.write_polar(root / "cfd" / "naca4406.csv", noise=0.002, seed=1, failed=((RE, 0, 5.0),))
    out = root / "tables" / "naca4406.json"
    rc = build.main(["--polar", str(polar), "--out", str(out), "--report", str(root / "report")])
    assert rc == 0
    return {"root": root, "polar": polar, "table": out, "model": fmt.load_table(out, section="naca4406")}


def _attached_truth_mask(alpha_deg, flap_deg):
    """Well inside the analytic section's attached range (stall at |alpha - a_L0/2| ~ 11 deg)."""
    return (alpha_deg > -6.0) & (alpha_deg < 7.0) & (np.abs(flap_deg) <= 20)


def test_model_is_a_section_model(built):
    assert isinstance(built["model"], SectionModel)
    assert built["model"].name == "naca4406"


def test_held_out_accuracy_attached(built):
    """Between the CFD alphas (half-degree offsets) and between flap curves (+-5, +-15 deg)."""
    m = built["model"]
    a_deg = np.arange(-9.5, 19.6, 1.0)
    for fl in (-15.0, -5.0, 0.0, 5.0, 15.0):
        fl_r = np.radians(fl)
        cl, cd, cm = m.coefficients(np.radians(a_deg), fl_r, RE)
        tl, td, tm = synthetic.truth(np.radians(a_deg), fl_r, RE)
        att = _attached_truth_mask(a_deg, np.full_like(a_deg, fl))
        assert att.sum() >= 10
        assert np.max(np.abs(cl - tl)[att]) <= 0.03, fl
        assert np.all(np.abs(cd - td)[att] <= np.maximum(0.05 * td[att], 0.003)), fl
        assert np.max(np.abs(cm - tm)[att]) <= 0.01, fl


def test_failed_row_never_fitted(built):
    cl, cd, cm = built["model"].coefficients(np.radians(5.0), 0.0, RE)
    tl, td, tm = synthetic.truth(np.radians(5.0), 0.0, RE)
    assert abs(cl - tl) < 0.02 and abs(cd - td) < 0.003 and abs(cm - tm) < 0.01
    assert built["model"].meta["fit"]["rows_failed_excluded"] == 1


def test_report_meets_targets_and_says_so(built):
    acc = built["model"].meta["accuracy"]["leave_one_out"]
    assert acc["cl"]["attached"]["target_met"] and acc["cd"]["attached"]["target_met"]
    assert acc["cl"]["attached"]["n"] > 50 and acc["cl"]["post-stall"]["n"] > 10
    md = (built["root"] / "report" / "naca4406-accuracy.md").read_text()
    assert "Leave-one-out" in md and "**met**" in md
    for png in ("fit", "full-circle", "loo-errors"):
        assert (built["root"] / "report" / f"naca4406-{png}.png").stat().st_size > 10_000


def test_report_flags_missed_targets(tmp_path):
    """Noisy CFD (0.05 in cl) cannot meet 0.03: the report must say 'not met'."""
    p = synthetic.write_polar(tmp_path / "noisy.csv", flaps_deg=(0, 10), noise=0.05, seed=3)
    pol = fit.read_polar(p)
    f = fit.fit_polar(pol)
    summary, loo, lfo = accuracy.accuracy(pol, f)
    assert summary["leave_one_out"]["cl"]["attached"]["target_met"] is False
    model = fmt.TableSectionModel("naca4406", fit.grid_data(f, fit.alpha_grid(f.settings)), -np.pi,
                                  np.radians(f.settings.alpha_step_deg), f.flap_axis, f.re_axis)
    md = accuracy.write_report(tmp_path / "rep", model, pol, f, summary, loo, lfo).read_text()
    assert "**not met**" in md and "- cl: Re 40000" in md
    # per sweep: one row per (Re, flap) with its alpha step and its own verdict, from the same errors
    rows = [r for r in md.splitlines() if r.startswith("| 40000 |")]
    assert len(rows) == 2 and all("**no**" in r for r in rows)
    for r, fl in zip(rows, (0, 10)):
        cells = [c.strip() for c in r.strip("|").split("|")]
        m = (loo["flap"] == np.radians(fl)) & (loo["region"] == "attached")
        e = np.abs(loo["loo_cl"][m] - loo["cfd_cl"][m])
        a = np.sort(pol.alpha[pol.flap == np.radians(fl)])
        assert float(cells[1]) == fl and float(cells[3]) == pytest.approx(np.degrees(np.median(np.diff(a))), abs=0.05)
        assert int(cells[4]) == int(m.sum()) and float(cells[5]) == pytest.approx(np.sqrt(np.mean(e ** 2)), abs=1e-4)


def _one_sided_slopes(m, a, fl, h):
    """Right and left finite-difference slopes of (cl, cd, cm) at alpha a [rad]."""
    f0 = np.array(m.coefficients(a, fl, RE))
    fp = np.array(m.coefficients(a + h, fl, RE))
    fm = np.array(m.coefficients(a - h, fl, RE))
    return (fp - f0) / h, (f0 - fm) / h


def test_c1_across_blend_boundaries(built):
    m = built["model"]
    width = np.radians(m.meta["fit"]["settings"]["blend_width_deg"])
    for c in m.meta["ranges"]["curves"]:
        lo, hi = np.radians(c["cfd_alpha_deg"])
        fl = np.radians(c["flap_deg"])
        for a in (lo - width, lo, hi, hi + width):
            jumps = []
            for h in (1e-3, 1e-4):
                r, l = _one_sided_slopes(m, np.array(a), fl, h)
                jumps.append(np.abs(r - l))
            # C1: the slope jump vanishes like h (a kink would leave it constant)
            assert np.all(jumps[1] < 0.02), (c["flap_deg"], np.degrees(a), jumps)
            assert np.all(jumps[1] <= 0.2 * jumps[0] + 1e-3), (c["flap_deg"], np.degrees(a), jumps)


def test_c1_everywhere_dense_scan(built):
    """Slope jumps over the full circle (nodes, blend, +-180 deg) all vanish with h."""
    m = built["model"]
    a = np.radians(np.arange(-180.0, 180.0, 0.25)) + 1e-7
    h = 1e-5
    for fl in np.radians(FLAPS):
        r, l = _one_sided_slopes(m, a, fl, h)
        assert np.max(np.abs(r - l)) < 5e-3


def test_kink_detector_can_fail():
    """The same check flags a C0-only curve (|alpha|), so the C1 tests are meaningful."""
    class Kinked:
        def coefficients(self, a, f, re):
            return np.abs(a), np.abs(a), np.abs(a)
    r, l = _one_sided_slopes(Kinked(), np.array(0.0), 0.0, 1e-4)
    assert np.all(np.abs(r - l) > 1.9)


def test_full_circle_and_periodicity(built):
    m = built["model"]
    a = np.radians(np.linspace(-180, 180, 3601))
    for fl in np.radians((-20.0, 3.0, 20.0)):
        cl, cd, cm = m.coefficients(a, fl, RE)
        assert np.all(np.isfinite(cl)) and np.all(cd > 0)
        for k, (x, y) in enumerate(zip(m.coefficients(a, fl, RE), m.coefficients(a + 2 * np.pi, fl, RE))):
            np.testing.assert_allclose(x, y, atol=1e-9)
        np.testing.assert_allclose(np.array(m.coefficients(-np.pi, fl, RE)), np.array(m.coefficients(np.pi, fl, RE)),
                                   atol=1e-12)
        np.testing.assert_allclose(np.array(m.coefficients(np.array(7.0), fl, RE)),
                                   np.array(m.coefficients(np.array(7.0 - 2 * np.pi), fl, RE)), atol=1e-9)
    # at 90 deg the plate model: cd = C_D90, cl = 0, cm = -C_D90/4 (normal force at mid chord)
    cd90 = m.meta["fit"]["cd90"]
    cl, cd, cm = m.coefficients(np.pi / 2, 0.0, RE)
    assert abs(cd - cd90) < 1e-6 and abs(cl) < 1e-6 and abs(cm + cd90 / 4) < 1e-6


def test_plate_model_physics():
    a = np.radians(np.linspace(-179, 179, 359))
    cl, cd, cm = highangle.plate_coefficients(a, 1.98, 0.02)
    cl2, cd2, cm2 = highangle.plate_coefficients(-a, 1.98, 0.02)
    np.testing.assert_allclose(cl, -cl2, atol=1e-12)   # symmetric plate: odd lift, even drag
    np.testing.assert_allclose(cd, cd2, atol=1e-12)
    np.testing.assert_allclose(cm, -cm2, atol=1e-12)
    assert np.all(cd >= 0.02 - 1e-12)                  # never below skin friction
    # nose-down moment for positive incidence in forward and reverse flow (cp aft of c/4)
    assert np.all(cm[(a > 0)] < 0)
    # cd90 recovered from plate points
    pts = np.radians(np.arange(50, 131, 10.0))
    l, d, _ = highangle.plate_coefficients(pts, 1.7, 0.02)
    assert abs(highangle.fit_cd90(pts, l, d) - 1.7) < 0.01
    # centre-of-pressure law recovered from plate points, and clipped to [0, 1/4]
    l, d, m = highangle.plate_coefficients(pts, 1.7, 0.02, xcp_k=0.08)
    assert abs(highangle.fit_xcp_k(pts, l, d, m) - 0.08) < 1e-9
    l, d, m = highangle.plate_coefficients(pts, 1.7, 0.02, xcp_k=0.4)
    assert highangle.fit_xcp_k(pts, l, d, m) == 0.25


def test_blend_is_c1_on_a_steep_curve():
    f = lambda x, nu: (3.0 * x if nu == 0 else 3.0 + 0 * x)  # noqa: E731
    plate = lambda x: highangle.plate_coefficients(x, 1.98, 0.02)[0]  # noqa: E731
    lo, hi, w = np.radians(-8.0), np.radians(15.0), np.radians(10.0)
    for edge in (lo - w, lo, hi, hi + w):
        h = 1e-6
        v = lambda x: highangle.blend(np.array([x]), f, lo, hi, w, plate)[0]  # noqa: E731
        right = (v(edge + h) - v(edge)) / h
        left = (v(edge) - v(edge - h)) / h
        assert abs(right - left) < 1e-3
    assert abs(highangle.blend(np.array([hi + w + 0.1]), f, lo, hi, w, plate)[0] - plate(hi + w + 0.1)) < 1e-12


def test_cd90_from_cfd_when_available(tmp_path):
    a = np.concatenate([np.arange(-10.0, 20.1, 1.0), np.arange(50.0, 91.0, 10.0)])
    p = synthetic.write_polar(tmp_path / "wide.csv", flaps_deg=(0,), alphas_deg=a)
    f = fit.fit_polar(fit.read_polar(p))
    assert "least-squares" in f.cd90_source
    assert abs(f.cd90 - 1.9) < 0.03        # the analytic section's post-stall plate has C_D90 = 1.9


def test_grid_reproduces_fit(built):
    """Hermite on the 0.5 deg grid vs the fitted splines themselves, inside the CFD range."""
    pol = fit.read_polar(built["polar"])
    f = fit.fit_polar(pol)
    a = np.radians(np.random.default_rng(0).uniform(-10, 20, 400))
    w = np.radians(f.settings.blend_width_deg)
    for (i, j), c in f.curves.items():
        got = built["model"].coefficients(a, c.flap, c.re)
        for k, coeff in enumerate(fit.COEFFS):
            assert np.max(np.abs(got[k] - c.value(coeff, a, f.cd90, w, f.xcp_k))) < 2e-4


def test_single_flap_table_and_build_errors(tmp_path, capsys):
    p = synthetic.write_polar(tmp_path / "one.csv", flaps_deg=(0,))
    out = tmp_path / "t" / "naca4406.json"
    assert build.main(["--polar", str(p), "--out", str(out)]) == 0
    m = fmt.load_table(out)
    a = np.radians(np.arange(-5.0, 6.0, 1.0))
    np.testing.assert_allclose(m.coefficients(a, np.radians(15.0), RE), m.coefficients(a, 0.0, RE))
    assert max(m.meta["accuracy"]["grid_vs_fit_max_error"].values()) < 2e-4
    capsys.readouterr()
    assert build.main(["--polar", str(tmp_path / "none.csv"), "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "file not found" in err[0]


def test_reynolds_interpolation(tmp_path):
    p = synthetic.write_polar(tmp_path / "re.csv", res=(2.5e4, 6.4e4), flaps_deg=(0, 10))
    out = tmp_path / "t" / "naca4406.json"
    build.build_table(p, out)
    m = fmt.load_table(out)
    a = np.radians(np.arange(-5.5, 6.0, 1.0))
    cl, cd, _ = m.coefficients(a, np.radians(5.0), 4e4)
    tl, td, _ = synthetic.truth(a, np.radians(5.0), 4e4)
    assert np.max(np.abs(cl - tl)) < 0.03
    assert np.all(np.abs(cd - td) <= np.maximum(0.05 * td, 0.003))
    # clamped outside the Re range
    np.testing.assert_allclose(m.coefficients(a, 0.0, 1e3), m.coefficients(a, 0.0, 2.5e4))


def _rewrite_polar(path, df):
    """Write an edited polar back through the format module, its sidecar's failed list made to match."""
    from monocopter.cfd2d import polar as polar_format
    meta = json.loads(path.with_suffix(".json").read_text())
    meta["failed"] = [{"case": c, "reason": "marked failed"} for c in df.loc[df.status == "failed", "case"]]
    polar_format.write_polar(df, path, meta)


def test_finest_mesh_only_and_dropped_curve(tmp_path):
    import pandas as pd
    p = synthetic.write_polar(tmp_path / "m.csv", flaps_deg=(0, 10, 20))
    df = pd.read_csv(p)
    coarse = df.copy()
    coarse["mesh_level"] = 1
    coarse["cl"] += 0.5                         # a coarse mesh that is badly off
    coarse["case"] += "_L1"
    both = pd.concat([df, coarse], ignore_index=True)
    # flap 10 on the production (fine) mesh: only 2 valid alphas left (too few even for an
    # increment curve); the coarse points there must not stand in for the failed fine ones
    sel = (both.flap_deg == 10) & (both.alpha_deg > -9) & (both.mesh_level == 2)
    both.loc[sel, "status"] = "failed"
    both.loc[sel, ["cl", "cd", "cm"]] = np.nan
    _rewrite_polar(p, both)
    pol = fit.read_polar(p)
    assert pol.mesh_level == "2" and pol.n_other_mesh == len(df)
    f = fit.fit_polar(pol)
    assert f.extra["dropped"] == [(4e4, 10.0, 2)]
    np.testing.assert_allclose(np.degrees(f.flap_axis), [0, 20])
    a = np.radians(2.0)
    c = f.curves[(0, 0)]
    assert abs(c.value("cl", np.array([a]), f.cd90, 0.17)[0] - synthetic.truth(a, 0.0, 4e4)[0]) < 0.01


def test_hole_in_re_flap_rectangle_is_filled(tmp_path):
    import pandas as pd
    p = synthetic.write_polar(tmp_path / "h.csv", res=(3e4, 5e4), flaps_deg=(0, 10, 20))
    df = pd.read_csv(p)
    sel = (df.flap_deg == 10) & (df.re == 3e4)
    df.loc[sel, "status"] = "failed"
    df.loc[sel, ["cl", "cd", "cm"]] = np.nan
    _rewrite_polar(p, df)
    f = fit.fit_polar(fit.read_polar(p))
    assert f.filled == [(3e4, 10.0, "flap")]
    data = fit.grid_data(f, fit.alpha_grid(f.settings))
    np.testing.assert_allclose(data[0, 1], 0.5 * (data[0, 0] + data[0, 2]))


@pytest.fixture()
def copy_table(built, tmp_path):
    dst = tmp_path / "tables"
    shutil.copytree(built["table"].parent, dst)
    return dst / "naca4406.json"


def _edit_json(path, fn):
    meta = json.loads(path.read_text())
    fn(meta)
    path.write_text(json.dumps(meta))


def test_loader_accepts_copy(copy_table):
    m = fmt.load_table(copy_table, section="naca4406")
    assert m.data.shape == (1, 5, 721, 6)


def test_loader_rejects_truncated_grid(copy_table):
    g = fmt.grid_path_for(copy_table)
    g.write_text("\n".join(g.read_text().splitlines()[:-40]) + "\n")
    with pytest.raises(TableError, match="changed or is truncated"):
        fmt.load_table(copy_table)


def test_loader_rejects_truncated_metadata(copy_table):
    copy_table.write_text(copy_table.read_text()[:500])
    with pytest.raises(TableError, match="not valid JSON"):
        fmt.load_table(copy_table)


def test_loader_rejects_changed_source_polar(copy_table):
    src = copy_table.parent / "sources" / "naca4406.csv"
    src.write_text(src.read_text().replace("converged", "unsteady", 1))
    with pytest.raises(TableError, match="has changed"):
        fmt.load_table(copy_table)
    assert fmt.load_table(copy_table, verify_sources=False) is not None


def test_loader_rejects_source_of_another_section(copy_table):
    side = copy_table.parent / "sources" / "naca4406.json"
    d = json.loads(side.read_text())
    d["section"] = "naca0012"
    side.write_text(json.dumps(d))
    _edit_json(copy_table, lambda m: [s.update(sha256=sha256_file(side)) for s in m["sources"]
                                      if s["role"] == "polar-sidecar"])
    with pytest.raises(TableError, match="is for section 'naca0012'"):
        fmt.load_table(copy_table)


def test_loader_rejects_missing_source(copy_table):
    (copy_table.parent / "sources" / "naca4406.json").unlink()
    with pytest.raises(TableError, match="not found"):
        fmt.load_table(copy_table)


def test_loader_rejects_wrong_section_and_version(copy_table):
    with pytest.raises(TableError, match="not 'naca0012'"):
        fmt.load_table(copy_table, section="naca0012")
    _edit_json(copy_table, lambda m: m.update(format="monocopter-table/2"))
    with pytest.raises(TableError, match="unsupported table format"):
        fmt.load_table(copy_table)


def test_loader_rejects_axes_mismatch_even_with_fresh_hash(copy_table):
    _edit_json(copy_table, lambda m: m["axes"].update(flap_deg=[-20, -10, 0, 10, 25]))
    with pytest.raises(TableError, match="coordinates do not match"):
        fmt.load_table(copy_table)


def test_loader_rejects_nan_and_row_mismatch(copy_table):
    g = fmt.grid_path_for(copy_table)
    lines = g.read_text().splitlines()
    parts = lines[100].split(",")
    parts[3] = "nan"
    lines[100] = ",".join(parts)
    g.write_text("\n".join(lines) + "\n")
    _edit_json(copy_table, lambda m: m["grid"].update(sha256=sha256_file(g)))
    with pytest.raises(TableError, match="non-finite"):
        fmt.load_table(copy_table)
    _edit_json(copy_table, lambda m: m["grid"].update(rows=m["grid"]["rows"] - 1))
    with pytest.raises(TableError, match="row count"):
        fmt.load_table(copy_table)


def test_polar_reader_rejects_bad_files(tmp_path):
    p = synthetic.write_polar(tmp_path / "a.csv", flaps_deg=(0,))
    text = p.read_text().splitlines()
    bad = tmp_path / "b.csv"
    bad.write_text("\n".join([text[0].replace(",cm,", ",cmx,")] + text[1:]))
    shutil.copy(p.with_suffix(".json"), bad.with_suffix(".json"))
    with pytest.raises(TableError, match="columns"):
        fit.read_polar(bad)
    nofile = tmp_path / "c.csv"
    shutil.copy(p, nofile)
    with pytest.raises(TableError, match="sidecar"):
        fit.read_polar(nofile)
    # a converged row with a NaN coefficient must be marked failed, not fitted
    import pandas as pd
    df = pd.read_csv(p)
    df.loc[3, "cd"] = np.nan
    df.to_csv(bad, index=False)
    with pytest.raises(TableError, match="non-finite"):
        fit.read_polar(bad)
    # a failed row carrying finite garbage is refused, so it can never enter the fit
    df = pd.read_csv(p)
    df.loc[3, "status"] = "failed"
    df.to_csv(bad, index=False)
    side = json.loads(p.with_suffix(".json").read_text())
    side["failed"] = [{"case": df.loc[3, "case"], "reason": "diverged"}]
    bad.with_suffix(".json").write_text(json.dumps(side))
    with pytest.raises(TableError, match="failed row carries coefficients"):
        fit.read_polar(bad)
    side = json.loads(p.with_suffix(".json").read_text())
    side["section"] = "naca0012"
    p.with_suffix(".json").write_text(json.dumps(side))
    with pytest.raises(TableError, match="section"):
        fit.read_polar(p)


def test_section_model_registry(built, tmp_path, monkeypatch):
    from monocopter import tables
    shutil.copytree(built["table"].parent, tmp_path / "tables")
    monkeypatch.setenv("MONOCOPTER_HOME", str(tmp_path))
    tables.registry._load.cache_clear()
    m = tables.section_model("naca4406")
    assert m is not None and m.name == "naca4406"
    assert tables.section_model("naca0012") is None


def test_cli_polar(built, capsys, tmp_path):
    from monocopter.cli import main
    t = str(built["table"])
    assert main(["polar", "--table", t, "--alpha", "5", "-170", "--flap", "10", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    cl, cd, cm = built["model"].coefficients(np.radians([5.0, -170.0]), np.radians(10.0), RE)
    assert out["section"] == "naca4406" and out["re"] == RE
    np.testing.assert_allclose([p["cl"] for p in out["points"]], cl, rtol=1e-9)
    np.testing.assert_allclose([p["cm"] for p in out["points"]], cm, rtol=1e-9)
    assert main(["polar", "--table", t, "--alpha", "4"]) == 0
    text = capsys.readouterr().out
    assert "naca4406" in text and f"{float(built['model'].coefficients(np.radians(4.0), 0.0, RE)[0]):.4f}" in text
    png = tmp_path / "p.png"
    assert main(["polar", "--table", t, "--plot", str(png)]) == 0
    assert png.stat().st_size > 10_000
    bad = tmp_path / "bad.json"
    bad.write_text("{")
    assert main(["polar", "--table", str(bad), "--alpha", "3"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "not valid JSON" in err[0]


def test_stall_angle_not_fooled_by_plate_hump(tmp_path):
    """A sweep to 90 deg (the CFD default sweep) has a flat-plate cl hump near 40 deg; stall is the first one."""
    al = np.array([-10, -6, -3, 0, 3, 6, 9, 12, 15, 20, 30, 45, 60, 75, 90.])
    p = synthetic.write_polar(tmp_path / "wide.csv", flaps_deg=(0,), alphas_deg=al)
    f = fit.fit_polar(fit.read_polar(p))
    a_minus, a_plus = accuracy.stall_angles(f.curves[(0, 0)])
    # the analytic section stalls at alpha ~ a_L0/2 + 11 deg = 8.7 deg (logistic width 1.5 deg)
    assert a_plus is not None and 5.0 < np.degrees(a_plus) < 10.0
    assert a_minus is None              # its negative stall (-13 deg) lies beyond the sweep
    lab = accuracy.regions(np.radians(al), a_minus, a_plus)
    assert list(lab[:5]) == ["attached"] * 5 and lab[-5:].tolist() == ["post-stall"] * 5


def test_shipped_tables_load_and_are_smooth():
    """Every table shipped in tables/ passes the loader's checks (hashes, schema, provenance),
    covers the full circle and is C1 in alpha."""
    from monocopter.paths import tables_dir
    shipped = sorted(tables_dir().glob("*.json"))
    if not shipped:
        pytest.skip("no shipped tables in this checkout")
    for path in shipped:
        m = fmt.load_table(path, section=path.stem)
        a = np.radians(np.arange(-180.0, 180.0, 0.25)) + 1e-7
        for fl in m.flap_axis:
            cl, cd, cm = m.coefficients(a, fl, m.re_axis[0])
            assert np.all(np.isfinite(cl)) and np.all(cd > 0)
            r, l = _one_sided_slopes(m, a, fl, 1e-5)
            assert np.max(np.abs(r - l)) < 5e-3


def test_five_point_curve_builds_with_gcv_fallback(tmp_path):
    """The smallest curve the fit accepts (5 alphas, e.g. the quick workflow level) still builds:
    leave-one-out would leave 4 points, below scipy's minimum, so it falls back to GCV."""
    p = synthetic.write_polar(tmp_path / "five.csv", flaps_deg=(0,), alphas_deg=np.array([-4.0, 0, 4, 8, 30]))
    out = tmp_path / "t" / "naca4406.json"
    assert build.main(["--polar", str(p), "--out", str(out)]) == 0
    m = fmt.load_table(out)
    tl = synthetic.truth(np.radians(2.0), 0.0, RE)[0]
    assert abs(m.coefficients(np.radians(np.array([2.0])), 0.0, RE)[0][0] - tl) < 0.1

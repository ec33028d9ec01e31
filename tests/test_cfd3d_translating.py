"""cfd3d.translating: the translating-wing case is generated right (no OpenFOAM run), and its references.

What must hold: the inflow is the hover speed of the 75 %-span station along +x, the wing's
chord line is at the asked angle of attack, every dictionary parses (PyFoam) with nothing left
unfilled, the box's background cell is the level's, and the lifting-line reference reduces to
a0 / (1 + a0 / (pi AR)) on a linear section.
"""
import math
import re

import numpy as np
import pytest

from monocopter.cfd3d import mesh3d, translating as tr
from monocopter.errors import InputError
from monocopter.vehicle import load_vehicle


def _stl_points(path):
    return np.array([[float(x) for x in m.groups()] for m in
                     re.finditer(r"vertex\s+(\S+)\s+(\S+)\s+(\S+)", path.read_text())])


@pytest.mark.parametrize("alpha", [0.0, 5.0, 10.0])
def test_case_has_the_hover_inflow_and_the_angle_of_attack(tmp_path, alpha):
    from PyFoam.RunDictionary.ParsedParameterFile import ParsedParameterFile
    v = load_vehicle("samarai")
    spec = tr.TranslatingSpec(alpha_deg=alpha, mesh="fam1", iterations=300, average_iterations=50, nprocs=2)
    facts = tr.build_case(spec, tmp_path / "c")
    case = tmp_path / "c"
    # the hover Reynolds number at 75 % span: Omega(hover_rpm_guess) x distance from the spin axis
    hc = tr.HoverCondition(**facts["hover"])
    assert hc.speed == pytest.approx(v.hover_rpm_guess * 2 * math.pi / 60 * hc.radius, rel=1e-12)
    assert hc.reynolds == pytest.approx(30300, rel=0.01)        # config/vehicles/samarai.yaml's figure
    assert hc.aspect_ratio == pytest.approx(0.24 ** 2 / (0.24 * 0.0725), rel=1e-9)
    U = ParsedParameterFile(str(case / "0" / "U"))
    inlet = U["boundaryField"]["inlet"]["value"]
    assert str(inlet).split()[0] == "uniform"
    assert [float(x) for x in inlet[1]] == pytest.approx([hc.speed, 0.0, 0.0], rel=1e-9)
    assert U["boundaryField"]["wing"]["type"] == "noSlip" and U["boundaryField"]["sides"]["type"] == "slip"
    # the chord line (leading edge = min x, trailing edge = max x) of every station, leading edge up
    pts = _stl_points(case / "constant" / "triSurface" / "wing.stl")
    for y in v.wing.y:
        st = pts[np.abs(pts[:, 1] - y) < 1e-9]
        le, te = st[np.argmin(st[:, 0])], st[np.argmax(st[:, 0])]
        assert math.degrees(math.atan2(le[2] - te[2], te[0] - le[0])) == pytest.approx(alpha, abs=1e-6)
    for rel in ("system/controlDict", "system/fvSolution", "system/fvSchemes", "system/decomposeParDict",
                "system/blockMeshDict", "system/snappyHexMeshDict", "constant/transportProperties", "0/p", "0/U"):
        text = (case / rel).read_text()
        assert not re.search(r"@[A-Z_]+@", text), rel
        ParsedParameterFile(str(case / rel))                 # parses as an OpenFOAM dictionary
    cd = ParsedParameterFile(str(case / "system" / "controlDict"))
    assert cd["application"] == "simpleFoam" and cd["endTime"] == 300
    assert cd["functions"]["forces"]["rhoInf"] == pytest.approx(v.air.density)
    tp = ParsedParameterFile(str(case / "constant" / "transportProperties"))
    assert float(tp["nu"]) == pytest.approx(v.air.kinematic_viscosity)
    assert ParsedParameterFile(str(case / "system" / "decomposeParDict"))["numberOfSubdomains"] == 2
    snappy = (case / "system" / "snappyHexMeshDict").read_text()
    assert "addLayers       true;" in snappy and "wing { nSurfaceLayers 3; }" in snappy
    assert "wing { level (5 5); patchInfo { type wall; } }" in snappy


def test_box_background_cell_is_the_levels_core_cell():
    span = 0.24
    for name in mesh3d.FAMILY:
        lev = mesh3d.LEVELS[name]
        nx, ny, nz = tr.box_counts(lev)
        core_cell = 2 * mesh3d.Domain.for_span(span).core_half / lev.n_core
        assert (tr.UPSTREAM + tr.DOWNSTREAM) * span / nx == pytest.approx(core_cell, rel=1e-12)
        assert 2 * tr.HALF_WIDTH * span / ny == pytest.approx(core_cell, rel=1e-12) and ny == nz
        text = tr.block_mesh_dict(span, lev)
        assert f"({nx} {ny} {nz}) simpleGrading (1 1 1)" in text


def test_spec_refuses_the_plate_levels_and_wild_angles():
    with pytest.raises(InputError, match="mesh"):
        tr.TranslatingSpec(mesh="medium").check()
    with pytest.raises(InputError, match="alpha_deg"):
        tr.TranslatingSpec(alpha_deg=35).check()


def test_lifting_line_reference_is_the_finite_wing_slope_on_a_linear_section():
    """On a linear section cl = a0 (alpha - alpha0) the fixed point is a0 / (1 + a0 / (pi AR))."""
    a0, alpha0 = 5.9, math.radians(-2.0)

    class Linear:
        def coefficients(self, a, flap, re):
            a = np.asarray(a, float)
            return a0 * (a - alpha0), 0 * a, 0 * a

    v = load_vehicle("samarai")
    hc = tr.hover_condition(v)
    alpha = math.radians(6.0)
    out = tr.lifting_line_cl(Linear(), alpha, hc)
    assert out == pytest.approx(a0 / (1 + a0 / (math.pi * hc.aspect_ratio)) * (alpha - alpha0), rel=1e-8)


def test_thin_airfoil_zero_lift_angle():
    """NACA 4406 (4 % camber at 40 %): -4.1545 deg by quadrature of the closed-form camber slope;
    a symmetric section: zero; thickness does not enter."""
    assert math.degrees(tr.thin_airfoil_zero_lift("naca4406")) == pytest.approx(-4.1545, abs=2e-3)
    assert tr.thin_airfoil_zero_lift("naca4412") == pytest.approx(tr.thin_airfoil_zero_lift("naca4406"), abs=1e-12)
    assert tr.thin_airfoil_zero_lift("naca0012") == pytest.approx(0.0, abs=1e-12)


def _fake_result(alpha, lift_n, mesh="fam1"):
    """A result.json as record_case writes it, without OpenFOAM."""
    import dataclasses
    from monocopter.vehicle import vehicle_fingerprint
    v = load_vehicle("samarai")
    hc = tr.hover_condition(v)
    q = 0.5 * v.air.density * hc.speed ** 2 * hc.area
    spec = tr.TranslatingSpec(alpha_deg=alpha, mesh=mesh)
    return {"spec": dataclasses.asdict(spec), "hover": dataclasses.asdict(hc),
            "mesh_level": dataclasses.asdict(mesh3d.LEVELS[mesh]), "vehicle_sha256": vehicle_fingerprint("samarai"),
            "cells": 1234, "layers": {}, "checkMesh": {}, "iterations_run": 800, "stopped_early": False,
            "lift_N": lift_n, "drag_N": 0.1 * lift_n, "side_N": 0.0, "lift_spread": 0.01,
            "CL": lift_n / q, "CD": 0.1 * lift_n / q, "wall_time_s": {}, "cpu_time_s": {"snappyHexMesh": 1.0, "simpleFoam": 2.0}}


def test_a_recorded_table_is_re_referenced_with_its_cfd_kept(tmp_path):
    """collect --recorded: the cases a table recorded give the same CFD columns as their folders did,
    the references made anew; a table of another vehicle definition is refused."""
    import json
    from monocopter.errors import MonocopterError
    work = tmp_path / "work"
    res = _fake_result(5.0, 0.25)
    d = work / tr.case_id(tr.TranslatingSpec(alpha_deg=5.0))
    d.mkdir(parents=True)
    (d / "result.json").write_text(json.dumps(res))
    csv1, js1, _ = tr.collect("fam1", work, tmp_path / "a")
    csv2, js2, _ = tr.collect("fam1", None, tmp_path / "b", recorded=js1)
    assert csv2.read_text() == csv1.read_text()
    p1, p2 = json.loads(js1.read_text()), json.loads(js2.read_text())
    assert p2["cases"] == p1["cases"] and p2["cases_from"] == str(js1)
    assert len(p2["section_table_sha256"]) == 64
    p1["vehicle_sha256"] = "0" * 64
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps(p1))
    with pytest.raises(MonocopterError, match="another definition"):
        tr.collect("fam1", None, tmp_path / "c", recorded=bad)
    with pytest.raises(MonocopterError, match="not 'samarai' on fam2"):
        tr.collect("fam2", None, tmp_path / "c", recorded=js1)
    with pytest.raises(MonocopterError, match="--work"):
        tr.collect("fam1", work, tmp_path / "c", recorded=js1)
    assert not (tmp_path / "c").exists()


def test_the_infinite_wing_is_the_sections_slab_on_the_levels_cells(tmp_path):
    """planform infinite: the 75 %-span section at alpha, straight through a slab one background
    cell wide (slip sides, so symmetry planes), the wake box only, the mesh's seed point in the slab
    and outside the wing, the coefficients referred to chord x slab width."""
    from PyFoam.RunDictionary.ParsedParameterFile import ParsedParameterFile
    v = load_vehicle("samarai")
    hc = tr.hover_condition(v)
    lev = mesh3d.LEVELS["fam2"]
    spec = tr.TranslatingSpec(alpha_deg=4.0, mesh="fam2", planform="infinite")
    facts = tr.build_case(spec, tmp_path / "c")
    case = tmp_path / "c"
    y0, y1 = tr.slab_y(hc.span, lev)
    cell = 2 * mesh3d.Domain.for_span(hc.span).core_half / lev.n_core
    assert y1 - y0 == pytest.approx(cell, rel=1e-12) and 0.5 * (y0 + y1) == pytest.approx(0.5 * hc.span)
    assert facts["box_cells"][1] == 1 and facts["reference_area_m2"] == pytest.approx(hc.chord * cell, rel=1e-12)
    bm = ParsedParameterFile(str(case / "system" / "blockMeshDict"))
    ys = sorted({float(p[1]) for p in bm["vertices"]})
    assert ys == pytest.approx([y0, y1], rel=1e-7)
    # one constant section, chord of the 75 % station, at alpha, reaching past both sides
    pts = _stl_points(case / "constant" / "triSurface" / "wing.stl")
    assert pts[:, 1].min() < y0 - 0.5 * cell and pts[:, 1].max() > y1 + 0.5 * cell
    for y in np.unique(np.round(pts[:, 1], 12)):
        st = pts[np.abs(pts[:, 1] - y) < 1e-9]
        le, te = st[np.argmin(st[:, 0])], st[np.argmax(st[:, 0])]
        assert math.degrees(math.atan2(le[2] - te[2], te[0] - le[0])) == pytest.approx(4.0, abs=1e-6)
        assert np.hypot(*(te - le)[[0, 2]]) == pytest.approx(hc.chord, rel=1e-6)
    snappy = ParsedParameterFile(str(case / "system" / "snappyHexMeshDict"))
    assert set(snappy["castellatedMeshControls"]["refinementRegions"]) == {"wake"}
    loc = [float(x) for x in snappy["castellatedMeshControls"]["locationInMesh"]]
    assert y0 < loc[1] < y1 and loc[0] > pts[:, 0].max()
    assert tr.case_id(spec).endswith("-infinite") and tr.case_id(spec) != tr.case_id(tr.TranslatingSpec(alpha_deg=4.0, mesh="fam2"))


def test_the_rectangular_wing_is_the_section_at_its_aspect_ratio_on_the_same_cells(tmp_path):
    """planform rectangular: the 75 %-span section, straight, at alpha, aspect_ratio chords long
    from y = 0; the box keeps the vehicle's background cell and its margins beyond both tips
    (widened by whole cells), the tip tubes sit at the rectangle's ends, and the coefficients are
    referred to chord x span; the references are of that wing."""
    from PyFoam.RunDictionary.ParsedParameterFile import ParsedParameterFile
    v = load_vehicle("samarai")
    hc = tr.hover_condition(v)
    lev = mesh3d.LEVELS["fam1"]
    cell = tr.core_cell(hc.span, lev.n_core)
    spec = tr.TranslatingSpec(alpha_deg=3.0, mesh="fam1", planform="rectangular", aspect_ratio=6.6)
    facts = tr.build_case(spec, tmp_path / "c")
    b = 6.6 * hc.chord
    pts = _stl_points(tmp_path / "c" / "constant" / "triSurface" / "wing.stl")
    assert pts[:, 1].min() == pytest.approx(0.0, abs=1e-12) and pts[:, 1].max() == pytest.approx(b, rel=1e-9)
    for y in (0.0, b):
        st = pts[np.abs(pts[:, 1] - y) < 1e-9]
        le, te = st[np.argmin(st[:, 0])], st[np.argmax(st[:, 0])]
        assert math.degrees(math.atan2(le[2] - te[2], te[0] - le[0])) == pytest.approx(3.0, abs=1e-6)
        assert np.hypot(*(te - le)[[0, 2]]) == pytest.approx(hc.chord, rel=1e-6)
    assert facts["reference_area_m2"] == pytest.approx(b * hc.chord, rel=1e-12)
    bm = ParsedParameterFile(str(tmp_path / "c" / "system" / "blockMeshDict"))
    ys = sorted({float(q[1]) for q in bm["vertices"]})
    n_y = facts["box_cells"][1]
    assert (ys[1] - ys[0]) / n_y == pytest.approx(cell, rel=1e-7)               # the same background cell
    assert n_y == tr.box_counts(lev)[1] + math.ceil((b - hc.span) / cell)
    assert 0.5 * (ys[0] + ys[1]) == pytest.approx(0.5 * b, rel=1e-7)
    assert -ys[0] >= (tr.HALF_WIDTH - 0.5) * hc.span - 1e-9                    # at least the vehicle's margin
    geo = ParsedParameterFile(str(tmp_path / "c" / "system" / "snappyHexMeshDict"))["geometry"]
    assert float(geo["tip"]["point1"][1]) == pytest.approx(b, rel=1e-6) and float(geo["rootTip"]["point1"][1]) == 0.0
    assert float(geo["wake"]["max"][1]) > b
    assert tr.case_id(spec).endswith("-ar6.6")
    # the reduced-order side flies the same rectangle: lifting line at AR 6.6
    hw = tr.wing_condition(spec, hc)
    assert hw.aspect_ratio == pytest.approx(6.6, rel=1e-12) and hw.area == pytest.approx(b * hc.chord, rel=1e-12)
    for bad in ({"planform": "rectangular"}, {"aspect_ratio": 6.6}, {"planform": "rectangular", "aspect_ratio": 40.0}):
        with pytest.raises(InputError, match="aspect_ratio"):
            tr.TranslatingSpec(**bad).check()


def test_a_level_variant_carries_its_wing_level_and_layers(tmp_path):
    spec = tr.TranslatingSpec(alpha_deg=0.0, mesh="fam1", planform="infinite", wing_level=7, n_layers=8)
    lev = spec.level()
    assert lev.name == "fam1-w7-l8" and lev.wing_level == (7, 7) and lev.n_layers == 8
    assert lev.n_core == mesh3d.LEVELS["fam1"].n_core and tr.TranslatingSpec(mesh="fam1").level() is mesh3d.LEVELS["fam1"]
    facts = tr.build_case(spec, tmp_path / "c")
    assert facts["mesh_level"]["name"] == "fam1-w7-l8"
    snappy = (tmp_path / "c" / "system" / "snappyHexMeshDict").read_text()
    assert "wing { level (7 7); patchInfo { type wall; } }" in snappy and "wing { nSurfaceLayers 8; }" in snappy
    assert "fam1-w7-l8" in tr.case_id(spec)


@pytest.mark.parametrize("field, kw", [("planform", {"planform": "half"}), ("wing_level", {"wing_level": 12}),
                                       ("n_layers", {"n_layers": -1})])
def test_spec_names_the_bad_field(field, kw):
    with pytest.raises(InputError, match=field):
        tr.TranslatingSpec(**kw).check()


def test_an_unknown_level_is_refused_before_the_case_is_named():
    with pytest.raises(InputError, match="mesh"):
        tr.case_id(tr.TranslatingSpec(mesh="fam9"))


def test_the_infinite_wing_ladder_table(tmp_path):
    """infinite_wing.collect: per case the wall cell (background cell / 2^level), the 2-D table's and
    the thin airfoil's section lift at the case's angle, the CFD against the table; finite-wing
    cases under the same folder are left out."""
    import csv
    import dataclasses
    import json
    from monocopter.cfd3d import infinite_wing as iw
    v = load_vehicle("samarai")
    hc = tr.hover_condition(v)
    work = tmp_path / "work"
    for spec, cl in ((tr.TranslatingSpec(alpha_deg=0.0, mesh="fam1", planform="infinite"), 0.52),
                     (tr.TranslatingSpec(alpha_deg=0.0, mesh="fam1", planform="infinite", wing_level=6), 0.36),
                     (tr.TranslatingSpec(alpha_deg=0.0, mesh="fam1"), 0.28)):
        res = _fake_result(0.0, 1.0)
        area = tr.reference_area(spec, hc)
        q = tr.dynamic_pressure_area(v, hc, area)
        res.update(spec=dataclasses.asdict(spec), mesh_level=dataclasses.asdict(spec.level()), reference_area_m2=area,
                   lift_N=cl * q, CL=cl, layers={"patches": {"wing": {"layers": 2.9, "thickness_m": 2e-3}}})
        d = work / tr.case_id(spec)
        d.mkdir(parents=True)
        (d / "result.json").write_text(json.dumps(res))
    csv_path, json_path, png = iw.collect(work, tmp_path / "out")
    rows = list(csv.DictReader(csv_path.open()))
    assert [r["level"] for r in rows] == ["fam1", "fam1-w6"] and png.stat().st_size > 0
    cell = 2 * mesh3d.Domain.for_span(hc.span).core_half / 8
    assert float(rows[0]["wall_cell_m"]) == pytest.approx(cell / 32, rel=1e-5)
    assert float(rows[1]["wall_cell_m"]) == pytest.approx(cell / 64, rel=1e-5)
    table = tr._section(v)[1]
    cl_table = float(table.coefficients([0.0], 0.0, hc.reynolds)[0][0])
    assert float(rows[0]["cl_2d_table"]) == pytest.approx(cl_table, rel=1e-5)
    assert float(rows[0]["cfd_vs_table"]) == pytest.approx(0.52 / cl_table - 1, rel=1e-4)
    assert float(rows[0]["cl_thin"]) == pytest.approx(-2 * math.pi * tr.thin_airfoil_zero_lift("naca4406"), rel=1e-5)
    assert len(json.loads(json_path.read_text())["cases"]) == 2


@pytest.mark.parametrize("alpha", [0.0, 8.0])
def test_a_band_and_a_near_wake_box_of_the_wings_cells(tmp_path, alpha):
    """--band / --near-wake: cells of the wing level within band_chords chords of the wing (and one
    level coarser to three times that), and a box of them from just ahead of the trailing edge of
    the pitched section to near_wake_chords chords behind it, covering the wing's span."""
    from PyFoam.RunDictionary.ParsedParameterFile import ParsedParameterFile
    v = load_vehicle("samarai")
    hc = tr.hover_condition(v)
    spec = tr.TranslatingSpec(alpha_deg=alpha, mesh="fam1", wing_level=6, band_chords=0.1, near_wake_chords=1.0)
    assert spec.level().name == "fam1-w6-b0.1-n1" and spec.level().band_chords == 0.1
    tr.build_case(spec, tmp_path / "c")
    snappy = ParsedParameterFile(str(tmp_path / "c" / "system" / "snappyHexMeshDict"))
    regions = snappy["castellatedMeshControls"]["refinementRegions"]
    assert regions["wing"]["mode"] == "distance"
    (d1, l1), (d2, l2) = [[float(x) for x in pair] for pair in regions["wing"]["levels"]]
    assert (d1, l1, l2) == (pytest.approx(0.1 * hc.chord, rel=1e-5), 6, 5) and d2 == pytest.approx(3 * d1, rel=1e-5)
    assert regions["nearWake"]["mode"] == "inside" and float(regions["nearWake"]["levels"][0][1]) == 6
    box = snappy["geometry"]["nearWake"]
    lo, hi = np.array([float(x) for x in box["min"]]), np.array([float(x) for x in box["max"]])
    pts = _stl_points(tmp_path / "c" / "constant" / "triSurface" / "wing.stl")
    te = pts[np.argmax(pts[:, 0])]                          # the trailing edge, pitched to alpha
    assert np.all(lo < te) and np.all(te < hi)
    assert hi[0] - te[0] == pytest.approx(hc.chord, rel=0.05)
    assert lo[1] < pts[:, 1].min() and hi[1] > pts[:, 1].max()


def test_a_band_about_an_unknown_surface_is_refused():
    with pytest.raises(ValueError, match="not a surface"):
        mesh3d.snappy_dict(mesh3d.LEVELS["fam1"], {"wing": "wing.stl"}, [], (0, 0, 0), bands={"disc": [(0.01, 5)]})
    with pytest.raises(InputError, match="band_chords"):
        tr.TranslatingSpec(band_chords=5.0).check()


def test_the_span_loading_is_each_strips_lift_over_its_chord_and_width(tmp_path):
    """span_loading.strip_loading: the bins' mean lift over the window, per strip cl = L / (q c dy)
    with the wing's chord at the strip's middle; the plot is written where a case has one."""
    from monocopter.cfd3d import span_loading
    v = load_vehicle("samarai")
    spec = tr.TranslatingSpec(alpha_deg=0.0, mesh="fam1")
    wing = tr.case_wing(spec, v, 0.0)
    post = tmp_path / "case" / "postProcessing" / "forces" / "0"
    post.mkdir(parents=True)
    edges = np.linspace(wing.y[0], wing.y[-1], 5)
    lift = np.array([[0.01, 0.02, 0.02, 0.01], [0.03, 0.04, 0.04, 0.03]])     # the window is the last row
    vec = lambda z: f"(0 0 {z})"  # noqa: E731
    post.joinpath("forceBin.dat").write_text(
        f"# bins : 4\n# start : {edges[0]}\n# delta : {edges[1] - edges[0]}\n# Time "
        + " ".join(f"{k}:(total_x total_y total_z) {k}:(p_x p_y p_z) {k}:(v_x v_y v_z)" for k in range(4)) + "\n"
        + "\n".join(f"{t} " + " ".join(f"{vec(z)} {vec(z)} {vec(0)}" for z in row) for t, row in zip((1, 2), lift)) + "\n")
    q = 20.0
    sl = span_loading.strip_loading(tmp_path / "case", wing, q, 1)
    chord = np.interp(0.5 * (edges[1:] + edges[:-1]), wing.y, wing.chord)
    assert sl["lift_N"] == pytest.approx(lift[-1]) and sl["y_edges_m"] == pytest.approx(edges)
    assert sl["cl"] == pytest.approx(lift[-1] / (q * chord * np.diff(edges)), rel=1e-12)
    assert span_loading.strip_loading(tmp_path / "none", wing, q, 1) is None
    png = span_loading.plot([{"spec": {"alpha_deg": 0.0}, "span_loading": sl}], tmp_path / "s.png", "t", ("slab", 0.2))
    assert png.stat().st_size > 1000 and span_loading.plot([{"spec": {"alpha_deg": 0.0}}], tmp_path / "n.png", "t") is None

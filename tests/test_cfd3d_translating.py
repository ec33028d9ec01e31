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
    csv1, js1 = tr.collect("fam1", work, tmp_path / "a")
    csv2, js2 = tr.collect("fam1", None, tmp_path / "b", recorded=js1)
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

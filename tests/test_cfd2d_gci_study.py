"""The GCI study report: per-level errors, the averaging-noise check and the level recommendation."""
import json
import math

import pytest

from monocopter.cfd2d.gci_study import load_by_key, recommend_level, study, write_report

CELLS = {0: 7168, 1: 14378, 2: 28672}


def _result(level, alpha, cl, u95=0.0, status="unsteady"):
    return {"case": f"naca4406_re40000_flap0_a{alpha:g}_L{level}", "section": "naca4406", "re": 40000.0,
            "flap_deg": 0.0, "alpha_deg": float(alpha), "mesh_level": level, "status": status,
            "cl": cl, "cd": 0.02 * cl, "cm": -0.1 * cl, "cl_u95": u95, "cd_u95": 0.02 * u95, "cm_u95": 0.1 * u95,
            "mesh": {"cells": CELLS[level]}, "cpu_s": {"total": 10.0 * 2 ** level}, "wall_s": {"total": 1.0}}


def _second_order(phi_exact, k, level):
    h = math.sqrt(1.0 / CELLS[level])
    return phi_exact * (1 + k * h ** 2 / math.sqrt(1.0 / CELLS[0]) ** 2)


def test_study_recovers_order_errors_and_recommends_level(tmp_path):
    cfg = {"section": "naca4406", "re": 40000, "levels": [0, 1, 2],
           "points": [{"flap_deg": 0, "alpha_deg": 0, "attached": True}, {"flap_deg": 0, "alpha_deg": 4, "attached": True},
                      {"flap_deg": 0, "alpha_deg": 20}]}
    for lvl in (0, 1, 2):
        for alpha, k in ((0, 0.12), (4, 0.08)):       # L0 12 % and 8 % off: L1 6 % and 4 %
            (tmp_path / f"a{alpha}_{lvl}.json").write_text(json.dumps(_result(lvl, alpha, _second_order(0.5, k, lvl))))
    # post-stall point: level differences smaller than the averaging noise
    for lvl, cl in ((0, 1.00), (1, 1.02), (2, 1.01)):
        (tmp_path / f"a20_{lvl}.json").write_text(json.dumps(_result(lvl, 20, cl, u95=0.05)))
    entries = study(load_by_key(tmp_path), cfg)
    g = entries[0]["coefficients"]["cl"]
    assert g["p"] == pytest.approx(2.0, abs=0.02)
    assert g["phi_ext"] == pytest.approx(0.5, rel=1e-3)
    assert g["error_vs_ext"][2] == pytest.approx(0.12, rel=0.02) and g["error_vs_ext"][1] == pytest.approx(0.06, rel=0.03)
    assert g["resolved"] and not entries[2]["coefficients"]["cl"]["resolved"]
    assert entries[0]["cpu_s"] == [40.0, 20.0, 10.0]
    rec = recommend_level(entries, cfg["levels"], target=0.05)
    assert rec["level"] == 2                       # L1 is 6 % off at alpha 0
    assert recommend_level(entries, cfg["levels"], target=0.07)["level"] == 1
    report = write_report(entries, cfg, tmp_path / "r" / "gci.md", target=0.05)
    text = report.read_text()
    assert "Coarsest level within 5 %: level 2" in text and "within the averaging noise" in text
    assert json.loads(report.with_suffix(".json").read_text())["recommendation"]["level"] == 2


def test_missing_and_failed_levels_are_reported_not_computed(tmp_path):
    cfg = {"section": "naca4406", "re": 40000, "levels": [0, 1, 2], "points": [{"flap_deg": 0, "alpha_deg": 0}]}
    (tmp_path / "a.json").write_text(json.dumps(_result(0, 0, 0.3)))
    (tmp_path / "b.json").write_text(json.dumps(_result(1, 0, 0.3, status="failed")))
    e = study(load_by_key(tmp_path), cfg)[0]
    assert e["missing_levels"] == [2] and "coefficients" not in e
    (tmp_path / "c.json").write_text(json.dumps(_result(2, 0, 0.3)))
    assert study(load_by_key(tmp_path), cfg)[0]["failed"] == ["naca4406_re40000_flap0_a0_L1"]


def test_a_finer_level_check_is_reported_against_the_finest_of_the_three(tmp_path):
    CELLS[3] = 57196
    cfg = {"section": "naca4406", "re": 40000, "levels": [0, 1, 2],
           "points": [{"flap_deg": 0, "alpha_deg": 4, "attached": True}],
           "checks": [{"flap_deg": 0, "alpha_deg": 4, "level": 3}]}
    for lvl, cl in ((0, 0.56), (1, 0.58), (2, 0.82), (3, 0.80)):
        (tmp_path / f"a4_{lvl}.json").write_text(json.dumps(_result(lvl, 4, cl, u95=0.01)))
    e = study(load_by_key(tmp_path), cfg)[0]
    assert e["checks"][3]["cl"] == 0.80 and e["coefficients"]["cl"]["phi"][0] == 0.82
    text = write_report([e], cfg, tmp_path / "gci.md").read_text()
    assert "## Finer-level checks" in text and "| 0 | 4 | 3 | 0.8000 (0.0100) |" in text and "0.8200, +2.5 %" in text
    # the check's case is run by the study, after its own cases
    from monocopter.cfd2d.sweep2d import gci_cases
    cases = gci_cases({"gci": cfg})
    assert [c["mesh_level"] for c in cases] == [0, 1, 2, 3]


def test_a_diverging_attached_point_is_named_in_the_recommendation():
    from monocopter.cfd2d.gci_study import _diverging_words
    from monocopter.foam.gci import gci3
    n = [40000, 20000, 10000]
    fine_moves_most = gci3(0.817, 0.583, 0.562, *n)        # alpha 4 deg: the bubble reattaches on L2 only
    converging = gci3(0.200, 0.208, 0.261, *n)             # alpha 0 deg
    entries = [{"flap_deg": 0.0, "alpha_deg": a, "attached": True, "coefficients": {"cl": {"note": g.note}}}
               for a, g in ((0.0, converging), (4.0, fine_moves_most))]
    words = _diverging_words(entries)
    assert "(0, 4) diverges" in words and "(0, 0)" not in words
    assert _diverging_words(entries[:1]) == ""

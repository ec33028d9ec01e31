"""Committed per-case records: 2-D export and restore (a sweep skips restored cases), and the 3-D restore."""
import json
import shutil
from pathlib import Path

import pytest

from monocopter.cfd2d.collect import load_results
from monocopter.cfd2d.run2d import read_cached_result
from monocopter.cfd2d.run_records import FORMAT, export_records, record, restore_records
from monocopter.paths import project_root

SHIPPED = project_root() / "tables" / "cfd2d_runs" / "default"


def _a_result(name="naca4406_re25000_flap0_a4_L2"):
    return {"case": name, "section": "naca4406", "re": 25000.0, "flap_deg": 0.0, "alpha_deg": 4.0,
            "mesh_level": 2, "status": "unsteady", "reason": "", "solver": "pimpleFoam",
            "cl": 0.58, "cd": 0.04, "cm": -0.1, "cl_rms": 0.01, "cd_rms": 0.001, "cm_rms": 0.002,
            "cl_u95": 0.005, "cd_u95": 0.0004, "cm_u95": 0.001, "avg_window_s": 0.3, "window": [10.0, 30.0],
            "n_periods": 12.0, "n_batches": 10, "stationary": True, "within_tolerance": True,
            "shedding_hz": 40.0, "iterations": 900, "wall_s": {"total": 400.0}, "cpu_s": {"total": 410.0},
            "final_residuals": {"p": 1e-5}, "mesh": {"cells": 28672, "n_around": 256, "n_radial": 112,
                                                     "first_cell_height_c": 1e-3, "points": 1},
            "notes": ["fidelity default; solver settings {...}", "ran PIMPLE: SIMPLE did not settle"],
            "force_history": [[0.0, 1.0]]}


def test_a_restored_record_gives_back_every_field_the_record_keeps(tmp_path):
    res = _a_result()
    (tmp_path / "res").mkdir()
    (tmp_path / "res" / f"{res['case']}.json").write_text(json.dumps(res))
    export_records(tmp_path / "res", tmp_path / "rec")
    written, kept = restore_records(tmp_path / "rec", tmp_path / "back")
    assert len(written) == 1 and not kept
    back = read_cached_result(written[0], res["case"])
    assert back is not None
    for k in ("cl", "cd", "cm", "cl_u95", "status", "window", "within_tolerance", "cpu_s", "mesh_level"):
        assert back[k] == res[k], k
    assert back["mesh"]["cells"] == 28672 and "force_history" not in back
    assert back["notes"][:2] == res["notes"] and "restored from the compact record" in back["notes"][-1]
    # the record of the restored result is the record it came from: re-exporting does not churn git
    assert record(back) == record(res)


def test_restore_keeps_a_result_that_is_already_there(tmp_path):
    res = _a_result()
    (tmp_path / "res").mkdir()
    (tmp_path / "res" / f"{res['case']}.json").write_text(json.dumps(res))
    export_records(tmp_path / "res", tmp_path / "rec")
    before = (tmp_path / "res" / f"{res['case']}.json").read_text()
    written, kept = restore_records(tmp_path / "rec", tmp_path / "res")
    assert not written and len(kept) == 1
    assert (tmp_path / "res" / f"{res['case']}.json").read_text() == before


def test_a_record_under_another_name_or_without_coefficients_is_refused(tmp_path):
    rec = record(_a_result())
    (tmp_path / "rec").mkdir()
    (tmp_path / "rec" / "other_name.json").write_text(json.dumps(rec))
    with pytest.raises(ValueError, match="does not match its file name"):
        restore_records(tmp_path / "rec", tmp_path / "out")
    (tmp_path / "rec" / "other_name.json").unlink()
    rec["cl"] = None
    (tmp_path / "rec" / f"{rec['case']}.json").write_text(json.dumps(rec))
    with pytest.raises(ValueError, match="lacks what a case result needs"):
        restore_records(tmp_path / "rec", tmp_path / "out")
    assert not list((tmp_path / "out").glob("*.json"))       # nothing half-written


def test_the_shipped_default_records_restore_and_collect(tmp_path):
    recs = sorted(SHIPPED.glob("*.json"))
    assert recs, "tables/cfd2d_runs/default holds the default level's finished cases"
    written, _ = restore_records(SHIPPED, tmp_path / "results")
    assert len(written) == len(recs)
    results = load_results(tmp_path / "results")
    assert {r["case"] for r in results} == {p.stem for p in recs}
    assert all(json.loads(p.read_text())["format"] == FORMAT for p in recs)


def test_the_sweep_skips_a_restored_case(tmp_path, monkeypatch):
    """run_one must return a restored result without starting a solver."""
    from monocopter.cfd2d import run2d, sweep2d
    src = next(iter(sorted(SHIPPED.glob("*.json"))))
    shutil.copy(src, tmp_path / src.name)
    restore_records(tmp_path, tmp_path / "out" / "results")
    rec = json.loads(src.read_text())

    def no_solver(*a, **k):
        raise AssertionError("a restored case was run again")
    monkeypatch.setattr(run2d, "run_case", no_solver)
    case = {k: rec[k] for k in ("section", "re", "flap_deg", "alpha_deg", "mesh_level")}
    got = sweep2d.run_one(case, "default", tmp_path / "out", sweep2d.load_config())
    assert got["cl"] == rec["cl"] and Path(tmp_path / "out" / "results" / src.name).exists()


def test_the_3d_restore_takes_only_the_fidelitys_cases_and_keeps_what_is_there(tmp_path):
    from monocopter.cfd3d import sweep3d
    from monocopter.errors import MonocopterError
    cfg = sweep3d.load_config()
    shipped = project_root() / "tables" / "cfd3d_runs" / "default"
    recs = tmp_path / "recs"
    recs.mkdir()
    for f in sorted(shipped.glob("*.json"))[:2]:
        shutil.copy(f, recs / f.name)
    (recs / "not-a-case.json").write_text("{}")             # a stray file is not a case: skipped
    written, kept = sweep3d.restore(cfg, "default", recs, tmp_path / "out")
    assert sorted(p.parent.name for p in written) == sorted(f.stem for f in sorted(shipped.glob("*.json"))[:2])
    assert not (tmp_path / "out" / "not-a-case").exists()
    assert json.loads(written[0].read_text()) == json.loads((recs / f"{written[0].parent.name}.json").read_text())
    written2, kept2 = sweep3d.restore(cfg, "default", recs, tmp_path / "out")
    assert not written2 and len(kept2) == 2
    bad = next(iter(sorted(shipped.glob("*.json"))))
    rec = json.loads(bad.read_text())
    rec["case"] = "something-else"
    (recs / bad.name).write_text(json.dumps(rec))
    with pytest.raises(MonocopterError, match="not a result.json"):
        sweep3d.restore(cfg, "default", recs, tmp_path / "out2")

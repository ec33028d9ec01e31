"""cfd3d.steady3d: the steady MRF case, and the steady (SIMPLE) method of a 3-D sweep level.

The steady case is the transient MRF case with SIMPLE dictionaries.  A level with a
`steady` block solves each state with SIMPLE and keeps it when the
loads settle (sweep3d.run_one); an unsettled or failed steady solve falls back to
the transient, which records the steady attempt's verdict.
"""
from __future__ import annotations

import copy
from dataclasses import replace
import json
import re
import shutil

import numpy as np
import pytest

from monocopter.cfd3d import case3d, forces3d, steady3d, sweep3d
from monocopter.errors import InputError


def test_steady_case_keeps_the_mrf_case_and_swaps_the_time_stepping(tmp_path):
    from PyFoam.RunDictionary.ParsedParameterFile import ParsedParameterFile
    spec = case3d.CaseSpec(mesh="tiny", rpm=600, feather_deg=5, solver="rotatingFramePimpleFoam-absolute")
    steady3d.build_steady_case(spec, tmp_path / "s", iterations=700)
    case3d.build_case(case3d.CaseSpec(mesh="tiny", rpm=600, feather_deg=5), tmp_path / "t")
    s, t = tmp_path / "s", tmp_path / "t"
    cd = ParsedParameterFile(str(s / "system" / "controlDict"))
    assert cd["application"] == "simpleFoam" and cd["endTime"] == 700 and cd["deltaT"] == 1
    assert cd["writeControl"] == "timeStep" and cd["writeInterval"] == 700
    assert str(cd["functions"]["forces"]) == str(ParsedParameterFile(str(t / "system" / "controlDict"))["functions"]["forces"])
    assert "default steadyState;" in (s / "system" / "fvSchemes").read_text()
    sol = ParsedParameterFile(str(s / "system" / "fvSolution"))
    assert sol["SIMPLE"]["consistent"] in (True, "yes") and "PIMPLE" not in sol
    pref = re.search(r"pRefPoint\s+\(([^)]*)\)", (t / "system" / "fvSolution").read_text()).group(1)
    assert [float(x) for x in sol["SIMPLE"]["pRefPoint"]] == [float(x) for x in pref.split()]
    # the rotation: the same MRF zone and rate as the transient pimpleFoam-MRF case
    assert (s / "constant" / "MRFProperties").read_text() == (t / "constant" / "MRFProperties").read_text()
    assert not (s / "constant" / "rotatingFrameProperties").exists()
    for name in ("blockMeshDict", "snappyHexMeshDict"):
        assert (s / "system" / name).read_text() == (t / "system" / name).read_text()


SETTINGS = steady3d.SteadySettings(iterations=1000, window=100, average_windows=2, drift_tol=0.005, range_tol=0.02)


def _history(fz):
    it = np.arange(1, len(fz) + 1, dtype=float)
    F = np.column_stack([0.1 * fz, 0 * fz, fz])
    M = np.column_stack([0 * fz, 0 * fz, -0.05 * fz])
    return it, F, M


def test_a_settled_simple_history_is_ok_with_the_mean_of_its_last_windows():
    k = np.arange(1000)
    fz = 0.3 + 0.2 * np.exp(-k / 80.0) + 1e-4 * np.sin(k)
    a = steady3d.assess(*_history(fz), SETTINGS, bound=10.0, solver_error=None)
    assert a.status == "ok", a.reason
    assert a.force_w[2] == pytest.approx(0.3, rel=1e-3)
    assert a.drift < 1e-3


def test_a_drifting_or_cycling_simple_history_is_unconverged_and_a_crash_failed():
    k = np.arange(1000)
    drifting = 0.3 + 1e-4 * k                              # window means move 7 % apart
    a = steady3d.assess(*_history(drifting), SETTINGS, bound=10.0, solver_error=None)
    assert a.status == "unconverged" and "not yet periodic" in a.reason
    cycling = 0.3 * (1 + 0.1 * np.sin(2 * np.pi * k / 50))  # equal window means, 20 % swing
    a = steady3d.assess(*_history(cycling), SETTINGS, bound=10.0, solver_error=None)
    assert a.status == "unconverged" and "swings" in a.reason
    a = steady3d.assess(*_history(0.3 + 0 * k), SETTINGS, bound=10.0, solver_error="simpleFoam failed (exit 1)")
    assert a.status == "failed"


def test_steady_settings_name_the_field_and_range():
    with pytest.raises(InputError, match="steady.iterations"):
        steady3d.SteadySettings(iterations=10).check()
    with pytest.raises(InputError, match="steady.window"):
        steady3d.SteadySettings(iterations=500, window=100, average_windows=4).check()


def _tiny_level(cfg, steady: dict) -> dict:
    cfg = copy.deepcopy(cfg)
    cfg["fidelities"]["steadytest"] = {
        "mesh": "tiny", "revolutions": 0.5, "average_revolutions": 0.25, "drift_tol": 1.0, "max_co": 0.9,
        "nprocs": 1, "solver": "pimpleFoam-MRF", "steady": steady,
        "sweeps": {"rpm": {"vehicle": "samarai", "coning_deg": 0, "feather_deg": 5, "rpm": [600]}}}
    return cfg


@pytest.mark.openfoam
def test_an_unsettled_steady_solve_falls_back_to_the_transient_and_says_so(tmp_path):
    # on the tiny mesh SIMPLE swings by 15-25 % (docs/cfd3d.md): the transient must take over
    cfg = _tiny_level(sweep3d.load_config(), {"iterations": 200, "window": 50, "average_windows": 2,
                                              "range_tol": 0.02})
    r = sweep3d.run_one(cfg, "steadytest", "rpm-00", tmp_path)
    assert r["method"] == "transient" and r["status"] != "failed"
    assert r["steady_attempt"]["status"] == "unconverged" and r["steady_attempt"]["iterations"] == 200
    assert json.loads((tmp_path / "rpm-00" / "result.json").read_text())["method"] == "transient"
    row = sweep3d.table_row(r)
    assert row["solver"] == "pimpleFoam-MRF"
    # called again (a killed transient resuming): the recorded attempt stands, SIMPLE is not re-run
    log = tmp_path / "rpm-00" / "steady" / "log.solver"
    before = log.stat().st_mtime_ns
    again = sweep3d.run_one(cfg, "steadytest", "rpm-00", tmp_path)
    assert log.stat().st_mtime_ns == before and again["steady_attempt"] == r["steady_attempt"]


@pytest.mark.openfoam
def test_a_settled_steady_solve_is_the_result(tmp_path):
    # a loose rule accepts the tiny mesh's SIMPLE mean: the steady result is written, no transient run
    cfg = _tiny_level(sweep3d.load_config(), {"iterations": 200, "window": 50, "average_windows": 2,
                                              "drift_tol": 0.5, "range_tol": 0.5})
    r = sweep3d.run_one(cfg, "steadytest", "rpm-00", tmp_path)
    assert r["method"] == "steady" and r["status"] == "ok", r["reason"]
    assert not (tmp_path / "rpm-00" / "case").exists()
    assert 0.01 < r["force_w_N"][2] < 0.2           # the tiny mesh's lift at 600 RPM, 5 deg: ~0.05 N
    row = sweep3d.table_row(r)
    assert row["solver"] == "simpleFoam-MRF" and np.isnan(row["revolutions"])


@pytest.mark.openfoam
def test_the_transient_after_an_unsettled_steady_solve_starts_from_its_flow(tmp_path):
    # revolutions_from_steady: the transient starts from the SIMPLE solution (mapped onto the
    # same mesh) and runs that many revolutions; a folder started otherwise is not resumed
    cfg = _tiny_level(sweep3d.load_config(), {"iterations": 200, "window": 50, "average_windows": 2,
                                              "range_tol": 0.02})
    cfg["fidelities"]["steadytest"]["revolutions_from_steady"] = 0.4
    r = sweep3d.run_one(cfg, "steadytest", "rpm-00", tmp_path, keep_fields=True)
    assert r["method"] == "transient" and r["status"] != "failed", r["reason"]
    assert r["steady_attempt"]["status"] == "unconverged"
    assert r["start"]["from"] == "steady" and r["start"]["iterations"] == 200
    assert r["spec"]["revolutions"] == 0.4 and sweep3d.table_row(r)["revolutions"] == 0.4
    case, steady = tmp_path / "rpm-00" / "case", tmp_path / "rpm-00" / "steady"
    u0 = case3d._read_vector_field(case / "0" / "U")
    u_steady = case3d._read_vector_field(steady / "200" / "U")
    assert np.abs(u0 - u_steady).max() == 0.0 and np.abs(u_steady).max() > 1.0   # the flow, not rest
    _, spec = sweep3d.case_spec(cfg, "steadytest", "rpm-00")
    spec = replace(spec, revolutions=0.4)
    sha = r["vehicle_sha256"]
    shutil.copytree(case / "0", case / "0.01")       # as if a killed run had written its first time
    assert case3d.resume_time(spec, case, sha, "steady") == pytest.approx(0.01)
    assert case3d.resume_time(spec, case, sha, "rest") is None


def test_simple_stops_early_only_after_two_settled_checks_in_a_row():
    s = steady3d.SteadySettings(iterations=2500, window=100, average_windows=4, drift_tol=0.005,
                                range_tol=0.02, check_every=250)
    k = np.arange(2500)
    settling = 0.3 + 0.2 * np.exp(-k / 150.0)
    # creeping: settles, pauses, then creeps on by 0.4 % per 250 iterations (as fam2 did)
    creeping = 0.3 + 0.2 * np.exp(-k / 150.0) + 0.3 * 0.016 * np.clip((k - 1300) / 1000.0, 0, None)
    def first_stop(fz):
        prev = None
        for end in range(250, 2500, 250):
            stop, prev = steady3d.settled_early(*_history(fz[:end]), s, bound=10.0, previous=prev)
            if stop:
                return end
        return None
    stop = first_stop(settling)
    assert stop is not None and stop <= 1750          # of 2,500
    it, F, M = _history(settling[:stop])
    early = steady3d.assess(it, F, M, replace(s, iterations=stop), bound=10.0, solver_error=None)
    assert early.status == "ok" and early.force_w[2] == pytest.approx(0.3, rel=s.drift_tol)
    # one passing check is not enough: the creep that starts after it is caught by the next
    assert first_stop(creeping) is None
    # settled, with window means that wander by 0.05-0.07 % about the level (fam3 at 5 deg): stops;
    # the same wander on the creep: still caught
    wobble = 0.3 * 0.0007 * np.sin(2 * np.pi * k / 700.0)
    assert first_stop(settling + wobble) is not None
    assert first_stop(creeping + wobble) is None
    span = 400
    assert steady3d._remaining_change(*_history(np.repeat([0.32164, 0.32149, 0.32173], span))[:2], span) == \
        pytest.approx(0.00024 / 0.32173)
    with pytest.raises(InputError, match="steady.check_every"):
        steady3d.SteadySettings(iterations=500, window=100, average_windows=2, check_every=50).check()


@pytest.mark.openfoam
def test_a_settled_steady_solve_stops_at_a_check_and_its_history_spans_the_restarts(tmp_path):
    # loose tolerances accept the tiny mesh's SIMPLE: checked every 100 iterations, it stops
    # after two passing checks in a row, well before its 600 iterations
    cfg = _tiny_level(sweep3d.load_config(), {"iterations": 600, "window": 25, "average_windows": 2,
                                              "drift_tol": 0.5, "range_tol": 0.5, "check_every": 100})
    r = sweep3d.run_one(cfg, "steadytest", "rpm-00", tmp_path)
    assert r["method"] == "steady" and r["status"] == "ok", r["reason"]
    its = r["history"]["iteration"]
    assert its[-1] < 600 and its[-1] % 100 == 0 and r["settings"]["check_every"] == 100
    assert np.all(np.diff(its) > 0)                  # one history across the restarted spans
    logs = sorted(p.name for p in (tmp_path / "rpm-00" / "steady").glob("log.solver*"))
    assert logs[0] == "log.solver" and f"log.solver-to-{its[-1]:.0f}" in logs


@pytest.mark.openfoam
def test_a_steady_solve_asked_for_more_iterations_goes_on_from_its_last_one(tmp_path):
    spec = case3d.CaseSpec(mesh="tiny", rpm=600, feather_deg=5, solver="pimpleFoam-MRF")
    d = tmp_path / "steady"
    first = steady3d.solve(spec, d, 200)
    assert first["resumed_from_iteration"] is None and first["iterations_run"] == 200
    it1, F1, _ = forces3d.read_history(d, {})
    more = steady3d.solve(spec, d, 300)
    assert more["resumed_from_iteration"] == 200 and more["iterations_run"] == 300
    it2, F2, _ = forces3d.read_history(d, {})
    assert it2[0] == 1 and it2[-1] == 300 and np.all(np.diff(it2) == 1)   # one history, no iteration redone
    assert np.array_equal(F2[:200], F1)                                      # the first 200 kept as they were
    assert (d / "log.solver-to-300").is_file()
    # another state in the folder is not resumed: built afresh
    other = steady3d.solve(case3d.CaseSpec(mesh="tiny", rpm=600, feather_deg=10, solver="pimpleFoam-MRF"), d, 100)
    assert other["resumed_from_iteration"] is None and forces3d.read_history(d, {})[0][-1] == 100


def test_an_unsettled_attempt_stands_whatever_the_early_stop_check():
    # an attempt that ran to its end is the same attempt with or without check_every
    s = steady3d.SteadySettings(iterations=6000, window=100, average_windows=4, check_every=250)
    recorded = {"iterations": 6000, "window": 100, "average_windows": 4, "drift_tol": 0.005, "range_tol": 0.02}
    assert sweep3d._same_steady(recorded, s)
    assert not sweep3d._same_steady({**recorded, "iterations": 2500}, s)
    assert not sweep3d._same_steady(None, s)


@pytest.mark.openfoam
def test_an_attempt_whose_flow_was_not_kept_is_solved_again_for_a_start_from_it(tmp_path):
    # first without revolutions_from_steady: the unsettled attempt is recorded, its fields dropped;
    # the level then asks to start from the SIMPLE flow: SIMPLE runs again rather than failing
    cfg = _tiny_level(sweep3d.load_config(), {"iterations": 200, "window": 50, "average_windows": 2,
                                              "range_tol": 0.02})
    sweep3d.run_one(cfg, "steadytest", "rpm-00", tmp_path)
    (tmp_path / "rpm-00" / "result.json").unlink()
    cfg["fidelities"]["steadytest"]["revolutions_from_steady"] = 0.4
    r = sweep3d.run_one(cfg, "steadytest", "rpm-00", tmp_path)
    assert r["status"] != "failed", r["reason"]
    assert r["start"]["from"] == "steady" and r["spec"]["revolutions"] == 0.4

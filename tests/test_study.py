"""monocopter study: design sweeps over vehicle fields (flight/study.py)."""
from __future__ import annotations

import json

import pandas as pd
import pytest
import yaml

from monocopter.cli import main
from monocopter.errors import InputError
from monocopter.flight.study import apply_setting, parse_setting, run_study, stability_crossings
from monocopter.paths import resolve_vehicle


def test_settings_parse_ranges_lists_and_paths():
    s = parse_setting("point_masses[0].position[2]=-0.04:-0.08:5")
    assert s.path == ("point_masses", 0, "position", 2)
    assert s.values == pytest.approx((-0.04, -0.05, -0.06, -0.07, -0.08))
    assert parse_setting("wing.mass=0.006, 0.01").values == (0.006, 0.01)
    for bad in ("wing.mass", "wing..mass=1", "wing.mass=a,b", "wing.mass=1:2", "wing.mass=1:2:1",
                "wing.mass=nan"):
        with pytest.raises(InputError, match="--set"):
            parse_setting(bad)


def test_apply_setting_sets_one_entry_or_a_whole_list_and_names_bad_paths():
    d = yaml.safe_load(resolve_vehicle("samarai").read_text())
    out = apply_setting(d, ("point_masses", 0, "position", 2), -0.05)
    assert out["point_masses"][0]["position"] == [0.003, -0.025, -0.05]
    assert d["point_masses"][0]["position"][2] == -0.06          # the original is untouched
    out = apply_setting(d, ("wing", "stations", "chord"), 0.07)
    assert out["wing"]["stations"]["chord"] == [0.07] * 4
    with pytest.raises(InputError, match=r"'point_masses\[2\]'.*index 2 out of range"):
        apply_setting(d, ("point_masses", 2, "mass"), 1.0)
    with pytest.raises(InputError, match="'wing.span'.*no such field"):
        apply_setting(d, ("wing", "span", "x"), 1.0)
    with pytest.raises(InputError, match="is a mapping"):
        apply_setting(d, ("wing", "stations"), 1.0)


def test_ballast_sweep_crosses_the_stability_boundary(tmp_path, capsys):
    """docs/design.md: with the keel ballast 1.5, 3 (shipped) and 5 mm ahead of the CM the least
    stable eigenvalue is -0.27, -0.041 and +0.35/s on the level-2 section table (-0.44, -0.24,
    +0.09 on level 0); the boundary lies between 3 and 5 mm (3.21).  Run on two worker
    processes: the shipped row equals the command on the shipped file."""
    out = tmp_path / "study"
    rc = main(["study", "--vehicle", "samarai", "--set", "point_masses[0].position[0]=0.0015,0.003,0.005",
               "--out", str(out), "--jobs", "2", "--json"])
    assert rc == 0
    doc = json.loads(capsys.readouterr().out)
    growth = [r["max_growth_1_s"] for r in doc["rows"]]
    assert growth == pytest.approx([-0.270, -0.041, 0.350], abs=0.02)   # stability.JACOBIAN_INFLOW_TOL
    assert [r["stable"] for r in doc["rows"]] == [True, True, False]
    saved = json.loads((out / "study.json").read_text())
    (cross,) = saved["stability_crossings"]["point_masses[0].position[0]"]
    assert 0.003 < cross < 0.005
    table = pd.read_csv(out / "study.csv")
    assert list(table["point_masses[0].position[0]"]) == [0.0015, 0.003, 0.005]
    assert table["rpm"].is_monotonic_increasing               # the feather falls and the rate rises
    assert (out / "study.png").stat().st_size > 20_000
    assert main(["stability", "--json"]) == 0
    shipped = json.loads(capsys.readouterr().out)["summary"]
    assert doc["rows"][1]["rpm"] == pytest.approx(shipped["rpm"], rel=1e-9)
    assert doc["rows"][1]["max_growth_1_s"] == pytest.approx(shipped["max_growth_1_s"], rel=1e-9)


def test_variants_that_cannot_hover_are_rows(tmp_path):
    """The keel 8 cm down (2 g) leaves no trim on the CFD table (on the level-2 section table 7 cm
    still trims, with the motor at its limit: docs/design.md); the row says so, its neighbours
    are analysed; and the flat-wing (no propeller) cannot hover at any wing mass."""
    d = yaml.safe_load(resolve_vehicle("samarai").read_text())
    rows = run_study(d, [parse_setting("point_masses[0].position[2]=-0.06,-0.08")], "samarai.yaml", jobs=1)
    assert [r["hovers"] for r in rows] == [True, False]
    assert "no hover trim" in rows[1]["reason"] and rows[1]["verdict"].startswith("samarai cannot hover")
    assert rows[1]["rpm"] != rows[1]["rpm"]                      # NaN, not a made-up number
    assert stability_crossings(rows, "point_masses[0].position[2]") == []
    flat = yaml.safe_load(resolve_vehicle("flat-wing").read_text())
    rows = run_study(flat, [parse_setting("wing.mass=0.004,0.006")], "flat-wing.yaml", jobs=1)
    assert [r["hovers"] for r in rows] == [False, False]
    assert all("no propeller" in r["reason"] for r in rows)


def test_bad_values_stop_the_study_before_it_runs(capsys, tmp_path):
    rc = main(["study", "--set", "wing.stations.chord=-1,0.05", "--out", str(tmp_path / "x")])
    err = capsys.readouterr().err
    assert rc == 2 and "wing.stations.chord=-1" in err and "'wing.stations.chord[0]'" in err
    assert "allowed" in err and not (tmp_path / "x").exists()

"""The bad-input corpus: every reader and command, given a bad file, name, flag or folder,
stops with exit code 2 and one line naming the file and the field, no traceback, and leaves
existing files as they were.

The commands run in-process through monocopter.cli.main (an exception that escapes the
CLI's handling fails the test with its traceback); a few run as real processes to check
stderr end to end.  File corpora: tests/data/bad_scenarios, tests/data/bad_vehicles
(first line '# expect-field: FIELD'); tables, CFD tables and sweep configurations are
mutated copies of the shipped ones, built in tmp folders.
"""
from __future__ import annotations

import hashlib
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import yaml

from monocopter.cli import main

REPO = Path(__file__).resolve().parents[1]
DATA = Path(__file__).parent / "data"
BAD_SCENARIOS = sorted((DATA / "bad_scenarios").glob("*.yaml"))
BAD_VEHICLES = sorted((DATA / "bad_vehicles").glob("*.yaml"))


# ---------------------------------------------------------------- helpers

def expected_field(path: Path) -> str:
    first = path.read_text().splitlines()[0]
    assert first.startswith("# expect-field: "), path
    return first.split(": ", 1)[1].strip()


def snapshot(folder: Path) -> dict:
    """{relative path: sha256} of every file under folder."""
    return {str(p.relative_to(folder)): hashlib.sha256(p.read_bytes()).hexdigest()
            for p in sorted(folder.rglob("*")) if p.is_file()}


def run_cli(capsys, *argv) -> tuple[int, str]:
    rc = main([str(a) for a in argv])
    return rc, capsys.readouterr().err


def assert_one_line_error(rc: int, err: str, *needles: str) -> str:
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert rc == 2, err
    assert "Traceback" not in err
    assert len(lines) == 1, err
    for n in needles:
        assert n in lines[0], (n, lines[0])
    return lines[0]


@pytest.fixture
def workdir(tmp_path, monkeypatch):
    """A scratch working folder holding an earlier flight's output, which must survive."""
    monkeypatch.chdir(tmp_path)
    old = tmp_path / "old_out"
    old.mkdir()
    (old / "summary.json").write_text('{"status": "an earlier flight"}\n')
    (old / "history.csv").write_text("t\n0\n")
    return tmp_path


def test_corpus_is_large_enough():
    assert len(BAD_SCENARIOS) + len(BAD_VEHICLES) + len(TABLE_CASES) + len(CFD_CASES) + len(SWEEP_CASES) \
        + len(SWEEP3D_CASES) + len(POLAR_CASES) + len(FLAG_CASES) >= 60


# ---------------------------------------------------------------- scenario files (fly)

@pytest.mark.parametrize("path", BAD_SCENARIOS, ids=[p.stem for p in BAD_SCENARIOS])
def test_bad_scenario(path, workdir, capsys):
    before = snapshot(workdir)
    rc, err = run_cli(capsys, "fly", path, "--vehicle", "samarai", "--no-plots", "--quiet", "--duration", "0.01")
    assert_one_line_error(rc, err, str(path), f"field '{expected_field(path)}'")
    assert snapshot(workdir) == before          # nothing written: no flights/ folder, old output intact
    assert not Path("/tmp/elsewhere").exists() or "name_absolute" not in path.stem


@pytest.mark.parametrize("path", BAD_VEHICLES, ids=[p.stem for p in BAD_VEHICLES])
def test_bad_vehicle(path, workdir, capsys):
    before = snapshot(workdir)
    rc, err = run_cli(capsys, "vehicle", path)
    assert_one_line_error(rc, err, str(path), f"field '{expected_field(path)}'")
    assert snapshot(workdir) == before


def test_alias_bomb_is_refused_quickly(capsys, workdir):
    t0 = time.perf_counter()
    rc, err = run_cli(capsys, "vehicle", DATA / "bad_vehicles" / "alias_bomb.yaml")
    assert_one_line_error(rc, err, "expands to", "through aliases")
    assert time.perf_counter() - t0 < 5.0


# files that cannot be kept in the corpus folder as text
def _not_utf8(tmp: Path) -> Path:
    p = tmp / "latin1.yaml"
    p.write_bytes(b"name: probe\ndescription: caf\xe9\n")
    return p


def _folder(tmp: Path) -> Path:
    p = tmp / "a_folder.yaml"
    p.mkdir()
    return p


def _binary(tmp: Path) -> Path:
    p = tmp / "binary.yaml"
    p.write_bytes(bytes(range(256)) * 4)
    return p


@pytest.mark.parametrize("command", ["fly", "vehicle"])
@pytest.mark.parametrize("make", [_not_utf8, _folder, _binary], ids=["not_utf8", "folder", "binary"])
def test_unreadable_input_files(command, make, workdir, capsys):
    p = make(workdir)
    before = snapshot(workdir)
    rc, err = run_cli(capsys, command, p, *(["--no-plots", "--quiet"] if command == "fly" else []))
    assert_one_line_error(rc, err, str(p), "field '<file>'")
    assert snapshot(workdir) == before


# ---------------------------------------------------------------- section tables (polar)

def _copy_table(tmp: Path) -> Path:
    dst = tmp / "tables"
    (dst / "sources").mkdir(parents=True)
    for f in ("naca4406.json", "naca4406.grid.csv"):
        shutil.copy(REPO / "tables" / f, dst / f)
    for f in (REPO / "tables" / "sources").glob("polar_naca4406.*"):
        shutil.copy(f, dst / "sources" / f.name)
    return dst / "naca4406.json"


def _meta_edit(fn):
    def apply(meta_path: Path):
        meta = json.loads(meta_path.read_text())
        fn(meta)
        meta_path.write_text(json.dumps(meta))
    return apply


def _text_edit(fn):
    def apply(meta_path: Path):
        meta_path.write_bytes(fn(meta_path.read_bytes()))
    return apply


def _grid_edit(fn):
    """Change the grid and record its new hash, so only the content check can catch it."""
    def apply(meta_path: Path):
        from monocopter.filehash import sha256_file
        g = meta_path.with_name("naca4406.grid.csv")
        g.write_text(fn(g.read_text()))
        meta = json.loads(meta_path.read_text())
        meta["grid"]["sha256"] = sha256_file(g)
        meta_path.write_text(json.dumps(meta))
    return apply


def _secret_row(text: str) -> str:
    lines = text.splitlines()
    lines[5] = "secret-content," + lines[5].split(",", 1)[1]
    return "\n".join(lines) + "\n"


TABLE_CASES = {
    "grid_absolute": (_meta_edit(lambda m: m["grid"].update(file="/etc/passwd")), "grid.file"),
    "grid_parent": (_meta_edit(lambda m: m["grid"].update(file="../naca4406.grid.csv")), "grid.file"),
    "grid_subfolder": (_meta_edit(lambda m: m["grid"].update(file="sources/polar_naca4406.csv")), "grid.file"),
    "grid_not_string": (_meta_edit(lambda m: m["grid"].update(file=7)), "grid.file"),
    "source_outside": (_meta_edit(lambda m: m["sources"][0].update(path="../../../../etc/passwd")), "sources[].path"),
    "ranges_flap_missing": (_meta_edit(lambda m: m["ranges"].pop("flap_deg")), "ranges.flap_deg"),
    "ranges_re_not_pair": (_meta_edit(lambda m: m["ranges"].update(re=[40000])), "ranges.re"),
    "ranges_alpha_text": (_meta_edit(lambda m: m["ranges"].update(alpha_deg=["-180", "180"])), "ranges.alpha_deg"),
    "format_missing": (_meta_edit(lambda m: m.pop("format")), "format"),
    "grid_key_missing": (_meta_edit(lambda m: m.pop("grid")), "'grid'"),
    "axes_not_mapping": (_meta_edit(lambda m: m.update(axes=[1, 2])), "'axes'"),
    "metadata_truncated": (_text_edit(lambda b: b[: len(b) // 2]), "not valid JSON"),
    "metadata_not_utf8": (_text_edit(lambda b: b"\xff\xfe" + b), "not valid JSON"),
    "metadata_list": (_text_edit(lambda b: b"[1, 2, 3]"), "not a JSON object"),
    "grid_truncated": (lambda m: m.with_name("naca4406.grid.csv").write_text(
        m.with_name("naca4406.grid.csv").read_text()[:5000]), "has changed or is truncated"),
    "grid_text_in_row": (_grid_edit(_secret_row), "corrupt grid"),
}


@pytest.mark.parametrize("case", list(TABLE_CASES))
def test_bad_table(case, tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    meta = _copy_table(tmp_path)
    mutate, needle = TABLE_CASES[case]
    mutate(meta)
    before = snapshot(tmp_path)
    rc, err = run_cli(capsys, "polar", "--table", meta, "--alpha", "5")
    line = assert_one_line_error(rc, err, str(meta.parent / "naca4406."), needle)
    assert "root:" not in line and "secret-content" not in line    # never quotes another file's content
    assert snapshot(tmp_path) == before


# ---------------------------------------------------------------- 3-D CFD tables (validate)

def _copy_cfd(tmp: Path) -> Path:
    for ext in ("csv", "json"):
        shutil.copy(REPO / "tables" / "cfd3d" / f"cfd3d_quick.{ext}", tmp / f"cfd3d_quick.{ext}")
    return tmp / "cfd3d_quick.csv"


def _cell(col: str, value: str, row: int = 0):
    def apply(csv: Path):
        lines = csv.read_text().splitlines()
        head = lines[0].split(",")
        cells = lines[row + 1].split(",")
        cells[head.index(col)] = value
        lines[row + 1] = ",".join(cells)
        csv.write_text("\n".join(lines) + "\n")
    return apply


def _prov(fn):
    def apply(csv: Path):
        p = csv.with_suffix(".json")
        p.write_text(fn(p.read_text()))
    return apply


CFD_CASES = {
    "vehicle_parent": (_cell("vehicle", "../../../etc/passwd"), "vehicle"),
    "vehicle_absolute": (_cell("vehicle", "/tmp/evil"), "vehicle"),
    "vehicle_shell": (_cell("vehicle", "samarai;touch x"), "vehicle"),
    "rpm_text": (_cell("rpm", "fast", 2), "column 'rpm' row 4"),
    "force_text": (_cell("Fz_N", "lots"), "column 'Fz_N' row 2"),
    "status_unknown": (_cell("status", "great"), "column 'status'"),
    "row_extra_fields": (lambda csv: csv.write_text(csv.read_text() + "a,b,c" + ",x" * 40 + "\n"), "unreadable"),
    "column_missing": (lambda csv: csv.write_text(csv.read_text().replace("Fz_N,", "Fz,", 1)), "missing columns"),
    "provenance_missing": (lambda csv: csv.with_suffix(".json").unlink(), "provenance"),
    "provenance_truncated": (_prov(lambda t: t[: len(t) // 3]), "unreadable"),
    "provenance_list": (_prov(lambda t: "[1, 2]"), "not a JSON object"),
    "provenance_cases_text": (_prov(lambda t: json.dumps({**json.loads(t), "cases": "all"})), "'cases'"),
}


@pytest.mark.parametrize("case", list(CFD_CASES))
def test_bad_cfd_table(case, tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    csv = _copy_cfd(tmp_path)
    mutate, needle = CFD_CASES[case]
    mutate(csv)
    before = snapshot(tmp_path)
    rc, err = run_cli(capsys, "validate", "--table", csv, "--no-free-wake", "--json", "--csv", tmp_path / "out.csv")
    line = assert_one_line_error(rc, err, str(csv), needle)
    assert "root:" not in line
    assert snapshot(tmp_path) == before


# ---------------------------------------------------------------- polars (tables.build)

def _copy_polar(tmp: Path) -> Path:
    for ext in ("csv", "json"):
        shutil.copy(REPO / "tables" / "sources" / f"polar_naca4406.{ext}", tmp / f"polar_naca4406.{ext}")
    return tmp / "polar_naca4406.csv"


POLAR_CASES = {
    "truncated": (lambda p: p.write_text(p.read_text()[:2000]), "field 'status'"),
    "status_unknown": (lambda p: p.write_text(p.read_text().replace("converged", "weird")), "field 'status'"),
    "not_utf8": (lambda p: p.write_bytes(b"\xff\xfe" + p.read_bytes()), "field 'csv'"),
    "missing": (lambda p: p.unlink(), "field 'polar'"),
}


@pytest.mark.parametrize("case", list(POLAR_CASES))
def test_bad_polar(case, tmp_path, capsys):
    from monocopter.tables.build import main as build_main
    polar = _copy_polar(tmp_path)
    POLAR_CASES[case][0](polar)
    (tmp_path / "tables").mkdir()
    old = _copy_table(tmp_path / "old")                         # an existing table the failed build must keep
    before = snapshot(tmp_path)
    rc = build_main(["--polar", str(polar), "--out", str(old)])
    assert_one_line_error(rc, capsys.readouterr().err, str(polar), POLAR_CASES[case][1])
    assert snapshot(tmp_path) == before


# ---------------------------------------------------------------- 2-D sweep configuration

def _sweep_cfg(edit):
    def make(tmp: Path) -> Path:
        cfg = yaml.safe_load((REPO / "config" / "cfd2d.yaml").read_text())
        edit(cfg)
        p = tmp / "cfd2d.yaml"
        p.write_text(yaml.safe_dump(cfg))
        return p
    return make


def _sweep_text(old: str, new: str):
    def make(tmp: Path) -> Path:
        text = (REPO / "config" / "cfd2d.yaml").read_text()
        assert old in text
        p = tmp / "cfd2d.yaml"
        p.write_text(text.replace(old, new, 1))
        return p
    return make


def _quick(**kw):
    return _sweep_cfg(lambda c: c["fidelity"]["quick"].update(kw))


SWEEP_CASES = {
    "section_shell": (_quick(sections=["naca4406; touch /tmp/x #"]), "fidelity.quick.sections[0]"),
    "section_parent": (_quick(sections=["../../naca4406"]), "fidelity.quick.sections[0]"),
    "section_newline": (_quick(sections=["naca4406\n"]), "fidelity.quick.sections[0]"),
    "section_not_string": (_quick(sections=[4406]), "fidelity.quick.sections"),
    "unknown_top_key": (_sweep_cfg(lambda c: c.update(fidelty={})), "fidelty"),
    "unknown_level_key": (_quick(alpha_deg=[0]), "fidelity.quick.alpha_deg"),
    "mesh_level_99": (_quick(mesh_level=99), "fidelity.quick.mesh_level"),
    "re_zero": (_quick(re=[0]), "fidelity.quick.re[0]"),
    "alpha_nan": (_sweep_text("alphas_deg: [-4, 0, 4, 8, 30]", "alphas_deg: [.nan, 0]"),
                  "fidelity.quick.alphas_deg[0]"),
    "flaps_text": (_quick(flaps_deg="zero"), "fidelity.quick.flaps_deg"),
    "solver_unknown_key": (_quick(solver={"simple_iters": 800}), "fidelity.quick.solver.simple_iters"),
    "run_flag_quoted": (_quick(run={"force_pimple": "yes"}), "fidelity.quick.run.force_pimple"),
    "mesh_negative": (_sweep_cfg(lambda c: c["common"]["mesh"].update(n_around=-5)), "common.mesh.n_around"),
    "gci_level": (_sweep_cfg(lambda c: c["gci"].update(levels=[0, 9])), "gci.levels[1]"),
    "config_is_folder": (lambda tmp: (tmp / "cfgdir").mkdir() or tmp / "cfgdir", "<file>"),
    "config_missing": (lambda tmp: tmp / "nope.yaml", "<file>"),
}


@pytest.mark.parametrize("case", list(SWEEP_CASES))
def test_bad_sweep_configuration(case, tmp_path, capsys):
    from monocopter.cfd2d import sweep2d
    make, needle = SWEEP_CASES[case]
    path = make(tmp_path)
    before = snapshot(tmp_path)
    rc = sweep2d.main(["--config", str(path), "list", "--fidelity", "quick"])
    cap = capsys.readouterr()
    assert_one_line_error(rc, cap.err, str(path), needle)
    assert cap.out == ""                       # no case listed, no command built
    assert snapshot(tmp_path) == before


def _sweep3d(edit):
    def make(tmp: Path) -> Path:
        cfg = yaml.safe_load((REPO / "config" / "cfd3d.yaml").read_text())
        edit(cfg)
        p = tmp / "cfd3d.yaml"
        p.write_text(yaml.safe_dump(cfg))
        return p
    return make


def _rpm_sweep(**kw):
    return _sweep3d(lambda c: c["fidelities"]["quick"]["sweeps"]["rpm"].update(kw))


SWEEP3D_CASES = {
    "vehicle_parent": (_rpm_sweep(vehicle="../../../etc/passwd"), "fidelities.quick.sweeps.rpm.vehicle"),
    "vehicle_unknown": (_rpm_sweep(vehicle="seed-pod"), "fidelities.quick.sweeps.rpm.vehicle"),
    "sweep_name_shell": (_sweep3d(lambda c: c["fidelities"]["quick"]["sweeps"].update(
        {"rpm; touch x": c["fidelities"]["quick"]["sweeps"]["rpm"]})), "fidelities.quick.sweeps.rpm; touch x"),
    "sweep_unknown_key": (_rpm_sweep(rpms=[100]), "fidelities.quick.sweeps.rpm.rpms"),
    "rpm_text": (_rpm_sweep(rpm=[100, "fast"]), "fidelities.quick.sweeps.rpm.rpm[1]"),
    "level_unknown_key": (_sweep3d(lambda c: c["fidelities"]["quick"].update(revs=6)), "fidelities.quick.revs"),
    "nprocs_zero": (_sweep3d(lambda c: c["fidelities"]["quick"].update(nprocs=0)), "fidelities.quick.nprocs"),
    "top_unknown_key": (_sweep3d(lambda c: c.update(fidelity={})), "fidelity"),
}


@pytest.mark.parametrize("case", list(SWEEP3D_CASES))
def test_bad_3d_sweep_configuration(case, tmp_path, capsys):
    from monocopter.cfd3d import sweep3d
    make, needle = SWEEP3D_CASES[case]
    path = make(tmp_path)
    before = snapshot(tmp_path)
    rc = sweep3d.main(["list", "--config", str(path), "--fidelity", "quick"])
    cap = capsys.readouterr()
    assert_one_line_error(rc, cap.err, str(path), f"field '{needle}'")
    assert cap.out == ""
    assert snapshot(tmp_path) == before


def test_the_shipped_sweep_configuration_passes():
    from monocopter.cfd2d import sweep2d
    cfg = sweep2d.load_config()
    assert {c["section"] for c in sweep2d.sweep_cases(cfg, "paper")} == {"naca4406", "plate-t3"}


# ---------------------------------------------------------------- command-line flags and folders

def _existing_file(tmp: Path) -> str:
    (tmp / "taken").write_text("keep me\n")
    return str(tmp / "taken")


def _below_a_file(tmp: Path) -> str:
    (tmp / "taken").write_text("keep me\n")
    return str(tmp / "taken" / "sub")


FLAG_CASES = {
    "fly_duration_zero": (lambda t: ["fly", "hover", "--duration", "0"], "duration"),
    "fly_duration_nan": (lambda t: ["fly", "hover", "--duration", "nan"], "duration"),
    "fly_duration_huge": (lambda t: ["fly", "hover", "--duration", "1e9"], "duration"),
    "fly_out_is_a_file": (lambda t: ["fly", "hover", "--out", _existing_file(t)], "field 'out'"),
    "fly_out_below_a_file": (lambda t: ["fly", "hover", "--out", _below_a_file(t)], "field 'out'"),
    "fly_missing_scenario": (lambda t: ["fly", str(t / "none.yaml")], "no such scenario file"),
    "fly_vehicle_folder": (lambda t: ["fly", "hover", "--vehicle", str(_folder(t))], "field '<file>'"),
    "polar_alpha_nan": (lambda t: ["polar", "--table", "naca4406", "--alpha", "nan"], "--alpha"),
    "polar_re_negative": (lambda t: ["polar", "--table", "naca4406", "--alpha", "3", "--re", "-5"], "--re"),
    "polar_unknown_table": (lambda t: ["polar", "--table", "naca0015", "--alpha", "3"], "field '--table'"),
    "polar_table_traversal": (lambda t: ["polar", "--table", "../../etc/passwd", "--alpha", "3"], "field '--table'"),
    "vehicle_missing": (lambda t: ["vehicle", str(t / "none.yaml")], "no such vehicle file"),
    "trim_vehicle_folder": (lambda t: ["trim", "--vehicle", str(_folder(t))], "field '<file>'"),
    "validate_table_missing": (lambda t: ["validate", "--table", str(t / "none.csv")], "provenance"),
    "validate_csv_below_a_file": (lambda t: ["validate", "--no-free-wake", "--csv", _below_a_file(t) + "/c.csv"],
                                  "field 'csv'"),
    "validate_plots_is_a_file": (lambda t: ["validate", "--no-free-wake", "--plots", _existing_file(t)],
                                 "field 'plots'"),
}


@pytest.mark.parametrize("case", list(FLAG_CASES))
def test_bad_flag(case, workdir, capsys):
    make, needle = FLAG_CASES[case]
    argv = make(workdir)
    before = snapshot(workdir)
    rc, err = run_cli(capsys, *argv)
    assert_one_line_error(rc, err, needle)
    assert snapshot(workdir) == before
    assert not (workdir / "flights").exists()


def test_empty_tables_folder_is_an_error_not_the_analytic_section(tmp_path, capsys, monkeypatch):
    """MONOCOPTER_TABLES pointing at a folder without the vehicle's table: an error naming the
    section and the folder, never a silent switch to the analytic section."""
    empty = tmp_path / "no_tables"
    empty.mkdir()
    monkeypatch.setenv("MONOCOPTER_TABLES", str(empty))
    rc, err = run_cli(capsys, "trim")
    assert_one_line_error(rc, err, "no table for section 'naca4406'", str(empty), "section_model: analytic")


def test_analytic_sections_only_when_the_vehicle_asks(tmp_path, monkeypatch):
    from monocopter.aero.factory import make_aero, section_model_sources, vehicle_section_sources
    from monocopter.vehicle import load_vehicle
    monkeypatch.setenv("MONOCOPTER_TABLES", str(tmp_path))
    flat = load_vehicle("flat-wing")                     # wing.section_model: analytic
    assert vehicle_section_sources(flat) == {"plate-t3": "analytic"}
    assert section_model_sources(make_aero(flat)) == {"plate-t3": "analytic"}
    monkeypatch.delenv("MONOCOPTER_TABLES")
    sam = load_vehicle("samarai")
    assert vehicle_section_sources(sam) == {"naca4406": "table"}
    assert section_model_sources(make_aero(sam))["naca4406"] == "table"


def test_section_name_with_a_trailing_newline_has_no_table():
    from monocopter.errors import TableError
    from monocopter.tables.registry import section_model
    assert section_model("naca4406") is not None
    with pytest.raises(TableError, match="unknown section"):
        section_model("naca4406\n")


# ---------------------------------------------------------------- limits in the user's units

def _scenario(control: dict):
    from monocopter.flight.scenarios import scenario_from_dict
    return scenario_from_dict({"name": "probe", "control": control}, "probe.yaml")


def test_flap_limit_compared_in_degrees_as_written():
    """samarai.yaml allows max_deflection_deg: 30; a scenario asking 30 deg is accepted, 30.01 is not."""
    from monocopter.errors import InputError
    from monocopter.flight.scenarios import _controller
    from monocopter.vehicle import load_vehicle
    v = load_vehicle("samarai")
    assert v.wing.flap.max_deflection_deg == 30.0
    ctrl = _controller(_scenario({"type": "constant", "flap_deg": 30}), v)
    assert np.degrees(ctrl.flap) == pytest.approx(30.0)
    with pytest.raises(InputError) as exc:
        _controller(_scenario({"type": "constant", "flap_deg": 30.01}), v)
    assert exc.value.field == "control.flap_deg" and "[-30, 30] deg" in str(exc.value)


def test_propeller_speed_capped_at_the_motor_limit():
    """samarai's motor: max_speed 6000 rad/s = 57296 RPM.  1,000,000 RPM is refused with the
    limit in RPM; 50,000 RPM is flown."""
    from monocopter.errors import InputError
    from monocopter.flight.scenarios import _controller
    from monocopter.vehicle import load_vehicle
    v = load_vehicle("samarai")
    limit_rpm = v.propeller.max_speed * 30 / np.pi
    assert limit_rpm == pytest.approx(57295.78, abs=0.01)
    with pytest.raises(InputError) as exc:
        _controller(_scenario({"type": "constant", "prop_rpm": 1_000_000}), v)
    assert exc.value.field == "control.prop_rpm" and "57295.8] rpm" in str(exc.value)
    with pytest.raises(InputError) as exc:
        _controller(_scenario({"type": "schedule", "time_s": [0, 1], "flap_deg": [0, 0],
                               "prop_time_s": [0, 1], "prop_rpm_schedule": [50000, 60000]}), v)
    assert exc.value.field == "control.prop_rpm_schedule[1]"
    ok = _controller(_scenario({"type": "constant", "prop_rpm": 50000}), v)
    assert ok.prop_speed == pytest.approx(50000 * np.pi / 30)


def test_yaml_numbers_and_booleans():
    from monocopter.errors import InputError
    from monocopter.schema import parse_yaml
    d = parse_yaml("a: 1e9\nb: 2.5E-3\nc: 1.5e5\nd: true\ne: 'false'\nf: yes\ng: 10\n", "x.yaml")
    assert d == {"a": 1e9, "b": 2.5e-3, "c": 1.5e5, "d": True, "e": "false", "f": "yes", "g": 10}
    assert isinstance(d["a"], float) and isinstance(d["g"], int)
    with pytest.raises(InputError, match="expected a boolean"):
        _scenario_morphing('"false"')
    assert _scenario_morphing("false") is False


def _scenario_morphing(text: str):
    from monocopter.flight.scenarios import scenario_from_dict
    from monocopter.schema import parse_yaml
    return scenario_from_dict(parse_yaml(f"name: probe\nmorphing: {text}\n", "m.yaml"), "m.yaml").morphing


# ---------------------------------------------------------------- atomic writes

def _build_small_table(path: Path, offset: float = 0.0) -> Path:
    from monocopter.tables.format import write_table
    alpha = np.radians(np.linspace(-180, 180, 73))
    data = np.zeros((1, 1, alpha.size, 6))
    data[0, 0, :, 0] = np.sin(2 * alpha) + offset
    meta = {"section": "naca0012", "created": "test", "ranges": {"alpha_deg": [-180, 180], "flap_deg": [0, 0],
            "re": [1e5, 1e5]}, "fit": {}, "accuracy": {}, "sources": []}
    return write_table(path, meta, np.array([1e5]), np.array([0.0]), alpha, data)


@pytest.mark.parametrize("fail_at", ["metadata", "second_rename"])
def test_failed_table_rebuild_keeps_the_old_table(fail_at, tmp_path, monkeypatch):
    from monocopter.tables import format as fmt
    from monocopter.tables.format import load_table
    path = _build_small_table(tmp_path / "naca0012.json")
    before = snapshot(tmp_path)
    if fail_at == "metadata":
        def boom(*a, **k):
            raise OSError(28, "No space left on device")
        monkeypatch.setattr(fmt, "_metadata_text", boom)
    else:
        real = os.replace
        calls = []

        def replace(src, dst):
            calls.append(dst)
            if len(calls) == 4:          # old grid aside, new grid in, old meta aside, new meta in: fail
                raise OSError(5, "I/O error")
            return real(src, dst)
        monkeypatch.setattr(os, "replace", replace)
    with pytest.raises(OSError):
        _build_small_table(tmp_path / "naca0012.json", offset=1.0)
    monkeypatch.undo()
    assert snapshot(tmp_path) == before                       # same files, same bytes, no temp files left
    m = load_table(path, verify_sources=False)
    assert m.coefficients(np.radians([45.0]), 0.0, 1e5)[0][0] == pytest.approx(1.0, abs=1e-6)


def test_table_rebuild_replaces_both_files(tmp_path):
    from monocopter.tables.format import load_table
    path = _build_small_table(tmp_path / "naca0012.json")
    _build_small_table(path, offset=1.0)
    m = load_table(path, verify_sources=False)
    assert m.coefficients(np.radians([45.0]), 0.0, 1e5)[0][0] == pytest.approx(2.0, abs=1e-6)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["naca0012.grid.csv", "naca0012.json"]


def test_truncated_cached_case_result_is_rerun(tmp_path, monkeypatch):
    from monocopter.cfd2d import run2d, sweep2d
    from monocopter.cfd2d.case2d import CaseSpec
    cfg = sweep2d.load_config()
    case = sweep2d.sweep_cases(cfg, "quick")[0]
    name = CaseSpec(**case).name
    (tmp_path / "results").mkdir()
    stored = tmp_path / "results" / f"{name}.json"
    good = run2d.CaseResult(case["section"], case["re"], case["flap_deg"], case["alpha_deg"], case["mesh_level"],
                            status="converged", cl=0.5, cd=0.02, cm=-0.1, solver="simpleFoam", case=name,
                            wall_s={"total": 1.0})
    stored.write_text(json.dumps(good.to_json())[:40])                     # killed mid-write by an older version
    calls = []

    def fake_run_case(case_dir, spec, settings, ctl, meshes):
        calls.append(spec.name)
        return good
    monkeypatch.setattr(run2d, "run_case", fake_run_case)
    r = sweep2d.run_one(case, "quick", tmp_path, cfg)
    assert calls == [name] and r["cl"] == 0.5
    assert json.loads(stored.read_text())["cl"] == 0.5                     # the rerun replaced it whole
    r2 = sweep2d.run_one(case, "quick", tmp_path, cfg)                     # and now it is reused
    assert calls == [name] and r2["cl"] == 0.5


# ---------------------------------------------------------------- real processes

def _env():
    return dict(os.environ, PYTHONPATH=str(REPO / "src") + os.pathsep + os.environ.get("PYTHONPATH", ""))


@pytest.mark.parametrize("argv", [
    ["fly", str(DATA / "bad_scenarios" / "name_parent_dir.yaml"), "--quiet"],
    ["vehicle", str(DATA / "bad_vehicles" / "alias_bomb.yaml")],
], ids=["fly_name_parent_dir", "vehicle_alias_bomb"])
def test_real_process_prints_one_line(argv, tmp_path):
    res = subprocess.run([sys.executable, "-m", "monocopter", *argv], capture_output=True, text=True,
                         cwd=tmp_path, env=_env(), timeout=120)
    assert_one_line_error(res.returncode, res.stderr, "field '")
    assert list(tmp_path.iterdir()) == []


def test_ctrl_c_during_fly_saves_the_flight_so_far(tmp_path):
    """SIGINT while the compiled loop runs: history and summary of the steps flown, exit 130, a
    message, no traceback (numba once turned the interrupt into a SystemError and lost the run)."""
    out = tmp_path / "out"
    proc = subprocess.Popen([sys.executable, "-m", "monocopter", "fly", "gust", "--duration", "3000", "--no-plots",
                             "--out", str(out)], cwd=tmp_path, env=dict(_env(), MONOCOPTER_PROGRESS="always"),
                            stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    # Interrupt once the bar has counted more than 100 steps: the bar is drawn before the loop
    # runs (and before numba has compiled it on a cold cache), so a fixed sleep after its first
    # character can land before any step on a loaded machine.
    first = ""
    try:
        while True:
            ch = proc.stderr.read(1)
            assert ch, "fly ended before it had flown 100 steps: " + first[-2000:]
            first += ch
            counts = re.findall(r"\|\s*(\d+)/\d+", first[-400:])
            if counts and int(counts[-1]) > 100:
                break
        proc.send_signal(signal.SIGINT)
        _, rest = proc.communicate(timeout=300)
    finally:
        if proc.poll() is None:
            proc.kill()
    err = first + rest
    assert proc.returncode == 130, err[-2000:]
    assert "Traceback" not in err and "SystemError" not in err
    assert "interrupted at t =" in err
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"].startswith("interrupted")
    rows = (out / "history.csv").read_text().splitlines()
    assert len(rows) > 100
    assert 0 < summary["final"]["t"] < 3000
    assert float(rows[-1].split(",")[0]) == pytest.approx(summary["final"]["t"], rel=1e-6)


# ---------------------------------------------------------------- the workflow (dry runs)

def _snakemake(*args):
    env = dict(os.environ, PYTHONPATH=str(REPO / "src"))
    return subprocess.run([sys.executable, "-m", "snakemake", "-n", "-p", *args], cwd=REPO, capture_output=True,
                          text=True, timeout=600, env=env)


@pytest.mark.parametrize("section", ["naca4406; touch /tmp/monocopter-injected #", "../../../tmp/naca4406"])
def test_dry_run_rejects_a_malicious_section_before_any_command(section, tmp_path):
    cfg = yaml.safe_load((REPO / "config" / "cfd2d.yaml").read_text())
    cfg["fidelity"]["quick"]["sections"] = [section]
    p = tmp_path / "cfd2d.yaml"
    p.write_text(yaml.safe_dump(cfg))
    res = _snakemake("--config", "fidelity=quick", f"results={tmp_path / 'results'}", f"cfd2d_settings={p}")
    text = res.stdout + res.stderr
    assert res.returncode != 0
    assert "fidelity.quick.sections[0]" in text and "unknown section" in text
    assert "Shell command" not in text and "rule cfd2d_case" not in text and "Job stats" not in text
    assert not Path("/tmp/monocopter-injected").exists()
    assert not (tmp_path / "results").exists()


@pytest.mark.parametrize("override, needle", [
    ("fidelty=quick", "'fidelty' was unexpected"),
    ("results=../outside", "results"),
], ids=["unknown_key", "results_parent"])
def test_dry_run_rejects_bad_workflow_configuration(override, needle):
    res = _snakemake("--config", "fidelity=quick", override)
    assert res.returncode != 0
    assert needle in res.stdout + res.stderr
    assert "Shell command" not in res.stdout + res.stderr


def test_shipping_tables_is_all_or_nothing(tmp_path, monkeypatch):
    """tables.ship checks a built table and moves it with its grid and source polars as one set; a
    built table that fails its check, or a move that fails half-way, leaves the shipped one intact."""
    from monocopter.tables.format import load_table
    from monocopter.tables.ship import main as ship_main
    built = _copy_table(tmp_path / "built").parent
    (built / "report_naca4406").mkdir()
    (built / "report_naca4406" / "naca4406-accuracy.md").write_text("# accuracy\n")
    (built / "report_naca4406" / ".snakemake_timestamp").write_text("")     # the workflow's directory stamp
    dest = tmp_path / "shipped"
    assert ship_main(["--from", str(built), "--to", str(dest)]) == 0
    load_table(dest / "naca4406.json", section="naca4406")
    assert (dest / "reports" / "naca4406-accuracy.md").is_file()
    assert not (dest / "reports" / ".snakemake_timestamp").exists()            # not shipped
    shipped = snapshot(dest)

    grid = built / "naca4406.grid.csv"
    grid.write_text(grid.read_text()[:-200])                     # a truncated rebuild
    assert ship_main(["--from", str(built), "--to", str(dest)]) == 2
    assert snapshot(dest) == shipped

    shutil.copy(REPO / "tables" / "naca4406.grid.csv", grid)      # a good rebuild, but the disk fails mid-way
    real, calls = os.replace, []

    def replace(src, dst):
        calls.append(dst)
        if len(calls) == 5:
            raise OSError(5, "I/O error")
        return real(src, dst)
    monkeypatch.setattr(os, "replace", replace)
    with pytest.raises(OSError):
        ship_main(["--from", str(built), "--to", str(dest)])
    monkeypatch.undo()
    assert snapshot(dest) == shipped


def test_validate_keeps_the_rows_evaluated_before_ctrl_c():
    from monocopter.validate.compare import compare, load_cfd_table
    df, _ = load_cfd_table(REPO / "tables" / "cfd3d" / "cfd3d_quick.csv")
    calls = []

    def model(vehicle, v, w):
        calls.append(1)
        if len(calls) == 3:
            raise KeyboardInterrupt
        return np.ones(3), np.zeros(3)
    cmp = compare(df, {"m": model})
    assert cmp.interrupted
    usable = df["status"] != "failed"
    done = cmp.table["m_Fz"].notna()
    assert done.sum() == 2 and done[usable].iloc[:2].all()
    assert (cmp.table.loc[usable & ~done, "m_error"] == "interrupted").all()


def test_shipping_a_3d_cfd_table_is_all_or_nothing(tmp_path):
    from monocopter.tables.ship import main as ship_main
    from monocopter.validate.compare import load_cfd_table
    built = tmp_path / "built"
    built.mkdir()
    csv = _copy_cfd(built)
    dest = tmp_path / "cfd3d"
    assert ship_main(["--cfd3d", str(csv), "--to", str(dest)]) == 0
    load_cfd_table(dest / csv.name)
    shipped = snapshot(dest)
    _cell("rpm", "fast")(csv)                                     # a broken rebuild is refused
    assert ship_main(["--cfd3d", str(csv), "--to", str(dest)]) == 2
    assert snapshot(dest) == shipped

"""Compact per-case records of a sweep, small enough to keep in git (tables/cfd2d_runs/).

A sweep's results folder holds the OpenFOAM run directories (hundreds of MB) next to one
result JSON per case; the record keeps what a table, a GCI or a cost estimate needs from
that JSON (coefficients, their RMS and 95 % half-widths, status, window, wall and CPU time,
mesh size, the settings the case ran with) and drops the rest. One file per case, named
like the case, so a sweep that is still running can be committed as its cases land.
"""
from __future__ import annotations

import json
from pathlib import Path

from ..atomic import write_text

KEYS = ("case", "section", "re", "flap_deg", "alpha_deg", "mesh_level", "status", "reason", "solver",
        "cl", "cd", "cm", "cl_rms", "cd_rms", "cm_rms", "cl_u95", "cd_u95", "cm_u95",
        "avg_window_s", "window", "n_periods", "n_batches", "stationary", "within_tolerance",
        "shedding_hz", "iterations", "wall_s", "cpu_s", "final_residuals")
FORMAT = "monocopter-cfd2d-run/1"


def record(result: dict) -> dict:
    """The compact record of one case result (run2d.CaseResult JSON)."""
    rec = {"format": FORMAT, **{k: result.get(k) for k in KEYS}}
    mesh = result.get("mesh") or {}
    rec["mesh"] = {k: mesh.get(k) for k in ("cells", "n_around", "n_radial", "first_cell_height_c")}
    rec["settings"] = next((n for n in result.get("notes", []) if n.startswith("fidelity ")), None)
    # a result restored from a record gives back that record (its restore note is not a decision)
    rec["decision"] = [n for n in result.get("notes", []) if not n.startswith(("fidelity ", RESTORED_PREFIX))]
    return rec


def export_records(results_dir: Path, dest: Path) -> list[Path]:
    """Write (or refresh) DEST/<case>.json for every result in results_dir; returns the changed files."""
    dest.mkdir(parents=True, exist_ok=True)
    changed = []
    for f in sorted(Path(results_dir).glob("*.json")):
        rec = record(json.loads(f.read_text()))
        text = json.dumps(rec, indent=1, sort_keys=False) + "\n"
        target = dest / f"{rec['case']}.json"
        if not target.exists() or target.read_text() != text:
            write_text(target, text)
            changed.append(target)
    return changed


def load_records(folder: Path) -> list[dict]:
    """All records in a folder (as written by export_records)."""
    out = []
    for f in sorted(Path(folder).glob("*.json")):
        rec = json.loads(f.read_text())
        if rec.get("format") == FORMAT:
            out.append(rec)
    return out


RESTORED_PREFIX = "restored from the compact record "
RESTORED_NOTE = RESTORED_PREFIX + "{path} (no run directory: cannot be reanalysed)"


def result_of(rec: dict, source: str) -> dict:
    """The case result a record came from, as far as the record keeps it: every table column,
    status, window, timing and mesh size; the force history is gone (``reanalyse``/``extend``
    cannot redo such a case, they need its run directory)."""
    if rec.get("format") != FORMAT:
        raise ValueError(f"{source}: not a {FORMAT} record")
    res = {k: rec.get(k) for k in KEYS}
    res["wall_s"] = res["wall_s"] or {}
    res["cpu_s"] = res["cpu_s"] or {}
    res["mesh"] = rec.get("mesh") or {}
    res["notes"] = ([rec["settings"]] if rec.get("settings") else []) + list(rec.get("decision") or []) \
        + [RESTORED_NOTE.format(path=source)]
    return res


def restore_records(folder: Path, results_dir: Path, shown=str) -> tuple[list[Path], list[Path]]:
    """Put every record of FOLDER back as RESULTS_DIR/<case>.json, so that a sweep (and the
    workflow) resumes after a new checkout without redoing finished cases.  A result that is
    already there is kept (it is at least as complete as its record).  Returns (written, kept)."""
    from .run2d import checked_result, read_cached_result

    results_dir = Path(results_dir)
    results_dir.mkdir(parents=True, exist_ok=True)
    written, kept = [], []
    for f in sorted(Path(folder).glob("*.json")):
        rec = json.loads(f.read_text())
        if rec.get("format") != FORMAT:
            continue
        name = rec.get("case")
        if not isinstance(name, str) or name != f.stem:
            raise ValueError(f"{f}: record's case {name!r} does not match its file name")
        target = results_dir / f"{name}.json"
        if target.exists() and read_cached_result(target, name) is not None:
            kept.append(target)
            continue
        res = result_of(rec, shown(f))
        if checked_result(res, name) is None:
            raise ValueError(f"{f}: record lacks what a case result needs (status, cl/cd/cm, solver)")
        write_text(target, json.dumps(res, indent=1) + "\n")
        written.append(target)
    return written, kept


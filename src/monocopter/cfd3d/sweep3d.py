"""The 3-D sweeps of config/cfd3d.yaml, one command per case (what the workflow calls).

    python -m monocopter.cfd3d.sweep3d list    --fidelity quick
    python -m monocopter.cfd3d.sweep3d case    --fidelity quick --case samarai-rpm-03 --out results/cfd3d/quick --np 2
    python -m monocopter.cfd3d.sweep3d collect --fidelity quick --results results/cfd3d/quick --out tables/cfd3d
    python -m monocopter.cfd3d.sweep3d run     --fidelity quick --out results/cfd3d/quick --np 2   (all cases, in turn)

`case` writes <out>/<case>/result.json (status ok | unconverged | failed, wind-
and body-frame forces and moments about the CM, provenance) next to the
OpenFOAM case folder <out>/<case>/case.  `collect` writes
<out>/cfd3d_<fidelity>.csv and its provenance cfd3d_<fidelity>.json.
"""
from __future__ import annotations

import argparse
import datetime as _dt
import json
import math
import platform
import shutil
import subprocess
import sys
from dataclasses import asdict, replace
from pathlib import Path

import numpy as np

from ..errors import InputError, MonocopterError
from ..filehash import sha256_file
from ..foam.times import time_dirs
from ..paths import config_dir, shown_path, tables_dir
from ..schema import load_yaml
from ..progress import Progress
from . import case3d, forces3d, uncertainty
from .force_table import BODY_COLUMNS, WIND_COLUMNS, table_path, write_table

DEFAULT_CONFIG = "cfd3d.yaml"
CASE_KEYS = ("vehicle", "rpm", "coning_deg", "feather_deg", "pivot_r_m", "with_disc")
RUN_KEYS = ("mesh", "revolutions", "average_revolutions", "max_co", "n_outer", "n_corr", "solver", "nprocs")


def load_config(path: str | Path | None = None) -> dict:
    p = Path(path) if path else config_dir() / DEFAULT_CONFIG
    if not p.exists():
        raise InputError(str(p), "<file>", "no such sweep configuration", "a YAML file like config/cfd3d.yaml")
    data = load_yaml(p, "3-D sweep configuration")
    from ..workflow_config import check_cfd3d_config
    check_cfd3d_config(data, str(p))
    data["_source"] = str(p)
    return data


def fidelity_settings(cfg: dict, fidelity: str) -> dict:
    fids = cfg["fidelities"]
    if fidelity not in fids:
        raise InputError(cfg["_source"], "fidelities", f"no level '{fidelity}'", ", ".join(fids))
    return fids[fidelity]


def expand_cases(cfg: dict, fidelity: str) -> dict[str, tuple[str, dict]]:
    """{case id: (sweep name, case parameters)} of one fidelity level, in sweep order.

    A sweep lists exactly one varied parameter (rpm or feather_deg or coning_deg)
    as a list; the others are scalars.
    """
    fid = fidelity_settings(cfg, fidelity)
    out = {}
    for sweep, sw in fid.get("sweeps", {}).items():
        lists = [k for k in ("rpm", "feather_deg", "coning_deg") if isinstance(sw.get(k), list)]
        if len(lists) != 1:
            raise InputError(cfg["_source"], f"fidelities.{fidelity}.sweeps.{sweep}",
                             f"varies {lists or 'nothing'}", "exactly one of rpm, feather_deg, coning_deg as a list")
        key = lists[0]
        for i, val in enumerate(sw[key]):
            params = {k: sw[k] for k in CASE_KEYS if k in sw}
            params[key] = float(val)
            out[f"{sweep}-{i:02d}"] = (sweep, params)
    return out


# the project's solver (openfoam_cases/solvers/); the others come with OpenFOAM
PROJECT_SOLVERS = ("rotatingFramePimpleFoam", "rotatingFramePimpleFoam-absolute")


def fidelity_solver(cfg: dict, fidelity: str) -> str:
    """The 3-D solver id of a fidelity level: its own `solver`, else the file's `solver`."""
    fid = fidelity_settings(cfg, fidelity)
    return fid.get("solver", cfg.get("solver", "pimpleFoam-MRF"))


def case_spec(cfg: dict, fidelity: str, case_id: str, nprocs: int | None = None,
              solver: str | None = None, mesh: str | None = None) -> tuple[str, case3d.CaseSpec]:
    """(sweep, spec) of a case; `mesh` runs it on another mesh level (the GCI's finer levels)."""
    cases = expand_cases(cfg, fidelity)
    if case_id not in cases:
        raise InputError(cfg["_source"], "case", f"no case '{case_id}' at fidelity {fidelity}",
                         ", ".join(cases) or "(none)")
    sweep, params = cases[case_id]
    fid = fidelity_settings(cfg, fidelity)
    run = {k: fid[k] for k in RUN_KEYS if k in fid}
    run["solver"] = solver or fidelity_solver(cfg, fidelity)
    if nprocs is not None:
        run["nprocs"] = nprocs
    if mesh is not None:
        run["mesh"] = mesh
    if params.get("pivot_r_m") is not None:
        params["pivot_r_m"] = tuple(float(x) for x in params["pivot_r_m"])
    spec = case3d.CaseSpec(**params, **run)
    spec.check(f"{cfg['_source']}: {fidelity}/{case_id}")
    return sweep, spec


def steady_settings(cfg: dict, fidelity: str):
    """The level's `steady` block as steady3d.SteadySettings, or None (transient only)."""
    block = fidelity_settings(cfg, fidelity).get("steady")
    if block is None:
        return None
    from .steady3d import SteadySettings
    st = SteadySettings(**block)
    st.check(f"{cfg['_source']}: fidelities.{fidelity}")
    return st


def run_one(cfg: dict, fidelity: str, case_id: str, out: Path, nprocs: int | None = None,
            solver: str | None = None, timeout: float | None = None, keep_fields: bool = False,
            mesh: str | None = None) -> dict:
    """Run one case and write <out>/<case_id>/result.json; returns the result.

    A level with a `steady` block solves the state with SIMPLE first (steady3d, folder
    <case_id>/steady) and keeps it when its loads settle; otherwise, and for levels
    without one, the transient runs (folder <case_id>/case), and the steady attempt's
    verdict is recorded beside it.  A case folder left by an unfinished transient run of
    the same case resumes (case3d.run_case)."""
    from ..atomic import write_text
    from ..vehicle import load_vehicle, vehicle_fingerprint
    sweep, spec = case_spec(cfg, fidelity, case_id, nprocs, solver, mesh)
    fingerprint = vehicle_fingerprint(spec.vehicle)   # the definition this case's geometry came from
    fid = fidelity_settings(cfg, fidelity)
    vehicle = load_vehicle(spec.vehicle)
    root = Path(out) / case_id
    root.mkdir(parents=True, exist_ok=True)
    head = {"case": case_id, "sweep": sweep, "fidelity": fidelity, "spec": asdict(spec), "vehicle_sha256": fingerprint}
    steady = steady_settings(cfg, fidelity)
    # the transient after an unsettled SIMPLE solve starts from its flow, and runs this many
    # revolutions, where the level says so (else from rest, for the level's revolutions)
    from_steady = fid.get("revolutions_from_steady")
    sdir = root / "steady"
    attempt = None
    attempt_file = root / "steady_attempt.json"
    if steady is not None and attempt_file.is_file():
        # an earlier call of this case already found SIMPLE unsettled (its transient may be
        # resuming now): the same spec and settings do not solve it again
        earlier = json.loads(attempt_file.read_text())
        if earlier.get("spec") == head["spec"] and _same_steady(earlier.get("settings"), steady):
            attempt = earlier["attempt"]
        if from_steady and attempt is not None and attempt["status"] == "unconverged":
            from .steady3d import resume_iteration
            if resume_iteration(spec, sdir) is None:
                attempt = None      # its flow was not kept (an attempt made before the level started from it)
    if steady is not None and attempt is None:
        from . import steady3d
        try:
            facts = steady3d.solve(spec, sdir, steady.iterations, timeout=timeout, settings=steady)
        except (RuntimeError, FileNotFoundError, subprocess.TimeoutExpired) as exc:
            facts = {"error": str(exc), "cells": None, "wall_time_s": None}
        it, F, M = forces3d.read_history(sdir, facts)
        ran = replace(steady, iterations=int(facts.get("iterations_run") or steady.iterations))   # an early stop
        a = steady3d.assess(it, F, M, ran, forces3d.force_bound_of(vehicle, spec, facts), facts.get("error"))
        attempt = {"status": a.status, "reason": a.reason, "drift": a.drift, "force_w_N": a.force_w.tolist(),
                   "moment_w_Nm": a.moment_w.tolist(), "cells": facts.get("cells"), "cpu_s": facts.get("cpu_s"),
                   "iterations": int(it[-1]) if len(it) else 0}
        if a.status == "ok":
            result = _steady_result(head, a, spec, steady, it, F, M, cells=facts.get("cells"),
                                    wall_time_s=facts.get("wall_time_s"), cpu_s=facts.get("cpu_s"))
            write_text(root / "result.json", json.dumps(result, indent=1))   # the workflow's resume trusts a whole file
            if not keep_fields:
                _drop_fields(sdir)
            return result
        if not keep_fields and not (from_steady and a.status == "unconverged"):
            _drop_fields(sdir)      # else the transient starts from these fields
        write_text(attempt_file, json.dumps({"spec": head["spec"], "settings": asdict(steady), "attempt": attempt}, indent=1))
    start_from = None
    if from_steady and attempt is not None and attempt["status"] == "unconverged":
        # (a steady solve that crashed or diverged leaves nothing to start from: from rest)
        spec = replace(spec, revolutions=float(from_steady))
        start_from = sdir
    case_dir = root / "case"
    try:
        facts = case3d.run_case(spec, case_dir, timeout=timeout, vehicle_sha256=fingerprint, start_from=start_from)
    except (RuntimeError, FileNotFoundError, subprocess.TimeoutExpired) as exc:   # meshing failed: the case fails, not the sweep
        facts = {"error": str(exc), "cells": None, "wall_time_s": None}
    t, F, M = forces3d.read_history(case_dir, facts)
    a = forces3d.assess(t, F, M, period=spec.period, end_time=spec.revolutions * spec.period,
                        average_revolutions=spec.average_revolutions, bound=forces3d.force_bound_of(vehicle, spec, facts),
                        drift_tol=float(fid.get("drift_tol", 0.03)), solver_error=facts.get("error"))
    result = {**head, "spec": asdict(spec), **_loads(a, spec), "method": "transient", "solver_run": spec.solver,
              "t_end_s": a.t_end, "cells": facts.get("cells"), "wall_time_s": facts.get("wall_time_s"),
              "resumed_from_s": facts.get("resumed_from_s"), "steady_attempt": attempt,
              "start": facts.get("start", {"from": "rest"}), "history": _thin(t, F, M, "t_s")}
    write_text(root / "result.json", json.dumps(result, indent=1))   # the workflow's resume trusts a whole file
    stopped_early = a.t_end < spec.revolutions * spec.period * (1 - 1e-3)
    # keep logs, dictionaries and force histories; drop the heavy fields, unless the run
    # stopped early (a timeout, a killed solver): the next `case` resumes from them
    if not keep_fields and not stopped_early:
        _drop_fields(case_dir)
        if start_from is not None:
            _drop_fields(sdir)
    return result


def record_steady(cfg: dict, fidelity: str, case_id: str, out: Path, nprocs: int | None = None,
                  mesh: str | None = None) -> dict:
    """Record a SIMPLE solve of this case that was stopped before its settings' end, as it
    stands, in <out>/<case_id>/result.json; runs no solver.

    For a solve that cycles instead of settling where the transient that would follow is beyond
    the machine (fam3 at 600 RPM, feather 20 deg: docs/cfd3d.md).  It is judged by the same
    rule as every SIMPLE result (steady3d.assess, over the iterations it ran), so a cycling one
    is recorded `unconverged` with its swing in the reason: flagged, never passed off as settled.
    The folder must hold a solve of this state, mesh and process count (steady3d.resume_iteration)."""
    from ..atomic import write_text
    from ..vehicle import load_vehicle, vehicle_fingerprint
    from . import steady3d
    sweep, spec = case_spec(cfg, fidelity, case_id, nprocs, None, mesh)
    steady = steady_settings(cfg, fidelity)
    root = Path(out) / case_id
    sdir = root / "steady"
    if steady is None:
        raise InputError(cfg["_source"], f"fidelities.{fidelity}.steady", "missing", "a level with a steady block")
    last = steady3d.resume_iteration(spec, sdir)
    if last is None:
        raise InputError(str(sdir), "steady solve", "none of this state, mesh and process count",
                         "the folder an interrupted `sweep3d case` of the same case left")
    facts = json.loads((sdir / case3d.CASE_FACTS).read_text())
    it, F, M = forces3d.read_history(sdir, facts)
    ran = replace(steady, iterations=int(it[-1]) if len(it) else last)
    a = steady3d.assess(it, F, M, ran, forces3d.force_bound_of(load_vehicle(spec.vehicle), spec, facts),
                        facts.get("error"))
    a = replace(a, reason=f"{a.reason}; SIMPLE stopped by hand at iteration {ran.iterations} of {steady.iterations}")
    head = {"case": case_id, "sweep": sweep, "fidelity": fidelity, "spec": asdict(spec),
            "vehicle_sha256": vehicle_fingerprint(spec.vehicle)}
    result = _steady_result(head, a, spec, ran, it, F, M,
                            cells=facts.get("cells") or case3d.n_cells(sdir / "processor0" if spec.nprocs > 1 else sdir),
                            wall_time_s=None, cpu_s=None, stopped_by_hand=True)
    write_text(root / "result.json", json.dumps(result, indent=1))
    return result


def _steady_result(head: dict, a, spec, settings, it, F, M, **facts) -> dict:
    """result.json of a SIMPLE solve (run_one's settled one, record_steady's stopped one)."""
    return {**head, **_loads(a, spec), "method": "steady", "solver_run": "simpleFoam-MRF",
            "settings": asdict(settings), "t_end_s": None, "resumed_from_s": None, **facts,
            "history": _thin(it, F, M, "iteration")}


def _same_steady(recorded: dict | None, steady) -> bool:
    """An unsettled attempt stands for the same settings; where SIMPLE is checked for an early
    stop (check_every) does not change an attempt that ran to its end."""
    if not isinstance(recorded, dict):
        return False
    now = asdict(steady)
    return {k: v for k, v in recorded.items() if k != "check_every"} == {k: v for k, v in now.items() if k != "check_every"}


def _loads(a, spec) -> dict:
    """The result fields of an assessment: status, loads in the wind and body frames, drift, statistics."""
    cone, feat = math.radians(spec.coning_deg), math.radians(spec.feather_deg)
    return {"status": a.status, "reason": a.reason, "force_w_N": a.force_w.tolist(), "moment_w_Nm": a.moment_w.tolist(),
            "force_b_N": forces3d.wind_to_body(a.force_w, cone, feat).tolist(),
            "moment_b_Nm": forces3d.wind_to_body(a.moment_w, cone, feat).tolist(), "drift": a.drift,
            "drift_components": a.drift_components.tolist(), "window_stat_95": a.stat.tolist(),
            "frame": "wind frame of the state (z along Omega); moments about the CM"}


def _thin(t, F, M, key: str) -> dict:
    k = max(1, len(t) // 400)
    return {key: t[::k].tolist(), "F_w_N": F[::k].tolist(), "M_w_Nm": M[::k].tolist()}


def _drop_fields(case_dir: Path) -> None:
    """Keep logs, dictionaries and force histories; drop the heavy fields and the mesh."""
    for p in list(case_dir.glob("processor*")) + [d for t, d in time_dirs(case_dir) if t > 0]:
        shutil.rmtree(p, ignore_errors=True)
    shutil.rmtree(case_dir / "constant" / "polyMesh", ignore_errors=True)


def table_row(r: dict, gci_record: dict | None = None) -> dict:
    """The force-table row (force_table.COLUMNS) of one case's result.json; the uncertainty
    columns from the mesh-family GCI record (cfd3d.uncertainty)."""
    s = r["spec"]
    ok = r["status"] != "failed"
    vals = (r["force_w_N"] + r["moment_w_Nm"] + r["force_b_N"] + r["moment_b_Nm"]) if ok else [math.nan] * 12
    row = {"sweep": r["sweep"], "case": r["case"], "vehicle": s["vehicle"], "rpm": s["rpm"],
           "coning_deg": s["coning_deg"], "feather_deg": s["feather_deg"], "status": r["status"],
           "pivot_r_m": " ".join(f"{x:.6g}" for x in s["pivot_r_m"]) if s.get("pivot_r_m") else "",
           "drift": r["drift"], "cells": r["cells"], "mesh": s["mesh"], "solver": r.get("solver_run", s["solver"]),
           "revolutions": s["revolutions"] if r.get("method", "transient") == "transient" else math.nan,
           "t_end_s": r["t_end_s"], "wall_time_s": r["wall_time_s"]}
    row.update(dict(zip(WIND_COLUMNS + BODY_COLUMNS, vals)))
    row.update(uncertainty.state_uncertainty(r, gci_record))
    return row


def _not_run(cfg: dict, fidelity: str, cid: str) -> dict:
    sweep, spec = case_spec(cfg, fidelity, cid)
    nan3 = [math.nan] * 3
    return {"case": cid, "sweep": sweep, "fidelity": fidelity, "status": "failed", "reason": "not run",
            "spec": asdict(spec), "force_w_N": nan3, "moment_w_Nm": nan3, "force_b_N": nan3, "moment_b_Nm": nan3,
            "drift": math.nan, "t_end_s": 0.0, "cells": None, "wall_time_s": None}


def collect(cfg: dict, fidelity: str, results: Path, out: Path, allow_missing: bool = False,
            gci: Path | None = None) -> tuple[Path, Path]:
    """Gather the result.json of every case of a fidelity into a CSV table and its provenance JSON.

    allow_missing: a case without a result is recorded as failed ("not run") instead of an error.
    gci: the mesh-family GCI record (default: the shipped tables/cfd3d/gci_family.json, if any).
    """
    cases = expand_cases(cfg, fidelity)
    gci = Path(gci) if gci else tables_dir() / "cfd3d" / "gci_family.json"
    gci_record = uncertainty.read_record(gci)
    rows, prov_cases = [], []
    vehicles: dict[str, str | None] = {}   # vehicle name -> vehicle_fingerprint() of its cases
    for cid in cases:
        p = Path(results) / cid / "result.json"
        if not p.is_file() and allow_missing:
            r = _not_run(cfg, fidelity, cid)
            rows.append(table_row(r, gci_record))
            prov_cases.append({"case": cid, "status": "failed", "reason": "not run", "cells": None, "source": None})
            continue
        if not p.is_file():
            raise MonocopterError(f"collect: no result for case {cid} ({p}); run "
                                  f"`python -m monocopter.cfd3d.sweep3d case --fidelity {fidelity} --case {cid}` first")
        try:
            r = json.loads(p.read_text())
            name, sha = r["spec"]["vehicle"], r.get("vehicle_sha256")
        except (ValueError, KeyError, TypeError):
            raise MonocopterError(f"collect: {p} is not a whole case result; rerun the case "
                                  f"(python -m monocopter.cfd3d.sweep3d case --fidelity {fidelity} --case {cid})") from None
        if vehicles.setdefault(name, sha) != sha:
            raise MonocopterError(f"collect: the cases of vehicle '{name}' were run on different definitions "
                                  f"of it ({vehicles[name]} and {sha} in {p}); rerun them on one")
        rows.append(table_row(r, gci_record))
        prov_cases.append({"case": cid, "status": r["status"], "reason": r["reason"], "cells": r["cells"],
                           "source": str(p)})
    fid = fidelity_settings(cfg, fidelity)
    prov = {
        "fidelity": fidelity,
        "what": "3-D rotating-frame CFD of the vehicle in hover-type states: forces [N] and moments [N m] "
                "about the CM, wind frame (z along Omega, x = body x projected normal to Omega); *_b columns "
                "in the body frame; mean over the last `average_revolutions` revolutions",
        "status_meaning": {"ok": "periodic: window-mean drift below drift_tol",
                           "unconverged": "ran to the end, drift above drift_tol (values kept, flagged)",
                           "failed": "crashed / diverged / stopped early: no values"},
        "settings": {**{k: v for k, v in fid.items() if k != "sweeps"},
                     "solver": fidelity_solver(cfg, fidelity)},
        "solver_applications": sorted({r["solver"] for r in rows}),
        "mesh_cells": {r["case"]: r["cells"] for r in rows},
        "sweeps": fid.get("sweeps", {}),
        "config": cfg["_source"],
        "created_utc": _dt.datetime.now(_dt.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ"),
        "host": platform.node(), "openfoam": "v1912 (Debian package)",
        "vehicles": vehicles,
        "uncertainty": {"gci_record": shown_path(gci) if gci_record else None,
                        "gci_record_sha256": sha256_file(gci) if gci_record else None,
                        "level_gci": uncertainty.level_summary(gci_record, str(fid.get("mesh", ""))),
                        "definition": "u_F_rel: root-sum-square of the level's GCI of |F| at the nearest anchor, "
                                      "the change of |F| there to the level's banded level (the section-mesh part, "
                                      "where measured), the periodicity drift and the window's batch-means "
                                      "half-width; a fraction of |F|, 95 %; NaN (unknown) without a GCI for the "
                                      "level (docs/cfd3d.md)"},
        "cases": prov_cases,
    }
    return write_table(rows, prov, table_path(out, fidelity))


def restore(cfg: dict, fidelity: str, records: Path, out: Path) -> tuple[list[Path], list[Path]]:
    """Put the committed result.json of each finished case (tables/cfd3d_runs/<level>/<case>.json)
    back as <out>/<case>/result.json, so that the workflow and `run` skip it on a new checkout.
    Only files named after a case of the fidelity are taken (the name is checked against the
    case list before it becomes a path); a result already there is kept.  Restore after the
    solver is built: the new file's time stamp is what tells Snakemake the case is done."""
    from ..atomic import write_text
    cases = expand_cases(cfg, fidelity)
    written, kept = [], []
    for f in sorted(Path(records).glob("*.json")):
        if f.stem not in cases:
            continue
        rec = json.loads(f.read_text())
        if rec.get("case") != f.stem or "status" not in rec or "force_w_N" not in rec:
            raise MonocopterError(f"{f}: not a result.json of case {f.stem} (its 'case', 'status', 'force_w_N')")
        target = Path(out) / f.stem / "result.json"
        if target.exists():
            kept.append(target)
            continue
        target.parent.mkdir(parents=True, exist_ok=True)
        write_text(target, f.read_text())
        written.append(target)
    return written, kept


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m monocopter.cfd3d.sweep3d", description=__doc__.split("\n")[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    for name in ("list", "case", "collect", "run", "restore", "record-steady"):
        p = sub.add_parser(name)
        p.add_argument("--config", default=None, help="sweep configuration (default config/cfd3d.yaml)")
        p.add_argument("--fidelity", default="quick", help="quick, default or paper")
        if name in ("case", "run"):
            p.add_argument("--out", default=None, help="results folder (default results/cfd3d/<fidelity>)")
            p.add_argument("--np", type=int, default=None, dest="nprocs", help="MPI processes (decomposePar + mpirun)")
            p.add_argument("--solver", default=None, choices=case3d.SOLVERS)
            p.add_argument("--timeout", type=float, default=None, help="[s] per OpenFOAM application")
            p.add_argument("--keep-fields", action="store_true")
            p.add_argument("--mesh", default=None, choices=tuple(case3d.mesh3d.LEVELS),
                           help="run on this mesh level instead of the fidelity's (the GCI's finer levels)")
        if name == "case":
            p.add_argument("--case", required=True)
        if name == "record-steady":     # a SIMPLE solve stopped by hand, recorded as it stands (no solver runs)
            p.add_argument("--case", required=True)
            p.add_argument("--out", default=None, help="results folder (default results/cfd3d/<fidelity>)")
            p.add_argument("--np", type=int, default=None, dest="nprocs", help="the processes it ran with")
            p.add_argument("--mesh", default=None, choices=tuple(case3d.mesh3d.LEVELS))
        if name == "restore":
            p.add_argument("--from", dest="records", required=True,
                           help="folder of committed results, e.g. tables/cfd3d_runs/default")
            p.add_argument("--out", default=None, help="results folder (default results/cfd3d/<fidelity>)")
        if name == "collect":
            p.add_argument("--results", default=None, help="default results/cfd3d/<fidelity>")
            p.add_argument("--out", default="tables/cfd3d")
            p.add_argument("--allow-missing", action="store_true", help="record cases without a result as failed")
            p.add_argument("--gci", default=None, help="mesh-family GCI record (default tables/cfd3d/gci_family.json)")
    a = ap.parse_args(argv)
    try:
        cfg = load_config(a.config)
        default_out = Path("results") / "cfd3d" / a.fidelity
        if a.cmd == "list":
            print("\n".join(expand_cases(cfg, a.fidelity)))
        elif a.cmd == "case":
            r = run_one(cfg, a.fidelity, a.case, Path(a.out or default_out), a.nprocs, a.solver, a.timeout, a.keep_fields,
                        a.mesh)
            print(f"{a.case}: {r['status']} ({r['reason']}) F_w={np.round(r['force_w_N'], 5).tolist()} N")
        elif a.cmd == "run":
            cases = expand_cases(cfg, a.fidelity)
            with Progress(len(cases), desc="3-D sweep", unit="case") as bar:
                for cid in cases:
                    r = run_one(cfg, a.fidelity, cid, Path(a.out or default_out), a.nprocs, a.solver, a.timeout,
                                a.keep_fields, a.mesh)
                    bar.say(f"{cid}: {r['status']} ({r['reason']}) F_w={np.round(r['force_w_N'], 5).tolist()} N")
                    bar.advance()
        elif a.cmd == "record-steady":
            r = record_steady(cfg, a.fidelity, a.case, Path(a.out or default_out), a.nprocs, a.mesh)
            print(f"{a.case}: {r['status']} ({r['reason']}) F_w={np.round(r['force_w_N'], 5).tolist()} N")
        elif a.cmd == "restore":
            if not Path(a.records).is_dir():
                raise InputError("--from", "records", a.records, "an existing folder of result.json copies")
            w, k = restore(cfg, a.fidelity, Path(a.records), Path(a.out or default_out))
            print(f"{len(w)} results restored, {len(k)} already there")
        elif a.cmd == "collect":
            c, j = collect(cfg, a.fidelity, Path(a.results or default_out), Path(a.out), a.allow_missing, a.gci)
            print(f"wrote {c} and {j}")
    except MonocopterError as exc:
        print(f"sweep3d {a.cmd}: error: {exc}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())

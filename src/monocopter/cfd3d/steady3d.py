"""A steady rotating-frame solve of a hover state: stock simpleFoam with MRF over every cell.

    python -m monocopter.cfd3d.steady3d --mesh tiny --rpm 600 --feather 0 --work DIR [--iterations N]

At constant RPM a hover state is steady in the frame turning with the vehicle, so
SIMPLE iterations on the rotating-frame equations for the absolute velocity
(the equations pimpleFoam-MRF steps in time) should reach the time average of the
transient case without resolving the start-up.  The case is case3d's (same mesh,
boundary conditions, MRF zone and forces), with the time-stepping dictionaries
replaced: steadyState, SIMPLEC, under-relaxed velocity.  Writes <work>/<id>/result.json
with the loads averaged over the last iterations and the CPU time.
"""
from __future__ import annotations

import argparse
import json
import math
import re
import resource
import shutil
import subprocess
import sys
import time
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from ..errors import InputError, MonocopterError
from . import case3d, forces3d

FV_SCHEMES = """FoamFile { version 2.0; format ascii; class dictionary; object fvSchemes; }
ddtSchemes      { default steadyState; }
gradSchemes     { default Gauss linear; grad(U) cellLimited Gauss linear 1; }
divSchemes
{
    default         none;
    div(phi,U)      bounded Gauss limitedLinearV 1;
    div((nuEff*dev2(T(grad(U))))) Gauss linear;
}
laplacianSchemes { default Gauss linear limited 0.5; }
interpolationSchemes { default linear; }
snGradSchemes   { default limited 0.5; }
"""

FV_SOLUTION = """FoamFile {{ version 2.0; format ascii; class dictionary; object fvSolution; }}
solvers
{{
    p {{ solver GAMG; tolerance 1e-7; relTol 0.05; smoother GaussSeidel; nCellsInCoarsestLevel 20; }}
    U {{ solver smoothSolver; smoother symGaussSeidel; nSweeps 2; tolerance 1e-8; relTol 0.1; }}
}}
SIMPLE
{{
    nNonOrthogonalCorrectors 1;
    consistent      yes;
    pRefPoint       ({pref});
    pRefValue       0;
}}
// SIMPLEC; the explicit Coriolis source of MRF wants a velocity relaxed below 1
relaxationFactors {{ equations {{ U 0.7; }} fields {{ p 1; }} }}
"""


def build_steady_case(spec: case3d.CaseSpec, case_dir: Path, iterations: int) -> dict:
    """case3d's MRF case with SIMPLE instead of PIMPLE; `iterations` SIMPLE iterations."""
    spec = replace(spec, solver="pimpleFoam-MRF")
    facts = case3d.build_case(spec, case_dir)
    cd = case_dir / "system" / "controlDict"
    text = cd.read_text()
    for key, val in (("application", "simpleFoam"), ("endTime", str(iterations)), ("deltaT", "1"),
                     ("writeInterval", str(iterations)), ("adjustTimeStep", "no")):
        lines = text.split("\n")
        # top-level entries only (the forces function object has its own writeInterval)
        lines = [f"{key:<16}{val};" if ln.split()[:1] == [key] and not ln[:1].isspace() else ln for ln in lines]
        text = "\n".join(lines)
    text = text.replace("writeControl    adjustableRunTime;", "writeControl    timeStep;")
    cd.write_text(text)
    # the transient case's pressure reference point (the closed container needs one)
    pref = re.search(r"pRefPoint\s+\(([^)]*)\)", (case_dir / "system" / "fvSolution").read_text()).group(1)
    (case_dir / "system" / "fvSchemes").write_text(FV_SCHEMES)
    (case_dir / "system" / "fvSolution").write_text(FV_SOLUTION.format(pref=pref))
    return facts


@dataclass(frozen=True)
class SteadySettings:
    """A fidelity level's `steady` block (config/cfd3d.yaml): SIMPLE iterations, and how the
    loads are judged settled: the mean over the last `average_windows` windows of `window`
    iterations against the windows before (drift), and the swing of |F| over them (range)."""
    iterations: int = 2000
    window: int = 100
    average_windows: int = 4
    drift_tol: float = 0.005
    range_tol: float = 0.02
    # 0: all iterations in one run.  N: SIMPLE is checked every N iterations and stops where
    # it has settled (settled_early), else it runs to `iterations`
    check_every: int = 0

    def check(self, source: str = "steady") -> None:
        if not 50 <= self.iterations <= 100000:
            raise InputError(source, "steady.iterations", f"value {self.iterations}", "50-100000")
        if not 1 <= self.window or 2 * self.window * self.average_windows > self.iterations:
            raise InputError(source, "steady.window", f"{self.window} x {self.average_windows} windows",
                             "at least 1, two averaging spans within the iterations")
        for key in ("drift_tol", "range_tol"):
            if not 0 < getattr(self, key) <= 0.5:
                raise InputError(source, f"steady.{key}", f"value {getattr(self, key)}", "0-0.5")
        if self.check_every and not self.window <= self.check_every <= self.iterations:
            raise InputError(source, "steady.check_every", f"value {self.check_every}",
                             f"0 (no early stop) or {self.window}-{self.iterations} (window to iterations)")


def _remaining_change(it: np.ndarray, F: np.ndarray, span: int) -> float:
    """|F|'s change still to come, relative, extrapolated geometrically from the means of the
    last three spans of `span` iterations: inf where a monotone change does not shrink (a
    creep); where the two changes have opposite signs the means wander about a level, by no
    more than the larger change (fam3 at 600 RPM, 5 deg: spans 0.32164, 0.32149, 0.32173 N
    after 2,750 iterations, which the geometric rule alone, with its ratio 1.6, called inf)."""
    mag = np.linalg.norm(F, axis=1)
    end = it[-1]
    m = [mag[(it > end - (k + 1) * span) & (it <= end - k * span)].mean() for k in (2, 1, 0)]
    d1, d2 = m[1] - m[0], m[2] - m[1]
    scale = max(abs(m[2]), 1e-30)
    if d1 * d2 < 0.0:
        return max(abs(d1), abs(d2)) / scale
    if d1 == 0.0:
        return 0.0 if d2 == 0.0 else math.inf
    rho = abs(d2 / d1)
    return math.inf if rho >= 1.0 else abs(d2) * rho / (1.0 - rho) / scale


def settled_early(it: np.ndarray, F: np.ndarray, M: np.ndarray, settings: SteadySettings, bound: float,
                  previous: np.ndarray | None) -> tuple[bool, np.ndarray | None]:
    """Whether SIMPLE may stop at its last iteration: assess() passes there, the extrapolated
    remaining change is below drift_tol, and the same held at the previous check with |F|
    within drift_tol / 2 of it.  Two checks in a row, because a SIMPLE solution can pause and
    then creep on (fam2 at 600 RPM, 5 deg: it would have passed one check at 1,500 iterations
    and moved 1.3 % by 2,500; docs/cfd3d.md).  Returns (stop, this check's F if it passed)."""
    span = settings.window * settings.average_windows
    if len(it) == 0 or it[-1] < 3 * span:
        return False, None
    a = assess(it, F, M, replace(settings, iterations=int(it[-1])), bound, None)
    if a.status != "ok" or not _remaining_change(it, F, span) < settings.drift_tol:
        return False, None
    same = previous is not None and abs(np.linalg.norm(a.force_w) / np.linalg.norm(previous) - 1.0) < settings.drift_tol / 2
    return same, a.force_w


# what a steady solve depends on (the transient's time-stepping fields do not enter it)
STEADY_KEYS = ("vehicle", "rpm", "coning_deg", "feather_deg", "pivot_r_m", "with_disc", "mesh", "nprocs")


def resume_iteration(spec: case3d.CaseSpec, case_dir: Path) -> int | None:
    """The last iteration an earlier SIMPLE solve of the same state, mesh and process count
    wrote whole in case_dir (with its mesh), or None: SIMPLE restarts exactly from it."""
    case_dir = Path(case_dir)
    try:
        old = json.loads((case_dir / case3d.CASE_FACTS).read_text())["spec"]
    except (OSError, ValueError, KeyError, TypeError):
        return None
    if not all(case3d._same(old.get(k), getattr(spec, k)) for k in STEADY_KEYS):
        return None
    top, par = case3d._restart_points(case_dir)
    times = par if spec.nprocs > 1 else top
    mesh = (case_dir / "processor0" if spec.nprocs > 1 else case_dir) / "constant" / "polyMesh" / "owner"
    if not times or not mesh.is_file():
        return None
    return int(round(times[-1]))


def solve(spec: case3d.CaseSpec, case_dir: Path, iterations: int, nice: int = 10,
          timeout: float | None = None, settings: SteadySettings | None = None) -> dict:
    """Build, mesh and run the steady case; run facts with CPU and wall times and `error`
    (a solver crash or timeout is returned, not raised, as case3d.run_case does).

    With settings.check_every SIMPLE runs in spans of that many
    iterations, each restarting from the last written one (exact for SIMPLE), and stops at the
    first check where settled_early says so; facts["iterations_run"] says where it ended.
    A folder holding an earlier solve of the same case (resume_iteration) goes on from its last
    written iteration instead of starting afresh (`resumed_from_iteration`)."""
    def cpu():
        r = resource.getrusage(resource.RUSAGE_CHILDREN)
        return r.ru_utime + r.ru_stime

    case_dir = Path(case_dir)
    t0, c0 = time.time(), cpu()
    start = resume_iteration(spec, case_dir)
    if start is None:
        if case_dir.exists():
            shutil.rmtree(case_dir)
        facts = build_steady_case(spec, case_dir, iterations)
        facts["cells"] = case3d.mesh_case(case_dir, timeout=timeout, nice=nice)
        case3d.write_initial_velocity(case_dir, spec.omega, "pimpleFoam-MRF")   # topoSet: the MRF zone
        (case_dir / case3d.CASE_FACTS).write_text(json.dumps(facts, indent=1))
        facts["resumed_from_iteration"] = None
    else:
        facts = json.loads((case_dir / case3d.CASE_FACTS).read_text())
        facts["cells"] = facts.get("cells") or case3d.n_cells(case_dir if spec.nprocs == 1 else case_dir / "processor0")
        facts["resumed_from_iteration"] = start
    mesh_cpu, mesh_wall = cpu() - c0, time.time() - t0
    t0, c0 = time.time(), cpu()
    facts["error"] = None
    every = settings.check_every if settings is not None else 0
    if every:
        from ..vehicle import load_vehicle
        bound = forces3d.force_bound_of(load_vehicle(spec.vehicle), spec, facts)
    ends = list(range(every, iterations, every)) + [iterations] if every else [iterations]
    ends = [e for e in ends if e > (start or 0)]
    facts["iterations_run"] = start or 0      # each span run moves it on
    ctl = case_dir / "system" / "controlDict"
    if every:
        case3d._set_entry(ctl, "writeInterval", str(every))   # each span ends written: the next starts there
    previous = None
    try:
        if spec.nprocs > 1 and start is None:
            case3d._run(["decomposePar", "-force"], case_dir, "decomposePar", nice=nice)
        for k, end in enumerate(ends):
            case3d._set_entry(ctl, "endTime", str(end))
            log = "solver" if k == 0 and start is None else f"solver-to-{end}"
            if spec.nprocs > 1:
                case3d._mpirun(["simpleFoam"], case_dir, log, spec.nprocs, nice=nice, timeout=timeout)
            else:
                case3d._run(["simpleFoam"], case_dir, log, nice=nice, timeout=timeout)
            facts["iterations_run"] = end
            if end < iterations:
                it, F, M = forces3d.read_history(case_dir, {})
                stop, previous = settled_early(it, F, M, settings, bound, previous)
                if stop:
                    break
    except (RuntimeError, subprocess.TimeoutExpired) as exc:
        facts["error"] = str(exc)
    facts["cpu_s"] = {"mesh": mesh_cpu, "solve": cpu() - c0}
    facts["wall_s"] = {"mesh": mesh_wall, "solve": time.time() - t0}
    facts["wall_time_s"] = mesh_wall + facts["wall_s"]["solve"]
    return facts


def assess(it: np.ndarray, F: np.ndarray, M: np.ndarray, settings: SteadySettings, bound: float,
           solver_error: str | None) -> forces3d.Assessment:
    """Judge a SIMPLE run with the transient's own rule (forces3d.assess), iterations standing
    for time and windows of iterations for revolutions; then require the swing of |F| over
    the averaging span to stay within range_tol (SIMPLE can cycle with steady window means)."""
    a = forces3d.assess(it, F, M, period=float(settings.window), end_time=float(settings.iterations),
                        average_revolutions=float(settings.average_windows), bound=bound,
                        drift_tol=settings.drift_tol, solver_error=solver_error)
    if a.status != "ok":
        return a
    span = it > it[-1] - settings.window * settings.average_windows
    mag = np.linalg.norm(F[span], axis=1)
    swing = float(np.ptp(mag) / max(np.linalg.norm(a.force_w), 1e-30))
    if swing > settings.range_tol:
        return replace(a, status="unconverged",
                       reason=f"|F| swings by {100 * swing:.1f} % over the averaging span (> {100 * settings.range_tol:.1f} %): not settled")
    return replace(a, reason=f"settled: window drift {100 * a.drift:.2f} %, swing {100 * swing:.2f} %")


def run_steady(spec: case3d.CaseSpec, work: Path, settings: SteadySettings, nice: int = 10) -> dict:
    """One steady state outside the sweeps (the CLI): <work>/<id>/result.json."""
    from ..atomic import write_text
    from ..vehicle import load_vehicle

    cid = f"{spec.vehicle}-{spec.mesh}-rpm{spec.rpm:g}-feather{spec.feather_deg:+g}-steady"
    root = Path(work) / cid
    case_dir = root / "case"
    facts = solve(spec, case_dir, settings.iterations, nice=nice)
    it, F, M = forces3d.read_history(case_dir, facts)
    a = assess(it, F, M, settings, forces3d.force_bound_of(load_vehicle(spec.vehicle), spec, facts), facts["error"])
    result = {**facts, "status": a.status, "reason": a.reason, "iterations": int(it[-1]) if len(it) else 0,
              "force_w_N": a.force_w.tolist(), "moment_w_Nm": a.moment_w.tolist(), "drift": a.drift,
              "Fz_history_N": F[:: max(1, len(F) // 200), 2].tolist()}
    write_text(root / "result.json", json.dumps(result, indent=1))
    return result


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m monocopter.cfd3d.steady3d", description=__doc__.split("\n\n")[0])
    ap.add_argument("--mesh", default="tiny")
    ap.add_argument("--rpm", type=float, default=600.0)
    ap.add_argument("--feather", type=float, default=5.0)
    ap.add_argument("--iterations", type=int, default=SteadySettings.iterations)
    ap.add_argument("--window", type=int, default=SteadySettings.window)
    ap.add_argument("--np", dest="nprocs", type=int, default=1)
    ap.add_argument("--work", type=Path, required=True)
    a = ap.parse_args(argv)
    try:
        spec = case3d.CaseSpec(mesh=a.mesh, rpm=a.rpm, feather_deg=a.feather, nprocs=a.nprocs)
        spec.check("steady3d")
        settings = SteadySettings(iterations=a.iterations, window=a.window)
        settings.check("steady3d")
        r = run_steady(spec, a.work, settings)
    except (MonocopterError, RuntimeError) as exc:
        print(f"steady3d: error: {exc}", file=sys.stderr)
        return 2
    F, M = r["force_w_N"], r["moment_w_Nm"]
    print(f"{a.mesh} {a.rpm:g} RPM feather {a.feather:g}: {r['status']} ({r['reason']}): F {F[0]:.5g} {F[1]:.5g} "
          f"{F[2]:.5g} N, Mz {M[2]:.5g} N m, {r['cells']} cells, CPU solve {r['cpu_s']['solve']:.0f} s")
    return 0 if r["status"] != "failed" else 1


if __name__ == "__main__":
    sys.exit(main())

"""Run one 2-D case: SIMPLE first, PIMPLE with time averaging when SIMPLE does not settle.

Decision (from the residual and force histories, no per-angle rules):
1. simpleFoam up to ``SolverSettings.simple_iterations`` (stopped after ``simple_first_chunk``
   if cl already swings by more than ``simple_give_up_ptp``).  The case is *converged* when the
   solver exits cleanly with finite forces and either its residualControl was
   met, or the final initial residual of p is below ``steady_residual`` and the
   coefficients over the last ``steady_tail`` fraction of the iterations vary
   by less than ``steady_force_tol`` (peak to peak).
2. Otherwise pimpleFoam, started from the SIMPLE field (or from the free stream
   if SIMPLE blew up), run in chunks of ``pimple_chunk`` convective times up
   to ``pimple_t_max``.  After each chunk the force history is analysed
   (analyse_unsteady): the start-up transient is dropped, the dominant
   frequency of cl is found by FFT, the averaging window is the largest whole
   number of periods at the end of the record, and the run stops once that
   window holds at least ``min_periods`` periods and its two halves have the
   same mean (stationary), and the 95 % half-widths of the means (batch means,
   cfd2d/uncertainty.py) are within the RunControl tolerances; a run that reaches
   pimple_t_max first is kept with within_tolerance false.  A PIMPLE run whose coefficients stop moving is
   *converged*; one that keeps oscillating is *unsteady* (mean, RMS of the
   fluctuation, window, shedding frequency recorded).
3. *failed*: checkMesh errors, a solver crash (floating-point exception,
   non-zero exit), non-finite or absurd coefficients (|c| > ``max_abs_coeff``),
   a time-step collapse, or the wall-clock limit.  Failed cases keep NaN
   coefficients and a reason; they never enter an average.

Times are in convective units (c = 1 m, U = 1 m/s, so 1 s = c / U and
frequencies in Hz are reduced frequencies f c / U).
"""
from __future__ import annotations

import json
import math
import re
import shutil
import subprocess
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

from ..foam import env as foamenv
from ..foam.forces import ForceFileError, ForceHistory, read_coefficient_history
from ..foam.times import latest_time_dir, time_dirs
from .case2d import CaseSpec, SolverSettings, check_mesh, write_case
from .uncertainty import batch_means


@dataclass(frozen=True)
class RunControl:
    """When to stop, switch and give up (times in c / U, wall times in s)."""

    steady_residual: float = 1e-3
    steady_tail: float = 0.25
    steady_force_tol: float = 2e-3
    pimple_t_min: float = 12.0
    pimple_chunk: float = 6.0
    pimple_t_max: float = 30.0
    transient_min: float = 5.0      # always dropped from the start of the PIMPLE record
    transient_fraction: float = 0.25  # ... and at least this fraction of it
    min_periods: int = 3
    steady_rms_tol: float = 1e-3    # cl RMS below this in PIMPLE: the flow became steady
    max_abs_coeff: float = 20.0
    min_delta_t: float = 1e-7
    wall_limit_s: float = 1800.0
    force_pimple: bool = False      # skip the SIMPLE decision (tests, deliberate runs)
    simple_first_chunk: int = 500
    simple_give_up_ptp: float = 0.05  # cl peak-to-peak after the first chunk that means "unsteady"
    verify_steady_t: float = 0.0    # > 0: run PIMPLE this long from a converged SIMPLE state to check it is stable
    verify_tol_cl: float = 0.02     # ... and accept it if cl stays within this (cd within a quarter of it)
    # 95 % half-widths (batch means) a time mean must reach before the run stops; a run that
    # reaches pimple_t_max first is kept and flagged (within_tolerance false)
    u95_tol_cl: float = 0.01
    u95_tol_cd_rel: float = 0.02    # relative to |cd|
    u95_tol_cm: float = 0.005


@dataclass
class CaseResult:
    """Outcome of one case (one row of the polar table plus provenance)."""

    section: str
    re: float
    flap_deg: float
    alpha_deg: float
    mesh_level: int
    status: str = "failed"
    cl: float = math.nan
    cd: float = math.nan
    cm: float = math.nan
    cl_rms: float = math.nan
    cd_rms: float = math.nan
    cm_rms: float = math.nan
    cl_u95: float = math.nan        # 95 % half-width of the mean (batch means; docs/cfd2d.md)
    cd_u95: float = math.nan
    cm_u95: float = math.nan
    avg_window_s: float = math.nan
    shedding_hz: float = math.nan
    solver: str = ""
    iterations: int = 0
    case: str = ""
    reason: str = ""
    notes: list = field(default_factory=list)
    wall_s: dict = field(default_factory=dict)
    cpu_s: dict = field(default_factory=dict)
    window: list = field(default_factory=list)
    n_periods: float = math.nan
    stationary: bool | None = None
    n_batches: int | None = None
    within_tolerance: bool | None = None
    final_residuals: dict = field(default_factory=dict)
    mesh: dict = field(default_factory=dict)

    def to_json(self) -> dict:
        d = asdict(self)
        return {k: (None if isinstance(v, float) and not math.isfinite(v) else v) for k, v in d.items()}


# ---------------------------------------------------------------- logs

_RES = re.compile(r"Solving for (\w+), Initial residual = ([^,]+), Final residual = ([^,]+), No Iterations (\d+)")
_TIME = re.compile(r"^Time = (\S+)", re.M)
_DT = re.compile(r"^deltaT = (\S+)", re.M)


def log_summary(text: str) -> dict:
    """Iterations/steps, last initial residual per field, smallest deltaT, crash markers."""
    times = _TIME.findall(text)
    last = {}
    for m in _RES.finditer(text):
        last[m.group(1)] = float(m.group(2))
    dts = [float(x) for x in _DT.findall(text)]
    return {
        "steps": len(times),
        "last_time": float(times[-1]) if times else 0.0,
        "residuals": last,
        "min_delta_t": min(dts) if dts else math.nan,
        "residual_converged": "solution converged in" in text,
        "fpe": ("sigFpe::sigHandler" in text) or ("Floating point exception (core dumped)" in text),
        "fatal": "FOAM FATAL" in text,
        "ended": bool(re.search(r"^End\s*$", text, re.M)),
    }


def cpu_seconds(text: str) -> float:
    """CPU time of all runs in an (appended) solver log: the last ExecutionTime of each run, summed."""
    total = 0.0
    for run in re.split(r"^Exec\s+:", text, flags=re.M)[1:]:
        t = re.findall(r"^ExecutionTime = (\S+) s", run, re.M)
        if t:
            total += float(t[-1])
    return total


def _run_solver(case_dir: Path, app: str, log_name: str, wall_left: float) -> tuple[int, str, float]:
    """Run an OpenFOAM application in the case, appending to log_name; (exit code, log, wall s)."""
    env = foamenv.foam_env()
    t0 = time.monotonic()
    log_path = case_dir / log_name
    with open(log_path, "a") as log:
        try:
            proc = subprocess.run([app, "-case", str(case_dir)], env=env, stdout=log,
                                  stderr=subprocess.STDOUT, timeout=max(wall_left, 1.0))
            rc = proc.returncode
        except subprocess.TimeoutExpired:
            rc = -999
    return rc, log_path.read_text(errors="replace"), time.monotonic() - t0


# ---------------------------------------------------------------- analysis

def _finite_and_sane(h: ForceHistory, limit: float, skip: float = 0.0) -> bool:
    """All coefficients finite, and below `limit` once `skip` time units have passed.

    The first steps after a restart from a SIMPLE field carry a pressure
    impulse (huge but harmless coefficients), hence `skip`.
    """
    arr = np.concatenate([h.cl, h.cd, h.cm])
    if len(h) == 0 or not np.all(np.isfinite(arr)):
        return False
    late = h.time >= h.time[0] + skip
    if not np.any(late):
        return True
    arr = np.concatenate([h.cl[late], h.cd[late], h.cm[late]])
    return bool(np.max(np.abs(arr)) < limit)


def steady_verdict(h: ForceHistory, summary: dict, ctl: RunControl) -> tuple[bool, dict]:
    """Whether a SIMPLE history is converged, and the tail statistics used to judge it."""
    n = len(h)
    if n < 10:
        return False, {}
    k = max(5, int(ctl.steady_tail * n))
    tail = ForceHistory(h.time[-k:], h.cl[-k:], h.cd[-k:], h.cm[-k:])
    ptp = {c: float(np.ptp(getattr(tail, c))) for c in ("cl", "cd", "cm")}
    res_p = summary["residuals"].get("p", 1.0)
    ok_forces = max(ptp.values()) < ctl.steady_force_tol
    converged = summary["residual_converged"] or (res_p < ctl.steady_residual and ok_forces)
    return bool(converged and ok_forces), {"tail_ptp": ptp, "res_p": res_p}


def _uniform(h: ForceHistory, t0: float, t1: float):
    t = h.time
    dt = float(np.median(np.diff(t))) if len(t) > 2 else 1.0
    n = int(min(max((t1 - t0) / dt, 8), 20000))
    tu = np.linspace(t0, t1, n)
    return tu, {c: np.interp(tu, t, getattr(h, c)) for c in ("cl", "cd", "cm")}


def dominant_frequency(t: np.ndarray, y: np.ndarray, f_min: float = 0.0) -> tuple[float, float]:
    """Dominant frequency [1/time unit] above f_min of a uniformly sampled signal, and its power share.

    The signal is linearly detrended first; the share is the peak's power (5 bins)
    over the power of all non-zero frequencies, so a record dominated by drift
    or broadband noise has a small share.
    """
    if len(y) < 16:
        return math.nan, 0.0
    y = y - np.polyval(np.polyfit(t - t[0], y, 1), t - t[0])
    if np.allclose(y, 0.0):
        return math.nan, 0.0
    w = np.hanning(len(y))
    spec = np.abs(np.fft.rfft(y * w)) ** 2
    freq = np.fft.rfftfreq(len(y), t[1] - t[0])
    spec[0] = 0.0
    total = spec.sum()
    search = spec.copy()
    search[freq < f_min] = 0.0
    k = int(np.argmax(search))
    if k < 1 or search[k] == 0.0:
        return math.nan, 0.0
    if 1 <= k < len(spec) - 1:              # parabolic refinement of the peak
        a, b, c = np.log(spec[k - 1] + 1e-300), np.log(spec[k] + 1e-300), np.log(spec[k + 1] + 1e-300)
        den = a - 2 * b + c
        shift = 0.5 * (a - c) / den if den != 0 else 0.0
        f = freq[k] + shift * (freq[1] - freq[0])
    else:
        f = freq[k]
    share = float(spec[max(k - 2, 0):k + 3].sum() / total)
    return float(f), share


def analyse_unsteady(h: ForceHistory, ctl: RunControl) -> dict:
    """Averaging window, mean, RMS and shedding frequency of a PIMPLE force history.

    Returns a dict with keys: kind ('steady' | 'periodic' | 'irregular' | 'aperiodic';
    irregular = a dominant oscillation with fewer than min_periods periods in the record),
    done (enough stationary record), window (t0, t1), mean/rms per coefficient,
    frequency, n_periods, stationary.
    """
    t_start, t_end = float(h.time[0]), float(h.time[-1])
    span = t_end - t_start
    # drop the start-up: at least transient_min, at least transient_fraction of the record
    t_cut = t_start + max(ctl.transient_min, ctl.transient_fraction * span)
    if t_end - t_cut < 1.0:
        return {"kind": "short", "done": False}
    tu, sig = _uniform(h, t_cut, t_end)
    rms_cl = float(np.std(sig["cl"]))
    rms_cd = float(np.std(sig["cd"]))
    out = {"window": [t_cut, t_end]}
    if rms_cl < ctl.steady_rms_tol and rms_cd < 0.5 * ctl.steady_rms_tol:
        drift = abs(float(sig["cl"][-1] - sig["cl"][0]))
        out.update(kind="steady", done=drift < 2 * ctl.steady_rms_tol, frequency=math.nan, n_periods=math.nan,
                   stationary=True)
    else:
        # only frequencies with at least 1.5 periods in the record: lower "peaks" are drift
        f, share = dominant_frequency(tu, sig["cl"], f_min=1.5 / (t_end - t_cut))
        periodic = math.isfinite(f) and f > 0 and share > 0.3
        n_per = math.floor((t_end - t_cut) * f) if periodic else 0
        if periodic and n_per >= ctl.min_periods:
            t0 = t_end - n_per / f           # whole periods ending at the end of the record
            tu, sig = _uniform(h, t0, t_end)
            out["window"] = [t0, t_end]
            out.update(kind="periodic", frequency=f, n_periods=float(n_per))
        elif periodic:
            # the dominant (lowest) oscillation is not resolved by the record: average all
            # of the post-transient record and do not report a shedding frequency
            out.update(kind="irregular", frequency=math.nan, n_periods=float(n_per), peak=[f, share])
        else:
            out.update(kind="aperiodic", frequency=math.nan, n_periods=math.nan, peak=[f, share])
        half = len(tu) // 2
        m1, m2 = np.mean(sig["cl"][:half]), np.mean(sig["cl"][half:])
        stationary = bool(abs(m1 - m2) < 0.25 * np.std(sig["cl"]) + 0.01)
        enough = (out["kind"] == "periodic") or (out["window"][1] - out["window"][0] >= 2.0 * ctl.pimple_chunk - 1e-9)
        out.update(stationary=stationary, done=bool(stationary and enough))
    periods = int(out["n_periods"]) if out["kind"] == "periodic" else None
    for c in ("cl", "cd", "cm"):
        out[c] = float(np.mean(sig[c]))
        out[c + "_rms"] = float(np.std(sig[c]))
        if out["kind"] == "steady":
            out[c + "_u95"] = 0.5 * float(np.ptp(sig[c]))   # settled: the residual drift bounds it
        else:
            u = batch_means(sig[c], n_periods=periods)
            out[c + "_u95"] = u.u95
            out["n_batches"] = u.n_batches
    out["within_tolerance"] = within_tolerance(out, ctl)
    out["done"] = bool(out["done"] and out["within_tolerance"])
    return out


def within_tolerance(stats: dict, ctl: RunControl) -> bool:
    """Whether the 95 % half-widths of the means are inside the run control's tolerances."""
    tol = {"cl": ctl.u95_tol_cl, "cd": ctl.u95_tol_cd_rel * abs(stats["cd"]), "cm": ctl.u95_tol_cm}
    return all(math.isfinite(stats[c + "_u95"]) and stats[c + "_u95"] <= tol[c] for c in tol)


# ---------------------------------------------------------------- stages

def _switch_to_pimple(case_dir: Path, from_simple: bool) -> None:
    """Same steps as './Allrun pimple': keep the SIMPLE record, start PIMPLE from its field."""
    stages = case_dir / "stages" / "simple"
    stages.mkdir(parents=True, exist_ok=True)
    for name in ("postProcessing", "log.simpleFoam"):
        if (case_dir / name).exists():
            shutil.move(str(case_dir / name), str(stages / name))
    latest = latest_time_dir(case_dir)
    if from_simple and latest is not None and latest.name != "0":
        shutil.copytree(latest, stages / latest.name)
        shutil.rmtree(case_dir / "0")
        latest.rename(case_dir / "0")
        shutil.rmtree(case_dir / "0" / "uniform", ignore_errors=True)
    else:                                   # SIMPLE blew up: start from the free stream
        shutil.rmtree(case_dir / "0", ignore_errors=True)
        shutil.copytree(case_dir / "0.orig", case_dir / "0")
    # earlier SIMPLE writes (chunk ends) would otherwise be PIMPLE's "latestTime"
    for _, p in time_dirs(case_dir):
        if p.name != "0":
            shutil.rmtree(p)
    sysd = case_dir / "system"
    for name in ("controlDict", "fvSchemes", "fvSolution"):
        if not (sysd / f"{name}.simple").exists():
            shutil.copy(sysd / name, sysd / f"{name}.simple")
        shutil.copy(sysd / f"{name}.pimple", sysd / name)


def _set_end_time(case_dir: Path, start: float, end: float) -> None:
    """Run the next chunk to `end`; the write interval (counted from the chunk's start) = chunk length."""
    from PyFoam.RunDictionary.ParsedParameterFile import ParsedParameterFile
    f = ParsedParameterFile(str(case_dir / "system" / "controlDict"))
    f["endTime"] = round(end, 6)
    f["writeInterval"] = round(end - start, 6)
    f.writeFile()


def _set_simple_end(case_dir: Path, end: int) -> None:
    from PyFoam.RunDictionary.ParsedParameterFile import ParsedParameterFile
    f = ParsedParameterFile(str(case_dir / "system" / "controlDict"))
    f["endTime"] = int(end)
    f["writeInterval"] = int(end)
    f.writeFile()


def _fill(res: CaseResult, stats: dict) -> None:
    for c in ("cl", "cd", "cm", "cl_rms", "cd_rms", "cm_rms", "cl_u95", "cd_u95", "cm_u95"):
        setattr(res, c, float(stats[c]))


def run_case(case_dir: Path, spec: CaseSpec, settings: SolverSettings, ctl: RunControl,
             mesh_cache: Path) -> CaseResult:
    """Write, mesh-check and run one case; never raises for solver trouble (status 'failed')."""
    res = CaseResult(spec.section, spec.re, spec.flap_deg, spec.alpha_deg, spec.mesh_level, case=spec.name)
    t_case = time.monotonic()
    try:
        desc = write_case(case_dir, spec, settings, mesh_cache)
        res.mesh = {k: desc["mesh"][k] for k in ("cells", "first_cell_height_c", "farfield_radius_c",
                                                 "n_around", "n_radial")}
        ok, log = check_mesh(case_dir)
        if not ok:
            res.reason = "checkMesh reported mesh errors"
            return res
        shutil.rmtree(case_dir / "0", ignore_errors=True)
        shutil.copytree(case_dir / "0.orig", case_dir / "0")
        _run(case_dir, res, settings, ctl, t_case)
    except (OSError, subprocess.SubprocessError, ForceFileError, ValueError) as exc:
        res.status = "failed"
        res.reason = f"{type(exc).__name__}: {exc}"
    finally:
        res.wall_s["total"] = round(time.monotonic() - t_case, 2)
        for app, logs in (("simpleFoam", ["log.simpleFoam", "stages/simple/log.simpleFoam"]),
                          ("pimpleFoam", ["log.pimpleFoam"])):
            for name in logs:
                if (case_dir / name).exists():
                    res.cpu_s[app] = round(cpu_seconds((case_dir / name).read_text(errors="replace")), 2)
        res.cpu_s["total"] = round(sum(res.cpu_s.values()), 2)
        if res.status == "failed":
            for c in ("cl", "cd", "cm", "cl_rms", "cd_rms", "cm_rms", "cl_u95", "cd_u95", "cm_u95",
                      "avg_window_s", "shedding_hz"):
                setattr(res, c, math.nan)
    return res


def _run(case_dir: Path, res: CaseResult, settings: SolverSettings, ctl: RunControl, t_case: float) -> None:
    wall_left = lambda: ctl.wall_limit_s - (time.monotonic() - t_case)  # noqa: E731
    simple_ok = False
    if not ctl.force_pimple:
        # SIMPLE in two chunks: a clearly oscillating history after the first stops it early
        first = min(ctl.simple_first_chunk, settings.simple_iterations)
        res.wall_s["simpleFoam"] = 0.0
        for end in (first, settings.simple_iterations):
            _set_simple_end(case_dir, end)
            rc, log, wall = _run_solver(case_dir, "simpleFoam", "log.simpleFoam", wall_left())
            res.wall_s["simpleFoam"] = round(res.wall_s["simpleFoam"] + wall, 2)
            summ = log_summary(log)
            try:
                hist = read_coefficient_history(case_dir / "postProcessing" / "forceCoeffs")
            except ForceFileError:
                hist = None
            if rc != 0 or summ["residual_converged"] or hist is None or end >= settings.simple_iterations:
                break
            k = max(5, int(ctl.steady_tail * len(hist)))
            if np.ptp(hist.cl[-k:]) > ctl.simple_give_up_ptp or not np.all(np.isfinite(hist.cl)):
                break
        res.iterations = summ["steps"]
        res.final_residuals = summ["residuals"]
        if rc == -999:
            res.reason = "wall-clock limit in simpleFoam"
            return
        sane = hist is not None and _finite_and_sane(hist, ctl.max_abs_coeff)
        simple_ok = rc == 0 and sane and not summ["fpe"]
        if simple_ok:
            conv, info = steady_verdict(hist, summ, ctl)
            if conv:
                k = max(5, int(ctl.steady_tail * len(hist)))
                steady = {c: float(np.mean(getattr(hist, c)[-k:])) for c in ("cl", "cd", "cm")}
                steady.update({c + "_rms": float(np.std(getattr(hist, c)[-k:])) for c in ("cl", "cd", "cm")})
                # a converged state has no sampling error: half the tail's peak-to-peak bounds the iteration error
                steady.update({c + "_u95": 0.5 * info["tail_ptp"][c] for c in ("cl", "cd", "cm")})
                note = (f"SIMPLE converged in {summ['steps']} iterations: residual control "
                        f"{summ['residual_converged']}, tail peak-to-peak {info['tail_ptp']}")
                if ctl.verify_steady_t <= 0:
                    _accept_steady(res, steady, hist, k, note)
                    return
                verdict = _verify_steady(case_dir, res, steady, ctl, wall_left)
                if verdict == "steady":
                    _accept_steady(res, steady, hist, k, note + f"; stays steady over {ctl.verify_steady_t:g} c/U "
                                   "of PIMPLE started from it")
                    return
                if verdict == "failed":
                    return
                res.notes.append(note + f"; but PIMPLE started from it departs within {ctl.verify_steady_t:g} c/U "
                                 "(an unstable steady state): continue PIMPLE")
                _pimple_loop(case_dir, res, ctl, wall_left, t_start=ctl.verify_steady_t,
                             t_end=max(ctl.pimple_t_min, ctl.verify_steady_t + ctl.pimple_chunk))
                return
            res.notes.append(f"SIMPLE not converged after {summ['steps']} iterations "
                             f"(p residual {info.get('res_p')}, tail peak-to-peak {info.get('tail_ptp')}): PIMPLE")
        else:
            res.notes.append(f"SIMPLE diverged or crashed (exit {rc}): PIMPLE from the free stream")
    _switch_to_pimple(case_dir, from_simple=simple_ok)
    res.wall_s["pimpleFoam"] = 0.0
    _pimple_loop(case_dir, res, ctl, wall_left, t_start=0.0, t_end=ctl.pimple_t_min)


def _accept_steady(res: CaseResult, steady: dict, hist: ForceHistory, k: int, note: str) -> None:
    res.status, res.solver = "converged", "simpleFoam"
    _fill(res, steady)
    res.within_tolerance = True
    res.avg_window_s = 0.0
    res.window = [float(hist.time[-k]), float(hist.time[-1])]
    res.notes.append(note)


def _verify_steady(case_dir: Path, res: CaseResult, steady: dict, ctl: RunControl, wall_left) -> str:
    """Run PIMPLE from a converged SIMPLE field: 'steady' if the coefficients stay put, else 'unsteady'/'failed'."""
    _switch_to_pimple(case_dir, from_simple=True)
    res.wall_s["pimpleFoam"] = 0.0
    _set_end_time(case_dir, 0.0, ctl.verify_steady_t)
    rc, log, wall = _run_solver(case_dir, "pimpleFoam", "log.pimpleFoam", wall_left())
    res.wall_s["pimpleFoam"] = round(wall, 2)
    summ = log_summary(log)
    if rc != 0 or summ["fpe"] or summ["fatal"]:
        res.reason = f"pimpleFoam crashed while checking the SIMPLE state (exit {rc})"
        return "failed"
    hist = read_coefficient_history(case_dir / "postProcessing" / "forceCoeffs").tail(1.0)
    if len(hist) == 0 or not _finite_and_sane(hist, ctl.max_abs_coeff):
        res.reason = "non-finite or absurd force coefficients while checking the SIMPLE state"
        return "failed"
    dev_cl = float(np.max(np.abs(hist.cl - steady["cl"])))
    dev_cd = float(np.max(np.abs(hist.cd - steady["cd"])))
    res.notes.append(f"steady check: max |cl - cl_SIMPLE| = {dev_cl:.4f}, max |cd - cd_SIMPLE| = {dev_cd:.5f} "
                     f"over {ctl.verify_steady_t:g} c/U")
    return "steady" if (dev_cl < ctl.verify_tol_cl and dev_cd < 0.25 * ctl.verify_tol_cl) else "unsteady"


def _pimple_loop(case_dir: Path, res: CaseResult, ctl: RunControl, wall_left, t_start: float, t_end: float) -> None:
    res.solver = "pimpleFoam"
    res.wall_s.setdefault("pimpleFoam", 0.0)
    while True:
        _set_end_time(case_dir, t_start, t_end)
        rc, log, wall = _run_solver(case_dir, "pimpleFoam", "log.pimpleFoam", wall_left())
        res.wall_s["pimpleFoam"] = round(res.wall_s["pimpleFoam"] + wall, 2)
        summ = log_summary(log)
        steps = summ["steps"]
        res.iterations = steps
        res.final_residuals = summ["residuals"]
        if rc == -999:
            res.reason = "wall-clock limit in pimpleFoam"
            return
        if rc != 0 or summ["fpe"] or summ["fatal"]:
            res.reason = f"pimpleFoam crashed (exit {rc}{', floating-point exception' if summ['fpe'] else ''})"
            return
        if summ["min_delta_t"] < ctl.min_delta_t:
            res.reason = f"time step collapsed to {summ['min_delta_t']:.3g}"
            return
        hist = read_coefficient_history(case_dir / "postProcessing" / "forceCoeffs")
        if not _finite_and_sane(hist, ctl.max_abs_coeff, skip=1.0):
            res.reason = "non-finite or absurd force coefficients (diverged)"
            return
        stats = analyse_unsteady(hist, ctl)
        if stats.get("done") or t_end >= ctl.pimple_t_max - 1e-9:
            break
        t_start, t_end = t_end, min(t_end + ctl.pimple_chunk, ctl.pimple_t_max)
    if stats.get("kind") == "short":
        res.reason = "PIMPLE record too short to average"
        return
    apply_unsteady_stats(res, stats)


def apply_unsteady_stats(res, stats: dict) -> None:
    """Put analyse_unsteady's numbers into a CaseResult (or a result dict)."""
    get = (lambda k: res[k]) if isinstance(res, dict) else (lambda k: getattr(res, k))  # noqa: E731
    put = res.__setitem__ if isinstance(res, dict) else (lambda k, v: setattr(res, k, v))
    for c in ("cl", "cd", "cm", "cl_rms", "cd_rms", "cm_rms", "cl_u95", "cd_u95", "cm_u95"):
        v = float(stats[c])
        put(c, None if isinstance(res, dict) and not math.isfinite(v) else v)
    put("n_batches", stats.get("n_batches"))
    put("within_tolerance", bool(stats.get("within_tolerance")))
    window = [float(x) for x in stats["window"]]
    put("window", window)
    put("avg_window_s", window[1] - window[0])
    put("stationary", stats.get("stationary"))
    n = stats.get("n_periods", math.nan)
    put("n_periods", None if n is None or (isinstance(n, float) and math.isnan(n)) else n)
    if stats["kind"] == "steady":
        put("status", "converged")
        put("shedding_hz", None if isinstance(res, dict) else math.nan)
        get("notes").append("PIMPLE settled to a steady state")
    else:
        put("status", "unsteady")
        f = float(stats.get("frequency", math.nan))
        put("shedding_hz", (None if math.isnan(f) else f) if isinstance(res, dict) else f)
        extra = f", dominant oscillation {stats['peak'][0]:.3g} Hz not resolved by the record" \
            if stats["kind"] == "irregular" else ""
        get("notes").append(f"PIMPLE {stats['kind']}: {stats.get('n_periods')} periods in the window "
                            f"[{window[0]:.2f}, {window[1]:.2f}], stationary {stats.get('stationary')}, "
                            f"enough record {stats.get('done')}{extra}; 95 % half-widths cl {stats['cl_u95']:.4g} "
                            f"cd {stats['cd_u95']:.4g} cm {stats['cm_u95']:.4g} ({stats.get('n_batches')} batches), "
                            f"within tolerance {stats.get('within_tolerance')}")


def _simple_history(case_dir: Path) -> ForceHistory:
    for d in (case_dir / "stages" / "simple" / "postProcessing", case_dir / "postProcessing"):
        if (d / "forceCoeffs").is_dir():
            return read_coefficient_history(d / "forceCoeffs")
    raise ForceFileError(f"{case_dir}: no SIMPLE force history")


def reanalyse_result(result: dict, case_dir: Path, ctl: RunControl) -> dict:
    """Recompute the averages of a PIMPLE case from its stored force history (no solver run);
    a converged SIMPLE case gets the half-widths of its settled tail."""
    if result.get("status") == "failed":
        return result
    if result.get("solver") == "simpleFoam":
        hist = _simple_history(case_dir)
        k = max(5, int(ctl.steady_tail * len(hist)))
        for c in ("cl", "cd", "cm"):
            result[c + "_u95"] = 0.5 * float(np.ptp(getattr(hist, c)[-k:]))
        result["within_tolerance"] = True
        return result
    if result.get("solver") != "pimpleFoam":
        return result
    hist = read_coefficient_history(case_dir / "postProcessing" / "forceCoeffs")
    stats = analyse_unsteady(hist, ctl)
    if stats.get("kind") == "short":
        return result
    # the new analysis replaces the record's last one, so reanalysing twice leaves the notes as once
    notes = result["notes"]
    last = max((i for i, n in enumerate(notes) if _is_analysis_note(n)), default=None)
    apply_unsteady_stats(result, stats)
    if last is not None:
        notes[last] = notes.pop()
    note = "averages recomputed from the stored force history (sweep2d reanalyse)"
    if note not in notes:
        notes.append(note)
    return result


def _is_analysis_note(note: str) -> bool:
    """A note written by apply_unsteady_stats."""
    return note == "PIMPLE settled to a steady state" or (note.startswith("PIMPLE ") and " periods in the window " in note)


def extend_case(result: dict, case_dir: Path, ctl: RunControl) -> dict:
    """Continue the PIMPLE run of an unsteady case whose means are over tolerance, chunk by chunk
    from its last written time, until they are within it or the record reaches pimple_t_max."""
    if result.get("status") != "unsteady" or result.get("within_tolerance") is not False:
        return result
    hist = read_coefficient_history(case_dir / "postProcessing" / "forceCoeffs")
    t_last = float(hist.time[-1])
    if t_last >= ctl.pimple_t_max - 1e-9:
        return result
    names = {f.name for f in CaseResult.__dataclass_fields__.values()}
    res = CaseResult(**{k: (math.nan if v is None and isinstance(getattr(CaseResult, k, None), float) else v)
                        for k, v in result.items() if k in names})
    res.wall_s, res.cpu_s = dict(res.wall_s), dict(res.cpu_s)
    t0 = time.monotonic()
    wall_left = lambda: ctl.wall_limit_s - (time.monotonic() - t0)  # noqa: E731
    res.notes = list(res.notes) + [f"over the averaging tolerance at t = {t_last:g} c/U: PIMPLE continued "
                                   f"(sweep2d extend) up to {ctl.pimple_t_max:g} c/U"]
    _pimple_loop(case_dir, res, ctl, wall_left, t_start=t_last, t_end=min(t_last + ctl.pimple_chunk, ctl.pimple_t_max))
    if res.reason:
        res.status = "failed"
        for c in ("cl", "cd", "cm", "cl_rms", "cd_rms", "cm_rms", "cl_u95", "cd_u95", "cm_u95",
                  "avg_window_s", "shedding_hz"):
            setattr(res, c, math.nan)
    res.wall_s["total"] = round(res.wall_s.get("total", 0.0) + time.monotonic() - t0, 2)
    log = case_dir / "log.pimpleFoam"
    if log.exists():
        res.cpu_s["pimpleFoam"] = round(cpu_seconds(log.read_text(errors="replace")), 2)
        res.cpu_s["total"] = round(sum(v for k, v in res.cpu_s.items() if k != "total"), 2)
    return res.to_json()


def write_result(res: CaseResult, path: Path) -> None:
    write_result_dict(res.to_json(), path)


def write_result_dict(result: dict, path: Path) -> None:
    from ..atomic import write_text
    write_text(path, json.dumps(result, indent=1))


RESULT_STATUSES = ("converged", "unsteady", "failed")


def read_cached_result(path: Path, name: str) -> dict | None:
    """A stored case result, or None if it cannot be trusted (missing, truncated, not this
    case, a status or coefficient of the wrong kind): the caller reruns the case."""
    try:
        r = json.loads(Path(path).read_text())
    except (OSError, ValueError):
        return None
    return checked_result(r, name)


def checked_result(r, name: str) -> dict | None:
    """r if it is a usable result of case NAME (read_cached_result's rules), else None."""
    if not isinstance(r, dict) or r.get("case") != name or r.get("status") not in RESULT_STATUSES:
        return None
    for k in ("cl", "cd", "cm"):
        v = r.get(k)
        if not (v is None or (isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v))):
            return None
        if r["status"] != "failed" and v is None:
            return None
    if not isinstance(r.get("solver"), str) or not isinstance(r.get("wall_s"), dict):
        return None
    return r

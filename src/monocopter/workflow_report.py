"""The workflow's closing report: does it hover, is it stable, how good is the model, then the details.

    python -m monocopter.workflow_report --out results/report_quick.md --fidelity quick \
        --vehicle config/vehicles/samarai.yaml --hover results/hover/quick/stability.json \
        --polar P.csv ... --table T.json ... --validation V.json ... --flight DIR ... \
        --benchmarks results/benchmarks/quick --trim-band results/hover/quick/trim_band.json \
        --ensemble results/flights/quick/gust --calibration results/tables/quick/calibration/samarai.json

writes the Markdown (figures linked by relative path) and, beside it with the suffix
.html, one self-contained HTML file (figures embedded) from the same content
(report_document.py).  It opens with a one-screen summary: the vehicle, its hover trim,
the stability verdict, the flown (calibrated) model's trim with its 95 % band, the
model-vs-CFD verdict per load, the flights' outcome and a flight ensemble's spread; the
details follow as tables with units and the figures (the calibration: its parameters against
their priors, each load's error per state, trained-on and held-out apart).  Every number is read from the files
the workflow wrote (nothing is typed in).
"""
from __future__ import annotations

import argparse
import datetime as _dt
import json
import math
from pathlib import Path

import numpy as np
import pandas as pd

from . import atomic
from .aero.inflow import DEFAULT_INFLOW as FLOWN   # the flights' default inflow
from .report_document import Figure, Heading, Summary, Table, Text, to_html, to_markdown
from .validate.compare import varied_coordinate
from .validate.verdict import MODEL_ERROR, UNKNOWN, VERDICTS, WITHIN

LOADS = ("Fx", "Fy", "Fz", "Mx", "My", "Mz")
SUMMARY_LOADS = ("Fz", "Fx", "Mz")
LOAD_NAMES = {"Fz": "lift Fz", "Fx": "in-plane force Fx", "Fy": "radial force Fy", "Mx": "moment Mx",
              "My": "moment My", "Mz": "torque Mz"}
GOOD, FAIR = 0.10, 0.30       # rms error / |CFD load|: below GOOD good, below FAIR fair, else poor
REGION_ORDER = ("attached", "attached-interior", "stall", "post-stall")
TABLE_FIGURES = {"-fit": "the table against its CFD points", "-full-circle": "the table over the full circle of angles",
                 "-loo-errors": "leave-one-out errors at the CFD points"}
LEVEL_NOTES = {"quick": "quick: coarse meshes and few points; it proves the chain works, its numbers are not "
                        "calibration data (docs/workflow.md)"}
MODEL_NAMES = {"none": "blade elements, no inflow", "uniform_momentum": "blade elements, uniform momentum inflow",
               "annular_bemt": "blade elements, annular momentum (BEMT) with tip loss",
               "free_wake": "blade elements, free wake",
               "calibrated": "blade elements, uniform momentum inflow, calibrated to the 3-D CFD"}


def _model(name: str, flown: str = FLOWN) -> str:
    """A model's name in words, the one the flights use marked as such."""
    return MODEL_NAMES.get(name, name) + (" (flown)" if name == flown else "")


def _f(x, fmt=".4g") -> str:
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "-"
    return format(float(x), fmt)


def _pct(x, signed=True) -> str:
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "-"
    return f"{100 * x:+.0f} %" if signed else f"{100 * x:.0f} %"


def _grade(rms: float) -> str:
    return "good" if rms < GOOD else ("fair" if rms < FAIR else "poor")


# ------------------------------------------------------------------ the vehicle and its hover

def vehicle_facts(path) -> dict:
    from .vehicle import load_vehicle, mass_properties
    v = load_vehicle(path)
    mp = mass_properties(v)
    return {"name": v.name, "description": v.description, "mass_kg": mp.mass,
            "span_m": float(v.wing.y[-1] - v.wing.y[0]), "propeller": v.propeller is not None}


def hover_summary_rows(hover: dict | None) -> list:
    if hover is None:
        return [("Hover", "not analysed in this run", "warn")]
    if not hover["hovers"]:
        return [("Hover", f"cannot hover: {hover['reason']}", "bad")]
    t, s = hover["trim"], hover["summary"]
    return [("Hover trim", f"{t['rpm']:.1f} RPM, feather {t['feather_deg']:+.2f} deg, coning {t['coning_deg']:+.2f} deg, "
                           f"orbit radius {1e3 * t['orbit_radius_m']:.2f} mm", ""),
            ("Propeller", f"{t['prop_speed_rad_s']:.0f} rad/s ({t['prop_rpm']:.0f} RPM), "
                          f"{100 * (1 - s['motor_margin']):.0f} % of its limit; shaft power {s['shaft_power_W']:.2f} W",
             "warn" if s["motor_margin"] < 0.1 else ""),
            ("Stability", hover["verdict"], "good" if s["stable"] else "bad")]


def hover_section(hover: dict | None, hover_path: Path | None) -> list:
    if hover is None:
        return []
    blocks = [Heading("Hover trim and stability")]
    if not hover["hovers"]:
        return blocks + [Text(f"{hover['vehicle']} cannot hover: {hover['reason']}")]
    t = hover["trim"]
    blocks.append(Table(["quantity", "value"], [
        ["rotation rate", f"{t['rpm']:.1f} RPM ({t['rate_rad_s']:.3f} rad/s)"],
        ["coning", f"{t['coning_deg']:+.3f} deg"],
        ["feather", f"{t['feather_deg']:+.3f} deg (seed eq. 16, inertia only: {t['feather_eq16_deg']:+.3f} deg)"],
        ["propeller speed", f"{t['prop_speed_rad_s']:.1f} rad/s ({t['prop_rpm']:.0f} RPM)"],
        ["orbit", f"radius {1e3 * t['orbit_radius_m']:.3f} mm, speed {t['orbit_speed_m_s']:.4f} m/s"],
        ["trim residual", f"{max(abs(x) for x in t['residual_force_N_moment_Nm']):.1e} (N and N m)"]],
        caption="Hover trim (steady spin with the side force balanced by a tight orbit)."))
    rows = []
    for m in hover["modes"]:
        lam = m["eigenvalue"]
        rows.append([m["kind"], f"{lam['re']:+.4f} {lam['im']:+.4f}i", _f(m["freq_rad_s"], ".3f"),
                     _f(m["damping_ratio"], ".3f"), _f(m["time_constant_s"], ".3g"), m["words"]])
    blocks.append(Table(["mode", "eigenvalue [1/s]", "frequency [rad/s]", "damping ratio", "time constant [s]",
                         "motion"], rows,
                        caption="Hover modes, least damped first (body-frame eigenvalues; a precession's "
                                "frequency is its inertial rate, > 0 with the spin)."))
    if hover_path is not None:
        for name, cap in (("balance.png", "Moments about the CM against feather and coning at the trim "
                                          "(seed Fig. 10): aerodynamic solid, minus gyroscopic and propeller dashed."),
                          ("modes.png", "Growth rate of each hover mode against its frequency.")):
            if (hover_path.parent / name).is_file():
                blocks.append(Figure(hover_path.parent / name, cap))
    return blocks


# ------------------------------------------------------------------ model vs CFD

def load_errors(rows: list[dict], models: list[str]) -> dict:
    """{model: {load: {rms, worst, n}}} of (model - CFD) / |CFD load| over the periodic states."""
    ok = [r for r in rows if r.get("status") == "ok"]
    out = {}
    for m in models:
        out[m] = {}
        for ld in LOADS:
            e = np.array([r.get(f"{m}_{ld}_relerr") for r in ok], float)
            e = e[np.isfinite(e)]
            out[m][ld] = {"rms": float(np.sqrt(np.mean(e ** 2))) if len(e) else float("nan"),
                          "worst": float(np.abs(e).max()) if len(e) else float("nan"), "n": int(len(e))}
    return out


def cfd_drift(rows: list[dict]) -> float:
    d = np.array([r.get("drift") for r in rows if r.get("status") == "ok"], float)
    d = d[np.isfinite(d)]
    return float(d.max()) if len(d) else float("nan")


def validation_summary_rows(data: dict) -> list:
    rows, models = data.get("rows") or [], data.get("models") or []
    if not models:
        return [("Model vs CFD", "no model was evaluated (CFD values only)", "warn")]
    errs = load_errors(rows, models)
    drift = cfd_drift(rows)
    n_ok = sum(r.get("status") == "ok" for r in rows)
    out = []
    for m in models:
        parts, worst = [], 0.0
        for ld in SUMMARY_LOADS:
            e = errs[m][ld]
            parts.append(f"{LOAD_NAMES[ld]} {_pct(e['rms'], False)} ({_grade(e['rms'])})")
            worst = max(worst, e["rms"]) if math.isfinite(e["rms"]) else worst
        out.append((f"Model vs CFD: {_model(m, data.get('flown_model', FLOWN))}", "rms error over the periodic states: " + ", ".join(parts),
                    "good" if worst < GOOD else ("warn" if worst < FAIR else "bad")))
    out.append(("CFD uncertainty", f"{n_ok} of {len(rows)} states periodic; their window-to-window drift "
                                   f"is at most {_pct(drift, False)} of the force. "
                                   + (data.get("summary") or {}).get("cfd_uncertainty", ""), ""))
    flown = data.get("flown_model", FLOWN)
    counts = ((data.get("summary") or {}).get("verdicts") or {}).get(flown)
    if counts:
        out.append((f"Referee: {_model(flown, flown)}", "; ".join(
            f"{LOAD_NAMES[ld]}: " + ", ".join(f"{counts[ld][v]} {v}" for v in VERDICTS if counts[ld][v])
            for ld in SUMMARY_LOADS if ld in counts),
            "warn" if any(counts[ld][UNKNOWN] for ld in SUMMARY_LOADS if ld in counts) else ""))
    return out


def validation_section(path: Path) -> list:
    data = json.loads(path.read_text())
    rows, models, s = data.get("rows") or [], data.get("models") or [], data.get("summary", {})
    settings = data.get("cfd_settings") or {}
    blocks = [Heading("Reduced-order model against the 3-D CFD"),
              Text(f"CFD table {data.get('cfd_table', path.name)} (fidelity {data.get('fidelity')}, mesh "
                   f"{settings.get('mesh', '?')}, solver {settings.get('solver', '?')}): {s.get('cases', len(rows))} "
                   f"states, {s.get('cases_ok', '?')} periodic, {s.get('cases_unconverged', '?')} not periodic, "
                   f"{s.get('cases_failed', '?')} failed. Errors are (model - CFD) / |CFD force| for forces and "
                   f"/ |CFD moment| for moments, {data.get('frame', 'wind frame')}. Grades: rms below "
                   f"{100 * GOOD:.0f} % good, below {100 * FAIR:.0f} % fair, else poor.")]
    if s.get("cfd_uncertainty"):
        blocks.append(Text(s["cfd_uncertainty"] + "."))
    if models:
        errs = load_errors(rows, models)
        tab = []
        for m in models:
            for ld in LOADS:
                e = errs[m][ld]
                tab.append([_model(m, data.get("flown_model", FLOWN)), LOAD_NAMES[ld], _pct(e["rms"], False), _pct(e["worst"], False), str(e["n"]),
                            _grade(e["rms"]) if math.isfinite(e["rms"]) else "-"])
        blocks.append(Table(["model", "load", "rms error", "worst state", "periodic states", "grade"], tab,
                            caption="Model error per load over the periodic CFD states."))
    facts = []
    for sweep, sw in (s.get("sweeps") or {}).items():
        for k, val in sw.items():
            if k.startswith("lift_exponent"):
                facts.append([sweep, "lift ~ RPM^n, n over 200-1000 RPM", k.split("1000_", 1)[-1], _f(val, ".3f")])
            elif k.startswith("Fx_sign_change"):
                who = k.split("feather_deg_", 1)[-1]
                txt = ", ".join(f"{x:.1f} deg" for x in val) if isinstance(val, list) and val else "none in range"
                facts.append([sweep, "feather where Fx changes sign", who, txt])
    if facts:
        blocks.append(Table(["sweep", "figure", "source", "value"], facts))
    blocks += validation_state_tables(rows, models, data.get("frame", "wind frame"))
    plots = sorted(path.parent.glob("plots/*.png")) + sorted(path.parent.glob("*.png"))
    blocks += [Figure(p, f"Model against CFD: {p.stem.replace('_', ' ')}.") for p in plots]
    return blocks


def validation_state_tables(rows, models, frame, loads=("Fz", "Fx", "Mz")) -> list:
    """Per state: the CFD load and its uncertainty, each model's value, and its error relative to
    the state's |F| or |M| with the referee's verdict (validate.verdict)."""
    if not rows:
        return []
    out = [Text(f"Per state ({frame}); error = (model - CFD) / |CFD force or moment|, beside the CFD's "
                "uncertainty u (95 %, a fraction of the same |F| or |M|; '-' = unknown) and the verdict: "
                f"'{MODEL_ERROR}' only where |error| exceeds u combined with the model's own band, "
                f"'{WITHIN}' where it does not, '{UNKNOWN}' where the table has no u.")]
    for sweep in dict.fromkeys(r["sweep"] for r in rows):
        sub = [r for r in rows if r["sweep"] == sweep]
        varied = varied_coordinate(r["rpm"] for r in sub)
        head = [varied, "status"]
        for ld in loads:
            unit = "N" if ld.startswith("F") else "N m"
            head += [f"{ld} CFD [{unit}]", f"{ld} u CFD"] + [f"{ld} {m}" for m in models] + [f"{ld} err {m}" for m in models]
        body = []
        for r in sub:
            cells = [_f(r[varied]), str(r["status"])]
            for ld in loads:
                col = f"{ld}_N" if ld.startswith("F") else f"{ld}_Nm"
                cells += [_f(r.get(col)), _pct(r.get(f"cfd_u_{ld}"), False)]
                cells += [_f(r.get(f"{m}_{ld}")) for m in models]
                cells += [_pct(r.get(f"{m}_{ld}_relerr")) + (f" ({r[f'{m}_{ld}_verdict']})" if r.get(f"{m}_{ld}_verdict") else "")
                          for m in models]
            body.append(cells)
        out.append(Table(head, body, caption=f"{sweep} ({sub[0]['vehicle']}, mesh {sub[0].get('mesh', '?')})"))
    return out


# ------------------------------------------------------------------ 2-D CFD and section tables

def polar_section(polar: Path) -> list:
    df = pd.read_csv(polar)
    counts = df["status"].value_counts().to_dict()
    blocks = [Heading(f"2-D polar {polar.name}", 3),
              Text(f"{len(df)} cases: " + ", ".join(f"{n} {s}" for s, n in sorted(counts.items())))]
    side = polar.with_suffix(".json")
    reasons = {}
    if side.exists():
        for f in json.loads(side.read_text()).get("failed", []):
            if isinstance(f, dict):
                reasons[str(f.get("case", f.get("name", "")))] = str(f.get("reason", ""))
    fails = df[df["status"] == "failed"]
    if len(fails):
        rows = []
        for _, row in fails.iterrows():
            name = str(row.get("case", ""))
            rows.append([name, next((r for k, r in reasons.items() if k and k in name), "see the case log")])
        blocks.append(Table(["case", "reason"], rows, caption="Failed cases (never averaged into the table):"))
    section = str(df["section"].iloc[0]) if len(df) else polar.stem
    blocks += [Figure(p, f"{section}: {p.stem.replace('_', ' ')} (CFD points against the references).")
               for p in sorted((polar.parent / f"plots_{section}").glob("*.png"))[:12]]
    return blocks


def table_section(table: Path) -> list:
    meta = json.loads(table.read_text())
    blocks = [Heading(f"Section table {meta.get('section', table.stem)}", 3)]
    acc = meta.get("accuracy")
    if not isinstance(acc, dict):
        return blocks + [Text("The table's metadata has no accuracy figures.")]
    rows = []
    def part(name, coef):       # a figure group may be null (one flap angle: no leave-one-flap-out)
        return (acc.get(name) or {}).get(coef) or {}

    for coef in ("cl", "cd", "cm"):
        loo = part("leave_one_out", coef)
        regions = [r for r in REGION_ORDER if r in loo] + [r for r in loo if r not in REGION_ORDER]
        for reg in regions:
            e = loo[reg]
            if not isinstance(e, dict) or not e.get("n"):
                continue                # a region without CFD points has no figures
            f_ = part("fit_residual", coef).get(reg) or {}
            fo = part("leave_one_flap_out", coef).get(reg) or {}
            met = e.get("target_met")
            rows.append([coef, reg, str(e.get("n", "-")), _f(e.get("rms"), ".3f"), _f(e.get("max"), ".3f"),
                         _f(f_.get("rms"), ".3f") if f_ else "-", _f(fo.get("rms"), ".3f") if fo else "-",
                         e.get("target", "-"), "-" if met is None else ("met" if met else "not met")])
    if rows:
        if acc.get("method"):
            blocks.append(Text(f"Accuracy: {acc['method']}."))
        blocks.append(Table(["coefficient", "region", "CFD points", "leave-one-out rms", "leave-one-out max",
                             "fit residual rms", "leave-one-flap-out rms", "target", "met"], rows,
                            caption="How well the table reproduces CFD points it was not fitted to "
                                    "(coefficient errors, absolute)."))
    else:
        blocks.append(Text("No accuracy figures: no region of the polar has a CFD point the check could leave out."))
    if acc.get("regions") and rows:
        blocks.append(Text(f"Regions: {acc['regions']}."))
    figs = sorted((table.parent / f"report_{table.stem}").glob("*.png")) + sorted(table.parent.glob(f"{table.stem}*.png"))
    for p in figs[:6]:
        what = next((w for k, w in TABLE_FIGURES.items() if p.stem.endswith(k)), p.stem.replace("_", " "))
        blocks.append(Figure(p, f"{table.stem}: {what}."))
    return blocks


# ------------------------------------------------------------------ flights

def flight_outcome(folder: Path) -> dict:
    """status, flown time [s], horizontal drift [m], altitude change [m], final and largest tilt [deg]."""
    status = (folder / "status.txt").read_text().strip() if (folder / "status.txt").exists() else "not run"
    out = {"name": folder.name, "status": status, "ok": status == "ok"}
    hist = folder / "history.csv"
    if hist.exists():
        h = pd.read_csv(hist)
        h = h[h["t"] >= 0] if (h["t"] >= 0).any() else h
        if len(h):
            a, b = h.iloc[0], h.iloc[-1]
            out.update({"flown_s": float(b["t"] - a["t"]), "drift_m": float(np.hypot(b["x"] - a["x"], b["y"] - a["y"])),
                        "climb_m": float(b["z"] - a["z"]), "tilt_end_deg": float(b["tilt_deg"]),
                        "tilt_max_deg": float(h["tilt_deg"].max()), "rpm_start": float(a["rpm"]),
                        "rpm_end": float(b["rpm"])})
    summary = folder / "summary.json"
    if summary.exists():
        s = json.loads(summary.read_text())
        out["realtime_factor"] = s.get("realtime_factor")
        out["inflow"] = s.get("inflow")
        cal = s.get("calibration")
        out["calibration"] = (f"{Path(cal['file']).name} {str(cal['sha256'])[:12]}" if cal and cal.get("used")
                              else "none")
    return out


def flight_words(o: dict) -> str:
    if "flown_s" not in o:
        return o["status"]
    return (f"{o['status']}: {o['flown_s']:.1f} s flown, drifted {o['drift_m']:.2f} m, altitude "
            f"{o['climb_m']:+.2f} m, tilt {o['tilt_end_deg']:.1f} deg at the end (largest {o['tilt_max_deg']:.1f} deg)")


def flights_section(flights) -> list:
    blocks = [Heading("Validation flights")]
    outs = [flight_outcome(Path(f)) for f in flights]
    rows = [[o["name"], o["status"], _f(o.get("flown_s"), ".2f"), _f(o.get("drift_m"), ".3f"), _f(o.get("climb_m"), "+.3f"),
             _f(o.get("tilt_end_deg"), ".2f"), _f(o.get("tilt_max_deg"), ".2f"),
             f"{_f(o.get('rpm_start'), '.0f')} -> {_f(o.get('rpm_end'), '.0f')}", _f(o.get("realtime_factor"), ".3g"),
             o.get("calibration", "-")]
            for o in outs]
    blocks.append(Table(["scenario", "status", "flown [s]", "horizontal drift [m]", "altitude change [m]",
                         "final tilt [deg]", "largest tilt [deg]", "spin [RPM]", "real-time factor",
                         "calibration (sha256)"], rows))
    for f in flights:
        for name, cap in (("trajectory.png", "trajectory"), ("states.png", "body rates, inertial rates, "
                                                                        "velocity, altitude and flap")):
            if (Path(f) / name).is_file():
                blocks.append(Figure(Path(f) / name, f"{Path(f).name}: {cap}."))
    return blocks


# ------------------------------------------------------------------ calibration
def calibration_section(path: Path) -> list:
    """The calibration record (monocopter calibrate): parameters against their priors, then each
    load's error per state before and after calibration, trained-on and held-out states apart."""
    from .calibrate.crossval import rms_table
    from .calibrate.states import LOADS
    rec = json.loads(Path(path).read_text())
    c = rec["correction"]
    blocks = [Heading("Calibration of the reduced-order model to the 3-D CFD"),
              Text(f"{Path(path).name}: inflow {rec['inflow']}, CFD table {rec['cfd_table']['path']} (sha256 "
                   f"{rec['cfd_table']['sha256'][:12]}), {len(rec['training_states'])} training states; MAP fit "
                   f"with physical priors, model discrepancy {100 * c['data_width']:.1f} % (docs/calibration.md).")]
    blocks.append(Table(["parameter", "prior", "fitted (1 std)"],
                        [[p, f"{c['prior']['mean'][p]:.3g} +- {c['prior']['std'][p]:.3g}",
                          f"{c[p]:.3g} +- {c['std'][p]:.2g}"] for p in c["prior"]["mean"]],
                        caption="The correction's parameters: a std close to the prior's means the CFD states do not "
                                "constrain that parameter."))

    def u(r):
        return _f(100 * r["u_cfd"], ".1f") if isinstance(r.get("u_cfd"), (int, float)) else "unknown"

    def rows_of(rows):
        return [[r["case"], _f(r["rpm"], ".0f"), _f(r["feather_deg"], "+.0f"), u(r)]
                + [f"{100 * r[f'{l}_before_relerr']:+.1f} / {100 * r[f'{l}_calibrated_relerr']:+.1f}" for l in LOADS]
                + ["outside" if r.get("outside_box") else ""] for r in rows]

    head = ["case", "RPM", "feather [deg]", "u_cfd [%]"] + [f"{l} [%]" for l in LOADS] + ["box"]
    cv = rec.get("cross_validation") or {}
    groups = [("trained on", [r for r in rec["evaluation"] if r["role"] == "train"]),
              ("in the table, not trained on", [r for r in rec["evaluation"] if r["role"] == "held-out"]),
              ("leave-one-state-out", [r for n, g in cv.items() if n.startswith("loo:") for r in g.get("rows", [])])]
    groups += [(f"held-out sweep {n[6:]}", g.get("rows", [])) for n, g in cv.items() if n.startswith("sweep:")]
    summary = []
    for title, rows in groups:
        if not rows:
            continue
        tb, tc, tg = (rms_table(rows, k) for k in ("before", "correction", "calibrated"))
        summary.append([title, str(len(rows))] + [f"{100 * tb[l]:.0f} / {100 * tc[l]:.0f} / {100 * tg[l]:.0f}"
                                                 for l in LOADS])
    from .calibrate.crossval import GOAL_LOADS, GOAL_TEXT, goal_summary
    goal = []
    for title, rows in groups[1:]:
        counts, misses = goal_summary(rows)
        if rows and any(n for _, n in counts.values()):
            goal.append([title] + [f"{m} / {n}" for m, n in counts.values()] + ["; ".join(misses) or "none"])
    if goal:
        blocks.append(Table(["held-out states"] + [f"{l} met" for l in GOAL_LOADS] + ["misses"], goal,
                            caption=f"The held-out goal: {GOAL_TEXT}."))
    blocks.append(Table(["states", "n"] + [f"{l} [%]" for l in LOADS], summary,
                        caption="RMS error / |CFD load|: before / correction only / calibrated (correction + GP mean). "
                                "Trained-on states are fitted by construction; the held-out rows are the ones that count."))
    for title, rows in groups:
        if rows:
            blocks.append(Table(head, rows_of(rows), caption=f"Error / |CFD load| per state, {title}: before / "
                                                             "calibrated (u_cfd: the CFD's stated uncertainty of |F|)."))
    return blocks


# ------------------------------------------------------------------ uncertainty: trim band, flight ensemble

def _calibration_words(cal: dict | None) -> str:
    if not cal:
        return "calibration: not recorded"
    if cal.get("used"):
        return f"calibration {cal.get('file')} (sha256 {str(cal.get('sha256'))[:12]})"
    return f"uncalibrated model ({cal.get('note')})"


def trim_band_summary_rows(trim: dict) -> list:
    """The calibrated trim with its 95 % band, and which calibration (monocopter trim --uncertainty --json)."""
    u = trim.get("uncertainty") or {}
    n, b = u.get("nominal", {}), u.get("band95", {})
    if not n:
        return [("Hover trim with 95 % band", "no band in the trim file", "warn")]
    # a re-trim that failed leaves its band null in the JSON: shown as nan and flagged, not a crash
    b = {k: (math.nan if v is None else v) for k, v in b.items()}
    known = all(map(math.isfinite, b.values()))
    txt = (f"{n['rpm']:.1f} +- {b['rpm']:.1f} RPM, feather {n['feather_deg']:+.2f} +- {b['feather_deg']:.2f} deg, "
           f"coning {n['coning_deg']:+.2f} +- {b['coning_deg']:.2f} deg; {_calibration_words(trim.get('calibration'))}"
           + ("" if known else "; a re-trim of the band failed, so the band is unknown ("
              + "; ".join(u.get("failed") or ["the trim file does not say which"]) + ")")
           + (f"; not in the band (no stated uncertainty): {', '.join(u['unstated'])}" if u.get("unstated") else "")
           + ("; the band passes the trim envelope (" + "; ".join(u["beyond_envelope"]) + ")"
              if u.get("beyond_envelope") else ""))
    flag = known and not u.get("unstated") and not u.get("beyond_envelope")
    return [("Hover trim, flown model (95 % band)", txt, "" if flag else "warn")]


def trim_band_section(trim: dict) -> list:
    u = trim.get("uncertainty") or {}
    if not u:
        return []
    cal = trim.get("calibration") or {}
    blocks = [Heading("Hover trim of the flown model, with its uncertainty"),
              Text(f"Model: {_model(trim.get('inflow', FLOWN))}, {_calibration_words(cal)}"
                   + (f"; the trim state is outside the calibrated box ({cal['outside']})" if cal.get("outside") else "")
                   + f". Band: {u.get('method')}.")]
    n, b = u["nominal"], u["band95"]
    blocks.append(Table(["quantity", "trim", "95 % band (+-)"],
                        [["rotation rate [RPM]", _f(n["rpm"], ".1f"), _f(b["rpm"], ".1f")],
                         ["feather [deg]", _f(n["feather_deg"], "+.3f"), _f(b["feather_deg"], ".3f")],
                         ["coning [deg]", _f(n["coning_deg"], "+.3f"), _f(b["coning_deg"], ".3f")],
                         ["propeller [RPM]", _f(n["prop_rpm"], ".0f"), _f(b["prop_rpm"], ".0f")]],
                        caption="Hover trim and the half-width of its 95 % band."))
    blocks.append(Table(["source", "1 std", "RPM", "feather [deg]", "coning [deg]", "note"],
                        [[s["name"], f"{s['std']:.3g} {s['unit']}", _f(s["effect_1std"]["rpm"], "+.2f"),
                          _f(s["effect_1std"]["feather_deg"], "+.3f"), _f(s["effect_1std"]["coning_deg"], "+.3f"),
                          s.get("note", "")] for s in u.get("sources", [])],
                        caption="Each source's 1-std effect on the trim (the band adds their variances)."))
    return blocks


def ensemble_outcome(folder: Path) -> dict | None:
    summary = folder / "summary.json"
    if not summary.exists():
        return None
    s = json.loads(summary.read_text())
    return {"name": folder.name, "ensemble": s.get("ensemble"), "calibration": s.get("calibration")}


def ensemble_summary_rows(folders) -> list:
    out = []
    for f in folders:
        o = ensemble_outcome(Path(f))
        e = o and o["ensemble"]
        if not e:
            out.append((f"Flight ensemble: {Path(f).name}", "not flown", "warn"))
            continue
        fin = e["final"]
        out.append((f"Flight ensemble: {o['name']}",
                    f"{e['ok']} of {e['samples']} sampled flights ok; at the end tilt "
                    f"{fin['tilt_deg']['p2.5']:.1f}..{fin['tilt_deg']['p97.5']:.1f} deg (nominal "
                    f"{fin['tilt_deg']['nominal']:.1f}), height {fin['z']['p2.5']:.2f}..{fin['z']['p97.5']:.2f} m "
                    f"(nominal {fin['z']['nominal']:.2f}), 2.5-97.5 %", "good" if e["ok"] == e["samples"] else "warn"))
    return out


def ensemble_section(folders) -> list:
    blocks = []
    for f in folders:
        o = ensemble_outcome(Path(f))
        e = o and o["ensemble"]
        if not e:
            continue
        blocks += [Heading(f"Flight ensemble: {o['name']}"),
                   Text(f"{e['samples']} flights of the scenario, each with the model moved by one sample of its "
                        f"uncertainty (the correction's parameters from their covariance, the calibration GP's load "
                        f"errors and the section tables' cl and cd offsets, held over the flight) and trimmed with it; {_calibration_words(o['calibration'])}. "
                        f"{e['ok']} flew to the end" + (f"; stopped: {'; '.join(e['failed'])}" if e["failed"] else "")
                        + ".")]
        rows = [[c, _f(v["nominal"], ".4g"), _f(v["p2.5"], ".4g"), _f(v["p97.5"], ".4g"), _f(e["max_band95"][c], ".3g")]
                for c, v in e["final"].items()]
        blocks.append(Table(["quantity", "nominal at the end", "2.5 %", "97.5 %", "largest 95 % width"], rows,
                            caption="Spread of the sampled flights (SI units, angles in degrees)."))
        if (Path(f) / "ensemble.png").is_file():
            blocks.append(Figure(Path(f) / "ensemble.png", f"{o['name']}: the sampled flights and their 95 % band "
                                                           "beside the nominal flight."))
    return blocks


# ------------------------------------------------------------------ run time

def benchmark_section(bench_dir: Path) -> list:
    rows = []
    for f in sorted(bench_dir.rglob("*.tsv")):
        try:
            df = pd.read_csv(f, sep="\t")
        except Exception:  # noqa: BLE001 - a half-written benchmark file is skipped, not fatal
            continue
        if "s" in df:
            rows.append((str(f.relative_to(bench_dir)), float(df["s"].iloc[-1]),
                         float(df["max_rss"].iloc[-1]) if "max_rss" in df else float("nan")))
    if not rows:
        return []
    total = sum(r[1] for r in rows)
    return [Heading("Run time per step"), Text(f"{len(rows)} steps, {total:.0f} s of wall time in all."),
            Table(["step", "wall time [s]", "max RSS [MB]"],
                  [[n, f"{s:.1f}", _f(m, ".0f")] for n, s, m in sorted(rows, key=lambda r: -r[1])[:40]])]


# ------------------------------------------------------------------ the report

def build_report(fidelity: str, polars=(), tables=(), validations=(), flights=(), benchmarks=None,
                 vehicle=None, hover=None, trim_band=None, ensembles=(), calibration=None) -> list:
    """The report's blocks (module doc)."""
    hover_data = json.loads(Path(hover).read_text()) if hover else None
    facts = vehicle_facts(vehicle) if vehicle else None
    now = _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds")
    blocks = [Heading(f"monocopter calibration report ({fidelity})", 1),
              Text(f"Generated {now} by the Snakemake workflow (Snakefile); every number is read from the "
                   "files the workflow wrote.")]
    summary = [("Fidelity", LEVEL_NOTES[fidelity], "warn")] if fidelity in LEVEL_NOTES else []
    if facts:
        summary.append(("Vehicle", f"{facts['name']}: {facts['description']} ({1e3 * facts['mass_kg']:.1f} g, "
                                   f"wing {100 * facts['span_m']:.0f} cm)", ""))
    if hover is not None or vehicle is not None:
        summary += hover_summary_rows(hover_data)
    trim_data = json.loads(Path(trim_band).read_text()) if trim_band else None
    if trim_data is not None:
        summary += trim_band_summary_rows(trim_data)
    for v in validations:
        summary += validation_summary_rows(json.loads(Path(v).read_text()))
    if flights:
        outs = [flight_outcome(Path(f)) for f in flights]
        summary.append(("Flights", "; ".join(f"{o['name']} {flight_words(o)}" for o in outs),
                        "good" if all(o["ok"] for o in outs) else "bad"))
    summary += ensemble_summary_rows(ensembles)
    if summary:
        blocks += [Heading("Summary"), Summary(summary)]
    blocks += hover_section(hover_data, Path(hover) if hover else None)
    if calibration:
        blocks += calibration_section(Path(calibration))
    if trim_data is not None:
        blocks += trim_band_section(trim_data)
    for v in validations:
        blocks += validation_section(Path(v))
    if flights:
        blocks += flights_section(flights)
    blocks += ensemble_section(ensembles)
    if polars:
        blocks.append(Heading("2-D section CFD"))
        for p in polars:
            blocks += polar_section(Path(p))
    if tables:
        blocks.append(Heading("Section tables (CFD surrogates)"))
        for t in tables:
            blocks += table_section(Path(t))
    if benchmarks is not None and Path(benchmarks).is_dir():
        blocks += benchmark_section(Path(benchmarks))
    return blocks


def write_report(out, fidelity: str, polars=(), tables=(), validations=(), flights=(), benchmarks=None,
                 vehicle=None, hover=None, trim_band=None, ensembles=(), calibration=None) -> Path:
    """Write the Markdown report at out and the self-contained HTML beside it (.html); returns out."""
    out = Path(out)
    blocks = build_report(fidelity, polars, tables, validations, flights, benchmarks, vehicle, hover, trim_band,
                          ensembles, calibration)
    atomic.write_text(out.with_suffix(".html"), to_html(blocks, f"monocopter report ({fidelity})"))
    atomic.write_text(out, to_markdown(blocks, out.parent) + "\n")
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m monocopter.workflow_report", description=__doc__.splitlines()[0])
    ap.add_argument("--out", required=True, type=Path, help="the Markdown report; the HTML goes beside it")
    ap.add_argument("--fidelity", default="quick")
    ap.add_argument("--vehicle", default=None, help="the vehicle YAML the run used")
    ap.add_argument("--hover", default=None, type=Path, help="monocopter stability --json output (figures beside it)")
    ap.add_argument("--polar", nargs="*", default=[])
    ap.add_argument("--table", nargs="*", default=[])
    ap.add_argument("--validation", nargs="*", default=[])
    ap.add_argument("--flight", nargs="*", default=[])
    ap.add_argument("--benchmarks", type=Path, default=None)
    ap.add_argument("--trim-band", default=None, type=Path, help="monocopter trim --uncertainty --json output")
    ap.add_argument("--ensemble", nargs="*", default=[], help="flight folders with an ensemble (fly --ensemble)")
    ap.add_argument("--calibration", default=None, type=Path, help="the run's calibration record (monocopter calibrate)")
    a = ap.parse_args(argv)
    write_report(a.out, a.fidelity, a.polar, a.table, a.validation, a.flight, a.benchmarks, a.vehicle, a.hover,
                 a.trim_band, a.ensemble, a.calibration)
    print(f"report: {a.out} and {a.out.with_suffix('.html')}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

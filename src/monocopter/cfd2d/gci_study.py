"""The grid-convergence study of the 2-D sweep: GCI per point, averaging noise, cost per level.

Reads per-case results (run2d result JSON or the compact records of run_records) at the
configured points and levels, and applies the three-grid GCI of ``gci.gci3`` to cl, cd, cm.
Beyond the bare GCI it reports, per point:
- each level's error against the Richardson-extrapolated value, and the GCI of the
  medium level (the 1-0 pair's error bound, same apparent order);
- whether the fine-medium difference is resolved at all: a time mean carries a 95 %
  half-width (u95, batch means), and when |phi_fine - phi_medium| is below the combined
  half-width the apparent order is noise, not discretisation (flagged);
- the CPU time per level, the input of the cost plan.
The summary recommends the coarsest level whose attached-flow cl error against the
extrapolated value is at most ``target`` (5 %) at every attached point.
"""
from __future__ import annotations

import json
import math
from pathlib import Path

from ..atomic import write_text
from ..foam.gci import gci3

COEFFS = ("cl", "cd", "cm")


def load_by_key(folder: Path) -> dict:
    """Results (or records) of a folder keyed by (section, re, flap, alpha, level)."""
    out = {}
    for f in sorted(Path(folder).glob("*.json")):
        r = json.loads(f.read_text())
        if "mesh_level" in r:
            out[(r["section"], float(r["re"]), float(r["flap_deg"]), float(r["alpha_deg"]), int(r["mesh_level"]))] = r
    return out


def _u95(r: dict, c: str) -> float:
    v = r.get(c + "_u95")
    return float(v) if v is not None else math.nan


def point_study(rs: list[dict]) -> dict:
    """GCI of one point from its results on the levels fine, medium, coarse (in that order)."""
    cells = [r["mesh"]["cells"] for r in rs]
    out = {"cells": cells, "status": [r["status"] for r in rs], "levels": [r["mesh_level"] for r in rs],
           "cpu_s": [(r.get("cpu_s") or {}).get("total") for r in rs],
           "wall_s": [(r.get("wall_s") or {}).get("total") for r in rs], "coefficients": {}}
    for c in COEFFS:
        phi = [float(r[c]) for r in rs]
        g = gci3(*phi, *cells)
        u = [_u95(r, c) for r in rs]
        noise21 = math.hypot(u[0], u[1]) if all(math.isfinite(x) for x in u[:2]) else math.nan
        resolved = not (math.isfinite(noise21) and abs(phi[0] - phi[1]) <= noise21)
        rp32 = g.r32 ** g.p if math.isfinite(g.p) else math.nan
        gci_medium = (1.25 * abs((phi[1] - phi[2]) / phi[1]) / (rp32 - 1.0)
                      if math.isfinite(rp32) and rp32 > 1 and phi[1] != 0 else math.nan)
        err = [(x - g.phi_ext) / g.phi_ext if g.phi_ext else math.nan for x in phi]
        out["coefficients"][c] = {
            "phi": phi, "u95": u, "p": g.p, "phi_ext": g.phi_ext, "gci_fine": g.gci_fine,
            "gci_medium": gci_medium, "error_vs_ext": err, "oscillatory": g.oscillatory,
            "resolved": resolved, "note": g.note}
    return out


def study(results: dict, gci_cfg: dict) -> list[dict]:
    levels = sorted(gci_cfg["levels"], reverse=True)       # fine first
    out = []
    for pt in gci_cfg["points"]:
        key = (gci_cfg["section"], float(gci_cfg["re"]), float(pt["flap_deg"]), float(pt["alpha_deg"]))
        rs = [results.get(key + (lvl,)) for lvl in levels]
        entry = {"flap_deg": float(pt["flap_deg"]), "alpha_deg": float(pt["alpha_deg"]),
                 "attached": bool(pt.get("attached", False))}
        if any(r is None for r in rs):
            entry["missing_levels"] = [lvl for lvl, r in zip(levels, rs) if r is None]
        elif any(r["status"] == "failed" for r in rs):
            entry["failed"] = [r["case"] for r in rs if r["status"] == "failed"]
        else:
            entry.update(point_study(rs))
        checks = [c["level"] for c in gci_cfg.get("checks", [])
                  if (float(c["flap_deg"]), float(c["alpha_deg"])) == (entry["flap_deg"], entry["alpha_deg"])]
        entry["checks"] = {int(lvl): {k: results[key + (lvl,)][k] for k in
                                      ("cl", "cd", "cm", "cl_u95", "cd_u95", "cm_u95", "status", "cpu_s")}
                           for lvl in checks if results.get(key + (lvl,)) is not None}
        out.append(entry)
    return out


def recommend_level(entries: list[dict], levels: list[int], target: float = 0.05) -> dict:
    """Coarsest level whose cl error vs the extrapolated value is <= target at every attached point."""
    attached = [e for e in entries if e["attached"] and "coefficients" in e]
    if not attached:
        return {"level": None, "reason": "no attached point has all three levels"}
    fine_first = sorted(levels, reverse=True)
    worst = {}
    for lvl in fine_first:
        i = fine_first.index(lvl)
        worst[lvl] = max(abs(e["coefficients"]["cl"]["error_vs_ext"][i]) for e in attached)
    ok = [lvl for lvl in sorted(levels) if worst[lvl] <= target]
    return {"level": ok[0] if ok else None, "worst_attached_cl_error": worst, "target": target,
            "points": [(e["flap_deg"], e["alpha_deg"]) for e in attached]}


def _diverging_words(entries: list[dict]) -> str:
    """A caveat for attached points whose cl diverges over the levels: their extrapolated value,
    and so the level recommendation there, is not an estimate of the error."""
    pts = [f"({e['flap_deg']:g}, {e['alpha_deg']:g})" for e in entries
           if e["attached"] and "diverging" in (e.get("coefficients", {}).get("cl", {}).get("note") or "")]
    return (f" The cl of {', '.join(pts)} diverges over the three levels: its extrapolated value is not an "
            "estimate of the error, and the finer-level checks below stand in for it.") if pts else ""


def _finite(o):
    """JSON-safe copy: non-finite floats become null, tuple keys strings."""
    if isinstance(o, float):
        return o if math.isfinite(o) else None
    if isinstance(o, dict):
        return {(k if isinstance(k, str) else f"L{k}" if isinstance(k, int) else str(k)): _finite(v)
                for k, v in o.items()}
    if isinstance(o, (list, tuple)):
        return [_finite(v) for v in o]
    return o


def _fmt(x, spec=".4f"):
    return "—" if x is None or (isinstance(x, float) and not math.isfinite(x)) else format(x, spec)


def write_report(entries: list[dict], gci_cfg: dict, report: Path, target: float = 0.05) -> Path:
    levels = sorted(gci_cfg["levels"], reverse=True)
    rec = recommend_level(entries, gci_cfg["levels"], target)
    L = ["# Grid convergence of the 2-D section CFD", "",
         f"Section {gci_cfg['section']}, Re {gci_cfg['re']:g}, O-grid levels {levels} (ratio sqrt 2 in each "
         "direction, level 2 finest); three-grid GCI of Celik et al. (2008): apparent order p, Richardson "
         "extrapolation, GCI = 1.25 |e| / (r^p - 1). Time means carry their 95 % half-width u95 (batch "
         "means, docs/cfd2d.md); a fine-medium difference below the combined u95 is not resolved and "
         "its p is noise. Written by `python -m monocopter.cfd2d.sweep2d gci`.", "",
         "## Summary", "",
         "| flap | alpha | attached | status (L2, L1, L0) | cl L0 / L1 / L2 | cl extrapolated | p | cl error L0 | cl error L1 | GCI_fine cl | GCI cd | GCI cm | resolved | CPU s (L2, L1, L0) |",
         "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for e in entries:
        head = f"| {e['flap_deg']:g} | {e['alpha_deg']:g} | {'yes' if e['attached'] else ''} |"
        if "coefficients" not in e:
            why = f"missing levels {e['missing_levels']}" if "missing_levels" in e else f"failed {e['failed']}"
            L.append(head + f" {why} |" + " |" * 10)
            continue
        cl, cd, cm = (e["coefficients"][c] for c in COEFFS)
        phi = cl["phi"]
        res = "/".join("y" if e["coefficients"][c]["resolved"] else "n" for c in COEFFS)
        L.append(head + f" {', '.join(e['status'])} | {phi[2]:.4f} / {phi[1]:.4f} / {phi[0]:.4f} | "
                 f"{_fmt(cl['phi_ext'])} | {_fmt(cl['p'], '.2f')} | {_fmt(100 * cl['error_vs_ext'][2], '+.1f')} % | "
                 f"{_fmt(100 * cl['error_vs_ext'][1], '+.1f')} % | {_fmt(100 * cl['gci_fine'], '.1f')} % | "
                 f"{_fmt(100 * cd['gci_fine'], '.1f')} % | {_fmt(100 * cm['gci_fine'], '.1f')} % | {res} | "
                 f"{', '.join(_fmt(x, '.0f') for x in e['cpu_s'])} |")
    L += ["", "resolved: cl/cd/cm, whether the fine-medium difference exceeds the combined averaging "
          "half-width (n: the GCI of that coefficient is not meaningful).", ""]
    if rec["level"] is not None or rec.get("worst_attached_cl_error"):
        worst = ", ".join(f"L{k} {100 * v:.1f} %" for k, v in sorted(rec["worst_attached_cl_error"].items()))
        L += [f"Attached points {rec['points']}: worst cl error against the extrapolated value {worst}. "
              f"Coarsest level within {100 * target:g} %: "
              f"{'level ' + str(rec['level']) if rec['level'] is not None else 'none of them'}."
              + _diverging_words(entries), ""]
    checked = [e for e in entries if e.get("checks")]
    if checked:
        L += ["## Finer-level checks", "",
              "A level finer than the study's at a few points (config `gci.checks`): how far the finest "
              "level of the three and the Richardson value lie from it.", "",
              "| flap | alpha | level | cl (u95) | cd (u95) | cm (u95) | finest of the three: cl, change | extrapolated cl, change | CPU s |",
              "|---|---|---|---|---|---|---|---|---|"]
        for e in checked:
            for lvl, c in sorted(e["checks"].items()):
                fine = e["coefficients"]["cl"] if "coefficients" in e else None
                vs = (f"{fine['phi'][0]:.4f}, {100 * (fine['phi'][0] / c['cl'] - 1):+.1f} % | "
                      f"{_fmt(fine['phi_ext'])}, {_fmt(100 * (fine['phi_ext'] / c['cl'] - 1), '+.1f')} %") if fine else "| "
                cpu = c["cpu_s"].get("total") if isinstance(c["cpu_s"], dict) else c["cpu_s"]
                L.append(f"| {e['flap_deg']:g} | {e['alpha_deg']:g} | {lvl} | {c['cl']:.4f} ({_fmt(c['cl_u95'])}) | "
                         f"{c['cd']:.5f} ({_fmt(c['cd_u95'], '.5f')}) | {c['cm']:.4f} ({_fmt(c['cm_u95'])}) | {vs} | "
                         f"{_fmt(cpu, '.0f')} |")
        L += [""]
    L += ["## Per point", ""]
    for e in entries:
        L += [f"### flap {e['flap_deg']:g} deg, alpha {e['alpha_deg']:g} deg", ""]
        if "coefficients" not in e:
            L += ["not complete", ""]
            continue
        L += ["| coefficient | L2 (u95) | L1 (u95) | L0 (u95) | p | extrapolated | GCI_fine | GCI L1 | error L1 | error L0 | oscillatory | note |",
              "|---|---|---|---|---|---|---|---|---|---|---|---|"]
        for c in COEFFS:
            g = e["coefficients"][c]
            vals = " | ".join(f"{v:.5f} ({_fmt(u, '.5f')})" for v, u in zip(g["phi"], g["u95"]))
            note = g["note"] or ("" if g["resolved"] else "fine-medium difference within the averaging noise")
            L.append(f"| {c} | {vals} | {_fmt(g['p'], '.2f')} | {_fmt(g['phi_ext'], '.5f')} | "
                     f"{_fmt(100 * g['gci_fine'], '.2f')} % | {_fmt(100 * g['gci_medium'], '.2f')} % | "
                     f"{_fmt(100 * g['error_vs_ext'][1], '+.1f')} % | {_fmt(100 * g['error_vs_ext'][2], '+.1f')} % | "
                     f"{g['oscillatory']} | {note} |")
        L += ["", f"cells {e['cells']}, status {e['status']}, CPU s {e['cpu_s']}, wall s {e['wall_s']}", ""]
    report = Path(report)
    report.parent.mkdir(parents=True, exist_ok=True)
    for path, text in ((report, "\n".join(L) + "\n"),
                       (report.with_suffix(".json"),
                        json.dumps(_finite({"points": entries, "recommendation": rec}), indent=1) + "\n")):
        write_text(path, text)
    return report

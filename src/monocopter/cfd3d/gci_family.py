"""Grid convergence of the 3-D CFD over the mesh family at the anchor states.

    python -m monocopter.cfd3d.gci_family [--config config/cfd3d.yaml] [--level fam1=DIR ...] \\
        [--out tables/cfd3d]

The `gci` block of config/cfd3d.yaml names the anchor states (600 RPM, feather 5 and
20 deg) and, per family level, where its results are: a sweep3d results folder
(<case>/result.json) or a force table (cfd3d_<fidelity>.csv).  The same state is
looked up on every level; failed results do not count, unconverged ones count and are
named (`unconverged_levels`, and a note in the markdown).  For every load (|F|, |M| and
the six components) the record gives the value per level, the apparent order p and
the extrapolated value (foam.gci.gci3_h, the cell size at the wing as h), and each
level's GCI

    GCI_k = Fs |phi_ext - phi_k| / scale_k

as a fraction of the level's |F| (forces) or |M| (moments), the scales validate's
relative errors use; for the finest level this is Roache's GCI_fine.  Fs = 1.25 when
the three levels are in the asymptotic range (monotone convergence, p within a factor
2 of the formal order P_FORMAL), else Fs = 3 with p = P_FORMAL; with two levels only,
Fs = 3 and p = P_FORMAL; with fewer, no GCI.  Missing levels are named.  Written:
<out>/gci_family.{json,csv,md}; sweep3d collect reads the json (cfd3d.uncertainty).

The family refines every length by one ratio, so it keeps snappyHexMesh's thin shell of wall
cells about the wing on every level, and the section error that shell makes (the infinite
wing, docs/cfd3d.md) is not in the GCI.  The optional `band_levels` of the block name the
banded levels' results (mesh3d.BAND_FAMILY: the same background, the wing's cells one level
finer, with a band and a near wake of them); per anchor the record gives each banded level's
change against its plain level,

    band_change_k = (phi_band - phi_k) / (|F| or |M| of level k),

which cfd3d.uncertainty counts as the level's section-mesh part.
"""
from __future__ import annotations

import argparse
import datetime as _dt
import json
import math
import sys
from pathlib import Path

import numpy as np
import pandas as pd

from ..errors import InputError, MonocopterError
from ..foam.gci import gci3_h
from .force_table import WIND_COLUMNS, read_table
from .mesh3d import BAND_FAMILY, FAMILY, FAMILY_RATIO, LEVELS
from .mesh_levels import wing_cell_size

# transient results: the fixed Courant number ties dt to the cell size, and the time scheme is
# Euler: first order.  Steady (SIMPLE) results carry no time error: the spatial schemes' second order.
P_FORMAL = 1.0
P_FORMAL_STEADY = 2.0
SAFETY_ASYMPTOTIC, SAFETY_OTHER = 1.25, 3.0
LOADS = ("F", "M") + WIND_COLUMNS           # F, M: |force|, |moment|
RECORD = "gci_family"
STATE_KEYS = ("vehicle", "rpm", "coning_deg", "feather_deg")


def _loads_of(force, moment) -> dict:
    f, m = np.asarray(force, float), np.asarray(moment, float)
    vals = {"F": float(np.linalg.norm(f)), "M": float(np.linalg.norm(m))}
    vals.update(dict(zip(WIND_COLUMNS, map(float, np.concatenate([f, m])))))
    return vals


def _same_state(a: dict, b: dict) -> bool:
    return (str(a["vehicle"]) == str(b["vehicle"]) and not a.get("pivot_r_m") and not b.get("pivot_r_m")
            and all(abs(float(a[k]) - float(b[k])) < 1e-6 for k in STATE_KEYS[1:]))


def level_results(source: Path, level: str) -> list[dict]:
    """[{state keys, status, loads}] of one level's results: a sweep3d results folder
    (<case>/result.json), a folder of those records kept as <case>.json (tables/cfd3d_runs/),
    or a force table."""
    source = Path(source)
    out = []
    if source.suffix == ".csv":
        df, _ = read_table(source)
        for _, r in df.iterrows():
            if r.get("mesh", level) != level:
                continue
            pivot = r.get("pivot_r_m")
            out.append({**{k: r[k] for k in STATE_KEYS}, "pivot_r_m": "" if pd.isna(pivot) else str(pivot),
                        "status": r["status"], "source": str(source),
                        "loads": _loads_of([r[c] for c in WIND_COLUMNS[:3]], [r[c] for c in WIND_COLUMNS[3:]])})
        return out
    for p in sorted(source.glob("*/result.json")) + sorted(source.glob("*.json")):
        try:
            r = json.loads(p.read_text())
            s = r["spec"]
        except (ValueError, KeyError, TypeError, OSError):
            raise InputError(str(p), "<file>", "not a whole case result", "a result.json of sweep3d case") from None
        if s.get("mesh") != level:
            continue
        out.append({**{k: s[k] for k in STATE_KEYS}, "pivot_r_m": s.get("pivot_r_m"), "status": r["status"],
                    "source": str(p), "method": r.get("method", "transient"), "reason": r.get("reason", ""),
                    "loads": _loads_of(r["force_w_N"], r["moment_w_Nm"])})
    return out


def _scale(load: str, loads: dict) -> float:
    return loads["M"] if load.startswith("M") else loads["F"]


def load_gci(load: str, levels: list[str], found: dict[str, dict], p_formal: float = P_FORMAL) -> dict:
    """One load's convergence record over the levels present (coarse to fine in `levels`)."""
    present = [lv for lv in levels if lv in found]
    h = {lv: wing_cell_size(lv) for lv in present}
    vals = {lv: found[lv][load] for lv in present}
    scales = {lv: _scale(load, found[lv]) for lv in present}
    rec = {"values": vals, "h_rel": h, "p": math.nan, "phi_ext": math.nan, "safety": math.nan,
           "method": "none", "asymptotic": None, "oscillatory": None, "gci_level": {}, "note": ""}
    if len(present) < 2:
        rec["note"] = "fewer than two levels: no GCI"
        return rec
    fine, med = present[-1], present[-2]
    r21 = h[med] / h[fine]
    if len(present) >= 3:
        coarse = present[-3]
        g = gci3_h(vals[fine], vals[med], vals[coarse], h[fine], h[med], h[coarse])
        # Celik's order takes |ln|e32/e21||: a diverging load still gets a positive p (gci3_h names it)
        rec.update(p=g.p, oscillatory=bool(g.oscillatory), note=g.note, diverging=bool(g.diverging))
        ok = (not g.oscillatory and not g.diverging and math.isfinite(g.p) and 0.5 * p_formal <= g.p <= 2.0 * p_formal)
        rec["asymptotic"] = bool(ok)
        p, fs = (g.p, SAFETY_ASYMPTOTIC) if ok else (p_formal, SAFETY_OTHER)
        rec["method"] = "three levels, observed order" if ok else "three levels outside the asymptotic range: formal order, Fs 3"
    else:
        p, fs = p_formal, SAFETY_OTHER
        rec["method"] = "two levels: formal order, Fs 3"
    if vals[fine] == vals[med]:
        phi_ext = vals[fine]
    else:
        rp = r21 ** p
        phi_ext = (rp * vals[fine] - vals[med]) / (rp - 1.0)
    rec.update(phi_ext=phi_ext, p_used=p, safety=fs,
               gci_level={lv: fs * abs(phi_ext - vals[lv]) / scales[lv] if scales[lv] > 0 else math.nan
                          for lv in present})
    return rec


def plain_level(banded: str) -> str:
    """The family level a banded level refines the wing of (fam1-band -> fam1)."""
    if banded not in BAND_FAMILY:
        raise InputError("gci", "band_levels", f"level '{banded}'", ", ".join(BAND_FAMILY))
    return FAMILY[BAND_FAMILY.index(banded)]


def _hit(results: list[dict], anchor: dict) -> dict | None:
    """The anchor's result in one level's results (the last one found), failed ones left out."""
    hits = [r for r in results if _same_state(r, anchor) and r["status"] != "failed"]
    return hits[-1] if hits else None


def _source(hit: dict) -> dict:
    return {**{k: hit.get(k, "transient") for k in ("source", "status", "method")}, "reason": hit.get("reason", "")}


def band_change(anchor: dict, found: dict[str, dict], band_results: dict[str, list[dict]]) -> dict:
    """{plain level: {mesh, source..., change: {load: (phi_band - phi_plain) / scale_plain}}} of the
    banded levels that have the anchor, where its plain level has it too."""
    out = {}
    for banded, results in band_results.items():
        plain, hit = plain_level(banded), _hit(results, anchor)
        if hit is None or plain not in found:
            continue
        base = found[plain]
        out[plain] = {"mesh": banded, **_source(hit),
                      "change": {ld: (hit["loads"][ld] - base[ld]) / _scale(ld, base) for ld in LOADS}}
    return out


def family_record(anchors: list[dict], levels: dict[str, Path], band_levels: dict[str, Path] | None = None) -> dict:
    """The GCI record of every anchor over the levels {name: results source}, coarse to fine, and
    the banded levels' changes against their plain levels (band_levels {banded name: source})."""
    names = list(levels)
    h = [wing_cell_size(lv) for lv in names]
    if any(b >= a for a, b in zip(h, h[1:])):
        raise InputError("gci", "levels", f"{names} are not ordered coarse to fine", "the family's levels, coarse first")
    results = {lv: level_results(src, lv) for lv, src in levels.items()}
    for lv in band_levels or {}:
        plain_level(lv)                         # refuses a name that is not a banded level
    band_results = {lv: level_results(src, lv) for lv, src in (band_levels or {}).items()}
    out = []
    for a in anchors:
        found, sources, missing = {}, {}, []
        for lv in names:
            hit = _hit(results[lv], a)
            if hit:
                found[lv] = hit["loads"]
                sources[lv] = _source(hit)
            else:
                missing.append(lv)
        steady = bool(sources) and all(src["method"] == "steady" for src in sources.values())
        p_formal = P_FORMAL_STEADY if steady else P_FORMAL
        # an unconverged level (not periodic, or a SIMPLE solve that cycles) counts, and is named
        unconverged = [lv for lv, src in sources.items() if src["status"] != "ok"]
        out.append({"state": {k: a[k] for k in STATE_KEYS}, "levels": sources, "missing_levels": missing,
                    "unconverged_levels": unconverged,
                    "p_formal": p_formal, "loads": {ld: load_gci(ld, names, found, p_formal) for ld in LOADS},
                    "band": band_change(a, found, band_results)})
    return {"what": "grid convergence of the 3-D CFD over the mesh family at the anchor states; gci_level: "
                    "Fs |phi_ext - phi_k| / (|F| or |M| of level k), a fraction (95 %); band: the banded "
                    "level's change (phi_band - phi_k) / (|F| or |M| of level k)",
            "levels": names, "ratio": FAMILY_RATIO,
            "p_formal": f"per anchor: {P_FORMAL_STEADY:g} if every level's result is steady, else {P_FORMAL:g}",
            "sources": {lv: str(src) for lv, src in levels.items()},
            "band_sources": {lv: str(src) for lv, src in (band_levels or {}).items()},
            "created_utc": _dt.datetime.now(_dt.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ"),
            "anchors": out}


def record_rows(rec: dict) -> list[dict]:
    rows = []
    for a in rec["anchors"]:
        for ld, g in a["loads"].items():
            row = {**a["state"], "load": ld, "missing_levels": " ".join(a["missing_levels"]),
                   "p": g["p"], "phi_ext": g["phi_ext"], "safety": g["safety"], "asymptotic": g["asymptotic"],
                   "oscillatory": g["oscillatory"], "diverging": g.get("diverging"), "method": g["method"],
                   "note": g.get("note", "")}
            for lv in rec["levels"]:
                row[f"{lv}"] = g["values"].get(lv, math.nan)
                row[f"gci_{lv}"] = g["gci_level"].get(lv, math.nan)
            rows.append(row)
    return rows


def to_markdown(rec: dict) -> str:
    lv = rec["levels"]
    head = (["rpm", "feather_deg", "load"] + lv + ["p", "extrapolated"] + [f"GCI {x}" for x in lv]
            + ["asymptotic", "method", "note"])
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in record_rows(rec):
        if r["load"] not in ("F", "Fz_N", "Fx_N", "Mz_Nm"):
            continue
        cells = [f"{r['rpm']:g}", f"{r['feather_deg']:g}", r["load"]] + [f"{r[x]:.4g}" for x in lv]
        cells += [f"{r['p']:.2f}", f"{r['phi_ext']:.4g}"] + [f"{100 * r['gci_' + x]:.1f} %" for x in lv]
        cells += [str(r["asymptotic"]), r["method"], r["note"]]
        lines.append("| " + " | ".join(cells) + " |")
    notes = [f"- {a['state']['rpm']:g} RPM, feather {a['state']['feather_deg']:g} deg: missing "
             + ", ".join(a["missing_levels"]) for a in rec["anchors"] if a["missing_levels"]]
    notes += [f"- {a['state']['rpm']:g} RPM, feather {a['state']['feather_deg']:g} deg: {lv} {a['levels'][lv]['status']} "
              f"({a['levels'][lv]['reason']}): its value enters the GCI, flagged"
              for a in rec["anchors"] for lv in a.get("unconverged_levels", [])]
    band = ["", "The banded levels (the wing's cells one level finer, a band of them 0.1 chord thick and a near "
            "wake one chord long) against their plain levels, (banded - plain) / |F| or |M| of the plain level:", "",
            "| rpm | feather_deg | level | banded | status | F | Fz_N | Fx_N | Mz_Nm |", "|---|---|---|---|---|---|---|---|---|"]
    rows = [f"| {a['state']['rpm']:g} | {a['state']['feather_deg']:g} | {lv} | {b['mesh']} | {b['status']} | "
            + " | ".join(f"{100 * b['change'][ld]:+.1f} %" for ld in ("F", "Fz_N", "Fx_N", "Mz_Nm")) + " |"
            for a in rec["anchors"] for lv, b in a.get("band", {}).items()]
    return ("GCI of each level: Fs |extrapolated - value| / |F| (forces) or |M| (moments) of that level; "
            f"ratio {rec['ratio']}, formal order {rec['p_formal']}.\n\n" + "\n".join(lines) + "\n"
            + ("\n" + "\n".join(notes) + "\n" if notes else "")
            + ("\n".join(band + rows) + "\n" if rows else ""))


def write_record(rec: dict, out: Path) -> list[Path]:
    from ..atomic import write_text
    out = Path(out)
    paths = [out / f"{RECORD}.json", out / f"{RECORD}.csv", out / f"{RECORD}.md"]
    write_text(paths[0], json.dumps(rec, indent=1))
    write_text(paths[1], pd.DataFrame(record_rows(rec)).to_csv(index=False))
    write_text(paths[2], to_markdown(rec))
    return paths


def config_block(cfg: dict) -> tuple[list[dict], dict[str, Path], dict[str, Path]]:
    """Anchors, level sources and banded-level sources (band_levels, {} if none) of the config's
    `gci` block (paths relative to the working folder)."""
    from ..schema import Reader
    r = Reader(cfg, cfg.get("_source", "config"))
    if not r.has("gci"):
        raise InputError(r.source, "gci", "no gci block", "anchors: [...] and levels: {fam1: DIR, ...}")
    g = r.sub("gci")
    g.reject_unknown(("anchors", "levels", "band_levels"))
    anchors = []
    for a in g.items("anchors"):
        a.reject_unknown(STATE_KEYS)
        anchors.append({"vehicle": a.name("vehicle", "samarai"), "rpm": a.number("rpm", 1.0, 20000.0, unit="RPM"),
                        "coning_deg": a.number("coning_deg", -89.0, 89.0, default=0.0, unit="deg"),
                        "feather_deg": a.number("feather_deg", -89.0, 89.0, unit="deg")})
    lv = g.sub("levels")
    lv.reject_unknown([k for k in LEVELS])
    levels = {str(k): Path(lv.string(str(k))) for k in lv.data}
    if not anchors or len(levels) < 2:
        raise InputError(r.source, "gci", f"{len(anchors)} anchors, levels {sorted(levels)}",
                         "at least one anchor and two mesh levels")
    band = {}
    if g.has("band_levels"):
        bl = g.sub("band_levels")
        bl.reject_unknown(BAND_FAMILY)
        band = {str(k): Path(bl.string(str(k))) for k in bl.data}
    return anchors, levels, band


def main(argv=None) -> int:
    from .sweep3d import load_config
    ap = argparse.ArgumentParser(prog="python -m monocopter.cfd3d.gci_family", description=__doc__.split("\n\n")[0])
    ap.add_argument("--config", default=None, help="sweep configuration with a gci block (default config/cfd3d.yaml)")
    ap.add_argument("--level", action="append", default=[], metavar="LEVEL=PATH",
                    help="a level's results folder or force table, instead of the config's (repeat, coarse to fine)")
    ap.add_argument("--out", default="tables/cfd3d")
    a = ap.parse_args(argv)
    try:
        anchors, levels, band = config_block(load_config(a.config))
        if a.level:
            levels = {}
            for item in a.level:
                name, sep, path = item.partition("=")
                if not sep or name not in LEVELS:
                    raise InputError("--level", item, "not LEVEL=PATH", "LEVEL one of " + ", ".join(LEVELS))
                levels[name] = Path(path)
        rec = family_record(anchors, levels, band)
        paths = write_record(rec, Path(a.out))
    except MonocopterError as exc:
        print(f"gci_family: error: {exc}", file=sys.stderr)
        return 2
    sys.stdout.write(to_markdown(rec))
    print("wrote " + ", ".join(map(str, paths)))
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""Each CFD state's numerical uncertainty: the force table's u_* columns (docs/cfd3d.md).

u_F_rel, a fraction of the state's |F| (95 %), is the root-sum-square of
- the mesh level's GCI of |F| at the nearest anchor state of the same vehicle, from the
  mesh-family record (gci_family.json, cfd3d.gci_family), when it has one for this level;
- at that anchor, the change of |F| from the level to its banded level (the wing's cells one
  level finer, with a band and a near wake of them), where the record has one: the error of
  the level's thin shell of wall cells, which the family's GCI does not see (u_band_F_rel;
  the measured change itself, a factor 1: the banded level is not exact either);
- the state's periodicity drift (forces3d.assess: change of the mean force between the
  last two averaging windows, / |F|);
- the window mean's statistical half-width from batch means over its revolutions
  (forces3d.batch_mean_halfwidth) when the window has two or more; with one revolution
  the drift stands for it.
Without a GCI for the level the uncertainty is unknown (NaN): the discretisation error
is the part that can dominate, and nothing else bounds it.  u_<comp>_rel are the same per
component, as fractions of |F| (forces) or |M| (moments), the scales of validate's
relative errors.  The nearest anchor is the one closest in (feather / 10 deg, log2 RPM,
coning / 10 deg).
"""
from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from .force_table import UNCERTAINTY_COLUMNS, WIND_COLUMNS

COMPONENT_COLUMNS = tuple(c for c in UNCERTAINTY_COLUMNS if c[2:-4] in ("Fx", "Fy", "Fz", "Mx", "My", "Mz"))


def read_record(path: Path | None) -> dict | None:
    """The mesh-family GCI record, or None if there is none."""
    if path is None or not Path(path).is_file():
        return None
    from ..errors import TableError
    try:
        rec = json.loads(Path(path).read_text())
        rec["anchors"], rec["levels"]
    except (ValueError, KeyError, TypeError, OSError) as exc:
        raise TableError(f"{path}: not a mesh-family GCI record ({exc}); rerun python -m monocopter.cfd3d.gci_family") from None
    return rec


def _distance(state: dict, anchor: dict) -> float:
    return math.hypot((float(state["feather_deg"]) - float(anchor["feather_deg"])) / 10.0,
                      math.log2(float(state["rpm"]) / float(anchor["rpm"])),
                      (float(state["coning_deg"]) - float(anchor["coning_deg"])) / 10.0)


def nearest_anchor(record: dict | None, state: dict, mesh: str) -> dict | None:
    """The record's anchor nearest the state, of the same vehicle, with a GCI of |F| for `mesh`."""
    if record is None or state.get("pivot_r_m"):
        return None
    usable = [a for a in record["anchors"] if a["state"]["vehicle"] == state["vehicle"]
              and _finite(a["loads"].get("F", {}).get("gci_level", {}).get(mesh))]
    return min(usable, key=lambda a: _distance(state, a["state"]), default=None)


def _finite(x) -> bool:
    return x is not None and isinstance(x, (int, float)) and math.isfinite(x)


def _rss(*parts) -> float:
    """Root-sum-square of the finite parts; NaN if the first (the GCI) is not finite."""
    if not _finite(parts[0]):
        return math.nan
    return math.sqrt(sum(p * p for p in parts if _finite(p)))


def state_uncertainty(result: dict, record: dict | None) -> dict:
    """The u_* columns of one case result (sweep3d result.json)."""
    s = result["spec"]
    out = {c: math.nan for c in UNCERTAINTY_COLUMNS}
    out["u_anchor"] = ""
    if result["status"] == "failed":
        return out
    drift = result.get("drift")
    drift_c = result.get("drift_components") or [drift] * 6      # older results: the force drift for all
    stat = result.get("window_stat_95") or [math.nan] * 7
    stat = [x if _finite(x) else math.nan for x in stat]
    out["u_stat_F_rel"] = stat[0]
    a = nearest_anchor(record, s, s["mesh"])
    if a is None:
        return out
    gci = a["loads"]
    out["u_gci_F_rel"] = gci["F"]["gci_level"][s["mesh"]]
    band = a.get("band", {}).get(s["mesh"], {}).get("change", {})
    out["u_band_F_rel"] = abs(band["F"]) if _finite(band.get("F")) else math.nan
    out["u_F_rel"] = _rss(out["u_gci_F_rel"], out["u_band_F_rel"], drift, stat[0])
    for k, (col, load) in enumerate(zip(COMPONENT_COLUMNS, WIND_COLUMNS)):
        out[col] = _rss(gci.get(load, {}).get("gci_level", {}).get(s["mesh"]), band.get(load), drift_c[k], stat[k + 1])
    st = a["state"]
    out["u_anchor"] = f"{st['vehicle']} {st['rpm']:g} rpm feather {st['feather_deg']:g} coning {st['coning_deg']:g}"
    return out


def level_summary(record: dict | None, mesh: str) -> list[dict]:
    """What a table of this mesh level states of its GCI: per anchor, the level's GCI of |F|
    and |M| (fractions, 95 %), how it was estimated, the levels it rests on, and the change of
    |F| and |M| to the level's banded level (NaN where not measured)."""
    out = []
    for a in (record or {}).get("anchors", []):
        st, loads = a["state"], a["loads"]
        band = a.get("band", {}).get(mesh, {})
        out.append({"anchor": f"{st['vehicle']} {st['rpm']:g} rpm feather {st['feather_deg']:g} coning {st['coning_deg']:g}",
                    "gci_F_rel": loads.get("F", {}).get("gci_level", {}).get(mesh, math.nan),
                    "gci_M_rel": loads.get("M", {}).get("gci_level", {}).get(mesh, math.nan),
                    "method": loads.get("F", {}).get("method", ""),
                    "levels_found": [lv for lv in record["levels"] if lv not in a.get("missing_levels", [])],
                    "band_level": band.get("mesh", ""),
                    "band_F_rel": band.get("change", {}).get("F", math.nan),
                    "band_M_rel": band.get("change", {}).get("M", math.nan)})
    return out


def table_uncertainty(df, col: str = "u_F_rel") -> np.ndarray:
    """A table's uncertainty column as floats (NaN = unknown; absent in older tables)."""
    if col not in df.columns:
        return np.full(len(df), np.nan)
    import pandas as pd
    return pd.to_numeric(df[col], errors="coerce").to_numpy(float)

"""The 3-D CFD force table: cfd3d_<fidelity>.csv and its provenance cfd3d_<fidelity>.json.

The one definition of the format: sweep3d collect writes it, `monocopter
validate` (validate.compare) and the mesh study (mesh_levels) read it here.
CSV columns, in this order (COLUMNS):
- sweep, case, vehicle, rpm, coning_deg, feather_deg, pivot_r_m (blank: the CM,
  else "x y z" [m] in body axes), status (ok | unconverged | failed);
- Fx_N..Mz_Nm: mean loads over the last averaging window, wind frame (z along
  Omega, x = body x projected normal to Omega), moments about the CM;
  Fx_b_N..Mz_b_Nm the same in body axes; NaN on failed rows;
- drift, cells, mesh, solver, revolutions, t_end_s, wall_time_s;
- u_F_rel (the state's numerical uncertainty, a fraction of |F|, 95 %), its parts
  u_gci_F_rel (the level's GCI at the nearest anchor), u_band_F_rel (its banded level's change
  there: the section-mesh part) and u_stat_F_rel (batch means),
  u_Fx_rel..u_Mz_rel per component (fractions of |F| or |M|), u_anchor (which anchor):
  cfd3d.uncertainty defines them.  NaN = unknown; tables written before them read as all NaN.
Provenance keys read back: table (the CSV's file name) and cases ([{case, status,
reason, cells, source}], one per row); vehicles ({name: sha256 of its definition}).
"""
from __future__ import annotations

import csv
import json
from pathlib import Path

import numpy as np
import pandas as pd

from ..errors import InputError, TableError, shown
from ..paths import tables_dir
from ..schema import check_name

COMPONENTS = ("Fx", "Fy", "Fz", "Mx", "My", "Mz")
WIND_COLUMNS = ("Fx_N", "Fy_N", "Fz_N", "Mx_Nm", "My_Nm", "Mz_Nm")
BODY_COLUMNS = ("Fx_b_N", "Fy_b_N", "Fz_b_N", "Mx_b_Nm", "My_b_Nm", "Mz_b_Nm")
STATE_COLUMNS = ("sweep", "case", "vehicle", "rpm", "coning_deg", "feather_deg", "pivot_r_m", "status")
RUN_COLUMNS = ("drift", "cells", "mesh", "solver", "revolutions", "t_end_s", "wall_time_s")
UNCERTAINTY_COLUMNS = ("u_F_rel", "u_gci_F_rel", "u_band_F_rel", "u_stat_F_rel") + tuple(f"u_{c}_rel" for c in COMPONENTS) + ("u_anchor",)
COLUMNS = STATE_COLUMNS + WIND_COLUMNS + BODY_COLUMNS + RUN_COLUMNS + UNCERTAINTY_COLUMNS
STATUSES = ("ok", "unconverged", "failed")
# what a reader needs (older tables may lack the run columns)
REQUIRED = STATE_COLUMNS[:6] + ("status",) + WIND_COLUMNS
NUMERIC = ("rpm", "coning_deg", "feather_deg") + WIND_COLUMNS
FIDELITY_ORDER = ("paper", "default", "coarse", "quick")     # best first


def table_path(folder: str | Path, fidelity: str) -> Path:
    return Path(folder) / f"cfd3d_{fidelity}.csv"


def find_table(fidelity: str | None = None, folder: Path | None = None) -> Path:
    """The table of a fidelity, or the best one shipped (FIDELITY_ORDER)."""
    folder = Path(folder) if folder else tables_dir() / "cfd3d"
    for fid in ([fidelity] if fidelity else FIDELITY_ORDER):
        p = table_path(folder, fid)
        if p.is_file():
            return p
    raise TableError(f"no 3-D CFD table {'for fidelity ' + fidelity if fidelity else ''} in {folder} "
                     f"(expected cfd3d_<{'|'.join(FIDELITY_ORDER)}>.csv)")


def write_table(rows: list[dict], provenance: dict, csv_path: Path) -> tuple[Path, Path]:
    """The CSV (columns COLUMNS, floats to 10 digits) and its provenance JSON beside it."""
    from ..atomic import replace_together, temp_beside
    csv_path = Path(csv_path)
    csv_path.parent.mkdir(parents=True, exist_ok=True)
    json_path = csv_path.with_suffix(".json")
    tmp_csv, tmp_json = temp_beside(csv_path), temp_beside(json_path)
    with open(tmp_csv, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=COLUMNS)
        w.writeheader()
        for row in rows:
            w.writerow({k: (f"{v:.10g}" if isinstance(v, float) else v) for k, v in row.items()})
    tmp_json.write_text(json.dumps({"table": csv_path.name, **provenance}, indent=1))
    replace_together([(tmp_csv, csv_path), (tmp_json, json_path)])   # table and provenance as one
    return csv_path, json_path


def read_table(path: Path) -> tuple[pd.DataFrame, dict]:
    """Read a table and its provenance; check that the two match."""
    path = Path(path)
    prov_path = path.with_suffix(".json")
    if not prov_path.is_file():
        raise TableError(f"{path}: provenance file {prov_path.name} is missing")
    try:
        df = pd.read_csv(path)
        prov = json.loads(prov_path.read_text())
    except (ValueError, OSError) as exc:
        raise TableError(f"{path}: unreadable ({exc})") from None
    missing = [c for c in REQUIRED if c not in df.columns]
    if missing:
        raise TableError(f"{path}: missing columns {missing}")
    for col in NUMERIC:
        num = pd.to_numeric(df[col], errors="coerce")
        bad = num.isna() & df[col].notna()
        if bad.any():
            raise TableError(f"{path}: column '{col}' row {int(np.flatnonzero(bad.to_numpy())[0]) + 2} "
                             "is not a number")
        df[col] = num.astype(float)
    for col in UNCERTAINTY_COLUMNS[:-1]:
        num = pd.to_numeric(df[col], errors="coerce") if col in df.columns else pd.Series(np.nan, index=df.index)
        if col in df.columns and (bad := num.isna() & df[col].notna()).any():
            raise TableError(f"{path}: column '{col}' row {int(np.flatnonzero(bad.to_numpy())[0]) + 2} "
                             "is not a number (a fraction, or empty for unknown)")
        if (num < 0).any():
            raise TableError(f"{path}: column '{col}' row {int(np.flatnonzero((num < 0).to_numpy())[0]) + 2} "
                             "is negative (allowed: a fraction >= 0, or empty for unknown)")
        df[col] = num.astype(float)
    df["u_anchor"] = ["" if pd.isna(x) else str(x) for x in df["u_anchor"]] if "u_anchor" in df.columns else ""
    bad_status = ~df["status"].isin(STATUSES)
    if bad_status.any():
        raise TableError(f"{path}: column 'status' row {int(np.flatnonzero(bad_status.to_numpy())[0]) + 2}: "
                         f"'{shown(df['status'][bad_status].iloc[0])}' (allowed: {', '.join(STATUSES)})")
    for i, name in enumerate(df["vehicle"]):
        try:
            check_name(name, str(path), f"vehicle (row {i + 2})")
        except InputError as exc:
            raise TableError(str(exc)) from None
    if not isinstance(prov, dict):
        raise TableError(f"{path}: provenance {prov_path.name} is not a JSON object")
    if not isinstance(prov.get("cases", []), list) or not all(isinstance(c, dict) and "case" in c
                                                              for c in prov.get("cases", [])):
        raise TableError(f"{path}: provenance {prov_path.name}: 'cases' is not a list of case records")
    if prov.get("table") != path.name or len(prov.get("cases", [])) != len(df):
        raise TableError(f"{path}: provenance {prov_path.name} describes {prov.get('table')!r} with "
                         f"{len(prov.get('cases', []))} cases, the table has {len(df)} rows")
    if set(df["case"]) != {c["case"] for c in prov["cases"]}:
        raise TableError(f"{path}: case names differ from its provenance")
    bad = df[(df["status"] != "failed") & ~np.isfinite(df[list(WIND_COLUMNS)]).all(axis=1)]
    if len(bad):
        raise TableError(f"{path}: non-failed rows without values: {list(bad['case'])}")
    return df, prov

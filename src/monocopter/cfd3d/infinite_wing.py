"""The 3-D mesh's own section: the infinite wing over a ladder of wall resolutions.

    python -m monocopter.cfd3d.translating case --planform infinite --mesh fam1 --alpha 0 --work DIR [--wing-level N] [--layers N]
    python -m monocopter.cfd3d.infinite_wing collect --work DIR --out tables/cfd3d/translating

The vehicle's 75 %-span section extruded through a slab one background cell wide with slip
sides (translating.py, planform "infinite"): the 3-D mesh spec's cells, surface levels and wall
layers, but no tips and no downwash, so its lift coefficient is the section's own on that mesh.
Set beside the 2-D section table at the same Reynolds number (tables/<section>.json) and the
thin-airfoil section (2 pi (alpha - alpha_L0)), it says whether the 3-D mesh's wing is the wing
the blade elements fly on, before any three-dimensional effect enters.  The ladder refines the
wall cell (the family's levels, or one level with a deeper wing surface level) and the layers.
"""
from __future__ import annotations

import argparse
import datetime as _dt
import json
import math
import sys
from pathlib import Path

from ..errors import MonocopterError
from ..vehicle import load_vehicle
from . import translating

UNSETTLED_SPREAD = 0.05     # a SIMPLE lift whose range over the averaging window exceeds this is not settled
COLUMNS = ("level", "alpha_deg", "wall_cell_m", "wall_cell_over_chord", "n_layers", "layers_mean", "layer_thickness_m",
           "cl_cfd", "cd_cfd", "lift_spread", "cl_2d_table", "cl_thin", "cfd_vs_table", "cells", "iterations",
           "cpu_s_solve")


def wall_cell(level: dict, span: float) -> float:
    """[m] the cell at the wing surface of a mesh level (its record): background cell / 2^level."""
    return translating.core_cell(span, int(level["n_core"])) / 2 ** int(level["wing_level"][1])


def results(work: Path, vehicle: str = "samarai") -> list[dict]:
    """The result.json of every infinite-wing case under work, coarsest wall cell first."""
    out = [json.loads(p.read_text()) for p in sorted(Path(work).glob(f"{vehicle}-*-infinite/result.json"))]
    out = [r for r in out if r["spec"].get("planform") == "infinite"]
    if not out:
        raise MonocopterError(f"infinite_wing collect: no {vehicle}-*-infinite/result.json under {work}")
    return out


def rows(res: list[dict], v) -> list[dict]:
    """The table's rows of the cases' results, on vehicle v's section table."""
    hc = translating.hover_condition(v)
    name, table = translating._section(v)
    alpha_l0 = translating.thin_airfoil_zero_lift(name)
    out = []
    for r in res:
        a = math.radians(r["spec"]["alpha_deg"])
        h = wall_cell(r["mesh_level"], hc.span)
        cl_table = float(table.coefficients([a], 0.0, hc.reynolds)[0][0])
        wing = r["layers"]["patches"].get("wing", {})
        out.append({"level": r["mesh_level"]["name"], "alpha_deg": r["spec"]["alpha_deg"], "wall_cell_m": h,
                    "wall_cell_over_chord": h / hc.chord, "n_layers": r["mesh_level"]["n_layers"],
                    "layers_mean": wing.get("layers"), "layer_thickness_m": wing.get("thickness_m"),
                    "cl_cfd": r["CL"], "cd_cfd": r["CD"], "lift_spread": r["lift_spread"], "cl_2d_table": cl_table,
                    "cl_thin": 2 * math.pi * (a - alpha_l0), "cfd_vs_table": r["CL"] / cl_table - 1,
                    "cells": r["cells"], "iterations": r["iterations_run"],
                    "cpu_s_solve": r["cpu_time_s"]["simpleFoam"]})
    return sorted(out, key=lambda x: (x["alpha_deg"], -x["wall_cell_m"], x["n_layers"]))


def collect(work: Path, out: Path, vehicle: str = "samarai") -> tuple[Path, Path, Path]:
    """infinite_wing.csv, .json (provenance, the cases' records) and .png under out."""
    from ..atomic import write_text
    from ..filehash import sha256_file
    from ..tables.registry import table_path
    res = results(work, vehicle)
    v = load_vehicle(vehicle)
    table_rows = rows(res, v)
    out = Path(out)
    csv_path = translating.write_rows_csv(out / "infinite_wing.csv", COLUMNS, table_rows)
    section = translating._section(v)[0]
    prov = {"table": csv_path.name, "made": _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"),
            "command": "python -m monocopter.cfd3d.infinite_wing collect", "vehicle": vehicle,
            "vehicle_sha256": res[0]["vehicle_sha256"], "hover": res[0]["hover"],
            "solver": "simpleFoam (OpenFOAM v1912), laminar, SIMPLEC, linearUpwind (openfoam_cases/wing3d)",
            "geometry": "the 75 %-span section extruded through a slab one background cell wide, slip sides",
            "section_table": f"tables/{section}.json", "section_table_sha256": sha256_file(table_path(section)),
            "cases": [translating.case_record(r, ("mesh_level", "reference_area_m2")) for r in res]}
    json_path = write_text(out / "infinite_wing.json", json.dumps(prov, indent=1))
    return csv_path, json_path, plot(table_rows, out / "infinite_wing.png")


def plot(table_rows: list[dict], path: Path) -> Path:
    """Section lift against the wall cell, per angle of attack, with the table's and the thin airfoil's."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from ..atomic import save_png
    fig, ax = plt.subplots(figsize=(7.2, 4.6))
    for k, a in enumerate(sorted({r["alpha_deg"] for r in table_rows})):
        sel = [r for r in table_rows if r["alpha_deg"] == a]
        col = f"C{k}"
        for settled, face, tag in ((True, col, ""), (False, "none", ", not settled (lift range > 5 %)")):
            pts = [r for r in sel if (r["lift_spread"] <= UNSETTLED_SPREAD) == settled]
            if pts:
                ax.plot([r["wall_cell_over_chord"] for r in pts], [r["cl_cfd"] for r in pts], "o", color=col,
                        markerfacecolor=face, label=f"CFD, alpha {a:g} deg{tag}")
        for r in sel:
            ax.annotate(r["level"], (r["wall_cell_over_chord"], r["cl_cfd"]), fontsize=6, color=col,
                        xytext=(3, 2), textcoords="offset points")
        ax.axhline(sel[0]["cl_2d_table"], color=col, ls="--", lw=1, label=f"2-D table, alpha {a:g} deg")
        ax.axhline(sel[0]["cl_thin"], color=col, ls=":", lw=1, label=f"thin airfoil, alpha {a:g} deg")
    ax.set_xscale("log")
    ax.set_xlabel("wall cell / chord")
    ax.set_ylabel("section lift coefficient")
    ax.set_title("Infinite wing on the 3-D mesh spec")
    ax.legend(fontsize=7)
    fig.tight_layout()
    return save_png(fig, path)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m monocopter.cfd3d.infinite_wing", description=__doc__.split("\n\n")[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    k = sub.add_parser("collect", help="the ladder's table, provenance and plot from the cases' results")
    k.add_argument("--work", type=Path, required=True, help="folder of the cases (translating case --planform infinite)")
    k.add_argument("--out", type=Path, default=Path("tables/cfd3d/translating"))
    k.add_argument("--vehicle", default="samarai")
    a = ap.parse_args(argv)
    try:
        for p in collect(a.work, a.out, a.vehicle):
            print(p)
    except MonocopterError as exc:
        print(f"infinite_wing: error: {exc}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())

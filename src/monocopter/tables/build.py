"""Build a section table from a CFD polar (the step the Snakemake workflow calls).

    python -m monocopter.tables.build --polar POLAR.csv --out tables/<section>.json [--report DIR]

Reads the polar and its JSON sidecar, fits the surrogate (fit.py), computes
the held-out accuracy (accuracy.py), copies the polar and sidecar into
``<out dir>/sources/`` (the table ships with the exact source it was built
from, bound to it by sha256; a later re-collected polar elsewhere does not
invalidate it, it only makes it stale until rebuilt), writes ``<section>.json`` + ``<section>.grid.csv`` (format.py) and,
with --report, the Markdown accuracy report and plots.
"""
from __future__ import annotations

import argparse
import datetime as _dt
import os
import shutil
import sys
from pathlib import Path

import numpy as np

from .. import __version__
from ..filehash import sha256_file
from ..errors import MonocopterError
from . import fit as fitmod
from . import format as fmt
from . import accuracy as rep


def _ship_source(src: Path, out_dir: Path) -> Path:
    dest_dir = out_dir / "sources"
    dest = dest_dir / src.name
    if dest.resolve() != src.resolve():
        dest_dir.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(src, dest)
    return dest


def _grid_error(fit, data, alpha, n: int = 2000) -> dict:
    """Max |Hermite grid - fitted curve| per coefficient over each curve's CFD range plus the blend."""
    from .evaluator import TableSectionModel

    model = TableSectionModel(fit.section, data, alpha[0], alpha[1] - alpha[0], fit.flap_axis, fit.re_axis)
    width = np.radians(fit.settings.blend_width_deg)
    err = dict.fromkeys(fitmod.COEFFS, 0.0)
    for c in fit.curves.values():
        a = np.linspace(c.alpha_lo - width, c.alpha_hi + width, n)
        got = model.coefficients(a, c.flap, c.re)
        for k, name in enumerate(fitmod.COEFFS):
            err[name] = max(err[name], float(np.max(np.abs(got[k] - c.value(name, a, fit.cd90, width, fit.xcp_k)))))
    return err


def build_table(polar_path, out_path, report_dir=None, settings: fitmod.FitSettings | None = None,
                ship_sources: bool = True) -> dict:
    """Fit, check and write a table; returns its metadata."""
    settings = settings or fitmod.FitSettings()
    polar_path, out_path = Path(polar_path), Path(out_path)
    polar = fitmod.read_polar(polar_path)
    if out_path.suffix != ".json":
        raise MonocopterError(f"--out {out_path}: must end in .json (the grid is written beside it)")
    fit = fitmod.fit_polar(polar, settings)
    alpha = fitmod.alpha_grid(settings)
    data = fitmod.grid_data(fit, alpha)
    summary, loo, lfo = rep.accuracy(polar, fit)
    summary["grid_vs_fit_max_error"] = _grid_error(fit, data, alpha)
    out_dir = out_path.parent
    out_dir.mkdir(parents=True, exist_ok=True)
    srcs = [polar.path, polar.sidecar_path]
    if ship_sources:
        srcs = [_ship_source(p, out_dir) for p in srcs]
    sources = [{"role": role, "path": os.path.relpath(p.resolve(), out_dir.resolve()),
                "original": str(orig), "sha256": sha256_file(p)}
               for role, p, orig in zip(("polar", "polar-sidecar"), srcs, (polar.path, polar.sidecar_path))]
    width = settings.blend_width_deg
    curves = []
    for (i, j), c in sorted(fit.curves.items()):
        a_m, a_p = rep.stall_angles(c)
        curves.append({"re": c.re, "flap_deg": float(np.degrees(c.flap)), "n_points": c.n_points,
                       "cfd_alpha_deg": [float(np.degrees(c.alpha_lo)), float(np.degrees(c.alpha_hi))],
                       "plate_beyond_alpha_deg": [float(np.degrees(c.alpha_lo)) - width,
                                                  float(np.degrees(c.alpha_hi)) + width],
                       "stall_alpha_deg": [None if a_m is None else float(np.degrees(a_m)),
                                           None if a_p is None else float(np.degrees(a_p))],
                       "cd0_plate": c.cd0,
                       **({"increment_over": {"re": c.base.re, "flap_deg": float(np.degrees(c.base.flap))},
                           "increment_alpha_deg": [float(np.degrees(x)) for x in c.points_alpha]}
                          if isinstance(c, fitmod.IncrementCurve) else {})})
    sc = polar.sidecar
    meta = {
        "section": polar.section,
        "created": _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"),
        "generator": f"monocopter {__version__} monocopter.tables.build",
        "units": "angles in degrees in this file and the grid (radians in code); slopes per radian; "
                 "cm about the quarter chord, positive nose-up; flap positive trailing edge down",
        "ranges": {"alpha_deg": [-180.0, 180.0],
                   "flap_deg": [float(np.degrees(fit.flap_axis[0])), float(np.degrees(fit.flap_axis[-1]))],
                   "re": [float(fit.re_axis[0]), float(fit.re_axis[-1])],
                   "outside": "flap and Re are clamped to these ranges; alpha is 360 deg periodic",
                   "curves": curves},
        "fit": {"method": "cubic smoothing spline in alpha per (Re, flap) curve (scipy make_smoothing_spline), "
                          "C1 blend into a flat-plate normal-force model; a sweep of 3-4 alphas is its base curve "
                          "plus a least-squares straight line in alpha (increment_over); evaluator: cubic Hermite in alpha, "
                          "linear in flap and ln(Re)",
                "settings": settings.to_dict(), "cd90": fit.cd90, "cd90_source": fit.cd90_source,
                "xcp_k": fit.xcp_k, "xcp_source": fit.xcp_source,
                "smoothing_lambda": [{"re": c.re, "flap_deg": float(np.degrees(c.flap)), **c.lam}
                                     for _, c in sorted(fit.curves.items())],
                "filled_curves": [{"re": r, "flap_deg": f, "interpolated_in": how} for r, f, how in fit.filled],
                "dropped_curves": [{"re": r, "flap_deg": f, "valid_points": n} for r, f, n in fit.extra["dropped"]],
                "points_used": int(polar.alpha.size), "rows_failed_excluded": polar.n_failed,
                "rows_unsteady_used": polar.n_unsteady, "mesh_level": polar.mesh_level,
                "rows_other_mesh_levels_unused": polar.n_other_mesh},
        "accuracy": summary,
        "sources": sources,
        "polar_provenance": {k: sc.get(k) for k in ("format", "created", "openfoam_version", "mesh", "settings")},
    }
    fmt.write_table(out_path, meta, fit.re_axis, fit.flap_axis, alpha, data)
    model = fmt.load_table(out_path, section=polar.section)      # the written files must load
    if report_dir is not None:
        rep.write_report(report_dir, model, polar, fit, summary, loo, lfo)
    return model.meta


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python -m monocopter.tables.build", description=__doc__.split("\n\n")[0])
    p.add_argument("--polar", required=True, help="monocopter-polar/1 CSV (its JSON sidecar beside it)")
    p.add_argument("--out", required=True, help="table metadata path, tables/<section>.json")
    p.add_argument("--report", default=None, help="directory for the Markdown accuracy report and plots")
    d = fitmod.FitSettings()
    p.add_argument("--smoothing", default=d.smoothing,
                   help="'loo' (leave-one-out choice per curve, default), 'gcv', or a fixed spline penalty")
    p.add_argument("--blend-width-deg", type=float, default=d.blend_width_deg)
    p.add_argument("--alpha-step-deg", type=float, default=d.alpha_step_deg)
    p.add_argument("--cd90", type=float, default=None, help="flat-plate C_D at 90 deg (default: CFD or 1.98)")
    p.add_argument("--weights", choices=("equal", "rms"), default=d.weights,
                   help="point weights: equal (default) or 1/sigma^2 from the unsteady rms and periods averaged")
    a = p.parse_args(argv)
    smoothing = a.smoothing if a.smoothing in ("gcv", "loo") else float(a.smoothing)
    settings = fitmod.FitSettings(smoothing=smoothing, blend_width_deg=a.blend_width_deg,
                                  alpha_step_deg=a.alpha_step_deg, cd90=a.cd90, weights=a.weights)
    try:
        meta = build_table(a.polar, a.out, a.report, settings)
    except MonocopterError as exc:
        print(f"monocopter.tables.build: error: {exc}", file=sys.stderr)
        return 2
    s = meta["accuracy"]["leave_one_out"]
    print(f"wrote {a.out} ({meta['section']}, {meta['grid']['rows']} grid rows); leave-one-out attached: "
          f"cl max {s['cl']['attached'].get('max', float('nan')):.4f}, "
          f"cd within target {100 * s['cd']['attached'].get('within_target', float('nan')):.0f} %")
    return 0


if __name__ == "__main__":
    sys.exit(main())

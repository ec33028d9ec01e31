"""Command line for 2-D section sweeps (the Snakemake workflow calls these; docs/cfd2d.md).

    python -m monocopter.cfd2d.sweep2d case    --section S --re RE --flap F --alpha A [--level L] [--fidelity NAME] [--out DIR]
    python -m monocopter.cfd2d.sweep2d list    [--fidelity NAME] [--gci] [--format args|names|json]
    python -m monocopter.cfd2d.sweep2d sweep   [--fidelity NAME] [--gci] [--out DIR]          (sequential, resumable)
    python -m monocopter.cfd2d.sweep2d reanalyse [--out DIR]                                  (averages from stored histories)
    python -m monocopter.cfd2d.sweep2d export  [--out DIR] --to FOLDER                        (compact per-case records for git)
    python -m monocopter.cfd2d.sweep2d envelope                                               (Re, alphas, flaps from the vehicle)
    python -m monocopter.cfd2d.sweep2d extend  [--gci-only] [--jobs N]                        (run cases over tolerance longer)
    python -m monocopter.cfd2d.sweep2d restore [--out DIR] --from FOLDER                     (records back as results: resume)
    python -m monocopter.cfd2d.sweep2d cost    --records FOLDER [--fidelity-levels ...]       (wall time from measured CPU)
    python -m monocopter.cfd2d.sweep2d validate --experiment CSV --run LABEL=FOLDER --outdir DIR
    python -m monocopter.cfd2d.sweep2d collect [--out DIR] [--section S] [--level L] --table CSV
    python -m monocopter.cfd2d.sweep2d plot    --table CSV [--outdir DIR] [--no-compare]
    python -m monocopter.cfd2d.sweep2d gci     [--out DIR] [--report MD]

One ``case`` call = one case: it writes the OpenFOAM case to DIR/cases/NAME and its result
to DIR/results/NAME.json (status converged/unsteady/failed, never an exception for solver
trouble), and skips work whose result already exists (``--force`` to redo).
"""
from __future__ import annotations

import argparse
import json
import sys
import time
from dataclasses import asdict, fields
from pathlib import Path

from ..errors import InputError
from ..paths import config_dir, project_root
from ..progress import Progress
from ..workflow_config import RE_RANGE

DEFAULT_CONFIG = "cfd2d.yaml"


# ---------------------------------------------------------------- configuration

def load_config(path: str | Path | None = None) -> dict:
    from ..workflow_config import load_cfd2d_config
    return load_cfd2d_config(Path(path) if path else config_dir() / DEFAULT_CONFIG)


def _dataclass_from(cls, values: dict, source: str, field_name: str, base=None):
    names = {f.name for f in fields(cls)}
    unknown = set(values) - names
    if unknown:
        raise InputError(source, field_name, f"unknown keys {sorted(unknown)}", ", ".join(sorted(names)))
    for f in fields(cls):       # YAML reads e.g. 1.0e9 (no exponent sign) as a string
        v = values.get(f.name)
        if f.type in ("float", "int") and v is not None and (isinstance(v, (str, bool)) or not isinstance(v, (int, float))):
            raise InputError(source, f"{field_name}.{f.name}", f"{v!r} is not a number", "a number (e.g. 1.0e+9)")
    merged = {**(asdict(base) if base is not None else {}), **values}
    return cls(**merged)


def fidelity_settings(cfg: dict, fidelity: str, source: str = DEFAULT_CONFIG, study: str | None = None):
    """(sweep dict, SolverSettings, RunControl, hinge_x) of a fidelity level.

    ``study="gci"``: the ``solver`` and ``run`` keys of the config's ``gci`` block override the
    fidelity's (the grid study needs longer records than a sweep).
    """
    from .case2d import SolverSettings
    from .mesh2d import MeshSpec
    from .run2d import RunControl

    levels = cfg.get("fidelity", {})
    if fidelity not in levels:
        raise InputError(source, "fidelity", f"unknown level '{fidelity}'", ", ".join(levels))
    fid = levels[fidelity]
    common = cfg.get("common", {})
    mesh = _dataclass_from(MeshSpec, {**common.get("mesh", {}), **fid.get("mesh", {})}, source,
                           f"fidelity.{fidelity}.mesh")
    over = cfg.get(study, {}) if study else {}
    solver_vals = {**common.get("solver", {}), **fid.get("solver", {}), **over.get("solver", {})}
    settings = _dataclass_from(SolverSettings, solver_vals, source, f"fidelity.{fidelity}.solver")
    settings = SolverSettings(**{**{f.name: getattr(settings, f.name) for f in fields(settings)}, "mesh": mesh})
    ctl = _dataclass_from(RunControl, {**fid.get("run", {}), **over.get("run", {})}, source,
                          f"{study}.run" if study else f"fidelity.{fidelity}.run")
    return fid, settings, ctl, float(common.get("hinge_x", 0.75))


ENVELOPE_KEYS = ("re", "alphas_deg", "flaps_deg")


def envelope_of(cfg: dict, source: str = DEFAULT_CONFIG):
    """The vehicle envelope named by the config's ``envelope`` block (cfd2d/envelope.py)."""
    from ..vehicle.loader import load_vehicle
    from .envelope import vehicle_envelope
    env = cfg.get("envelope")
    if not env or "vehicle" not in env:
        raise InputError(source, "envelope.vehicle", "missing", "a vehicle name or file (config/vehicles)")
    unknown = set(env) - {"vehicle", "rpm", "margin", "max_ratio"}
    if unknown:
        raise InputError(source, "envelope", f"unknown keys {sorted(unknown)}", "vehicle, rpm, margin, max_ratio")
    return vehicle_envelope(load_vehicle(env["vehicle"]), env.get("rpm"), float(env.get("margin", 0.25)),
                            max_ratio=float(env.get("max_ratio", 2.2)))


def sweep_axes(cfg: dict, fidelity: str, source: str = DEFAULT_CONFIG) -> dict:
    """re, alphas_deg and flaps_deg of a level; the value ``envelope`` takes them from the vehicle.
    A level's optional ``extra`` list adds sub-sweeps (each with its own re, alphas_deg, flaps_deg)."""
    return _envelope_axes(cfg, cfg["fidelity"][fidelity], source)


def _envelope_axes(cfg: dict, fid: dict, source: str = DEFAULT_CONFIG) -> dict:
    env = None
    out = {}
    for key in ENVELOPE_KEYS:
        if fid[key] == "envelope":
            env = env or envelope_of(cfg, source)
            out[key] = env.as_config()[key]
        else:
            out[key] = fid[key]
    return out


def sweep_cases(cfg: dict, fidelity: str, with_gci: bool = False) -> list[dict]:
    """All cases of a fidelity level (flap 0 first, then the other flaps, then the GCI levels)."""
    fid, _, _, hinge = fidelity_settings(cfg, fidelity)
    blocks = [sweep_axes(cfg, fidelity)] + [_envelope_axes(cfg, x) for x in fid.get("extra", [])]
    out = []
    for axes in blocks:
        flaps = sorted(axes["flaps_deg"], key=lambda f: (f != 0, abs(f), -f))
        for sec in fid["sections"]:
            for re_ in axes["re"]:
                for flap in flaps:
                    for a in axes["alphas_deg"]:
                        c = dict(section=sec, re=float(re_), flap_deg=float(flap), alpha_deg=float(a),
                                 mesh_level=int(fid["mesh_level"]), hinge_x=hinge)
                        if c not in out:
                            out.append(c)
    if with_gci:
        out += gci_cases(cfg, exclude=out)
    return out


def gci_cases(cfg: dict, exclude: list[dict] = ()) -> list[dict]:
    g = cfg["gci"]
    hinge = float(cfg.get("common", {}).get("hinge_x", 0.75))
    out = []
    runs = [(p, lvl) for p in g["points"] for lvl in g["levels"]]
    runs += [(c, c["level"]) for c in g.get("checks", [])]     # a finer level at a few points, last
    for p, lvl in runs:
        c = dict(section=g["section"], re=float(g["re"]), flap_deg=float(p["flap_deg"]),
                 alpha_deg=float(p["alpha_deg"]), mesh_level=int(lvl), hinge_x=hinge)
        if c not in exclude and c not in out:
            out.append(c)
    return out


def default_out(fidelity: str, gci_only: bool = False) -> Path:
    """Results folder: one per fidelity level; the GCI study (its own run control) has its own."""
    return project_root() / "results" / "cfd2d" / ("gci" if gci_only else fidelity)


# ---------------------------------------------------------------- commands

def run_one(case: dict, fidelity: str, out: Path, cfg: dict, force: bool = False, study: str | None = None) -> dict:
    """Run (or reuse) one case; returns its result dict (``study="gci"``: the GCI run control)."""
    from .case2d import CaseSpec
    from .run2d import read_cached_result, run_case, write_result

    spec = CaseSpec(**case)
    result_file = out / "results" / f"{spec.name}.json"
    if result_file.exists() and not force:
        cached = read_cached_result(result_file, spec.name)
        if cached is not None:
            return cached
        print(f"{result_file}: stored result unreadable or incomplete; rerunning the case", file=sys.stderr)
    _, settings, ctl, _ = fidelity_settings(cfg, fidelity, study=study)
    res = run_case(out / "cases" / spec.name, spec, settings, ctl, out / "meshes")
    res.notes.append(f"fidelity {fidelity}{'; ' + study + ' study' if study else ''}; solver settings {asdict(settings)}; run control {asdict(ctl)}")
    write_result(res, result_file)
    return res.to_json()


def _summary(r: dict) -> str:
    def f(x):
        return "nan" if x is None else f"{x:.4f}"
    return (f"{r['case']}: {r['status']} cl={f(r['cl'])} cd={f(r['cd'])} cm={f(r['cm'])} "
            f"solver={r['solver']} wall={r['wall_s'].get('total')}s cpu={r.get('cpu_s', {}).get('total')}s "
            f"{r.get('reason') or ''}")


def cmd_case(args) -> int:
    cfg = load_config(args.config)
    fid, _, _, hinge = fidelity_settings(cfg, args.fidelity)
    level = fid["mesh_level"] if args.level is None else args.level
    if not 0 <= level <= 4:
        raise InputError("--level", "level", f"{level}", "0..4")
    if not RE_RANGE[0] <= args.re <= RE_RANGE[1]:
        raise InputError("--re", "re", f"{args.re}", f"{RE_RANGE[0]:g}..{RE_RANGE[1]:g}")
    if not -180 <= args.alpha <= 180:
        raise InputError("--alpha", "alpha", f"{args.alpha} deg", "-180..180 deg")
    if not -45 <= args.flap <= 45:
        raise InputError("--flap", "flap", f"{args.flap} deg", "-45..45 deg")
    from ..sections.catalog import SECTION_NAME_HELP, parse_section_name
    try:
        parse_section_name(args.section)
    except ValueError as exc:
        raise InputError("--section", "section", str(exc), SECTION_NAME_HELP) from exc
    case = dict(section=args.section, re=float(args.re), flap_deg=float(args.flap),
                alpha_deg=float(args.alpha), mesh_level=int(level), hinge_x=hinge)
    out = Path(args.out) if args.out else default_out(args.fidelity)
    print(_summary(run_one(case, args.fidelity, out, cfg, args.force)))
    return 0


def cmd_list(args) -> int:
    cfg = load_config(args.config)
    cases = gci_cases(cfg) if args.gci_only else sweep_cases(cfg, args.fidelity, args.gci)
    from .case2d import CaseSpec
    for c in cases:
        if args.format == "json":
            print(json.dumps(c))
        elif args.format == "names":
            print(CaseSpec(**c).name)
        else:
            print(f"--section {c['section']} --re {c['re']:g} --flap {c['flap_deg']:g} "
                  f"--alpha {c['alpha_deg']:g} --level {c['mesh_level']}")
    return 0


def cmd_sweep(args) -> int:
    """Run the cases, ``--jobs`` at a time (one core each); finished results are reused."""
    from concurrent.futures import ProcessPoolExecutor, as_completed
    cfg = load_config(args.config)
    out = Path(args.out) if args.out else default_out(args.fidelity, args.gci_only)
    if args.gci_only:
        jobs = [(c, "gci") for c in gci_cases(cfg)]
    else:
        base = sweep_cases(cfg, args.fidelity)
        jobs = [(c, None) for c in base] + ([(c, "gci") for c in gci_cases(cfg, exclude=base)] if args.gci else [])
    if args.jobs < 1:
        raise InputError("--jobs", "jobs", str(args.jobs), ">= 1")
    t0 = time.monotonic()
    with Progress(len(jobs), desc="2-D sweep", unit="case") as bar, ProcessPoolExecutor(max_workers=args.jobs) as pool:
        futures = [pool.submit(run_one, c, args.fidelity, out, cfg, args.force, study) for c, study in jobs]
        for i, fut in enumerate(as_completed(futures), 1):
            bar.say(f"[{i}/{len(jobs)} {time.monotonic() - t0:7.0f}s] {_summary(fut.result())}")
            bar.advance()
    return 0


def cmd_reanalyse(args) -> int:
    from .run2d import reanalyse_result, write_result_dict
    cfg = load_config(args.config)
    _, _, ctl, _ = fidelity_settings(cfg, args.fidelity, study="gci" if args.gci_only else None)
    out = Path(args.out) if args.out else default_out(args.fidelity, args.gci_only)
    for f in sorted((out / "results").glob("*.json")):
        r = json.loads(f.read_text())
        before = (r["status"], r["cl"])
        r = reanalyse_result(r, out / "cases" / r["case"], ctl)
        write_result_dict(r, f)
        print(f"{r['case']}: {before} -> {(r['status'], r['cl'])}")
    return 0


def _extend_one(result_file: Path, case_dir: Path, ctl) -> dict:
    from .run2d import extend_case, write_result_dict
    r = extend_case(json.loads(result_file.read_text()), case_dir, ctl)
    write_result_dict(r, result_file)
    return r


def cmd_extend(args) -> int:
    """Continue every unsteady case whose means are over tolerance (results written before the
    tolerance existed, or a raised pimple_t_max)."""
    from concurrent.futures import ProcessPoolExecutor
    cfg = load_config(args.config)
    _, _, ctl, _ = fidelity_settings(cfg, args.fidelity, study="gci" if args.gci_only else None)
    out = Path(args.out) if args.out else default_out(args.fidelity, args.gci_only)
    todo = []
    for f in sorted((out / "results").glob("*.json")):
        r = json.loads(f.read_text())
        if r.get("status") == "unsteady" and r.get("within_tolerance") is False:
            todo.append((f, out / "cases" / r["case"]))
    with ProcessPoolExecutor(max_workers=max(1, args.jobs)) as pool:
        for r in pool.map(_extend_one, [f for f, _ in todo], [d for _, d in todo], [ctl] * len(todo)):
            print(_summary(r), f"within tolerance {r.get('within_tolerance')}", flush=True)
    return 0


def cmd_export(args) -> int:
    from .run_records import export_records
    out = Path(args.out) if args.out else default_out(args.fidelity, args.gci_only)
    for p in export_records(out / "results", Path(args.to)):
        print(p)
    return 0


def cmd_restore(args) -> int:
    from ..paths import shown_path
    from .run_records import restore_records
    out = Path(args.out) if args.out else default_out(args.fidelity, args.gci_only)
    src = Path(args.records)
    if not src.is_dir():
        raise InputError("--from", "records", args.records, "an existing folder of compact records")
    written, kept = restore_records(src, out / "results", shown=shown_path)
    print(f"{len(written)} results restored into {out / 'results'}, {len(kept)} already there")
    return 0


def cmd_envelope(args) -> int:
    import yaml
    cfg = load_config(args.config)
    e = envelope_of(cfg)
    print(f"hover {e.rpm:g} RPM: Re {e.re_root:.0f} at the root, {e.re_tip:.0f} at the tip")
    print(yaml.safe_dump(e.as_config(), default_flow_style=None, sort_keys=False), end="")
    return 0


def cmd_validate(args) -> int:
    from .gci_study import load_by_key
    from .validation import compare, error_summary, markdown, plot, read_measured
    meas = read_measured(Path(args.experiment))
    methods = {}
    for item in args.run:
        label, sep, folder = item.partition("=")
        if not sep or not Path(folder).is_dir():
            raise InputError("--run", "run", item, "LABEL=FOLDER with an existing folder of results or records")
        methods[label] = list(load_by_key(Path(folder)).values())
    table = compare(meas, methods)
    lo, hi = args.alpha_range
    summary = error_summary(table, (lo, hi))
    outdir = Path(args.outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    stem = Path(args.experiment).stem
    table.to_csv(outdir / f"{stem}_comparison.csv", index=False, float_format="%.5g")
    (outdir / f"{stem}_comparison.md").write_text(markdown(table, summary, (lo, hi)))
    print(plot(meas, table, outdir / f"{stem}_comparison.png", args.title or stem))
    print(summary.to_string(index=False))
    return 0


def cmd_cost(args) -> int:
    from .cost import case_cpu, cpu_by_level, rates_by_level, wall_hours
    cfg = load_config(args.config)
    folders = [Path(f) for f in args.records]
    per, rates = cpu_by_level(folders), rates_by_level(folders)
    print("level  cases  mean CPU [s]  median  max   SIMPLE [s/case]  PIMPLE [s per c/U]")
    for lvl, c in per.items():
        r = rates[lvl]
        print(f"{lvl:5d}  {c['cases']:5d}  {c['mean_s']:12.0f}  {c['median_s']:6.0f}  {c['max_s']:4.0f}"
              f"   {r['simple_s']:15.0f}  {r['pimple_s_per_t']:18.1f}")
    for fid in args.fidelity_levels or list(cfg["fidelity"]):
        cases = sweep_cases(cfg, fid)
        lvl = cases[0]["mesh_level"] if cases else None
        if lvl in rates:
            _, _, ctl, _ = fidelity_settings(cfg, fid)
            per_case = case_cpu(rates[lvl], ctl.pimple_t_max)
            print(f"{fid}: {len(cases)} cases at level {lvl}, up to {ctl.pimple_t_max:g} c/U each "
                  f"({per_case:.0f} CPU s): {wall_hours(len(cases), per_case, args.cores):.2f} h on {args.cores} cores")
    return 0


def cmd_collect(args) -> int:
    from .collect import collect
    out = Path(args.out) if args.out else default_out(args.fidelity)
    paths = collect(out, Path(args.table) if args.table else None, section=args.section,
                    level=args.level, fidelity=args.fidelity, config_path=args.config)
    for p in paths:
        print(p)
    return 0


def cmd_plot(args) -> int:
    from .plots import plot_polar
    for p in plot_polar(Path(args.table), Path(args.outdir) if args.outdir else None,
                        compare=not args.no_compare):
        print(p)
    return 0


def cmd_gci(args) -> int:
    from .gci_study import load_by_key, study, write_report
    cfg = load_config(args.config)
    out = Path(args.out) if args.out else default_out(args.fidelity, gci_only=True)
    results = Path(args.results) if args.results else out / "results"
    report = Path(args.report) if args.report else out / "gci.md"
    print(write_report(study(load_by_key(results), cfg["gci"]), cfg["gci"], report))
    return 0


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="python -m monocopter.cfd2d.sweep2d",
                                description="2-D section CFD sweeps in OpenFOAM (docs/cfd2d.md)")
    p.add_argument("--config", help="sweep settings (default config/cfd2d.yaml)")
    sub = p.add_subparsers(dest="cmd", required=True)

    def common(sp, out=True):
        sp.add_argument("--fidelity", default="default", help="quick | default | paper (config levels)")
        if out:
            sp.add_argument("--out", help="results folder (default results/cfd2d/FIDELITY)")

    sp = sub.add_parser("case", help="run one case")
    common(sp)
    sp.add_argument("--section", required=True)
    sp.add_argument("--re", type=float, required=True)
    sp.add_argument("--flap", type=float, default=0.0, help="flap deflection [deg], positive TE down")
    sp.add_argument("--alpha", type=float, required=True, help="angle of attack [deg], positive nose-up")
    sp.add_argument("--level", type=int, help="mesh level 0..2 (default: the fidelity's)")
    sp.add_argument("--force", action="store_true", help="rerun even if the result exists")
    sp.set_defaults(func=cmd_case)

    sp = sub.add_parser("list", help="print the cases of a fidelity level")
    common(sp, out=False)
    sp.add_argument("--gci", action="store_true", help="include the GCI points (levels 0-2)")
    sp.add_argument("--gci-only", action="store_true", help="only the GCI points")
    sp.add_argument("--format", choices=["args", "names", "json"], default="args")
    sp.set_defaults(func=cmd_list)

    sp = sub.add_parser("sweep", help="run all cases of a fidelity level one after another")
    common(sp)
    sp.add_argument("--gci", action="store_true", help="also run the GCI points (with the gci run control)")
    sp.add_argument("--gci-only", action="store_true",
                    help="only the GCI points (default --out results/cfd2d/gci)")
    sp.add_argument("--jobs", type=int, default=1, help="cases run at the same time (one core each)")
    sp.add_argument("--force", action="store_true")
    sp.set_defaults(func=cmd_sweep)

    sp = sub.add_parser("reanalyse", help="recompute PIMPLE averages from the stored force histories")
    common(sp)
    sp.add_argument("--gci-only", action="store_true", help="the GCI study's results (its run control)")
    sp.set_defaults(func=cmd_reanalyse)

    sp = sub.add_parser("extend", help="run unsteady cases over the averaging tolerance longer")
    common(sp)
    sp.add_argument("--gci-only", action="store_true", help="the GCI study's results (its run control)")
    sp.add_argument("--jobs", type=int, default=1)
    sp.set_defaults(func=cmd_extend)

    sp = sub.add_parser("export", help="compact per-case records (for git) from a results folder")
    common(sp)
    sp.add_argument("--gci-only", action="store_true", help="the GCI study's results folder")
    sp.add_argument("--to", required=True, help="destination folder, e.g. tables/cfd2d_runs/gci")
    sp.set_defaults(func=cmd_export)

    sp = sub.add_parser("restore", help="put committed records back as results (resume after a new checkout)")
    common(sp)
    sp.add_argument("--gci-only", action="store_true", help="the GCI study's results folder")
    sp.add_argument("--from", dest="records", required=True, help="folder of records, e.g. tables/cfd2d_runs/default")
    sp.set_defaults(func=cmd_restore)

    sp = sub.add_parser("envelope", help="Re, alphas and flaps the config's vehicle needs (its hover RPM)")
    sp.set_defaults(func=cmd_envelope)

    sp = sub.add_parser("validate", help="CFD polars against a measured one (table, errors, plot)")
    sp.add_argument("--experiment", required=True, help="measured polar CSV (alpha_deg, cl, cd, cm)")
    sp.add_argument("--run", action="append", required=True, help="LABEL=FOLDER of results or records (repeat)")
    sp.add_argument("--alpha-range", type=float, nargs=2, default=(-3.0, 9.0),
                    help="angles of the error summary [deg] (the attached range)")
    sp.add_argument("--outdir", required=True)
    sp.add_argument("--title")
    sp.set_defaults(func=cmd_validate)

    sp = sub.add_parser("cost", help="wall time of the fidelity levels from measured CPU per case")
    sp.add_argument("--records", action="append", required=True, help="folder of compact records (repeat)")
    sp.add_argument("--fidelity-levels", nargs="*", help="levels to estimate (default: all)")
    sp.add_argument("--cores", type=int, default=2)
    sp.set_defaults(func=cmd_cost)

    sp = sub.add_parser("collect", help="merge per-case results into polar tables")
    common(sp)
    sp.add_argument("--table", help="output CSV (default OUT/polar_SECTION_LLEVEL.csv)")
    sp.add_argument("--section", help="only this section")
    sp.add_argument("--level", type=int, help="only this mesh level (default: the fidelity's)")
    sp.set_defaults(func=cmd_collect)

    sp = sub.add_parser("plot", help="plot a polar table (and compare with NeuralFoil/XFOIL)")
    sp.add_argument("--table", required=True)
    sp.add_argument("--outdir", help="default: next to the table, folder TABLESTEM_plots")
    sp.add_argument("--no-compare", action="store_true")
    sp.set_defaults(func=cmd_plot)

    sp = sub.add_parser("gci", help="grid-convergence report from the GCI points' results")
    common(sp)
    sp.add_argument("--report", help="output Markdown (default OUT/gci.md; a .json beside it)")
    sp.add_argument("--results", help="folder of result JSON or compact records (default OUT/results), "
                                      "e.g. tables/cfd2d_runs/gci")
    sp.set_defaults(func=cmd_gci)
    return p


def main(argv: list[str] | None = None) -> int:
    from ..errors import MonocopterError
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except MonocopterError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())

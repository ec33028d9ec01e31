"""``monocopter calibrate [--table T] [--inflow I] [--out FILE]``: fit the reduced-order model to
the 3-D CFD force table (monocopter.calibrate) and write tables/calibration/<vehicle>.json.

Prints, per state and load, the error relative to the CFD load before calibration, with the
physical correction alone and with the GP's residual added, then the RMS of each over the
training states, the table's other states and the cross-validation splits.
"""
from __future__ import annotations

from ._common import add_quasi_steady_inflow_arg, add_vehicle_arg, print_json


def register(sub) -> None:
    p = sub.add_parser("calibrate", help="fit the blade-element model to the 3-D CFD table (correction + GP)")
    add_vehicle_arg(p)
    p.add_argument("--table", default=None, help="a CFD table CSV (default: the best shipped one)")
    add_quasi_steady_inflow_arg(p)
    p.add_argument("--out", default=None, metavar="FILE",
                   help="the record to write (default tables/calibration/<vehicle>.json)")
    p.add_argument("--no-crossval", action="store_true",
                   help="skip leave-one-state-out and the held-out sweeps (faster)")
    p.add_argument("--jobs", type=int, default=None, metavar="N",
                   help="processes for the cross-validation's fits (default: every core this process may use)")
    p.add_argument("--json", action="store_true", help="print the record as JSON instead of the tables")
    p.set_defaults(func=run)


def run(args) -> int:
    from pathlib import Path

    from ..atomic import check_writable_folder
    from ..calibrate.fit import fit
    from ..calibrate.record import write_record
    from ..cfd3d.force_table import find_table
    from ..errors import InputError
    from ..interrupts import safe_interrupts
    from ..paths import tables_dir
    from ..vehicle import load_vehicle

    if args.jobs is not None and args.jobs < 1:
        raise InputError("calibrate", "--jobs", str(args.jobs), ">= 1")
    v = load_vehicle(args.vehicle)
    out = Path(args.out) if args.out else tables_dir() / "calibration" / f"{v.name}.json"
    check_writable_folder(out.parent, "--out")
    table = Path(args.table) if args.table else find_table()
    with safe_interrupts():
        rec = fit(table, v, args.inflow, crossval=not args.no_crossval, jobs=args.jobs)
    write_record(rec, out)
    if args.json:
        print_json(rec)
        return 0
    print_report(rec)
    print(f"wrote {out}")
    return 0


def _line(r) -> str:
    from ..calibrate.states import LOADS
    cells = [f"{100 * r[f'{c}_before_relerr']:+6.1f} {100 * r[f'{c}_correction_relerr']:+6.1f} "
             f"{100 * r[f'{c}_calibrated_relerr']:+6.1f}±{200 * r[f'{c}_std_rel']:<5.1f}" for c in LOADS]
    flag = "  OUTSIDE: " + r["outside_box"] if r["outside_box"] else ""
    u = r.get("u_cfd", "unknown")
    u = f"{100 * u:6.1f}" if isinstance(u, (int, float)) else f"{u:>7}"
    return (f"{r['case']:>11} {r['status']:>11} {r['role']:>8} {r['rpm']:6.0f} {r['feather_deg']:+6.1f} {u}  "
            + " | ".join(cells) + flag)


def _parameters(values: dict, std: dict) -> str:
    return (f"cl x {values['cl_factor']:.3f}±{std['cl_factor']:.3f}, cd x {values['cd_factor']:.3f}±{std['cd_factor']:.3f}, "
            f"alpha shift {values['alpha_shift_deg']:+.2f}±{std['alpha_shift_deg']:.2f} deg, "
            f"stall delay {values['stall_delay']:.3f}±{std['stall_delay']:.3f}")


def print_report(rec: dict) -> None:
    from ..calibrate.crossval import rms_table
    from ..calibrate.states import LOADS
    c = rec["correction"]
    print(f"vehicle {rec['vehicle']['name']}, inflow {rec['inflow']}, CFD table {rec['cfd_table']['path']} "
          f"(sha256 {rec['cfd_table']['sha256'][:12]})")
    print("sections: " + ", ".join(f"{k}={s}" for k, s in rec["section_models"].items()))
    print(f"prior (1 std): {_parameters(c['prior']['mean'], c['prior']['std'])}")
    print(f"correction (MAP, 1 std): {_parameters(c, c['std'])} "
          f"(over {len(rec['training_states'])} states, model discrepancy {100 * c['data_width']:.1f} %, "
          f"{c['evaluations']} evaluations)")
    from ..calibrate.apply import credible
    ok, why = credible(rec)
    if not ok:
        print(f"WARNING: not used by trim, fly and validate: {why}")
    bound = [p for p, (lo, hi) in c["bounds"].items() if min(c[p] - lo, hi - c[p]) <= 1e-6 * (hi - lo)]
    if bound:
        print(f"WARNING: {', '.join(bound)} at the bound of the fit's box: the CFD asks for more than the "
              f"correction can give (its covariance there is not a posterior's)")
    for load, k in rec["gp"]["kernels"].items():
        print(f"GP {load}: {k['kernel']}")
    print("\nerror / |CFD load| [%]: before, correction only, calibrated ±2 std (wind frame, about the CM); "
          "u_cfd: the CFD's stated uncertainty of |F| [%]")
    head = f"{'case':>11} {'status':>11} {'role':>8} {'rpm':>6} {'feath':>6} {'u_cfd':>7}  " + " | ".join(
        f"{load:^27}" for load in LOADS)

    def block(title, rows):
        print(f"\n{title}")
        print(head)
        for r in rows:
            print(_line(r))

    block("final calibration at every table state", rec["evaluation"])
    summary = [("train", [r for r in rec["evaluation"] if r["role"] == "train"]),
               ("table states not trained on", [r for r in rec["evaluation"] if r["role"] == "held-out"])]
    cv = rec.get("cross_validation") or {}
    loo = [r for name, s in cv.items() if name.startswith("loo:") for r in s.get("rows", [])]
    if loo:
        block("leave-one-state-out (each state predicted by a calibration without it)", loo)
        summary.append(("leave-one-state-out", loo))
    for name, s in cv.items():
        if name.startswith("sweep:"):
            if "correction" not in s:
                print(f"\nheld-out sweep {name[6:]}: skipped ({s.get('skipped')})")
                continue
            block(f"held-out sweep {name[6:]} ({_parameters(s['correction'], s['std'])})", s.get("rows", []))
            summary.append((f"held-out sweep {name[6:]}", s.get("rows", [])))
    from ..calibrate.crossval import GOAL_TEXT, goal_summary
    held = [(t, rows) for t, rows in summary if t != "train"]
    print(f"\nheld-out goal: {GOAL_TEXT}")
    for title, rows in held:
        counts, misses = goal_summary(rows)
        if not any(n for _, n in counts.values()):
            print(f"  {title:<34} not recorded (a record made before the goal was judged)")
            continue
        print(f"  {title:<34} " + ", ".join(f"{l} met {m}/{n}" for l, (m, n) in counts.items())
              + (": misses " + "; ".join(misses) if misses else ""))
    print("\nRMS error / |CFD load| [%]          before -> correction -> calibrated")
    for title, rows in summary:
        if not rows:
            continue
        tb, tc, tg = (rms_table(rows, k) for k in ("before", "correction", "calibrated"))
        print(f"  {title:<34} " + "  ".join(f"{l} {100 * tb[l]:.0f}->{100 * tc[l]:.0f}->{100 * tg[l]:.0f}"
                                             for l in LOADS))

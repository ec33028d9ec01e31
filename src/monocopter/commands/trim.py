"""``monocopter trim [--vehicle PATH] [--json] [--plot PNG] [--no-calibration] [--uncertainty]``: the
vehicle's equilibrium (the powered hover trim: steady spin, tight orbit; without a propeller the
autorotation: steady descending spin) of the calibrated model (the vehicle's calibration file, when
it exists), its stability (eigenvalues) and the seed eq. 16 feather estimate beside the trimmed
feather; --uncertainty adds the 95 % band of the powered hover (flight/trim_uncertainty.py)."""
from __future__ import annotations

from ._common import add_calibration_arg, add_quasi_steady_inflow_arg, add_vehicle_arg, print_json


def register(sub) -> None:
    p = sub.add_parser("trim", help="equilibrium (powered hover or autorotation): rotation rate, coning, feather, "
                                    "propeller speed or descent speed, orbit, stability")
    add_vehicle_arg(p)
    p.add_argument("--json", action="store_true", help="print JSON instead of text")
    p.add_argument("--plot", default=None, metavar="PNG",
                   help="write the moment balance vs feather and coning (seed Fig. 10) to this file")
    add_quasi_steady_inflow_arg(p)
    add_calibration_arg(p)
    p.add_argument("--uncertainty", action="store_true",
                   help="also the 95 %% band of RPM, feather and coning from the calibration's GP std and "
                        "the section tables' uncertainty (linearised; about 10 re-trims)")
    p.set_defaults(func=run)


def run(args) -> int:
    import numpy as np

    from ..aero.factory import make_aero, section_model_sources
    from ..aero.re_range import describe, re_outside_tables
    from ..calibrate.apply import vehicle_calibration
    from ..errors import InputError
    from ..flight.stability import hover_modes
    from ..flight.trim import moment_sweeps, plot_moment_balance, trim_vehicle
    from ..vehicle import load_vehicle

    v = load_vehicle(args.vehicle)
    if args.uncertainty and v.propeller is None:
        raise InputError(v.source, "--uncertainty", "the band is propagated through the powered hover trim only",
                         "a vehicle with a propeller")
    cal = vehicle_calibration(v, args.inflow, use=not args.no_calibration)
    aero = make_aero(v, args.inflow, calibration=cal.record)
    tr = trim_vehicle(v, aero)
    modes = hover_modes(v, aero, tr)
    outside = re_outside_tables(aero, aero.loads(tr.v_cm_b, tr.omega_b, 0.0).re)
    cal_out = {**cal.as_dict(), "outside": trim_outside(cal, tr)}
    out = {"vehicle": v.name, "source": v.source, "inflow": args.inflow,
           "section_models": section_model_sources(aero), "calibration": cal_out, **tr.to_dict(),
           "stability": {"stable": bool(modes.max_growth_rate < 0), "max_growth_1_s": modes.max_growth_rate,
                         "modes": modes.table()},
           "re_outside_tables": outside,
           "frames": "body: x aft, y root->tip, z = x cross y, origin at the CM; "
                     "Omega_b = |Omega| (-cos b sin f, sin b, cos b cos f)"}
    if args.plot:
        plot_moment_balance(moment_sweeps(v, aero, tr), tr, args.plot)
        out["plot"] = args.plot
    if args.uncertainty:
        from ..flight.trim_uncertainty import trim_band
        out["uncertainty"] = trim_band(v, args.inflow, cal.record, nominal=tr).to_dict()
    if args.json:
        print_json(out)
        return 0
    d = np.degrees
    print(f"vehicle   {v.name}  ({v.source}); sections: "
          + ", ".join(f"{k}={s}" for k, s in out["section_models"].items()) + f"; inflow {args.inflow}")
    print(cal.line() + (f"; the trim is outside its calibrated box: {cal_out['outside']}" if cal_out["outside"] else ""))
    print(f"kind      {tr.kind}" + (f", descending at {tr.descent_speed:.3f} m/s" if tr.kind == "autorotation" else ""))
    print(f"rotation  {tr.rpm:.1f} RPM ({tr.rate:.3f} rad/s), counter-clockwise from above")
    print(f"coning    {d(tr.coning):+.3f} deg")
    print(f"feather   {d(tr.feather):+.3f} deg   (seed eq. 16, inertia only: {d(tr.feather_eq16):+.3f} deg; "
          f"gyroscopic balance at the trimmed coning: {d(tr.feather_gyro_balance):+.3f} deg)")
    if v.propeller is not None:
        print(f"propeller {tr.prop_speed:.1f} rad/s ({tr.prop_speed * 30 / np.pi:.0f} RPM), "
              f"thrust {aero_thrust(v, tr):.4f} N")
    print(f"orbit     radius {tr.orbit_radius * 1e3:.3f} mm, speed {tr.orbit_speed:.4f} m/s "
          "(the side force balanced by the centripetal force)")
    print("moments about the CM, body frame [mN m]:   x         y         z")
    for name, m in (("aerodynamic", tr.aero_moment_b), ("gyroscopic", tr.gyro_moment_b),
                    ("propeller", tr.prop_moment_b)):
        print(f"  {name:<12}                        " + "  ".join(f"{1e3 * c:+8.4f}" for c in m))
    print(f"residual  {np.abs(tr.residual).max():.2e} (max of force [N] and moment [N m])")
    for line in describe(outside):
        print(f"sections  {line}")
    top = modes.table()[0]
    print(f"stability {'stable' if modes.max_growth_rate < 0 else 'UNSTABLE'}: least stable eigenvalue "
          f"{top['growth_1_s']:+.3f} 1/s at {top['body_freq_rad_s']:.2f} rad/s body-frame (flight/stability.py)")
    if args.uncertainty:
        print_band(out["uncertainty"])
    if args.plot:
        print(f"plot      {args.plot}")
    return 0


def trim_outside(cal, tr) -> str:
    """'' or which coordinates of the trim state leave the calibration's box."""
    import math

    from ..calibrate.apply import outside_states
    return outside_states(cal.record, tr.rpm, math.degrees(tr.coning), math.degrees(tr.feather)) if cal.used else ""


def print_band(u: dict) -> None:
    n, b = u["nominal"], u["band95"]
    print("95 % band (" + u["method"] + "):")
    for key, unit, fmt in (("rpm", "RPM", ".1f"), ("feather_deg", "deg", "+.3f"), ("coning_deg", "deg", "+.3f"),
                           ("prop_rpm", "RPM (propeller)", ".0f")):
        print(f"  {key:<12} {format(n[key], fmt):>9} +- {format(b[key], fmt.lstrip('+'))} {unit}")
    for s in u["sources"]:
        e = s["effect_1std"]
        print(f"  1 std of {s['name']:<24} ({s['std']:.3g} {s['unit']}): rpm {e['rpm']:+.2f}, "
              f"feather {e['feather_deg']:+.3f} deg, coning {e['coning_deg']:+.3f} deg"
              + (f"  [{s['note']}]" if s["note"] else ""))
    for line in u.get("beyond_envelope", []):
        print(f"  WARNING: the band passes the trim envelope: {line}")


def aero_thrust(v, tr) -> float:
    return float(v.propeller.thrust_coefficient * tr.prop_speed ** 2) if v.propeller is not None else 0.0

"""Accuracy of a fitted section surrogate against its CFD points.

Two held-out measures, both per coefficient and per region:

- leave-one-out (LOO): each CFD point is removed, its curve refitted (with
  the full fit's smoothing penalty; with smoothing="loo" that penalty was
  itself chosen to minimise this error, a mild optimism: one parameter per
  curve and coefficient) and the blended surrogate predicts the point;
  at the ends of a sweep this is an extrapolation through the blend, which is
  what the flight model would see;
- leave-one-flap-out: every interior flap curve is predicted by the linear
  flap interpolation between its neighbours (the evaluator's rule).

Regions along each curve, from the stall angles of the full fit (the first cl
maximum above alpha = 0 and minimum below, within 30 deg; else where the lift
slope falls below half its value near 0) with a 2 deg margin: attached
(between the stall angles), stall (within 2 deg of one), post-stall (beyond).
Targets in the attached range: |cl error| <= 0.03 and |cd error| <= max(5 %
of cd, 0.003).
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from .fit import COEFFS, IncrementCurve, Polar, SectionFit, fit_curve, fit_increment

REGIONS = ("attached", "stall", "post-stall")
# the attached points that are not a sweep's first or last alpha (held out, those are extrapolations)
SUMMARY_REGIONS = REGIONS + ("attached-interior",)
STALL_MARGIN_DEG = 2.0
CL_TARGET = 0.03
CD_REL_TARGET = 0.05
CD_ABS_TARGET = 0.003


STALL_SLOPE_FRACTION = 0.5


STALL_SEARCH_DEG = 30.0


def stall_angles(curve, n: int = 4001) -> tuple[float | None, float | None]:
    """(negative, positive) stall angles [rad] of a fitted curve, None where the sweep shows none.

    Positive stall: the first local maximum of the fitted cl going up from
    alpha = 0, searched up to 30 deg (a sweep to 90 deg also has a flat-plate
    hump near 40-45 deg, which is not the stall).  Where cl has no maximum
    there (a soft stall onto a rising separated-flow branch), the first alpha
    where the lift slope falls below half its largest value within +-5 deg.
    The negative stall likewise, going down.  The slope rule is only the
    fallback because at low Re the attached lift curve itself has slope
    changes (laminar separation bubbles) that are not stall.
    """
    a = np.linspace(curve.alpha_lo, curve.alpha_hi, n)
    slope = curve.splines["cl"](a, 1)
    near = np.abs(a) <= np.radians(5.0)
    k0 = int(np.clip(np.searchsorted(a, 0.0), 0, n - 1))
    ref = float(np.max(slope[near])) if np.any(near) else float(slope[k0])
    lim = np.radians(STALL_SEARCH_DEG)

    def first(idx_order):
        # idx_order walks away from alpha = 0, up or down; a cl maximum going up
        # and a minimum going down both show as dcl/dalpha <= 0
        s = slope[idx_order]
        inside = np.abs(a[idx_order]) <= lim
        peak = np.nonzero((s <= 0.0) & inside)[0]
        if peak.size:
            return peak[0]
        if ref > 0:
            soft = np.nonzero((s < STALL_SLOPE_FRACTION * ref) & inside)[0]
            if soft.size:
                return soft[0]
        return None

    up_idx = np.arange(k0, n)
    down_idx = np.arange(k0, -1, -1)
    ku, kd = first(up_idx), first(down_idx)
    a_plus = a[up_idx[ku]] if ku is not None and up_idx[ku] < n - 1 else None
    a_minus = a[down_idx[kd]] if kd is not None and down_idx[kd] > 0 else None
    return a_minus, a_plus


def regions(alpha, a_minus, a_plus) -> np.ndarray:
    """Region label of each alpha [rad] given the stall angles [rad] (None: no stall that side)."""
    m = np.radians(STALL_MARGIN_DEG)
    alpha = np.asarray(alpha, float)
    lab = np.full(alpha.shape, "stall", dtype=object)
    att = np.ones(alpha.shape, bool)
    post = np.zeros(alpha.shape, bool)
    if a_plus is not None:
        att &= alpha < a_plus - m
        post |= alpha > a_plus + m
    if a_minus is not None:
        att &= alpha > a_minus + m
        post |= alpha < a_minus - m
    lab[att] = "attached"
    lab[post] = "post-stall"
    return lab


def _curve_points(polar: Polar, re: float, flap: float):
    m = (polar.re == re) & (polar.flap == flap)
    o = np.argsort(polar.alpha[m])
    return (polar.alpha[m][o],) + tuple(getattr(polar, c)[m][o] for c in COEFFS)


def _prediction_rows(keys: tuple[str, ...]) -> dict:
    """Empty columns of a prediction table: keys, then cfd_<c> and loo_<c> for each coefficient."""
    return {k: [] for k in keys + tuple(f"{w}_{c}" for c in COEFFS for w in ("cfd", "loo"))}


def _as_arrays(rows: dict) -> dict:
    return {k: np.array(v, dtype=object if k == "region" else float) for k, v in rows.items()}


def leave_one_out(polar: Polar, fit: SectionFit) -> dict:
    """Per-point LOO predictions: dict of arrays alpha, flap, re, region, cfd_<c>, loo_<c>."""
    width = np.radians(fit.settings.blend_width_deg)
    rows = _prediction_rows(("alpha", "flap", "re", "region", "end") + tuple("u95_" + c for c in COEFFS))
    for (i, j), curve in sorted(fit.curves.items()):
        a, cl, cd, cm = _curve_points(polar, curve.re, curve.flap)
        m = (polar.re == curve.re) & (polar.flap == curve.flap)
        o = np.argsort(polar.alpha[m])
        sig = {c: polar.sigma[c][m][o] for c in COEFFS} if polar.sigma else None
        lab = regions(a, *stall_angles(curve))
        vals = {"cl": cl, "cd": cd, "cm": cm}
        sparse = isinstance(curve, IncrementCurve)
        u95 = {c: (polar.u95[c][m][o] if polar.u95 else np.full(a.size, np.nan)) for c in COEFFS}
        for k in range(a.size):
            keep = np.arange(a.size) != k
            if keep.sum() < (2 if sparse else 5):
                continue
            if sparse:      # its line refitted to the other points, over the same base curve
                c_k = fit_increment(curve.re, curve.flap, a[keep], cl[keep], cd[keep], cm[keep], curve.base)
            else:
                c_k = fit_curve(curve.re, curve.flap, a[keep], cl[keep], cd[keep], cm[keep], fit.settings,
                                lam=curve.lam, sigma=None if sig is None else {c: sig[c][keep] for c in COEFFS})
            rows["alpha"].append(a[k])
            rows["flap"].append(curve.flap)
            rows["re"].append(curve.re)
            rows["region"].append(lab[k])
            rows["end"].append(float(k == 0 or k == a.size - 1))
            for c in COEFFS:
                rows["cfd_" + c].append(vals[c][k])
                rows["loo_" + c].append(float(c_k.value(c, np.array([a[k]]), fit.cd90, width, fit.xcp_k)[0]))
                rows["u95_" + c].append(float(u95[c][k]))
    return _as_arrays(rows)


def leave_one_flap_out(polar: Polar, fit: SectionFit) -> dict:
    """Interior flap curves predicted by linear flap interpolation of their neighbours' fits."""
    width = np.radians(fit.settings.blend_width_deg)
    rows = _prediction_rows(("alpha", "flap", "re", "region"))
    n_fl = len(fit.flap_axis)
    for (i, j), curve in sorted(fit.curves.items()):
        if j == 0 or j == n_fl - 1 or (i, j - 1) not in fit.curves or (i, j + 1) not in fit.curves:
            continue
        lo, hi = fit.curves[(i, j - 1)], fit.curves[(i, j + 1)]
        w = (curve.flap - lo.flap) / (hi.flap - lo.flap)
        a, cl, cd, cm = _curve_points(polar, curve.re, curve.flap)
        lab = regions(a, *stall_angles(curve))
        vals = {"cl": cl, "cd": cd, "cm": cm}
        for c in COEFFS:
            pred = ((1 - w) * lo.value(c, a, fit.cd90, width, fit.xcp_k)
                    + w * hi.value(c, a, fit.cd90, width, fit.xcp_k))
            rows["cfd_" + c].extend(vals[c])
            rows["loo_" + c].extend(pred)
        rows["alpha"].extend(a)
        rows["flap"].extend([curve.flap] * a.size)
        rows["re"].extend([curve.re] * a.size)
        rows["region"].extend(lab)
    return _as_arrays(rows)


def residuals(polar: Polar, fit: SectionFit) -> dict:
    """In-sample: the full fit at its own CFD points (same layout as leave_one_out)."""
    width = np.radians(fit.settings.blend_width_deg)
    rows = _prediction_rows(("alpha", "flap", "re", "region"))
    for _, curve in sorted(fit.curves.items()):
        a, cl, cd, cm = _curve_points(polar, curve.re, curve.flap)
        vals = {"cl": cl, "cd": cd, "cm": cm}
        for c in COEFFS:
            rows["cfd_" + c].extend(vals[c])
            rows["loo_" + c].extend(curve.value(c, a, fit.cd90, width, fit.xcp_k))
        rows["alpha"].extend(a)
        rows["flap"].extend([curve.flap] * a.size)
        rows["re"].extend([curve.re] * a.size)
        rows["region"].extend(regions(a, *stall_angles(curve)))
    return _as_arrays(rows)


def cd_tolerance(cd) -> np.ndarray:
    return np.maximum(CD_REL_TARGET * np.abs(cd), CD_ABS_TARGET)


def summarize(pred: dict) -> dict:
    """Per coefficient and region: n, rms and max |error|, and in the attached
    range the fraction of points within target and whether all are."""
    out = {}
    for c in COEFFS:
        err = pred["loo_" + c] - pred["cfd_" + c]
        out[c] = {}
        for r in SUMMARY_REGIONS:
            if r == "attached-interior":
                if "end" not in pred:
                    continue
                m = (pred["region"] == "attached") & (pred["end"] == 0)
            else:
                m = pred["region"] == r
            if not np.any(m):
                out[c][r] = {"n": 0}
                continue
            e = np.abs(err[m])
            d = {"n": int(m.sum()), "rms": float(np.sqrt(np.mean(e ** 2))), "max": float(e.max())}
            if c == "cd":
                d["max_rel"] = float(np.max(e / np.maximum(np.abs(pred["cfd_cd"][m]), 1e-12)))
            if r.startswith("attached") and c in ("cl", "cd"):
                tol = CL_TARGET if c == "cl" else cd_tolerance(pred["cfd_cd"][m])
                ok = e <= tol
                d["within_target"] = float(np.mean(ok))
                d["target_met"] = bool(np.all(ok))
                d["target"] = "|err| <= 0.03" if c == "cl" else "|err| <= max(5 % cd, 0.003)"
            out[c][r] = d
    return out


def accuracy(polar: Polar, fit: SectionFit) -> tuple[dict, dict, dict]:
    """(summary for the table metadata, LOO predictions, leave-one-flap-out predictions)."""
    loo = leave_one_out(polar, fit)
    lfo = leave_one_flap_out(polar, fit)
    summary = {"method": "leave-one-out refits per CFD point; leave-one-flap-out by linear flap interpolation",
               "regions": f"attached / stall (within {STALL_MARGIN_DEG:g} deg of a stall angle: the first cl "
                          f"extremum within {STALL_SEARCH_DEG:g} deg of 0, else where the lift slope falls below "
                          f"{STALL_SLOPE_FRACTION:g} x its value near 0 deg) / post-stall",
               "leave_one_out": summarize(loo),
               "misses_within_cfd_u95": misses_within_u95(loo),
               "fit_residual": summarize(residuals(polar, fit)),
               "leave_one_flap_out": summarize(lfo) if lfo["alpha"].size else None}
    return summary, loo, lfo


def _fmt_table(summary: dict) -> list[str]:
    lines = ["| coeff | region | n | rms err | max err | attached target | within target | met |",
             "|---|---|---|---|---|---|---|---|"]
    for c in COEFFS:
        for r in SUMMARY_REGIONS:
            if r not in summary[c]:
                continue
            d = summary[c][r]
            if d["n"] == 0:
                lines.append(f"| {c} | {r} | 0 | - | - | - | - | - |")
                continue
            tgt = d.get("target", "-")
            within = f"{100 * d['within_target']:.0f} %" if "within_target" in d else "-"
            met = ("yes" if d["target_met"] else "**no**") if "target_met" in d else "-"
            mx = f"{d['max']:.4f}" + (f" ({100 * d['max_rel']:.1f} %)" if "max_rel" in d else "")
            lines.append(f"| {c} | {r} | {d['n']} | {d['rms']:.4f} | {mx} | {tgt} | {within} | {met} |")
    return lines


U95_SHOWN = 1e-4      # below it a mean is a settled value: a miss's multiple of it says nothing


def attached_misses(pred: dict, c: str) -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
    """(signed held-out error, mask of attached points beyond the target, the CFD points' u95
    or None) of coefficient c ("cl" or "cd"): the one definition of a miss of the accuracy target."""
    err = pred["loo_" + c] - pred["cfd_" + c]
    tol = CL_TARGET if c == "cl" else cd_tolerance(pred["cfd_cd"])
    return err, (pred["region"] == "attached") & (np.abs(err) > tol), pred.get("u95_" + c)


def _misses(pred: dict, limit: int = 12) -> list[str]:
    out = []
    for c in ("cl", "cd"):
        err, miss, u = attached_misses(pred, c)
        bad = np.where(miss)[0]
        for k in bad[:limit]:
            uk = float(u[k]) if u is not None else float("nan")
            out.append(f"- {c}: Re {pred['re'][k]:.0f}, flap {np.degrees(pred['flap'][k]):+.1f} deg, "
                       f"alpha {np.degrees(pred['alpha'][k]):+.2f} deg: CFD {pred['cfd_' + c][k]:.4f}, "
                       f"held-out {pred['loo_' + c][k]:.4f}"
                       + (f"; the CFD mean's u95 {uk:.4f}: the miss is {abs(err[k]) / uk:.1f} x u95"
                          + (", within it" if abs(err[k]) <= uk else "") if np.isfinite(uk) and uk >= U95_SHOWN else
                          f"; a settled CFD value (u95 below {U95_SHOWN:g})" if np.isfinite(uk) else
                          "; the CFD mean states no u95")
                       + (" (sweep end: extrapolated)" if pred.get("end") is not None and pred["end"][k] else ""))
        if bad.size > limit:
            out.append(f"- {c}: ... and {bad.size - limit} more")
    return out


def per_curve(pred: dict, polar: Polar) -> list[str]:
    """Markdown rows of the attached-range leave-one-out error per (Re, flap) sweep, beside its
    alpha spacing: whether a sweep meets the targets depends on how densely it is sampled."""
    lines = ["| Re | flap [deg] | points | alpha step [deg] | attached held out | cl rms | cl max | cl met | "
             "cd within target | cd met |", "|---|---|---|---|---|---|---|---|---|---|"]
    for re, fl in sorted({(r, f) for r, f in zip(pred["re"], pred["flap"])}):
        a = np.sort(polar.alpha[(polar.re == re) & (polar.flap == fl)])
        m = (pred["re"] == re) & (pred["flap"] == fl) & (pred["region"] == "attached")
        step = f"{np.degrees(np.median(np.diff(a))):.1f}" if a.size > 1 else "-"
        if not np.any(m):
            lines.append(f"| {re:.0f} | {np.degrees(fl):+.0f} | {a.size} | {step} | 0 | - | - | - | - | - |")
            continue
        e = np.abs(pred["loo_cl"][m] - pred["cfd_cl"][m])
        ok_cd = np.abs(pred["loo_cd"][m] - pred["cfd_cd"][m]) <= cd_tolerance(pred["cfd_cd"][m])
        lines.append(f"| {re:.0f} | {np.degrees(fl):+.0f} | {a.size} | {step} | {int(m.sum())} | "
                     f"{np.sqrt(np.mean(e ** 2)):.4f} | {e.max():.4f} | {'yes' if np.all(e <= CL_TARGET) else '**no**'} | "
                     f"{100 * np.mean(ok_cd):.0f} % | {'yes' if np.all(ok_cd) else '**no**'} |")
    return lines


def misses_within_u95(pred: dict) -> dict:
    """Per coefficient: attached held-out misses (beyond the target) and how many of them lie
    within the CFD point's own 95 % half-width (the 'or' of the accuracy target)."""
    out = {}
    for c in ("cl", "cd"):
        err, bad, u = attached_misses(pred, c)
        within = bad & (np.abs(err) <= u) if u is not None else np.zeros_like(bad)
        out[c] = {"misses": int(bad.sum()), "within_u95": int(np.sum(within))}
    return out


def plot_surrogate(model, polar: Polar, out_png, full_circle: bool = False) -> Path:
    """cl, cd, cm vs alpha [deg]: the table model (lines) against its CFD points (markers)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axs = plt.subplots(1, 3, figsize=(15, 4.5))
    lo, hi = np.degrees(polar.alpha.min()), np.degrees(polar.alpha.max())
    a_deg = np.linspace(-180, 180, 1441) if full_circle else np.linspace(lo - 25, hi + 25, 600)
    res = np.unique(polar.re)
    for fl in np.unique(polar.flap):
        for re in res:
            cl, cd, cm = model.coefficients(np.radians(a_deg), fl, re)
            lab = f"flap {np.degrees(fl):+.0f} deg" + (f", Re {re:.0f}" if res.size > 1 else "")
            m = (polar.flap == fl) & (polar.re == re)
            for ax, y, pts in zip(axs, (cl, cd, cm), (polar.cl, polar.cd, polar.cm)):
                line, = ax.plot(a_deg, y, lw=1.2, label=lab)
                ax.plot(np.degrees(polar.alpha[m]), pts[m], "o", ms=3.5, color=line.get_color())
    for ax, name in zip(axs, ("c_l", "c_d", "c_m,c/4")):
        ax.set_xlabel("alpha [deg]")
        ax.set_ylabel(f"${name}$")
        ax.grid(alpha=0.3)
        if not full_circle:
            ax.axvspan(lo, hi, color="0.93", zorder=0)
    axs[0].legend(fontsize=7)
    fig.suptitle(f"{model.name}: surrogate (lines) vs CFD points (markers)"
                 + ("" if full_circle else "; shaded: CFD alpha range"))
    fig.tight_layout()
    out_png = Path(out_png)
    out_png.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out_png, dpi=110)
    plt.close(fig)
    return out_png


def _plot_errors(pred: dict, out_png) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axs = plt.subplots(1, 3, figsize=(15, 4))
    colors = {"attached": "tab:blue", "stall": "tab:orange", "post-stall": "tab:red"}
    for ax, c in zip(axs, COEFFS):
        err = pred["loo_" + c] - pred["cfd_" + c]
        for r in REGIONS:
            m = pred["region"] == r
            ax.plot(np.degrees(pred["alpha"][m]), err[m], "o", ms=3.5, color=colors[r], label=r)
        if c == "cl":
            ax.axhspan(-CL_TARGET, CL_TARGET, color="0.9", zorder=0)
        ax.set_xlabel("alpha [deg]")
        ax.set_ylabel(f"held-out error in {c}")
        ax.grid(alpha=0.3)
    axs[0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out_png, dpi=110)
    plt.close(fig)


def write_report(out_dir, model, polar: Polar, fit: SectionFit, summary: dict, loo: dict, lfo: dict) -> Path:
    """Markdown accuracy report with plots in out_dir; returns the Markdown path."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    name = fit.section
    plot_surrogate(model, polar, out_dir / f"{name}-fit.png")
    plot_surrogate(model, polar, out_dir / f"{name}-full-circle.png", full_circle=True)
    _plot_errors(loo, out_dir / f"{name}-loo-errors.png")
    s = summary["leave_one_out"]
    met = all(s[c]["attached"].get("target_met", True) for c in ("cl", "cd"))
    met_int = all(s[c].get("attached-interior", {}).get("target_met", True) for c in ("cl", "cd"))
    lines = [f"# Accuracy of the {name} section table", "",
             f"Source polar: `{polar.path.name}` ({polar.n_rows} rows: {polar.n_failed} failed and excluded, "
             f"{polar.n_unsteady} unsteady-averaged used; mesh level {polar.mesh_level}).",
             f"Re: {', '.join(f'{r:.0f}' for r in fit.re_axis)}; flap: "
             f"{', '.join(f'{np.degrees(f):+.1f}' for f in fit.flap_axis)} deg; "
             f"C_D90 = {fit.cd90:.3f} ({fit.cd90_source}); plate centre of pressure x_cp/c = "
             f"1/2 - {fit.xcp_k:.3f} cos(alpha) ({fit.xcp_source}).", "",
             f"Fit: cubic smoothing splines in alpha per curve (smoothing {fit.settings.smoothing}), "
             f"C1 blend over {fit.settings.blend_width_deg:g} deg into the flat-plate model, "
             f"grid step {fit.settings.alpha_step_deg:g} deg.", "",
             "## Leave-one-out (each CFD point removed and its curve refitted)", "",
             "The refits keep the full fit's smoothing penalty per curve and coefficient"
             + (" (itself chosen by this leave-one-out error over a grid of ten penalties: mildly optimistic)."
                if fit.settings.smoothing == "loo" else "."), ""]
    lines += _fmt_table(s)
    lines += ["", "Per sweep (attached points held out; the alpha step is the sweep's median spacing, and a "
              "held-out point is predicted across twice it):", "", *per_curve(loo, polar)]
    lines += ["", f"Attached-range targets (cl within {CL_TARGET}, cd within 5 % or 0.003): "
              + ("**met** at every held-out attached point." if met else
                 ("**not met** at every point, but met at every interior point (the misses are sweep ends, "
                  "where the held-out point is an extrapolation):" if met_int else
                  "**not met** at every point; misses:")), ""]
    if not met:
        w = summary["misses_within_cfd_u95"]
        lines += _misses(loo) + ["", "Against the CFD's own statistical uncertainty: "
                                 + "; ".join(f"{w[c]['within_u95']} of the {w[c]['misses']} {c} misses lie within "
                                             f"their point's u95" for c in ("cl", "cd") if w[c]["misses"])
                                 + " (the 95 % half-width of each time mean; the grid's error, the GCI study's, "
                                   "comes on top)."]
        lines += ["", "Where a miss sits at the end of a sweep it is an extrapolation through "
                                 "the blend (the point's neighbour on one side is missing); in the interior it "
                                 "means the curve changes faster than the alpha spacing resolves, or the CFD "
                                 "point is noisy (unsteady averages)."]
    if summary.get("fit_residual"):
        lines += ["", "## Fit residual (the surrogate at its own CFD points, not held out)", "",
                  "Where this is larger than the targets, the fit has smoothed the CFD scatter as noise "
                  f"(weights: {fit.settings.weights}; penalty per curve and coefficient by leave-one-out).", "",
                  *_fmt_table(summary["fit_residual"])]
    ge = summary.get("grid_vs_fit_max_error")
    if ge:
        lines += ["", "Grid interpolation (Hermite on the table grid vs the fitted curves, CFD range plus blend): "
                  "max |error| " + ", ".join(f"{c} {ge[c]:.1e}" for c in COEFFS) + "."]
    if summary.get("leave_one_flap_out"):
        lines += ["", "## Leave-one-flap-out (interior flap curves from linear interpolation of their neighbours)",
                  "", *_fmt_table(summary["leave_one_flap_out"]), "",
                  "This measures the evaluator's linear flap interpolation at twice the tabulated flap spacing; "
                  "with the shipped spacing the error is smaller (about a quarter, for a smooth flap dependence)."]
    inc = [c for _, c in sorted(fit.curves.items()) if isinstance(c, IncrementCurve)]
    if inc:
        lines += ["", "Sweeps with too few alphas for a spline of their own, fitted as their base curve plus a "
                  "least-squares straight line in alpha (held at its end values beyond the sweep's points; "
                  "their leave-one-out rows above test that line): "
                  + ", ".join(f"Re {c.re:.0f} flap {np.degrees(c.flap):+.1f} deg ({c.n_points} points at "
                              f"{', '.join(f'{np.degrees(a):g}' for a in c.points_alpha)} deg, over Re "
                              f"{c.base.re:.0f} flap {np.degrees(c.base.flap):+.1f} deg)" for c in inc)]
    if fit.extra.get("dropped"):
        lines += ["", "Curves left out (fewer than the minimum of valid CFD points; the evaluator interpolates "
                  "across them): " + ", ".join(f"Re {r:.0f} flap {f:+.1f} deg ({n} valid)" for r, f, n in fit.extra["dropped"])]
    if fit.filled:
        lines += ["", "Grid curves filled by interpolation (missing from the CFD): "
                  + ", ".join(f"Re {r:.0f} flap {f:+.1f} deg (in {how})" for r, f, how in fit.filled)]
    lines += ["", f"![fit]({name}-fit.png)", "", f"![full circle]({name}-full-circle.png)", "",
              f"![held-out errors]({name}-loo-errors.png)", ""]
    md = out_dir / f"{name}-accuracy.md"
    from ..atomic import write_text
    write_text(md, "\n".join(lines))
    return md

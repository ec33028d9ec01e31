"""Per-section surrogates of cl, cd, cm over (alpha, flap, Re) from a CFD polar.

The polar (monocopter-polar/1, defined in cfd2d/polar.py) is a set of curves:
for each (Re, flap) an alpha sweep.  Each curve and coefficient gets a cubic
smoothing spline in alpha (scipy.interpolate.make_smoothing_spline), its
penalty chosen per curve and coefficient by leave-one-out cross-validation
over a log grid (GCV and fixed penalties are options), fitted on converged and
unsteady-averaged points only; failed rows never enter.  Outside the curve's
CFD alpha range the spline is blended (C1) into the flat-plate model of
highangle.py.  Between flap angles and Reynolds numbers the evaluator
interpolates linearly (flap, log Re) on the tabulated curves.

Why scipy splines and not scikit-learn GPs/RBF: the data are structured
(dense 1-D sweeps, few flaps/Re), a 1-D spline per curve reproduces the lift
curve's kinks at stall better than a stationary 3-D kernel, cross-validation
chooses the smoothing without hand tuning, and the result has an exact derivative, which
the grid stores for the C1 Hermite evaluator (docs/tables.md).
"""
from __future__ import annotations

from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

from ..cfd2d import polar as polar_format
from ..errors import InputError
from . import highangle

COEFFS = ("cl", "cd", "cm")
_MESH_NAMES = ("coarsest", "coarse", "medium", "fine", "finer", "finest")


@dataclass
class Polar:
    """The usable rows of a polar file plus its provenance."""

    section: str
    path: Path
    sidecar_path: Path
    sidecar: dict
    re: np.ndarray          # [-]
    flap: np.ndarray        # [rad]
    alpha: np.ndarray       # [rad]
    cl: np.ndarray
    cd: np.ndarray
    cm: np.ndarray
    n_rows: int
    n_failed: int
    n_unsteady: int
    mesh_level: str
    n_other_mesh: int = 0
    sigma: dict = field(default_factory=dict)   # coefficient -> uncertainty of each mean (fit weights 1/sigma^2)
    u95: dict = field(default_factory=dict)     # coefficient -> the CFD's 95 % half-width of each mean (NaN: none)


# floors of the uncertainty of a time average (converged rows have ~zero rms)
SIGMA_FLOOR = {"cl": 0.01, "cd": 0.002, "cm": 0.005}


def mean_uncertainty(df, coeff: str) -> np.ndarray:
    """Uncertainty of each row's mean coefficient: rms / sqrt(number of shedding
    periods averaged, at least 1), floored by SIGMA_FLOOR.  Rows without a
    shedding frequency (irregular records) count as one period."""
    import pandas as pd

    rms = pd.to_numeric(df[coeff + "_rms"], errors="coerce").to_numpy(float)
    periods = (pd.to_numeric(df["avg_window_s"], errors="coerce").to_numpy(float)
               * pd.to_numeric(df["shedding_hz"], errors="coerce").to_numpy(float))
    periods = np.where(np.isfinite(periods) & (periods > 1.0), periods, 1.0)
    rms = np.where(np.isfinite(rms), np.abs(rms), 0.0)
    return np.maximum(rms / np.sqrt(periods), SIGMA_FLOOR[coeff])


def _mesh_rank(level) -> float:
    try:
        return float(level)
    except (TypeError, ValueError):
        s = str(level).lower()
        return float(_MESH_NAMES.index(s)) if s in _MESH_NAMES else float("nan")


def read_polar(path) -> Polar:
    """The rows of a monocopter-polar/1 table (cfd2d.polar) to fit: converged/unsteady ones.

    Where several mesh levels exist, each (Re, flap) curve uses one: the level
    with the most rows in that curve, ties going to the finer (higher number,
    or coarse < medium < fine); rows of other levels (mesh studies) are
    counted in n_other_mesh.  A file that breaks the format raises TableError.
    """
    path = Path(path)
    src = str(path)
    df, sidecar = polar_format.read_polar(path)
    valid = (df["status"] != "failed").to_numpy()      # converged and unsteady rows carry values
    rank = df["mesh_level"].map(_mesh_rank)
    if rank.isna().any():
        if df["mesh_level"].nunique() > 1:
            raise InputError(src, "mesh_level", f"cannot order levels {sorted(set(df['mesh_level'].astype(str)))}",
                             "numbers (higher = finer) or coarse/medium/fine")
        rank = rank.fillna(0.0)
    rank = rank.to_numpy(float)
    # one mesh level per (Re, flap) curve, so that a curve never mixes meshes
    # and a failed fine case is never replaced by a coarse one: the level with
    # the most rows in that curve (its production sweep), ties to the finer;
    # rows of other levels (mesh-study points) are left out and counted
    key = list(zip(df["re"].to_numpy(float), df["flap_deg"].to_numpy(float)))
    at_best = np.zeros(len(df), bool)
    for k in set(key):
        idx = np.array([q for q, kk in enumerate(key) if kk == k])
        lv, cnt = np.unique(rank[idx], return_counts=True)
        best = max(zip(cnt, lv))[1]
        at_best[idx[rank[idx] == best]] = True
    n_other_mesh = int((~at_best).sum())
    n_failed = int((~valid & at_best).sum())
    df = df[valid & at_best].copy()
    if len(df) == 0:
        raise InputError(src, "status", "no converged or unsteady rows on the production mesh level")
    levels = sorted(set(df["mesh_level"].astype(str)))
    n_unsteady = int((df["status"] == "unsteady").sum())
    for c in COEFFS:
        df["sigma_" + c] = mean_uncertainty(df, c)
        df["u95_" + c] = df[c + "_u95"].astype(float) if c + "_u95" in df else np.nan
    # duplicate runs of the same case at the same mesh: their mean (and the mean of their half-widths)
    g = df.groupby(["re", "flap_deg", "alpha_deg"], as_index=False)[
        list(COEFFS) + ["sigma_" + c for c in COEFFS] + ["u95_" + c for c in COEFFS]].mean()
    return Polar(section=sidecar["section"], path=path, sidecar_path=polar_format.sidecar_path(path), sidecar=sidecar,
                 re=g["re"].to_numpy(float), flap=np.radians(g["flap_deg"].to_numpy(float)),
                 alpha=np.radians(g["alpha_deg"].to_numpy(float)),
                 cl=g["cl"].to_numpy(float), cd=g["cd"].to_numpy(float), cm=g["cm"].to_numpy(float),
                 sigma={c: g["sigma_" + c].to_numpy(float) for c in COEFFS},
                 u95={c: g["u95_" + c].to_numpy(float) for c in COEFFS},
                 n_rows=int(at_best.sum()), n_failed=n_failed, n_unsteady=n_unsteady, mesh_level="/".join(levels),
                 n_other_mesh=n_other_mesh)


@dataclass
class FitSettings:
    """Fit options; angles in degrees (they are written to the table file)."""

    smoothing: str | float = "loo"     # "loo", "gcv" or a fixed spline penalty lambda (alpha in rad)
    blend_width_deg: float = 10.0      # width of the C1 blend into the plate model
    alpha_step_deg: float = 0.5        # grid spacing over -180..180 deg
    cd90: float | None = None          # None: from the CFD (|alpha| >= 45 deg) or Hoerner's 1.98
    min_points: int = 5                # fewest valid alphas for a curve to be fitted on its own
    min_increment_points: int = 3      # fewer (but at least this many): fitted as an increment over a full curve
    weights: str = "equal"             # "equal", or "rms": 1/sigma^2, sigma = rms/sqrt(periods) (mean_uncertainty)

    def to_dict(self) -> dict:
        return asdict(self)


@dataclass
class CurveFit:
    """Smoothing splines of one (Re, flap) alpha sweep; alpha in rad."""

    re: float
    flap: float
    alpha_lo: float
    alpha_hi: float
    cd0: float
    splines: dict
    lam: dict
    n_points: int

    def fitted(self, coeff: str):
        spl = self.splines[coeff]
        return lambda x, nu: spl(x, nu)

    def value(self, coeff: str, alpha, cd90: float, width: float, xcp_k: float = highangle.XCP_K_DEFAULT):
        """Blended coefficient at alpha [rad] over the full circle (width [rad])."""
        idx = COEFFS.index(coeff)
        plate = lambda a: highangle.plate_coefficients(a, cd90, self.cd0, xcp_k)[idx]  # noqa: E731
        return highangle.blend(alpha, self.fitted(coeff), self.alpha_lo, self.alpha_hi, width, plate)


class _Increment:
    """Least-squares straight line in alpha through a sparse sweep's differences from its
    base curve, held at its end values outside the sweep's alpha range (no extrapolated
    slope); callable like a scipy spline, ``(x, nu)``."""

    def __init__(self, alpha, delta):
        self.lo, self.hi = float(alpha.min()), float(alpha.max())
        self.slope, self.offset = np.polyfit(alpha, delta, 1) if alpha.size >= 2 else (0.0, float(delta[0]))

    def __call__(self, x, nu=0):
        x = np.asarray(x, float)
        if nu == 0:
            return self.offset + self.slope * np.clip(x, self.lo, self.hi)
        return np.where((x >= self.lo) & (x <= self.hi), self.slope, 0.0) if nu == 1 else np.zeros_like(x)


@dataclass
class IncrementCurve(CurveFit):
    """A sweep with too few alphas for a spline of its own (a flap or Re at a few working
    angles): its base curve plus a straight-line increment fitted to the differences at the
    sweep's points.  Inside the base's CFD range the increment is the line (held at its end
    values beyond the sweep's own points); beyond it the sum blends into the plate model as
    any curve does.  The flap or Re effect is thus taken as varying linearly with alpha over
    the working angles: the leave-one-out error of these points measures that model."""

    base: CurveFit | None = None
    points_alpha: tuple = ()          # the sweep's own alphas [rad]


def _sum_spline(base_spl, inc):
    return lambda x, nu=0: base_spl(x, nu) + inc(x, nu)


def fit_increment(re: float, flap: float, alpha, cl, cd, cm, base: CurveFit) -> IncrementCurve:
    """The IncrementCurve of one sparse sweep (alpha [rad]) over BASE."""
    alpha = np.asarray(alpha, float)
    data = {"cl": np.asarray(cl, float), "cd": np.asarray(cd, float), "cm": np.asarray(cm, float)}
    splines = {}
    for c in COEFFS:
        inc = _Increment(alpha, data[c] - base.splines[c](alpha, 0))
        splines[c] = _sum_spline(base.splines[c], inc)
    a = np.linspace(base.alpha_lo, base.alpha_hi, 721)
    cd0 = float(max(np.min(splines["cd"](a, 0)), 1e-4))
    return IncrementCurve(re=float(re), flap=float(flap), alpha_lo=base.alpha_lo, alpha_hi=base.alpha_hi, cd0=cd0,
                          splines=splines, lam={c: float("nan") for c in COEFFS}, n_points=int(alpha.size),
                          base=base, points_alpha=tuple(float(x) for x in np.sort(alpha)))


def base_for(re: float, flap: float, full: dict):
    """The full curve a sparse sweep at (re, flap) is an increment over: the nearest flap at
    the same Re, else the nearest Re (in ln Re) at the same flap; None if neither exists."""
    same_re = [k for k in full if k[0] == re]
    if same_re:
        return full[min(same_re, key=lambda k: (abs(k[1] - flap), abs(k[1])))]
    same_flap = [k for k in full if k[1] == flap]
    if same_flap:
        return full[min(same_flap, key=lambda k: abs(np.log(k[0] / re)))]
    return None


@dataclass
class SectionFit:
    section: str
    re_axis: np.ndarray       # [-]
    flap_axis: np.ndarray     # [rad]
    curves: dict              # (i_re, i_flap) -> CurveFit
    filled: list              # (re, flap_deg, "flap"|"re") grid curves filled by interpolation
    cd90: float
    cd90_source: str
    settings: FitSettings
    extra: dict = field(default_factory=dict)
    xcp_k: float = highangle.XCP_K_DEFAULT
    xcp_source: str = "thin-plate limits (x_cp = c/4 at 0 deg, c/2 at 90 deg)"


# candidate penalties for smoothing="loo" (alpha in rad): from nearly interpolating to stiff
LOO_LAMBDAS = tuple(10.0 ** e for e in range(-10, 0))


def loo_lambda(x, y, w=None, lambdas=LOO_LAMBDAS) -> float:
    """The penalty with the smallest weighted leave-one-out error over the interior
    points (each removed in turn, predicted by the spline of the rest); ties to the smoother."""
    from scipy.interpolate import make_smoothing_spline

    w = np.ones_like(y) if w is None else w
    best, best_err = lambdas[-1], np.inf
    for lam in sorted(lambdas, reverse=True):
        err = 0.0
        for k in range(1, x.size - 1):
            keep = np.arange(x.size) != k
            err += w[k] * (make_smoothing_spline(x[keep], y[keep], w=w[keep], lam=lam)(x[k]) - y[k]) ** 2
        if err < best_err * (1 - 1e-9):
            best, best_err = lam, err
    return best


def _spline(x, y, w, smoothing):
    """(spline, lambda used); lambda NaN when GCV chose it inside scipy.  w: weights."""
    from scipy.interpolate import make_smoothing_spline

    # leave-one-out needs 5 points left after removing one (scipy's minimum): a curve
    # with exactly MIN_CURVE_POINTS = 5 points falls back to GCV
    if smoothing == "gcv" or (smoothing == "loo" and x.size < 6):
        return make_smoothing_spline(x, y, w=w), float("nan")
    lam = loo_lambda(x, y, w) if smoothing == "loo" else float(smoothing)
    return make_smoothing_spline(x, y, w=w, lam=lam), lam


def fit_curve(re: float, flap: float, alpha, cl, cd, cm, settings: FitSettings,
              lam: dict | None = None, sigma: dict | None = None) -> CurveFit:
    """Fit one alpha sweep (alpha [rad]) with a smoothing spline per coefficient.

    ``sigma``: uncertainty of each point per coefficient (weights 1/sigma^2,
    normalised to mean 1); None: equal weights.  ``lam``: fixed penalties per
    coefficient (the held-out refits of accuracy.py reuse the full fit's), else
    chosen per ``settings.smoothing``.
    """
    order = np.argsort(alpha)
    alpha = np.asarray(alpha, float)[order]
    data = {"cl": np.asarray(cl, float)[order], "cd": np.asarray(cd, float)[order], "cm": np.asarray(cm, float)[order]}
    splines, used = {}, {}
    for c in COEFFS:
        how = lam[c] if lam is not None and np.isfinite(lam[c]) else settings.smoothing
        if sigma is None or settings.weights != "rms":
            w = np.ones(alpha.size)
        else:
            w = 1.0 / np.asarray(sigma[c], float)[order] ** 2
            w = w / w.mean()
        splines[c], used[c] = _spline(alpha, data[c], w, how)
    lam = used
    return CurveFit(re=float(re), flap=float(flap), alpha_lo=float(alpha[0]), alpha_hi=float(alpha[-1]),
                    cd0=float(max(np.min(data["cd"]), 1e-4)), splines=splines, lam=lam, n_points=len(alpha))


def choose_cd90(polar: Polar, settings: FitSettings) -> tuple[float, str]:
    if settings.cd90 is not None:
        return float(settings.cd90), "fit setting cd90 (user supplied)"
    est = highangle.fit_cd90(polar.alpha, polar.cl, polar.cd)
    if est is not None:
        n = int(np.sum(np.abs(polar.alpha) >= np.radians(45)))
        return est, f"least-squares fit of the normal-force model to {n} CFD points at |alpha| >= 45 deg"
    return highangle.CD90_HOERNER, highangle.CD90_SOURCE_HOERNER


def fit_polar(polar: Polar, settings: FitSettings | None = None) -> SectionFit:
    """Fit every (Re, flap) curve of the polar.

    Curves with fewer than ``min_points`` valid alphas are dropped (recorded in
    ``extra['dropped']``).  The axes are the Re and flap values of the fitted
    curves; a hole in that rectangle is filled by linear interpolation in flap
    at the same Re, or else in ln Re at the same flap (recorded in
    ``filled``); a hole that would need extrapolation is an InputError.
    """
    settings = settings or FitSettings()
    src = str(polar.path)
    width = np.radians(settings.blend_width_deg)
    if not 0.5 <= settings.blend_width_deg <= 45:
        raise InputError(src, "blend_width_deg", f"{settings.blend_width_deg}", "0.5-45 deg")
    if not 0.05 <= settings.alpha_step_deg <= 5 or abs(360 / settings.alpha_step_deg - round(360 / settings.alpha_step_deg)) > 1e-9:
        raise InputError(src, "alpha_step_deg", f"{settings.alpha_step_deg}", "0.05-5 deg, dividing 360")
    cd90, cd90_source = choose_cd90(polar, settings)
    k = highangle.fit_xcp_k(polar.alpha, polar.cl, polar.cd, polar.cm)
    if k is None:
        xcp = {}
    else:
        n = int(np.sum(np.abs(polar.alpha) >= np.radians(30)))
        xcp = {"xcp_k": k, "xcp_source": f"least-squares fit to {n} CFD points at |alpha| >= 30 deg"}
    fitted, dropped, sparse = {}, [], []
    for re, fl in sorted(set(zip(polar.re, polar.flap))):
        m = (polar.re == re) & (polar.flap == fl)
        if m.sum() < max(settings.min_points, 5):
            (sparse if m.sum() >= max(settings.min_increment_points, 2) else dropped).append((re, fl))
            continue
        sig = {c: polar.sigma[c][m] for c in COEFFS} if polar.sigma else None
        c = fit_curve(re, fl, polar.alpha[m], polar.cl[m], polar.cd[m], polar.cm[m], settings, sigma=sig)
        if c.alpha_hi - c.alpha_lo > 2 * np.pi - 2 * width - 1e-9:
            raise InputError(src, "alpha_deg", "the sweep leaves no room for the high-angle blend",
                             f"a range narrower than 360 - 2 x {settings.blend_width_deg} deg")
        fitted[(re, fl)] = c
    if not fitted:
        raise InputError(src, "alpha_deg", f"no (Re, flap) curve has {settings.min_points} valid points")
    full = dict(fitted)
    for re, fl in sparse:
        m = (polar.re == re) & (polar.flap == fl)
        base = base_for(re, fl, full)
        if base is None:
            dropped.append((re, fl))
            continue
        fitted[(re, fl)] = fit_increment(re, fl, polar.alpha[m], polar.cl[m], polar.cd[m], polar.cm[m], base)
    dropped = [(float(re), float(np.degrees(fl)), int(((polar.re == re) & (polar.flap == fl)).sum()))
               for re, fl in dropped]
    re_axis = np.unique([k[0] for k in fitted])
    flap_axis = np.unique([k[1] for k in fitted])
    curves, filled = {}, []
    for i, re in enumerate(re_axis):
        for j, fl in enumerate(flap_axis):
            if (re, fl) in fitted:
                curves[(i, j)] = fitted[(re, fl)]
                continue
            fls = [f for (r, f) in fitted if r == re]
            rs = [r for (r, f) in fitted if f == fl]
            if fls and min(fls) < fl < max(fls):
                filled.append((float(re), float(np.degrees(fl)), "flap"))
            elif rs and min(rs) < re < max(rs):
                filled.append((float(re), float(np.degrees(fl)), "re"))
            elif (donor := _increment_donor(re, fl, fitted)) is not None:
                # the flap's increment at the nearest Re that has it, added to this Re's curve
                # at a flap both Re have (flap and Re effects taken as additive)
                filled.append((float(re), float(np.degrees(fl)), f"flap increment at Re {donor[0]:g}"
                               f" over flap {np.degrees(donor[1]):+g} deg"))
            else:
                raise InputError(src, "flap_deg", f"no curve at Re={re:g}, flap={np.degrees(fl):g} deg and "
                                 "no neighbours to interpolate it from", "a rectangular (Re, flap) set of sweeps")
    return SectionFit(section=polar.section, re_axis=re_axis, flap_axis=flap_axis, curves=curves,
                      filled=filled, cd90=cd90, cd90_source=cd90_source, settings=settings,
                      extra={"dropped": dropped}, **xcp)


def _increment_donor(re: float, fl: float, fitted: dict):
    """(Re_k, flap_0): the nearest Re (ln Re) with a curve at FL and at a flap_0 that RE also
    has (the flap nearest FL); None where there is none."""
    for rk in sorted({r for r, f in fitted if f == fl and r != re}, key=lambda r: abs(np.log(r / re))):
        common = [f for f in {f for r, f in fitted if r == re} if (rk, f) in fitted]
        if common:
            return rk, min(common, key=lambda f: abs(f - fl))
    return None


def alpha_grid(settings: FitSettings) -> np.ndarray:
    """Grid nodes [rad], -pi..pi inclusive (the two ends hold the same values)."""
    n = int(round(360.0 / settings.alpha_step_deg))
    return np.linspace(-np.pi, np.pi, n + 1)


def grid_data(fit: SectionFit, alpha: np.ndarray, fd_step: float = 1e-6) -> np.ndarray:
    """Values and alpha-slopes [1/rad] on the grid: array [n_re, n_flap, n_alpha, 6]
    with (cl, dcl/dalpha, cd, dcd/dalpha, cm, dcm/dalpha)."""
    width = np.radians(fit.settings.blend_width_deg)
    n_re, n_fl = len(fit.re_axis), len(fit.flap_axis)
    out = np.full((n_re, n_fl, len(alpha), 6), np.nan)
    for (i, j), c in fit.curves.items():
        for k, coeff in enumerate(COEFFS):
            out[i, j, :, 2 * k] = c.value(coeff, alpha, fit.cd90, width, fit.xcp_k)
            # central difference of the C1 blended curve; error ~1e-10
            out[i, j, :, 2 * k + 1] = (c.value(coeff, alpha + fd_step, fit.cd90, width, fit.xcp_k)
                                       - c.value(coeff, alpha - fd_step, fit.cd90, width, fit.xcp_k)) / (2 * fd_step)
    # periodic ends: both ends are pure plate model, force exact equality
    out[:, :, -1, :] = out[:, :, 0, :]
    for re, fl_deg, how in fit.filled:
        i = int(np.searchsorted(fit.re_axis, re))
        j = int(np.searchsorted(fit.flap_axis, np.radians(fl_deg) - 1e-12))
        if how.startswith("flap increment"):
            rk, f0 = _increment_donor(re, fit.flap_axis[j], {(c.re, c.flap): c for c in fit.curves.values()})
            k = int(np.searchsorted(fit.re_axis, rk))
            j0 = int(np.searchsorted(fit.flap_axis, f0 - 1e-12))
            out[i, j] = out[i, j0] + out[k, j] - out[k, j0]
            continue
        if how == "flap":
            have = [q for q in range(n_fl) if (i, q) in fit.curves]
            x, xs, ys = fit.flap_axis[j], fit.flap_axis[have], out[i, have]
        else:
            have = [q for q in range(n_re) if (q, j) in fit.curves]
            x, xs, ys = np.log(fit.re_axis[i]), np.log(fit.re_axis[have]), out[have, j]
        k = int(np.searchsorted(xs, x))
        w = (x - xs[k - 1]) / (xs[k] - xs[k - 1])
        out[i, j] = (1 - w) * ys[k - 1] + w * ys[k]
    return out

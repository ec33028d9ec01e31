"""Fitting a calibration: the physical correction by least squares, then the residual GP.

    record = fit("tables/cfd3d/cfd3d_default.csv", vehicle, "uniform_momentum")

The correction's parameters are the maximum a posteriori estimate (a regularised least
squares, scipy least_squares inside correction.BOUNDS): the relative errors of the four loads
over the training states, each divided by its data width, plus each parameter's distance from
its physical prior (correction.PRIOR) in prior stds.  The data covariance of a load over the
states is s_model^2 R + diag(u_cfd^2): u_cfd the CFD's stated relative uncertainty (forces
only, 0 where the table states none), s_model the model's own discrepancy and R its
correlation between states (Kennedy and O'Hagan): squared-exponential over the flight state
with a length of one GP scale unit (1000 RPM, 10 deg).  The model's error is a smooth function
of the state: six states of an RPM sweep at one feather show nearly the same relative errors
and carry the information of about two independent ones, not six.  s_model is estimated as the
RMS of the errors whitened by R at the fit (floor DATA_WIDTH_FLOOR; up to three passes).
Without the priors a split that does not excite a parameter (the RPM sweep's single feather
and the stall delay) moves it to wherever the other parameters' compromise puts it; without R
it counts a sweep's like errors as independent evidence and pins the parameters it does see
(the alpha shift) too tightly to that one feather.  The parameters' covariance is the Laplace
(Gauss-Newton) one, (J^T J)^-1 of the whitened residual including the prior rows: a parameter
the states do not constrain keeps its prior std.  The GP is then fitted to what the corrected
model still misses at those states.  The record (record.py) holds both with
their provenance and the cross-validation (crossval.py).
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .correction import BOUNDS, PARAMETERS, CorrectedModels, Correction, prior
from .residual_gp import ResidualGP
from .states import States, model_loads, table_states


@dataclass
class Fitted:
    correction: Correction
    gp: ResidualGP
    cost: float                 # 0.5 sum of squared relative errors of the corrected model
    evaluations: int
    covariance: np.ndarray      # (4, 4) of PARAMETERS, Laplace
    data_width: float           # s_model, the estimated model discrepancy (relative)
    prior: tuple                # (mean, std) of PARAMETERS
    fit: "CorrectionFit"        # the correction's fit (a start for the cross-validation's splits)


DATA_WIDTH_FLOOR = 0.01         # below 1 % of a load the fit's relative errors are not informative
DISCREPANCY_LENGTH = 1.0        # [scale units: 1000 RPM, 10 deg] over which the model's error is alike
NUGGET = 1e-3                   # of the correlation: states never carry exactly the same error
FORCE_LOADS = np.array([1.0, 1.0, 0.0, 0.0])     # LOADS of which u_F_rel is the uncertainty


def corrected_loads(models: CorrectedModels, corr: Correction, states: States) -> np.ndarray:
    return model_loads(lambda v, vc, w: models.totals(corr, vc, w), models.vehicle, states)


@dataclass
class CorrectionFit:
    correction: Correction
    cost: float
    evaluations: int
    covariance: np.ndarray
    data_width: float


def discrepancy_correlation(states: States) -> np.ndarray:
    """(n, n) correlation of the model's discrepancy between the states: squared-exponential in
    the GP's scaled coordinates (1000 RPM, 10 deg) with length DISCREPANCY_LENGTH, plus a nugget."""
    from .residual_gp import features
    f = features(states.x)
    d2 = np.sum((f[:, None, :] - f[None, :, :]) ** 2, axis=-1)
    return np.exp(-0.5 * d2 / DISCREPANCY_LENGTH ** 2) + NUGGET * np.eye(len(f))


def whitener(states: States, s_model: float) -> list[np.ndarray]:
    """Per load, the inverse Cholesky factor of its data covariance over the states:
    s_model^2 (discrepancy correlation) + the CFD's stated variance (forces only)."""
    c = discrepancy_correlation(states)
    u = np.where(np.isfinite(states.u_cfd), states.u_cfd, 0.0)
    out = []
    for k in range(len(FORCE_LOADS)):
        cov = s_model ** 2 * c + np.diag((u * FORCE_LOADS[k]) ** 2)
        out.append(np.linalg.inv(np.linalg.cholesky(cov)))
    return out


def whitened(relerr: np.ndarray, w: list[np.ndarray]) -> np.ndarray:
    """(n, 4) relative errors -> the whitened data residual (4 n,)."""
    return np.concatenate([w[k] @ relerr[:, k] for k in range(relerr.shape[1])])


def laplace_covariance(jac: np.ndarray, prior_std: np.ndarray) -> np.ndarray:
    """The parameters' covariance (J^T J)^-1 at the MAP point (J of the whitened residual and the
    prior's rows).  least_squares returns a zero column for a parameter held at a bound (an active
    constraint): the data give it no curvature there, so it keeps its prior variance and the others
    are inverted without it (a held-out split that says nothing of one parameter can push it there)."""
    jac = np.asarray(jac, float)
    free = np.any(jac != 0.0, axis=0)
    cov = np.diag(np.asarray(prior_std, float) ** 2)
    jtj = jac[:, free].T @ jac[:, free]
    cov[np.ix_(free, free)] = np.linalg.inv(jtj)
    return cov


def fit_correction(models: CorrectedModels, states: States, prior_mean=None, prior_std=None,
                   passes: int = 3, start: CorrectionFit | None = None) -> CorrectionFit:
    """The MAP correction on the states (module doc); prior_std None: correction.prior of the
    vehicle; start: a fit to begin from (the cross-validation's splits start from the full fit,
    its parameters and discrepancy, to save evaluations), else the prior mean and 5 %."""
    from scipy.optimize import least_squares
    if prior_mean is None or prior_std is None:
        prior_mean, prior_std = prior(models.vehicle)
    mu, sd = np.asarray(prior_mean, float), np.asarray(prior_std, float)
    lo = np.array([BOUNDS[p][0] for p in PARAMETERS])
    hi = np.array([BOUNDS[p][1] for p in PARAMETERS])
    x = np.clip(mu, lo, hi) if start is None else np.array(list(start.correction.as_dict().values()))
    s_model, nfev = (0.05, 0) if start is None else (start.data_width, 0)
    unit = np.linalg.inv(np.linalg.cholesky(discrepancy_correlation(states)))

    def relerr(p):
        return (corrected_loads(models, Correction(*p), states) - states.cfd) / states.scale

    for _ in range(passes):
        w, used = whitener(states, s_model), s_model

        def residual(p):
            return np.concatenate([whitened(relerr(p), w), (p - mu) / sd])

        sol = least_squares(residual, x0=x, bounds=(lo, hi), diff_step=1e-4, x_scale=sd, xtol=1e-8, ftol=1e-10)
        x, nfev = sol.x, nfev + int(sol.nfev)
        # the discrepancy's std: RMS of the errors whitened by its correlation alone
        new = max(DATA_WIDTH_FLOOR, float(np.sqrt(np.mean(whitened(relerr(x), [unit] * 4) ** 2))))
        if abs(new - s_model) < 0.1 * s_model:
            break                       # the covariance below is that of the width used, within 10 %
        s_model = new
    cov = laplace_covariance(sol.jac, sd)
    cost = 0.5 * float(np.sum(relerr(x) ** 2))
    return CorrectionFit(Correction(*map(float, x)), cost, nfev, cov, used)


def fit_states(models: CorrectedModels, states: States, start: CorrectionFit | None = None) -> Fitted:
    cf = fit_correction(models, states, start=start)
    resid = states.cfd - corrected_loads(models, cf.correction, states)
    return Fitted(cf.correction, ResidualGP.fit(states.x, resid), cf.cost, cf.evaluations, cf.covariance,
                  cf.data_width, prior(models.vehicle), cf)


def load_training(table, vehicle, statuses=("ok",)):
    """(States, provenance, table path) of a CFD table's rows of a vehicle, checked against its definition."""
    from ..cfd3d.force_table import read_table
    from ..errors import TableError
    from ..validate.compare import check_vehicle_definitions
    path = Path(table)
    df, prov = read_table(path)
    check_vehicle_definitions(path, df[df["vehicle"] == vehicle.name], prov)
    states = table_states(df, vehicle.name, statuses)
    if len(states) < len(PARAMETERS) + 1:
        raise TableError(f"{path}: {len(states)} usable states of vehicle '{vehicle.name}' with status "
                         f"{'/'.join(statuses)} (a calibration needs at least {len(PARAMETERS) + 1})")
    return states, prov, path, df


def fit(table, vehicle, inflow: str, crossval: bool = True, statuses=("ok",), jobs: int | None = None) -> dict:
    """The calibration record (record.py) of `vehicle` with the named quasi-steady inflow model,
    fitted to the rows of the CFD table with one of `statuses`; the table's other non-failed rows
    (e.g. not periodic) are evaluated as held-out states only."""
    from ..aero.factory import section_model_sources
    from ..aero.inflow import QUASI_STEADY_KIND
    from ..errors import InputError
    from .crossval import evaluate_table, cross_validate
    from .record import make_record
    if inflow not in QUASI_STEADY_KIND:
        raise InputError("calibrate", "inflow", f"'{inflow}' is not a quasi-steady inflow model",
                         ", ".join(QUASI_STEADY_KIND))
    states, prov, path, df = load_training(table, vehicle, statuses)
    models = CorrectedModels(vehicle, inflow)
    fitted = fit_states(models, states)
    everything = table_states(df, vehicle.name)
    evaluation = evaluate_table(models, fitted, everything, set(states.cases))
    cv = cross_validate(models, states, start=fitted.fit, jobs=jobs) if crossval else None
    return make_record(vehicle, inflow, path, prov, section_model_sources(models.base), states, fitted,
                       evaluation, cv)

"""Honest errors of a calibration: states it did not train on.

- leave-one-state-out: each training state predicted by a calibration fitted to the others;
- held-out sweeps: trained on one sweep of the table, tested on the other (RPM -> feather and
  the reverse).
Each split refits the correction and the GP from scratch.  Errors are relative to the row's
force (or moment) magnitude (states.py): 'before' the uncorrected model, 'correction' the
fitted factors alone, 'calibrated' with the GP's mean added; 'std' is the GP's standard
deviation, in the same units.

The held-out goal (docs/calibration.md): a held-out Fz or Mz is met when the calibrated
error is within GOAL_FRACTION of the CFD's own value of that load, or within the CFD's
stated uncertainty of that load.  The errors above are relative to |F| or |M|, so the goal
is judged on the load itself: for the torque, a small part of |M| here (Mx is about 3 times
Mz), 3 % of |M| is 9 % of Mz.
"""
from __future__ import annotations

import numpy as np

from .correction import Correction
from .states import LOADS, States

GOAL_LOADS = ("Fz", "Mz")
GOAL_FRACTION = 0.10
GOAL_TEXT = (f"{' and '.join(GOAL_LOADS)} within {100 * GOAL_FRACTION:.0f} % of the CFD value, or within the CFD's "
             "stated uncertainty of that load (errors and u as % of the load's own CFD value)")


def goal_verdict(error: float, cfd: float, u_abs: float) -> str:
    """'met: 10 %' (|error| within GOAL_FRACTION of |cfd|), 'met: u' (within the CFD's stated
    uncertainty u_abs, same units), 'miss', or 'miss, u unknown' where the uncertainty is not stated."""
    if abs(error) <= GOAL_FRACTION * abs(cfd):
        return f"met: {100 * GOAL_FRACTION:.0f} %"
    if not np.isfinite(u_abs):
        return "miss, u unknown"
    return "met: u" if abs(error) <= u_abs else "miss"


def predict(models, fitted, states: States) -> dict:
    """Per-state loads of the uncorrected, corrected and calibrated model, the GP std, box messages."""
    from .fit import corrected_loads
    before = corrected_loads(models, Correction(), states)
    corr = corrected_loads(models, fitted.correction, states)
    mean, std, outside = fitted.gp.predict(states.x)
    return {"before": before, "correction": corr, "calibrated": corr + mean, "std": std, "outside": outside}


def state_rows(states: States, pred: dict, split: str, role) -> list[dict]:
    """One record per state: its state, CFD loads and each model's relative error per load."""
    rows = []
    for i in range(len(states)):
        r = states.frame.iloc[i]
        row = {"case": str(r["case"]), "sweep": str(r["sweep"]), "status": str(r["status"]),
               "rpm": float(r["rpm"]), "coning_deg": float(r["coning_deg"]), "feather_deg": float(r["feather_deg"]),
               "split": split, "role": role(str(r["case"])), "outside_box": pred["outside"][i],
               "u_cfd": float(states.u_cfd[i]) if np.isfinite(states.u_cfd[i]) else "unknown"}
        for k, load in enumerate(LOADS):
            s = states.scale[i, k]
            row[f"{load}_cfd"] = float(states.cfd[i, k])
            for key in ("before", "correction", "calibrated"):
                row[f"{load}_{key}"] = float(pred[key][i, k])
                row[f"{load}_{key}_relerr"] = float((pred[key][i, k] - states.cfd[i, k]) / s)
            row[f"{load}_std_rel"] = float(pred["std"][i, k] / s)
            u = float(states.u_load[i, k])
            row[f"{load}_u_rel"] = u if np.isfinite(u) else "unknown"
            err, cfd = float(pred["calibrated"][i, k] - states.cfd[i, k]), float(states.cfd[i, k])
            row[f"{load}_goal"] = goal_verdict(err, cfd, u * s)
            # the same error and uncertainty as fractions of the load's own CFD value
            row[f"{load}_goal_err"] = err / abs(cfd) if cfd else float("inf")
            row[f"{load}_goal_u"] = u * s / abs(cfd) if cfd and np.isfinite(u) else "unknown"
        rows.append(row)
    return rows


def evaluate_table(models, fitted, states: States, trained: set) -> list[dict]:
    """The final calibration at every non-failed state of the table, marked train or held-out."""
    return state_rows(states, predict(models, fitted, states), "all",
                      lambda c: "train" if c in trained else "held-out")


_SHARED: dict = {}      # what forked split workers read (models hold compiled kernels: not pickled)


def _run_split(name: str, mask) -> dict:
    from .fit import fit_states
    models, states, start = _SHARED["models"], _SHARED["states"], _SHARED["start"]
    train, test = states.subset(mask), states.subset(~mask)
    if len(train) < 3:
        return {"skipped": f"{len(train)} training states"}
    # leave-one-out begins at the full fit (one state less barely moves it); a held-out
    # sweep begins at the prior, so nothing learnt from the tested sweep steers its fit
    fitted = fit_states(models, train, start=start if name.startswith("loo:") else None)
    return {"correction": fitted.correction.as_dict(), "std": parameter_std(fitted),
            "rows": state_rows(test, predict(models, fitted, test), name, lambda c: "held-out")}


def cross_validate(models, states: States, start=None, jobs: int | None = None) -> dict:
    """{split name: {"correction", "std", "rows": per-state records of the test states}};
    start: the full fit, where each leave-one-out fit begins (fit.fit_correction).  The splits
    are independent fits: ``jobs`` processes (default: the cores this process may use) run them
    side by side, forked so that they share the models; the result does not depend on jobs."""
    import multiprocessing
    import os
    from concurrent.futures import ProcessPoolExecutor
    splits = {}
    for i, case in enumerate(states.cases):
        mask = np.ones(len(states), bool)
        mask[i] = False
        splits[f"loo:{case}"] = mask
    sweeps = sorted(set(states.frame["sweep"]))
    if len(sweeps) == 2:
        for train in sweeps:
            test = [s for s in sweeps if s != train][0]
            splits[f"sweep:{train}->{test}"] = (states.frame["sweep"] == train).to_numpy()
    jobs = max(1, min(len(splits), jobs if jobs is not None else len(os.sched_getaffinity(0))))
    _SHARED.update(models=models, states=states, start=start)
    try:
        if jobs == 1:
            return {name: _run_split(name, mask) for name, mask in splits.items()}
        with ProcessPoolExecutor(jobs, mp_context=multiprocessing.get_context("fork")) as pool:
            futures = {name: pool.submit(_run_split, name, mask) for name, mask in splits.items()}
            return {name: f.result() for name, f in futures.items()}
    finally:
        _SHARED.clear()


def parameter_std(fitted) -> dict:
    """{parameter: posterior std} of a fitted correction (Laplace)."""
    from .correction import PARAMETERS
    return dict(zip(PARAMETERS, np.sqrt(np.diag(fitted.covariance)).tolist()))


def rms_table(rows: list[dict], key: str) -> dict:
    """{load: RMS relative error} of rows for key in before | correction | calibrated."""
    return {load: float(np.sqrt(np.mean([r[f"{load}_{key}_relerr"] ** 2 for r in rows]))) if rows else float("nan")
            for load in LOADS}


def goal_summary(rows: list[dict]) -> tuple[dict, list[str]]:
    """({load: (met, judged)}, one phrase per miss) of held-out rows for GOAL_LOADS; rows written
    before the goal was recorded are not judged."""
    counts, misses = {}, []
    for load in GOAL_LOADS:
        judged = [r for r in rows if f"{load}_goal" in r]
        counts[load] = (sum(r[f"{load}_goal"].startswith("met") for r in judged), len(judged))
        for r in judged:
            if not r[f"{load}_goal"].startswith("met"):
                u = r[f"{load}_goal_u"]
                u = f"{100 * u:.1f} %" if isinstance(u, (int, float)) else "unknown"
                misses.append(f"{r['case']} ({r['feather_deg']:+.0f} deg, {r['rpm']:.0f} RPM) {load} "
                              f"{100 * r[f'{load}_goal_err']:+.1f} % of the CFD value (u {u})")
    return counts, misses

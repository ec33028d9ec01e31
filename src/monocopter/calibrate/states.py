"""The CFD states a calibration trains on, and the model's loads at them.

A state is one row of the 3-D CFD force table (cfd3d.force_table): its flight state
(RPM, coning, feather) and its wind-frame loads about the CM.  Four loads are fitted, the
ones the hover trim balances: Fz (lift), Fx (in-plane force), Mz (torque), Mx (roll moment).
Errors are relative to the magnitude of the row's force (or moment) vector, as validate
reports them, so the slow states weigh as much as the fast ones and a component near zero
does not blow up.  The CFD's own uncertainty of a state, where the table states it, is the
column u_F_rel (relative uncertainty of |F|, a fraction), and per load u_Fz_rel .. u_Mx_rel
(fractions of the same |F| or |M|); older tables lack them (NaN here).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

from ..cfd3d.force_table import WIND_COLUMNS

LOADS = ("Fz", "Fx", "Mz", "Mx")
LOAD_INDEX = (2, 0, 5, 3)                       # their places in the 6 wind-frame components
COORDINATES = ("rpm", "coning_deg", "feather_deg")
U_CFD_COLUMN = "u_F_rel"                        # the CFD's relative uncertainty of |F|, if the table has it
U_LOAD_COLUMNS = tuple(f"u_{load}_rel" for load in LOADS)   # each load's, a fraction of |F| or |M|


@dataclass
class States:
    frame: pd.DataFrame     # the table's rows (case, sweep, status, state, loads)
    x: np.ndarray           # (n, 3) rpm, coning [deg], feather [deg]
    cfd: np.ndarray         # (n, 4) LOADS [N, N m]
    scale: np.ndarray       # (n, 4) |CFD force| or |CFD moment| of the row
    u_cfd: np.ndarray       # (n,) the CFD's relative uncertainty of |F| (NaN: not stated)
    u_load: np.ndarray | None = None   # (n, 4) each load's, in units of scale (NaN: not stated)

    def __post_init__(self):
        if self.u_load is None:
            self.u_load = np.full((len(self.x), len(LOADS)), np.nan)

    def __len__(self) -> int:
        return len(self.x)

    def subset(self, mask) -> "States":
        mask = np.asarray(mask, bool)
        return States(self.frame[mask].reset_index(drop=True), self.x[mask], self.cfd[mask], self.scale[mask],
                      self.u_cfd[mask], self.u_load[mask])

    @property
    def cases(self) -> list[str]:
        return [str(c) for c in self.frame["case"]]


def table_states(df: pd.DataFrame, vehicle_name: str, statuses=("ok", "unconverged")) -> States:
    """The rows of one vehicle with one of the statuses (failed rows never), in table order."""
    sel = (df["vehicle"] == vehicle_name) & df["status"].isin(statuses) & (df["status"] != "failed")
    g = df[sel].reset_index(drop=True)
    wind = g[list(WIND_COLUMNS)].to_numpy(float)
    fmag = np.linalg.norm(wind[:, :3], axis=1)
    mmag = np.linalg.norm(wind[:, 3:], axis=1)
    scale = np.stack([fmag, fmag, mmag, mmag], axis=1)
    def column(name):
        return pd.to_numeric(g[name], errors="coerce").to_numpy(float) if name in g else np.full(len(g), np.nan)
    u_load = np.stack([column(c) for c in U_LOAD_COLUMNS], axis=1).reshape(len(g), len(LOADS))
    return States(g, g[list(COORDINATES)].to_numpy(float), wind[:, list(LOAD_INDEX)], scale, column(U_CFD_COLUMN),
                  u_load)


def model_loads(fn, vehicle, states: States) -> np.ndarray:
    """(n, 4) LOADS of a model fn(vehicle, v_cm_b, omega_b) -> (F_b, M_b) at the states, wind frame."""
    from ..validate.compare import model_wind_loads
    return np.array([model_wind_loads(fn, vehicle, row)[list(LOAD_INDEX)]
                     for _, row in states.frame.iterrows()]).reshape(len(states), len(LOADS))

"""The hover trim's 95 % band from the model's own uncertainty (docs/calibration.md).

Three sources, taken as independent:

- the calibration's correction parameters: their Laplace covariance (calibrate/fit.py), moved
  along each of its principal directions by -1 and +1 std (so correlated parameters move
  together), within the fit's box.  A parameter the CFD states did not constrain keeps its prior width, and the band
  carries it;
- the calibration's GP: its predictive std of each fitted load (Fz, Fx, Mz, Mx in the wind
  frame) at the trim state.  A load error is taken in the GP's own form, a constant times
  (rpm / 1000)^2, so it follows the rotation rate when the trim moves;
- the section tables: the leave-one-out RMS error of cl and cd in attached flow (the table's
  accuracy block), as a uniform offset of every wing section's cl (or cd) before the
  calibration's correction.  The correction was fitted on top of these tables, so part of
  such an offset is absorbed by it: this part of the band is an upper bound.

Linearised propagation: each source is moved by -1 and +1 std, the vehicle re-trimmed
(starting from the nominal trim) and the half-difference of the trims is that source's 1-std
effect; the variances add, and the band is +-1.96 std.  Where a source at -1 or +1 std leaves no
trim (the drag factor's +1 std asks more power than the motor has), the slope is taken over a
smaller step and the band lists the source under `beyond_envelope`: the band is then the
linearised spread, and its edge on that side is a state the vehicle cannot hold.  A source with zero std costs nothing
and adds nothing, so the band is exactly zero without uncertainty and grows linearly with it
(`scale`).  Fy and My have no GP (they are not fitted) and no band from it.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import SimulationError
from ..frames import wind_axes
from ..vehicle.mass import mass_properties
from .trim import G0, trim_hover

Z95 = 1.959963984540054            # two-sided 95 % of a normal distribution
OUTPUTS = ("rpm", "feather_deg", "coning_deg", "prop_rpm")
GP_LOADS = ("Fz", "Fx", "Mz", "Mx")
GP_INDEX = (2, 0, 5, 3)            # their places in the 6 wind-frame components
UNSTATED = "the tables state no uncertainty (no accuracy block, or analytic sections): not in the band"


def trim_outputs(tr) -> np.ndarray:
    return np.array([tr.rpm, math.degrees(tr.feather), math.degrees(tr.coning), tr.prop_speed * 30 / math.pi])


class LoadOffsetAero:
    """A quasi-steady model with a wind-frame load added, delta_w (rpm / rpm0)^2 (GP form)."""

    held = False

    def __init__(self, aero, delta_w, rpm0: float):
        self.aero, self.delta_w, self.rpm0 = aero, np.asarray(delta_w, float), float(rpm0)

    def totals(self, v_cm_b, omega_b, flap, wind_b=None):
        F, M = self.aero.totals(v_cm_b, omega_b, flap, wind_b)
        om = np.asarray(omega_b, float)
        q = (np.linalg.norm(om) * 30 / math.pi / self.rpm0) ** 2
        C = np.array(wind_axes(om)).reshape(3, 3)   # body -> wind; its transpose turns back
        return F + q * C.T @ self.delta_w[:3], M + q * C.T @ self.delta_w[3:]


@dataclass
class Source:
    name: str
    std: float                 # 1 std of the source [N, N m, or coefficient]
    unit: str
    effect: np.ndarray = field(default_factory=lambda: np.zeros(len(OUTPUTS)))   # 1-std effect on OUTPUTS
    note: str = ""
    beyond: str = ""           # where its band passes the trim envelope ("no trim at +1 std ..."), else ""


def gp_std_at(record: dict, tr) -> np.ndarray:
    """(4,) the GP's std of GP_LOADS at the trim state [N, N m]."""
    from ..calibrate.residual_gp import ResidualGP
    x = [tr.rpm, math.degrees(tr.coning), math.degrees(tr.feather)]
    return ResidualGP.from_record(record["gp"]).predict([x])[1][0]


def table_std(vehicle) -> dict:
    """{"cl": std, "cd": std}: the largest attached-flow leave-one-out RMS over the vehicle's wing
    section tables (0 where the sections are analytic: no stated uncertainty)."""
    import json

    from ..tables.registry import table_path, vehicle_section_tables
    out = {"cl": 0.0, "cd": 0.0}
    for name in vehicle_section_tables(vehicle):
        acc = json.loads(table_path(name).read_text(encoding="utf-8")).get("accuracy", {}).get("leave_one_out", {})
        for c in out:
            rms = acc.get(c, {}).get("attached", {}).get("rms")
            if isinstance(rms, (int, float)) and math.isfinite(rms):
                out[c] = max(out[c], float(rms))
    return out


@dataclass
class TrimBand:
    nominal: np.ndarray        # OUTPUTS of the nominal trim
    sources: list
    scale: float

    @property
    def std(self) -> np.ndarray:
        return np.sqrt(sum((s.effect ** 2 for s in self.sources), np.zeros(len(OUTPUTS))))

    @property
    def half_width(self) -> np.ndarray:
        return Z95 * self.std

    def to_dict(self) -> dict:
        return {"method": "linearised: each source moved by -1 and +1 std, re-trimmed; variances added; "
                          "95 % = 1.96 std",
                "scale": self.scale, "outputs": list(OUTPUTS),
                "nominal": dict(zip(OUTPUTS, self.nominal.tolist())),
                "band95": dict(zip(OUTPUTS, self.half_width.tolist())),
                "std": dict(zip(OUTPUTS, self.std.tolist())),
                "failed": [f"{s.name}: {s.note}" for s in self.sources if not np.all(np.isfinite(s.effect))],
                "beyond_envelope": [f"{s.name}: {s.beyond}" for s in self.sources if s.beyond],
                "unstated": [s.name for s in self.sources if s.note == UNSTATED],
                "sources": [{"name": s.name, "std": s.std, "unit": s.unit,
                             "effect_1std": dict(zip(OUTPUTS, s.effect.tolist())), "note": s.note}
                            for s in self.sources]}


def trim_band(vehicle, inflow: str, record: dict | None, nominal=None, scale: float = 1.0,
              gp: bool = True, tables: bool = True, parameters: bool = True) -> TrimBand:
    """The 95 % band of the hover trim of the model make_aero(vehicle, inflow, calibration=record)
    (module doc).  scale multiplies every source's std (0: no uncertainty)."""
    from ..aero.factory import make_aero
    from ..calibrate.correction import Correction, corrected_sections
    aero = make_aero(vehicle, inflow, calibration=record)
    tr0 = nominal if nominal is not None else trim_hover(vehicle, aero)
    guess = {"rate": tr0.rate, "coning": tr0.coning, "feather": tr0.feather, "prop_speed": tr0.prop_speed}
    x0 = trim_outputs(tr0)
    weight = mass_properties(vehicle).mass * G0
    sources = []

    def effect(make_model) -> tuple[np.ndarray, str, str]:
        """1-std effect by central differences.  Where -1 or +1 std has no trim (the motor cannot
        hold the rate), the step halves down to 1/8 std for the derivative, and the third item
        says where the band passes the vehicle's trim envelope.  Returns (effect, note, beyond)."""
        def trimmed(sign):
            return trim_outputs(trim_hover(vehicle, make_model(sign), guess=guess))
        out, fails = {}, []
        for sign in (-1.0, 1.0):
            try:
                out[sign] = trimmed(sign)
            except SimulationError as exc:
                fails.append((sign, exc))
        if not fails:
            return (out[1.0] - out[-1.0]) / 2, "", ""
        where = " and ".join(f"{s:+g} std" for s, _ in fails)
        beyond = f"no trim at {where} of {scale:g} x this source"
        for h in (0.5, 0.25, 0.125):
            try:
                lo, hi = trimmed(-h), trimmed(h)
            except SimulationError:
                continue
            return (hi - lo) / (2 * h), f"{beyond} ({fails[0][1]}); its 1-std effect is the slope over +-{h:g} std", beyond
        return np.full(len(OUTPUTS), np.nan), f"no trim at {where} nor within 1/8 std: {fails[0][1]}", ""

    if parameters and record is not None:
        from ..calibrate.apply import with_correction
        from ..calibrate.correction import BOUNDS, PARAMETERS
        from ..calibrate.record import record_correction, record_covariance
        box = np.array([BOUNDS[p] for p in PARAMETERS])
        mean = np.array(list(record_correction(record).as_dict().values()))
        cov = record_covariance(record)
        lam, vec = np.linalg.eigh(cov)
        sd = np.sqrt(np.maximum(np.diag(cov), 1e-300))
        for k in np.argsort(lam)[::-1]:
            d = vec[:, k] * math.sqrt(max(float(lam[k]), 0.0))          # 1 std along this direction
            main = PARAMETERS[int(np.argmax(np.abs(d) / sd))]
            s = Source(f"correction parameters, direction {len(sources) + 1}", scale * float(np.linalg.norm(d)), "1",
                       note="principal direction of the parameters' covariance, per std: "
                            + ", ".join(f"{p} {x:+.3g}" for p, x in zip(PARAMETERS, d)) + f" (mostly {main})")
            if s.std > 0:
                def model(sign, d=scale * d):
                    moved = np.clip(mean + sign * d, box[:, 0], box[:, 1])     # the fit's box truncates it
                    return make_aero(vehicle, inflow, calibration=with_correction(record, Correction(*moved)))
                s.effect, note, s.beyond = effect(model)
                s.note = "; ".join(n for n in (s.note, note) if n)
            sources.append(s)
    if gp and record is not None:
        std = scale * gp_std_at(record, tr0)
        for k, load in enumerate(GP_LOADS):
            s = Source(f"calibration GP {load}", float(std[k]), "N" if load.startswith("F") else "N m",
                       note=f"{100 * std[k] / weight:.1f} % of the weight" if load.startswith("F") else "")
            if s.std > 0:
                def model(sign, k=k):
                    d = np.zeros(6)
                    d[GP_INDEX[k]] = sign * std[k]
                    return LoadOffsetAero(aero, d, tr0.rpm)
                s.effect, note, s.beyond = effect(model)
                s.note = "; ".join(n for n in (s.note, note) if n)
            sources.append(s)
    if tables:
        tstd = table_std(vehicle)
        base = make_aero(vehicle, inflow)
        for coef in ("cl", "cd"):
            s = Source(f"section tables {coef}", scale * tstd[coef], "1",
                       note="attached-flow leave-one-out RMS, a uniform offset on every wing section (upper bound)"
                       if tstd[coef] > 0 else UNSTATED)
            if s.std > 0:
                def model(sign, coef=coef, d=s.std):
                    off = {f"{coef}_offset": sign * d}
                    return make_aero(vehicle, inflow, section_models=corrected_sections(base, Correction(), **off),
                                     calibration=record)
                s.effect, note, s.beyond = effect(model)
                s.note = note or s.note
            sources.append(s)
    return TrimBand(x0, sources, scale)

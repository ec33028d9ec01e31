"""The translating-wing check: the vehicle's wing alone, flying straight at the hover Reynolds number.

    python -m monocopter.cfd3d.translating case    --mesh fam1 --alpha 5 --work DIR [--np 2] [--iterations N]
    python -m monocopter.cfd3d.translating record  --mesh fam1 --alpha 5 --work DIR   (a solve stopped by hand)
    python -m monocopter.cfd3d.translating collect --mesh fam1 --work DIR --out tables/cfd3d/translating
    python -m monocopter.cfd3d.translating models  --alpha 0 5 10       (the reduced-order side only)

A lift with a known answer on the mesh settings of the rotating cases (a level of
mesh3d.LEVELS): no rotation, no disc, so whatever the CFD loses here is the mesh's
own, not the rotating frame's.  The wing (geometry.wing_triangles, the closed wing
with its section thickness) is pitched to the angle of attack alpha at 75 % span
(the station twist relative to that station kept), root quarter chord at the
origin, span along +y, leading edge towards -x.  Air comes in along +x at the
speed of the 75 %-span station in the trimmed hover (Omega at hover_rpm_guess
times that station's distance from the spin axis through the CM), so the chord
Reynolds number there is the hover one.  Stock simpleFoam, laminar, steady
(openfoam_cases/wing3d/); the box around the wing has the level's background
cell, surface levels, layers and region levels (a wake box and a tube along each
tip vortex), so its cells at the wing are those of the rotating case.

Compared with, on the same 2-D table (tables/<section>.json):
- the project's fixed-wing blade elements (aero.elements.straight_wing_elements)
  with inflow none (the 2-D lift, no induction) and free_wake (the free vortex
  wake of a wing started impulsively, kept for max_age);
- lifting-line theory with uniform downwash (elliptic loading, e = 1): the wing
  lift coefficient CL solves CL = cl(alpha - CL / (pi AR)); for a linear section
  this is the finite-wing slope a0 / (1 + a0 / (pi AR));
- and, as a diagnostic, the same lifting line on the inviscid thin-airfoil section
  (a0 = 2 pi, the camber line's zero-lift angle): what a wing whose boundary layer
  does not decamber the section would lift.
"""
from __future__ import annotations

import argparse
import csv
import dataclasses
import datetime as _dt
import io
import json
import math
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

from ..errors import InputError, MonocopterError
from ..vehicle import load_vehicle, mass_properties
from . import geometry, mesh3d
from .span_loading import plot as plot_span_loading, strip_loading

TEMPLATE = "wing3d"
# box around the wing, in spans: x from -UPSTREAM to DOWNSTREAM, y and z HALF_WIDTH either
# side of mid-span; whole numbers of the family's background cell (2.5 spans / n_core)
UPSTREAM, DOWNSTREAM, HALF_WIDTH = 2.5, 6.25, 3.125
PLANFORMS = ("finite", "infinite", "rectangular")
WAKE_SPANS = 20.0       # free wake kept this many spans behind the wing (max_age = WAKE_SPANS b / V)
STEP_SPANS = 0.125      # free-wake time step: the wing moves this many spans per step
SPAN_BINS = 12          # strips of the span loading (the forces function object's binData)


@dataclasses.dataclass(frozen=True)
class TranslatingSpec:
    vehicle: str = "samarai"
    alpha_deg: float = 5.0       # geometric angle of attack of the 75 %-span station
    mesh: str = "fam1"
    iterations: int = 800        # SIMPLE iterations
    average_iterations: int = 200  # loads averaged over the last ones
    nprocs: int = 1
    # "finite": the vehicle's wing with its free ends; "infinite": its 75 %-span section
    # extruded through a slab one background cell wide with slip sides (a 2-D wing on the
    # 3-D mesh spec: the mesh's own section lift, without tips or downwash)
    planform: str = "finite"
    # "rectangular": the 75 %-span section at its chord, straight and untwisted, of this aspect
    # ratio (span = aspect_ratio x chord), both ends free, on the same cells (the background cell
    # of the vehicle's span): does the finite wing's lift per section approach the infinite wing's
    # as the span grows?
    aspect_ratio: float | None = None
    # diagnostic variants of the level: its wing surface refinement level and wall layers
    # (None: the level's own); the case and its result carry the level they made
    wing_level: int | None = None
    n_layers: int | None = None
    band_chords: float | None = None          # MeshLevel.band_chords, near_wake_chords
    near_wake_chords: float | None = None

    def level(self) -> mesh3d.MeshLevel:
        """The mesh level of the case: self.mesh with this spec's overrides (wing_level, n_layers,
        band_chords, near_wake_chords) and a name that lists them."""
        if self.mesh not in mesh3d.LEVELS:
            raise InputError("translating case", "mesh", f"level '{self.mesh}'", ", ".join(mesh3d.LEVELS))
        lev = mesh3d.LEVELS[self.mesh]
        change = {}
        if self.wing_level is not None:
            change["wing_level"] = (int(self.wing_level),) * 2
        if self.n_layers is not None:
            change["n_layers"] = int(self.n_layers)
        for key in ("band_chords", "near_wake_chords"):
            if getattr(self, key) is not None:
                change[key] = float(getattr(self, key))
        if not change:
            return lev
        tags = (("w", self.wing_level), ("l", self.n_layers), ("b", self.band_chords), ("n", self.near_wake_chords))
        name = lev.name + "".join(f"-{k}{v:g}" for k, v in tags if v is not None)
        return dataclasses.replace(lev, name=name, **change)

    def check(self, source: str = "translating case") -> None:
        if self.planform not in PLANFORMS:
            raise InputError(source, "planform", f"'{self.planform}'", ", ".join(PLANFORMS))
        if (self.planform == "rectangular") != (self.aspect_ratio is not None):
            raise InputError(source, "aspect_ratio", f"{self.aspect_ratio} with planform {self.planform}",
                             "a value for the rectangular planform only")
        if self.aspect_ratio is not None and not 1.0 <= float(self.aspect_ratio) <= 20.0:
            raise InputError(source, "aspect_ratio", f"value {self.aspect_ratio}", "1-20")
        if not -20.0 <= self.alpha_deg <= 20.0:
            raise InputError(source, "alpha_deg", f"value {self.alpha_deg:g}", "-20 to 20 deg")
        if self.mesh not in mesh3d.LEVELS or mesh3d.LEVELS[self.mesh].wing_mode != "solid":
            solid = [k for k, v in mesh3d.LEVELS.items() if v.wing_mode == "solid"]
            raise InputError(source, "mesh", f"level '{self.mesh}'", "a level with the solid wing: " + ", ".join(solid))
        if not 10 <= self.iterations <= 100000 or not 1 <= self.average_iterations < self.iterations:
            raise InputError(source, "iterations", f"{self.iterations} with average_iterations {self.average_iterations}",
                             "10-100000, 1 <= average_iterations < iterations")
        if not 1 <= int(self.nprocs) <= 64:
            raise InputError(source, "nprocs", f"value {self.nprocs}", "1-64")
        if self.wing_level is not None and not 3 <= int(self.wing_level) <= 9:
            raise InputError(source, "wing_level", f"value {self.wing_level}", "3-9 (snappy surface refinement level)")
        if self.n_layers is not None and not 0 <= int(self.n_layers) <= 20:
            raise InputError(source, "n_layers", f"value {self.n_layers}", "0-20")
        for key in ("band_chords", "near_wake_chords"):
            x = getattr(self, key)
            if x is not None and not 0.0 <= float(x) <= 3.0:
                raise InputError(source, key, f"value {x}", "0-3 chords")


@dataclasses.dataclass(frozen=True)
class HoverCondition:
    rpm: float          # trim spin rate (the vehicle's hover_rpm_guess)
    y_station: float    # [m] the 75 %-span station (reference frame y)
    radius: float       # [m] its distance from the spin axis through the CM
    speed: float        # [m/s] Omega * radius: the translating wing's airspeed
    chord: float        # [m] chord at the station
    reynolds: float     # speed * chord / nu
    span: float         # [m]
    area: float         # [m^2] planform area
    aspect_ratio: float


def hover_condition(v) -> HoverCondition:
    """The hover Reynolds number of the wing at 75 % span, at the vehicle's hover RPM."""
    w = v.wing
    y75 = float(w.y[0] + 0.75 * (w.y[-1] - w.y[0]))
    cm = mass_properties(v).cm
    radius = float(math.hypot(np.interp(y75, w.y, w.x_quarter_chord) - cm[0], y75 - cm[1]))
    speed = v.hover_rpm_guess * 2 * math.pi / 60 * radius
    chord = float(np.interp(y75, w.y, w.chord))
    span = float(w.y[-1] - w.y[0])
    area = float(np.sum(0.5 * (w.chord[1:] + w.chord[:-1]) * np.diff(w.y)))
    return HoverCondition(float(v.hover_rpm_guess), y75, radius, speed, chord, speed * chord / v.air.kinematic_viscosity,
                          span, area, span ** 2 / area)


def pitched_wing(v, alpha: float):
    """The wing with its twist set so that the 75 %-span station is at alpha [rad]."""
    w = v.wing
    t75 = np.interp(hover_condition(v).y_station, w.y, w.twist)
    return dataclasses.replace(w, twist=np.asarray(w.twist, float) - t75 + alpha)


def core_cell(span: float, n_core: int) -> float:
    """[m] a level's background cell: 2.5 spans / n_core (MeshLevel.n_core)."""
    return 2.5 * span / n_core


def slab_y(span: float, lev: mesh3d.MeshLevel) -> tuple[float, float]:
    """[m] y bounds of the infinite wing's slab: one background cell about mid-span (clear of
    the tip tubes, inside the wake box)."""
    w = core_cell(span, lev.n_core)
    return 0.5 * span - 0.5 * w, 0.5 * span + 0.5 * w


def wing_span(spec: "TranslatingSpec", hc: HoverCondition) -> float:
    """[m] the span of the case's wing: the vehicle's, or aspect_ratio chords (rectangular)."""
    return float(spec.aspect_ratio) * hc.chord if spec.planform == "rectangular" else hc.span


def extra_y_cells(spec: "TranslatingSpec", hc: HoverCondition) -> int:
    """Background cells the box gains in y for a rectangular wing longer than the vehicle's: its
    span beyond the vehicle's, rounded up to whole cells (0 for the other planforms)."""
    if spec.planform != "rectangular":
        return 0
    h = core_cell(hc.span, spec.level().n_core)
    return max(0, int(math.ceil((wing_span(spec, hc) - hc.span) / h - 1e-9)))


def box_y(spec: "TranslatingSpec", hc: HoverCondition) -> tuple[float, float]:
    """[m] y bounds of the box: HALF_WIDTH vehicle spans about mid-span, widened by the extra
    cells of a longer wing about its own mid-span; the infinite wing's slab."""
    b, lev = hc.span, spec.level()
    if spec.planform == "infinite":
        return slab_y(b, lev)
    half = HALF_WIDTH * b + 0.5 * extra_y_cells(spec, hc) * core_cell(b, lev.n_core)
    mid = 0.5 * wing_span(spec, hc)
    return mid - half, mid + half


def box_counts(lev: mesh3d.MeshLevel, planform: str = "finite", extra_y: int = 0) -> tuple[int, int, int]:
    """Background cells (x, y, z) of the box: the level's core cell, 2.5 spans / n_core (the
    infinite wing's slab is one cell wide; a longer wing's box extra_y more in y)."""
    out = []
    for length in (UPSTREAM + DOWNSTREAM, 2 * HALF_WIDTH, 2 * HALF_WIDTH):
        if planform == "infinite" and len(out) == 1:
            out.append(1)
            continue
        n = length / 2.5 * lev.n_core
        if abs(n - round(n)) > 1e-9:
            raise ValueError(f"mesh level {lev.name}: {length:g} spans is {n:g} background cells, not a whole number")
        out.append(int(round(n)) + (extra_y if len(out) == 1 else 0))
    return tuple(out)


def block_mesh_dict(span: float, lev: mesh3d.MeshLevel, planform: str = "finite",
                    y_bounds: tuple[float, float] | None = None, extra_y: int = 0) -> str:
    """blockMeshDict of the box: uniform cells, patches inlet (x min), outlet (x max), sides
    (slip; for the infinite wing the slab's y faces too, which makes them symmetry planes).
    y_bounds and extra_y: a longer wing's box (box_y, extra_y_cells)."""
    x0, x1 = -UPSTREAM * span, DOWNSTREAM * span
    y0, y1 = (0.5 - HALF_WIDTH) * span, (0.5 + HALF_WIDTH) * span
    if planform == "infinite":
        y0, y1 = slab_y(span, lev)
    if y_bounds is not None:
        y0, y1 = y_bounds
    z0, z1 = -HALF_WIDTH * span, HALF_WIDTH * span
    nx, ny, nz = box_counts(lev, planform, extra_y)
    v = [(x0, y0, z0), (x1, y0, z0), (x1, y1, z0), (x0, y1, z0), (x0, y0, z1), (x1, y0, z1), (x1, y1, z1), (x0, y1, z1)]
    vtxt = "\n".join(f"    ({x:.8g} {y:.8g} {z:.8g})" for x, y, z in v)
    return f"""FoamFile {{ version 2.0; format ascii; class dictionary; object blockMeshDict; }}
convertToMeters 1;
vertices
(
{vtxt}
);
blocks ( hex (0 1 2 3 4 5 6 7) ({nx} {ny} {nz}) simpleGrading (1 1 1) );
edges ();
boundary
(
    inlet  {{ type patch; faces ( (0 4 7 3) ); }}
    outlet {{ type patch; faces ( (1 2 6 5) ); }}
    sides  {{ type patch; faces ( (0 1 5 4) (3 7 6 2) (0 3 2 1) (4 5 6 7) ); }}
);
"""


def wing_regions(lev: mesh3d.MeshLevel, span: float, chord: float,
                 planform: str = "finite", wing_span: float | None = None) -> list[tuple[str, str, int]]:
    """Refinement regions: the near wake (a box from ahead of the wing to 1.5 spans behind) at the
    level's wake level and a tube of radius 0.12 span (as around the rotating tip path) along
    each end's trailing vortex at its tip level (the infinite wing has no ends: the box only).
    Sizes in vehicle spans `span`; a longer wing (wing_span) has the box and tubes at its ends."""
    b, bw = span, span if wing_span is None else wing_span
    wake = (f"type searchableBox; min ({-0.2 * b:.6g} {-0.15 * b:.6g} {-0.25 * b:.6g}); "
            f"max ({1.5 * b:.6g} {bw + 0.15 * b:.6g} {0.25 * b:.6g});")
    tube = lambda y: (f"type searchableCylinder; point1 ({-0.5 * chord:.6g} {y:.6g} 0); "  # noqa: E731
                      f"point2 ({1.5 * b:.6g} {y:.6g} 0); radius {0.12 * b:.6g};")
    out = [("wake", wake, lev.wake_level)]
    if planform != "infinite":
        out += [("rootTip", tube(0.0), lev.tip_level), ("tip", tube(bw), lev.tip_level)]
    return out


def near_wake_box(lev: mesh3d.MeshLevel, wing, chord: float, y_range: tuple[float, float]) -> list:
    """The box of the wing's cells behind its trailing edge (every station's, pitched by its
    twist about its quarter chord): from just ahead of it to MeshLevel.near_wake_chords chords
    (of `chord`) behind, 0.15 chord above and below, over y_range; [] when the level has none."""
    if lev.near_wake_chords <= 0:
        return []
    te = geometry.trailing_edge(wing)
    x_te, z_te = te[:, 0], te[:, 2]
    pad = 0.05 * chord
    box = (f"type searchableBox; min ({x_te.min() - pad:.6g} {y_range[0] - pad:.6g} {z_te.min() - 0.15 * chord:.6g}); "
           f"max ({x_te.max() + lev.near_wake_chords * chord:.6g} {y_range[1] + pad:.6g} {z_te.max() + 0.15 * chord:.6g});")
    return [("nearWake", box, lev.wing_level[1])]


def straight_section_wing(v, alpha: float, y0: float, y1: float):
    """The 75 %-span section at its chord and alpha [rad], straight along y from y0 to y1."""
    w, hc = v.wing, hover_condition(v)
    two = lambda x: np.array([x, x], float)  # noqa: E731
    return dataclasses.replace(w, y=np.array([y0, y1]), chord=two(hc.chord), twist=two(alpha),
                               section=(w.section[int(np.searchsorted(w.y, hc.y_station))],) * 2,
                               x_quarter_chord=two(np.interp(hc.y_station, w.y, w.x_quarter_chord)),
                               z_quarter_chord=two(0.0), flap=None)


def infinite_wing(v, alpha: float, span: float, lev: mesh3d.MeshLevel):
    """The 75 %-span section at alpha [rad], extruded straight along y one slab width beyond
    each side of the slab (the sides cut it; its closed ends lie outside the mesh)."""
    y0, y1 = slab_y(span, lev)
    pad = y1 - y0
    return straight_section_wing(v, alpha, y0 - pad, y1 + pad)


def case_wing(spec: "TranslatingSpec", v, alpha: float):
    """The case's wing at alpha [rad]: the vehicle's pitched, the slab's section, or the rectangle."""
    hc = hover_condition(v)
    if spec.planform == "finite":
        return pitched_wing(v, alpha)
    if spec.planform == "infinite":
        return infinite_wing(v, alpha, hc.span, spec.level())
    return straight_section_wing(v, alpha, 0.0, wing_span(spec, hc))


def wing_condition(spec: "TranslatingSpec", hc: HoverCondition) -> HoverCondition:
    """The hover condition with the case's wing's span, area and aspect ratio (the rectangle's)."""
    if spec.planform != "rectangular":
        return hc
    b = wing_span(spec, hc)
    return dataclasses.replace(hc, span=b, area=b * hc.chord, aspect_ratio=b / hc.chord)


def reference_area(spec: "TranslatingSpec", hc: HoverCondition) -> float:
    """[m^2] the lift coefficient's reference: the planform, or the slab's chord x width."""
    if spec.planform == "infinite":
        y0, y1 = slab_y(hc.span, spec.level())
        return hc.chord * (y1 - y0)
    return wing_condition(spec, hc).area


def _fill(text: str, values: dict) -> str:
    from .case3d import _fill as fill
    return fill(text, values)


def build_case(spec: TranslatingSpec, case_dir: Path) -> dict:
    """Write the case directory (template, wing STL, mesh dictionaries); return its facts."""
    spec.check()
    v = load_vehicle(spec.vehicle)
    hc = hover_condition(v)
    lev = spec.level()
    from .case3d import case_from_template
    case_dir = Path(case_dir)
    tri_dir = case_from_template(TEMPLATE, case_dir)
    b, alpha = hc.span, math.radians(spec.alpha_deg)
    wing = case_wing(spec, v, alpha)
    tris = geometry.wing_triangles(wing)
    geometry.write_stl(tri_dir / "wing.stl", "wing", tris)
    y_box, extra = box_y(spec, hc), extra_y_cells(spec, hc)
    (case_dir / "system" / "blockMeshDict").write_text(block_mesh_dict(b, lev, spec.planform, y_box, extra))
    y_loc = float(np.dot((0.283, 0.717), slab_y(b, lev))) if spec.planform == "infinite" else \
        0.5 * wing_span(spec, hc) + 0.517 * (0.5 * (y_box[1] - y_box[0]))
    loc = (0.913 * DOWNSTREAM * b, y_loc, 0.377 * HALF_WIDTH * b)
    y_range = slab_y(b, lev) if spec.planform == "infinite" else (float(wing.y[0]), float(wing.y[-1]))
    regions = (wing_regions(lev, b, float(np.max(wing.chord)), spec.planform, wing_span(spec, hc))
               + near_wake_box(lev, wing, hc.chord, y_range))
    (case_dir / "system" / "snappyHexMeshDict").write_text(
        mesh3d.snappy_dict(lev, {"wing": "wing.stl"}, regions, loc, bands=mesh3d.wing_bands(lev, hc.chord)))
    values = {"ITERATIONS": int(spec.iterations), "RHO": v.air.density, "NU": v.air.kinematic_viscosity,
              "SPEED": f"{hc.speed:.10g}", "NPROCS": int(spec.nprocs), "SPAN_BINS": SPAN_BINS}
    for rel in ("system/controlDict", "system/decomposeParDict", "constant/transportProperties", "0/U"):
        p = case_dir / rel
        p.write_text(_fill(p.read_text(), values))
    facts = {"spec": dataclasses.asdict(spec), "hover": dataclasses.asdict(hc), "mesh_level": dataclasses.asdict(lev),
             "box_cells": list(box_counts(lev, spec.planform, extra)), "wing_triangles": int(len(tris)),
             "reference_area_m2": reference_area(spec, hc),
             "wing_twist_deg": np.degrees(wing.twist).tolist()}
    (case_dir / "translating.json").write_text(json.dumps(facts, indent=1))
    return facts


def run_case(spec: TranslatingSpec, work: Path, nice: int = 19) -> dict:
    """Build, mesh (blockMesh, snappyHexMesh, checkMesh), solve; record_case writes the result."""
    from ..atomic import write_text
    from .case3d import _mpirun, _run

    root = Path(work) / case_id(spec)
    case_dir = root / "case"
    build_case(spec, case_dir)
    wall = {}
    steps = [("blockMesh", ["blockMesh"]), ("snappyHexMesh", ["snappyHexMesh", "-overwrite"]), ("checkMesh", ["checkMesh"])]
    for log, app in steps:
        t0 = time.time()
        _run(app, case_dir, log, nice=nice)
        wall[log] = time.time() - t0
    for stray in case_dir.glob("constant/polyMesh/*Level"):
        stray.unlink()
    write_text(root / "mesh_wall_s.json", json.dumps(wall))
    if spec.nprocs > 1:
        _run(["decomposePar", "-force"], case_dir, "decomposePar", nice=nice)
        _mpirun(["simpleFoam"], case_dir, "solver", int(spec.nprocs), nice=nice)
    else:
        _run(["simpleFoam"], case_dir, "solver", nice=nice)
    for d in list(case_dir.glob("processor*")):
        shutil.rmtree(d, ignore_errors=True)
    return record_case(root)


def record_case(root: Path) -> dict:
    """<root>/result.json from a meshed case's logs and force history; also for a solve stopped
    before its end time (`iterations_run` then says how far it went)."""
    from ..atomic import write_text
    from ..foam.forces import read_force_moment_history
    from ..vehicle import vehicle_fingerprint
    from .case3d import n_cells
    from .mesh_report import checkmesh_summary, layer_summary

    root = Path(root)
    case_dir = root / "case"
    facts = json.loads((case_dir / "translating.json").read_text())
    spec = TranslatingSpec(**facts["spec"])
    facts["cells"] = n_cells(case_dir)
    snappy = (case_dir / "log.snappyHexMesh").read_text()
    facts["layers"] = layer_summary(snappy)
    facts["checkMesh"] = checkmesh_summary((case_dir / "log.checkMesh").read_text())
    it, F, _ = read_force_moment_history(case_dir / "postProcessing" / "forces")
    if len(it) < spec.average_iterations + 1 or not np.all(np.isfinite(F)):
        raise MonocopterError(f"{case_dir}: simpleFoam wrote {len(it)} force rows (non-finite or too few)")
    # CPU seconds as the applications report them (snappyHexMesh's total, the solver's ExecutionTime)
    mesh_cpu = re.findall(r"Finished meshing in = ([\d.eE+-]+) s", snappy)
    solver = re.findall(r"ExecutionTime = ([\d.eE+-]+) s\s+ClockTime = ([\d.eE+-]+) s",
                        (case_dir / "log.solver").read_text())
    mesh_wall = root / "mesh_wall_s.json"
    last = F[-spec.average_iterations:]
    v, hc = load_vehicle(spec.vehicle), HoverCondition(**facts["hover"])
    q = dynamic_pressure_area(v, hc, facts.get("reference_area_m2"))
    result = {**facts, "vehicle_sha256": vehicle_fingerprint(spec.vehicle), "iterations_run": int(it[-1]),
              "stopped_early": int(it[-1]) < spec.iterations,
              "lift_N": float(last[:, 2].mean()), "drag_N": float(last[:, 0].mean()), "side_N": float(last[:, 1].mean()),
              "CL": float(last[:, 2].mean() / q), "CD": float(last[:, 0].mean() / q),
              # convergence: the lift's range over the averaging window, relative to its mean
              "lift_spread": float(np.ptp(last[:, 2]) / max(abs(last[:, 2].mean()), 1e-30)),
              "cpu_time_s": {"snappyHexMesh": float(mesh_cpu[-1]) if mesh_cpu else None,
                             "simpleFoam": float(solver[-1][0]) if solver else None},
              "wall_time_s": {**(json.loads(mesh_wall.read_text()) if mesh_wall.is_file() else {}),
                              "simpleFoam": float(solver[-1][1]) if solver else None},
              "lift_history_N": F[:: max(1, len(F) // 200), 2].tolist(),
              "span_loading": strip_loading(case_dir, case_wing(spec, v, math.radians(spec.alpha_deg)),
                                            dynamic_pressure_area(v, hc, 1.0), spec.average_iterations)}
    write_text(root / "result.json", json.dumps(result, indent=1))
    return result


def dynamic_pressure_area(v, hc: HoverCondition, area: float | None = None) -> float:
    """[N] 1/2 rho V^2 S of the translating wing (vehicle v): the lift and drag coefficients'
    reference (S the planform, or `area`: the infinite wing's slab)."""
    return 0.5 * v.air.density * hc.speed ** 2 * (hc.area if area is None else area)


def case_id(spec: TranslatingSpec) -> str:
    tail = f"-ar{spec.aspect_ratio:g}" if spec.planform == "rectangular" else {"finite": "", "infinite": "-infinite"}[spec.planform]
    return f"{spec.vehicle}-{spec.level().name}-alpha{spec.alpha_deg:+05.1f}{tail}"


# ---- the reduced-order side -----------------------------------------------------------------

def _section(v):
    names = set(v.wing.section)
    if len(names) != 1:
        raise InputError(v.name, "wing.section", f"sections {sorted(names)}", "one section along the span")
    from ..tables.registry import section_model
    name = names.pop()
    return name, section_model(name, required=True)


def model_lift(v, alpha: float, n_elements: int = 16, spec: TranslatingSpec | None = None) -> dict:
    """Lift coefficients of the wing at alpha [rad]: blade elements (inflow none, free wake) and LLT;
    the vehicle's wing, or the case's (spec: the rectangular planform)."""
    from ..aero.elements import span_edges, straight_wing_elements
    from ..aero.model import AeroModel
    from ..aero.wake import WakeSettings

    spec = spec or TranslatingSpec()
    hc = wing_condition(spec, hover_condition(v))
    name, table = _section(v)
    wing = case_wing(spec, v, alpha)
    els = straight_wing_elements(span_edges(float(wing.y[0]), float(wing.y[-1]), n_elements),
                                 lambda y: np.interp(y, wing.y, wing.chord), lambda y: np.interp(y, wing.y, wing.twist),
                                 section=name)
    q = dynamic_pressure_area(v, hc)
    v_b = np.array([-hc.speed, 0.0, 0.0])        # the wing flies leading edge (-x) first
    out = {}
    m = AeroModel(els, {name: table}, inflow="none", air=v.air)
    out["CL_be_none"] = float(m.loads(v_b, np.zeros(3), 0.0).force_b[2] / q)
    dt = STEP_SPANS * hc.span / hc.speed
    settings = WakeSettings(max_age=WAKE_SPANS * hc.span / hc.speed, precision="float64")
    m = AeroModel(els, {name: table}, inflow="free_wake", wake_settings=settings, air=v.air)
    n = int(math.ceil(1.05 * settings.max_age / dt))
    lift = []
    for k in range(n):
        lift.append(m.step(k * dt, dt, v_b * k * dt, np.eye(3), v_b, np.zeros(3), 0.0).force_b[2])
    tail = np.asarray(lift[-int(round(1.0 / STEP_SPANS)):])    # the last span of travel
    out["CL_be_free_wake"] = float(tail.mean() / q)
    out["free_wake_tail_spread"] = float(np.ptp(tail) / max(abs(tail.mean()), 1e-30))
    out["CL_llt"] = lifting_line_cl(table, alpha, hc)
    a0 = 2 * math.pi
    out["CL_llt_thin"] = a0 / (1 + a0 / (math.pi * hc.aspect_ratio)) * (alpha - thin_airfoil_zero_lift(name))
    out["cl_2d"] = float(table.coefficients(np.array([alpha]), 0.0, hc.reynolds)[0][0])
    return out


def thin_airfoil_zero_lift(section: str, n: int = 4000) -> float:
    """Zero-lift angle [rad] of a section's camber line by thin-airfoil theory:
    alpha_L0 = -(1/pi) int_0^pi dz/dx (cos t - 1) dt, x = (1 - cos t) / 2 (no viscous effects)."""
    x, zu, zl = geometry.section_profile(section, n)      # cosine spacing: uniform in t
    zc = 0.5 * (zu + zl)
    t = np.linspace(0.0, math.pi, n + 1)
    tm = 0.5 * (t[1:] + t[:-1])
    slope = np.diff(zc) / np.diff(x)
    return float(-np.sum(slope * (np.cos(tm) - 1) * np.diff(t)) / math.pi)


def lifting_line_cl(table, alpha: float, hc: HoverCondition) -> float:
    """Lifting line with uniform downwash (elliptic loading, e = 1): CL = cl(alpha - CL / (pi AR)),
    cl of the section table at the 75 %-span Re; solved by damped fixed-point iteration."""
    cl = lambda a: float(table.coefficients(np.array([a]), 0.0, hc.reynolds)[0][0])  # noqa: E731
    CL = cl(alpha)
    for _ in range(500):
        new = cl(alpha - CL / (math.pi * hc.aspect_ratio))
        if abs(new - CL) < 1e-12:
            return new
        CL = 0.5 * (CL + new)
    raise MonocopterError(f"lifting line: no fixed point at alpha {math.degrees(alpha):g} deg")


# ---- the table --------------------------------------------------------------------------------

COLUMNS = ("alpha_deg", "CL_cfd", "CD_cfd", "lift_spread", "CL_2d", "CL_be_none", "CL_be_free_wake", "CL_llt",
           "CL_llt_thin", "deficit_vs_be_none", "deficit_vs_be_free_wake", "deficit_vs_llt", "deficit_vs_llt_thin",
           "cells", "iterations", "cpu_s_mesh", "cpu_s_solve")


CASE_KEYS = ("spec", "cells", "layers", "checkMesh", "iterations_run", "stopped_early", "lift_N", "drag_N", "side_N",
             "lift_spread", "wall_time_s", "cpu_time_s", "span_loading")


def case_record(result: dict, extra: tuple = ()) -> dict:
    """What a table's provenance keeps of a case's result: CASE_KEYS and `extra` (span_loading only
    where the case wrote one: cases run before the bins have none)."""
    return {k: result[k] for k in (*CASE_KEYS, *extra) if k != "span_loading" or result.get(k) is not None}


def results_from_work(work: Path, mesh: str, vehicle: str = "samarai", planform: str = "finite",
                      aspect_ratio: float | None = None) -> list[dict]:
    """The result.json of each case of this level under work (written by run_case or record_case)."""
    results = [json.loads(p.read_text()) for p in sorted(Path(work).glob(f"{vehicle}-{mesh}-alpha*/result.json"))]
    results = [r for r in results if r["spec"].get("planform", "finite") == planform
               and r["spec"].get("aspect_ratio") == aspect_ratio]
    if not results:
        raise MonocopterError(f"translating collect: no {vehicle}-{mesh}-alpha*/result.json under {work}")
    return results


def results_from_table(provenance: Path, mesh: str, vehicle: str = "samarai") -> list[dict]:
    """The CFD results a shipped table recorded (its .json), to compare them with the reduced-order
    models on today's section table without the case folders (which are not kept).  Refused when the
    vehicle definition changed since the CFD ran, since the CFD would then be of another wing."""
    from ..vehicle import vehicle_fingerprint
    prov = json.loads(Path(provenance).read_text())
    if prov.get("vehicle") != vehicle or prov.get("mesh_level", {}).get("name", mesh) != mesh:
        raise MonocopterError(f"translating collect: {provenance} is of vehicle {prov.get('vehicle')!r}, "
                              f"not {vehicle!r} on {mesh}")
    if prov["vehicle_sha256"] != vehicle_fingerprint(vehicle):
        raise MonocopterError(f"translating collect: {provenance} was run on another definition of vehicle "
                              f"{vehicle!r} (vehicle_sha256 differs); re-run its cases")
    q = dynamic_pressure_area(load_vehicle(vehicle), HoverCondition(**prov["hover"]))
    out = []
    for case in prov["cases"]:
        if case["spec"]["mesh"] != mesh:
            raise MonocopterError(f"translating collect: {provenance} holds a case on {case['spec']['mesh']}, not {mesh}")
        out.append({**case, "vehicle_sha256": prov["vehicle_sha256"], "mesh_level": prov["mesh_level"],
                    "CL": case["lift_N"] / q, "CD": case["drag_N"] / q})
    return out


def write_rows_csv(path: Path, columns, rows: list[dict]) -> Path:
    """The rows as CSV (floats to 6 significant digits), written atomically; the folder is made."""
    from ..atomic import write_text
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=columns, lineterminator="\n")
    w.writeheader()
    for row in rows:
        w.writerow({k: (f"{x:.6g}" if isinstance(x, float) else x) for k, x in row.items()})
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    return write_text(path, buf.getvalue())


def collect(mesh: str, work: Path | None, out: Path, vehicle: str = "samarai",
            recorded: Path | None = None, aspect_ratio: float | None = None) -> tuple[Path, Path, Path | None]:
    """translating_<mesh>.csv and .json (provenance) from the result.json files under work, or from
    the cases a table already recorded (`recorded`, its .json): the references are always made anew
    on today's section table.  aspect_ratio: the rectangular wing's cases instead
    (translating_<mesh>-ar<A>.csv).  Also the span loading's plot (<name>-span.png) where the
    cases have one (else None)."""
    from ..atomic import write_text
    from ..filehash import sha256_file
    from ..tables.registry import table_path
    if (work is None) == (recorded is None):
        raise MonocopterError("translating collect: give the case folder (--work) or a recorded table (--recorded)")
    planform = "finite" if aspect_ratio is None else "rectangular"
    results = (results_from_work(work, mesh, vehicle, planform, aspect_ratio) if recorded is None
               else results_from_table(recorded, mesh, vehicle))
    v = load_vehicle(vehicle)
    rows = []
    for r in sorted(results, key=lambda r: r["spec"]["alpha_deg"]):
        a = r["spec"]["alpha_deg"]
        mod = model_lift(v, math.radians(a), spec=TranslatingSpec(**r["spec"]))
        c = r["CL"]
        cpu = r["cpu_time_s"]
        rows.append({"alpha_deg": a, "CL_cfd": c, "CD_cfd": r["CD"], "lift_spread": r["lift_spread"],
                     "CL_2d": mod["cl_2d"], "CL_be_none": mod["CL_be_none"], "CL_be_free_wake": mod["CL_be_free_wake"],
                     "CL_llt": mod["CL_llt"], "CL_llt_thin": mod["CL_llt_thin"],
                     # the CFD's lift below each reference, relative to the reference
                     "deficit_vs_be_none": 1 - c / mod["CL_be_none"],
                     "deficit_vs_be_free_wake": 1 - c / mod["CL_be_free_wake"],
                     "deficit_vs_llt": 1 - c / mod["CL_llt"], "deficit_vs_llt_thin": 1 - c / mod["CL_llt_thin"],
                     "cells": r["cells"],
                     "iterations": r["iterations_run"], "cpu_s_mesh": cpu["snappyHexMesh"], "cpu_s_solve": cpu["simpleFoam"]})
    out = Path(out)
    name = f"translating_{mesh}" + ("" if aspect_ratio is None else f"-ar{aspect_ratio:g}")
    csv_path = write_rows_csv(out / f"{name}.csv", COLUMNS, rows)
    hc = wing_condition(TranslatingSpec(**results[0]["spec"]), hover_condition(v))
    prov = {
        "table": csv_path.name, "made": _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"),
        "command": f"python -m monocopter.cfd3d.translating collect --mesh {mesh}"
                   + (f" --recorded {recorded}" if recorded is not None else ""),
        "vehicle": vehicle, "vehicle_sha256": results[0]["vehicle_sha256"], "hover": dataclasses.asdict(hc),
        "solver": "simpleFoam (OpenFOAM v1912), laminar, SIMPLEC, linearUpwind (openfoam_cases/wing3d)",
        "mesh_level": results[0]["mesh_level"], "section_table": f"tables/{_section(v)[0]}.json",
        "models": {"be_none": "aero.elements.straight_wing_elements, inflow none, 16 elements",
                   "be_free_wake": f"the same, free_wake, max_age {WAKE_SPANS:g} spans / V, step {STEP_SPANS:g} span, "
                                   "float64, mean over the last span of travel",
                   "llt": "CL = cl(alpha - CL / (pi AR)), e = 1, cl of the table at the 75 %-span Re",
                   "llt_thin": "2 pi / (1 + 2 / AR) (alpha - alpha_L0), alpha_L0 of the camber line by "
                               "thin-airfoil theory (no viscous effects)"},
        "section_table_sha256": sha256_file(table_path(_section(v)[0])),
        "cases_from": str(recorded) if recorded is not None else "case folders",
        "cases": [case_record(r) for r in results],
    }
    json_path = write_text(out / f"{name}.json", json.dumps(prov, indent=1))
    png = plot_span_loading(prov["cases"], out / f"{name}-span.png", f"Span loading, {name.removeprefix('translating_')}")
    return csv_path, json_path, png


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m monocopter.cfd3d.translating", description=__doc__.split("\n\n")[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    c = sub.add_parser("case", help="mesh and solve the wing at each angle")
    c.add_argument("--mesh", default="fam1")
    c.add_argument("--alpha", type=float, nargs="+", required=True, help="angles of attack [deg]")
    c.add_argument("--work", type=Path, required=True, help="folder of the cases")
    c.add_argument("--np", type=int, default=1)
    c.add_argument("--iterations", type=int, default=TranslatingSpec.iterations)
    c.add_argument("--vehicle", default="samarai")
    c.add_argument("--planform", choices=PLANFORMS, default="finite")
    c.add_argument("--aspect-ratio", type=float, help="the rectangular planform's span / chord")
    c.add_argument("--wing-level", type=int, help="the wing's snappy surface level instead of the mesh level's")
    c.add_argument("--layers", type=int, help="wall layers instead of the mesh level's")
    c.add_argument("--band", type=float, help="chords of the wing's own cells about it (MeshLevel.band_chords)")
    c.add_argument("--near-wake", type=float, help="chords of them behind the trailing edge (near_wake_chords)")
    k = sub.add_parser("collect", help="write the table from the cases' results")
    k.add_argument("--mesh", default="fam1")
    k.add_argument("--work", type=Path, help="folder of the cases")
    k.add_argument("--recorded", type=Path,
                   help="a table's .json: its recorded CFD cases against the models on today's section table")
    k.add_argument("--out", type=Path, default=Path("tables/cfd3d/translating"))
    k.add_argument("--vehicle", default="samarai")
    k.add_argument("--aspect-ratio", type=float, help="the rectangular wing's cases of this aspect ratio")
    r = sub.add_parser("record", help="write result.json of cases whose solve was stopped before its end")
    r.add_argument("--mesh", default="fam1")
    r.add_argument("--alpha", type=float, nargs="+", required=True)
    r.add_argument("--work", type=Path, required=True)
    r.add_argument("--vehicle", default="samarai")
    r.add_argument("--planform", choices=PLANFORMS, default="finite")
    r.add_argument("--aspect-ratio", type=float)
    r.add_argument("--wing-level", type=int)
    r.add_argument("--layers", type=int)
    r.add_argument("--band", type=float)
    r.add_argument("--near-wake", type=float)
    m = sub.add_parser("models", help="print the reduced-order lift coefficients only")
    m.add_argument("--alpha", type=float, nargs="+", required=True)
    m.add_argument("--vehicle", default="samarai")
    m.add_argument("--aspect-ratio", type=float, help="the rectangular wing of this aspect ratio instead")
    a = ap.parse_args(argv)
    try:
        if a.cmd == "case":
            for alpha in a.alpha:
                spec = TranslatingSpec(vehicle=a.vehicle, alpha_deg=alpha, mesh=a.mesh, iterations=a.iterations,
                                       average_iterations=min(TranslatingSpec.average_iterations, a.iterations // 4),
                                       nprocs=a.np, planform=a.planform, aspect_ratio=a.aspect_ratio,
                                       wing_level=a.wing_level, n_layers=a.layers,
                                       band_chords=a.band, near_wake_chords=a.near_wake)
                r = run_case(spec, a.work)
                print(f"alpha {alpha:+.1f} deg: CL {r['CL']:.4f} CD {r['CD']:.4f} (spread {r['lift_spread']:.2%}), "
                      f"{r['cells']} cells, solver CPU {r['cpu_time_s']['simpleFoam']:.0f} s")
        elif a.cmd == "record":
            for alpha in a.alpha:
                root = Path(a.work) / case_id(TranslatingSpec(vehicle=a.vehicle, alpha_deg=alpha, mesh=a.mesh,
                                                              planform=a.planform, aspect_ratio=a.aspect_ratio,
                                                              wing_level=a.wing_level,
                                                              n_layers=a.layers, band_chords=a.band,
                                                              near_wake_chords=a.near_wake))
                if not (root / "case" / "translating.json").is_file():
                    raise MonocopterError(f"translating record: no case at {root}")
                res = record_case(root)
                print(f"alpha {alpha:+.1f} deg: CL {res['CL']:.4f} after {res['iterations_run']} iterations "
                      f"(spread {res['lift_spread']:.2%})")
        elif a.cmd == "collect":
            paths = collect(a.mesh, a.work, a.out, a.vehicle, recorded=a.recorded, aspect_ratio=a.aspect_ratio)
            print("\n".join(str(p) for p in paths if p))
        else:
            v = load_vehicle(a.vehicle)
            spec = TranslatingSpec(vehicle=a.vehicle, planform="finite" if a.aspect_ratio is None else "rectangular",
                                   aspect_ratio=a.aspect_ratio)
            spec.check("translating models")
            hc = wing_condition(spec, hover_condition(v))
            print(f"hover: {hc.rpm:g} RPM, station y {hc.y_station:.3f} m at r {hc.radius:.4f} m, V {hc.speed:.3f} m/s, "
                  f"Re {hc.reynolds:.0f}, AR {hc.aspect_ratio:.3f}")
            for alpha in a.alpha:
                mod = model_lift(v, math.radians(alpha), spec=spec)
                print(f"alpha {alpha:+.1f} deg: " + ", ".join(f"{k} {x:.4f}" for k, x in mod.items()))
    except (MonocopterError, subprocess.CalledProcessError, RuntimeError) as exc:
        print(f"translating: error: {exc}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""One 3-D rotating-frame case: generate it from openfoam_cases/rotor3d/, mesh it, run it.

A case is a flight state of hover type (no translation): spin rate [RPM] about
the CFD z axis, coning and feather [deg] of Omega in the body frame, the vehicle
placed by geometry.placement.  The far field is air at rest in the inertial
frame, so the relative velocity starts (and stays, far away) at -Omega x r.

Four solvers (`solver` in the spec, docs/cfd3d.md):
- pimpleFoam-MRF (default; stock pimpleFoam with an MRF zone over every cell):
  the rotating-frame equations for the absolute velocity U, constant Omega;
- SRFPimpleFoam (stock): the relative velocity Urel, constant Omega;
- rotatingFramePimpleFoam (the project's, openfoam_cases/solvers/): Urel with
  Omega(t) from constant/rotatingFrameProperties and the Euler term;
- rotatingFramePimpleFoam-absolute: the project's solver with `formulation
  absolute`, the absolute velocity U with the discrete equations of
  pimpleFoam-MRF (the same fields to round-off at constant RPM), Omega(t) from
  constant/rotatingFrameProperties.
At constant RPM all four solve the same equations.  The relative-velocity forms
carry -Omega x r (75 m/s at the wall at 600 RPM) and drift on these meshes, so
the absolute-velocity form is the default.
"""
from __future__ import annotations

import json
import math
import re
import shutil
import subprocess
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

from ..foam.env import foam_env, solver_path
from ..errors import InputError
from ..paraview import write_foam_marker
from ..paths import openfoam_cases_dir
from ..vehicle import load_vehicle
from . import geometry, mesh3d

TEMPLATE = "rotor3d"
SOLVERS = ("pimpleFoam-MRF", "SRFPimpleFoam", "rotatingFramePimpleFoam", "rotatingFramePimpleFoam-absolute")
# solvers for the absolute velocity U (U = 0 far away, fixed time step)
ABSOLUTE_SOLVERS = ("pimpleFoam-MRF", "rotatingFramePimpleFoam-absolute")
# solver name -> (OpenFOAM application, velocity field, rotation dictionary in constant/)
APPLICATIONS = {"pimpleFoam-MRF": ("pimpleFoam", "U", "MRFProperties"),
                "SRFPimpleFoam": ("SRFPimpleFoam", "Urel", "SRFProperties"),
                "rotatingFramePimpleFoam": ("rotatingFramePimpleFoam", "Urel", "rotatingFrameProperties"),
                "rotatingFramePimpleFoam-absolute": ("rotatingFramePimpleFoam", "U", "rotatingFrameProperties")}
FAR_PATCHES = ("side", "top", "bottom")


@dataclass(frozen=True)
class CaseSpec:
    """Everything that defines a 3-D case (angles in degrees, as in the config files)."""

    vehicle: str = "samarai"
    rpm: float = 600.0
    coning_deg: float = 0.0
    feather_deg: float = 5.0
    pivot_r_m: tuple[float, float, float] | None = None   # None: spin about the CM
    with_disc: bool = True
    mesh: str = "tiny"
    revolutions: float = 3.0      # simulated time, in revolutions
    average_revolutions: float = 1.0
    max_co: float = 0.9
    n_outer: int = 2              # PIMPLE outer correctors (>= 2: the explicit Coriolis source stays stable)
    n_corr: int = 1               # pressure correctors per outer corrector
    solver: str = "pimpleFoam-MRF"
    nprocs: int = 1
    write_revolutions: float = 1.0  # fields written every this many revolutions (the last 2 kept): where a run resumes
    extra: dict = field(default_factory=dict)

    def check(self, source: str = "case") -> None:
        if not 1.0 <= self.rpm <= 20000.0:
            raise InputError(source, "rpm", f"value {self.rpm:g}", "1-20000 RPM")
        for name in ("coning_deg", "feather_deg"):
            val = getattr(self, name)
            if not -89.0 <= val <= 89.0:
                raise InputError(source, name, f"value {val:g}", "-89 to 89 deg")
        if self.mesh not in mesh3d.LEVELS:
            raise InputError(source, "mesh", f"unknown level '{self.mesh}'", ", ".join(mesh3d.LEVELS))
        if self.solver not in SOLVERS:
            raise InputError(source, "solver", f"unknown solver '{self.solver}'", ", ".join(SOLVERS))
        if not 0.0 < self.average_revolutions < self.revolutions <= 200:
            raise InputError(source, "revolutions", f"{self.revolutions:g} with average_revolutions "
                             f"{self.average_revolutions:g}", "0 < average_revolutions < revolutions <= 200")
        if not 0.05 <= self.max_co <= 20:
            raise InputError(source, "max_co", f"value {self.max_co:g}", "0.05-20")
        if not 1 <= int(self.nprocs) <= 256:
            raise InputError(source, "nprocs", f"value {self.nprocs}", "1-256")
        if not 0.01 <= self.write_revolutions <= 200:
            raise InputError(source, "write_revolutions", f"value {self.write_revolutions:g}", "0.01-200")

    @property
    def omega(self) -> float:
        """Spin rate [rad/s]."""
        return self.rpm * 2 * math.pi / 60.0

    @property
    def period(self) -> float:
        """One revolution [s]."""
        return 60.0 / self.rpm


def _fill(text: str, values: dict) -> str:
    for k, v in values.items():
        text = text.replace(f"@{k}@", str(v))
    left = re.findall(r"@[A-Z_]+@", text)
    if left:
        raise RuntimeError(f"template placeholders not filled: {sorted(set(left))}")
    return text


def _split(n: int) -> tuple[int, int]:
    """Two factors of n, as square as possible, for hierarchical decomposition in x, y."""
    a = int(math.isqrt(n))
    while n % a:
        a -= 1
    return n // a, a


def case_from_template(template: str, case_dir: Path) -> Path:
    """A fresh copy of openfoam_cases/<template> at case_dir (an old one is removed); returns
    its constant/triSurface folder, where the geometry's STLs go."""
    case_dir = Path(case_dir)
    if case_dir.exists():
        shutil.rmtree(case_dir)
    shutil.copytree(openfoam_cases_dir() / template, case_dir)
    tri_dir = case_dir / "constant" / "triSurface"
    tri_dir.mkdir(parents=True, exist_ok=True)
    return tri_dir


def build_case(spec: CaseSpec, case_dir: Path) -> dict:
    """Write the case directory (templates, STLs, mesh dictionaries); return its geometry facts."""
    spec.check()
    v = load_vehicle(spec.vehicle)
    pl = geometry.placement(v, math.radians(spec.coning_deg), math.radians(spec.feather_deg), spec.pivot_r_m)
    case_dir = Path(case_dir)
    tri_dir = case_from_template(TEMPLATE, case_dir)
    lev = mesh3d.LEVELS[spec.mesh]
    surfaces = geometry.vehicle_surfaces(v, pl, with_disc=spec.with_disc, wing_mode=lev.wing_mode)
    stls = {}
    for name, tris in surfaces.items():
        geometry.write_stl(tri_dir / f"{name}.stl", name, tris)
        stls[name] = f"{name}.stl"
    span = v.wing.span
    r_swept = geometry.bounding_radius(surfaces)
    dom = mesh3d.Domain.for_span(span)
    ring = geometry._outward(mesh3d.tip_ring_triangles(r_swept, 0.12 * span, -0.05 * span))
    geometry.write_stl(tri_dir / "tipRing.stl", "tipRing", ring)
    (case_dir / "system" / "blockMeshDict").write_text(mesh3d.block_mesh_dict(dom, lev))
    loc = (0.37 * dom.core_half, 0.29 * dom.core_half, 0.61 * dom.z_up)
    regions, bands = mesh3d.rotor_regions(lev, r_swept, span), {}
    if lev.band_chords > 0 or lev.near_wake_chords > 0:     # the banded family (mesh3d.BAND_FAMILY)
        from .translating import hover_condition
        chord = hover_condition(v).chord
        bands = mesh3d.wing_bands(lev, chord)
        if lev.near_wake_chords > 0:
            wake = geometry.rotor_near_wake_triangles(v.wing, pl, lev.near_wake_chords * chord, 0.15 * chord, 0.05 * chord)
            geometry.write_stl(tri_dir / "nearWake.stl", "nearWake", wake)
            regions.append(("nearWake", 'type triSurfaceMesh; file "nearWake.stl";', lev.wing_level[1]))
    (case_dir / "system" / "snappyHexMeshDict").write_text(mesh3d.snappy_dict(lev, stls, regions, loc, bands=bands))

    fixed_dt = spec.solver in ABSOLUTE_SOLVERS
    nx, ny = _split(int(spec.nprocs))
    patches = " ".join(['"wing.*"'] + (["disc"] if "disc" in surfaces else []))
    cofr = " ".join(f"{c:.10g}" for c in pl.cm_cfd)
    dt = float(f"{time_step(spec, lev, dom, r_swept):.6g}") if fixed_dt else float(f"{spec.period / 2000:.6g}")
    values = {
        "SOLVER": APPLICATIONS[spec.solver][0], "OMEGA": f"{spec.omega:.10g}",
        "END_TIME": f"{end_time(spec, dt if fixed_dt else None):.8g}", "DELTA_T": f"{dt:.6g}",
        "ADJUST": "no" if fixed_dt else "yes", "WRITE_INTERVAL": f"{spec.write_revolutions * spec.period:.8g}",
        "MAX_CO": spec.max_co, "MAX_DELTA_T": f"{spec.period / 40:.6g}", "FORCE_PATCHES": patches,
        "RHO": v.air.density, "U_FIELD": APPLICATIONS[spec.solver][1], "COFR": cofr, "NPROCS": int(spec.nprocs), "NX": nx, "NY": ny,
        "NU": v.air.kinematic_viscosity, "RPM": f"{spec.rpm:.8g}",
        "N_OUTER": int(spec.n_outer), "N_CORR": int(spec.n_corr),
        "PREF_POINT": f"{0.11 * dom.core_half:.6g} {0.07 * dom.core_half:.6g} {0.8 * dom.z_up:.6g}",
    }
    rot_dict = APPLICATIONS[spec.solver][2]
    for name in ("SRFProperties", "MRFProperties", "rotatingFrameProperties"):
        if name != rot_dict:
            (case_dir / "constant" / name).unlink()
    for rel in ("system/controlDict", "system/decomposeParDict", "system/fvSolution",
                "constant/transportProperties") + ((f"constant/{rot_dict}",) if rot_dict else ()):
        p = case_dir / rel
        p.write_text(_fill(p.read_text(), values))
    if spec.solver == "rotatingFramePimpleFoam-absolute":
        (case_dir / "constant" / "rotatingFrameProperties").write_text(_absolute_frame_dict(values["OMEGA"]))
    facts = {"spec": asdict(spec), "span_m": span, "swept_radius_m": r_swept, "domain": asdict(dom),
             "mesh_level": asdict(lev), "cm_cfd_m": pl.cm_cfd.tolist(), "C_wb": pl.C_wb.tolist(),
             "pivot_r_m": pl.pivot_r.tolist(), "cm_r_m": pl.cm_r.tolist(),
             "surfaces": {k: int(len(t)) for k, t in surfaces.items()}}
    (case_dir / "case3d.json").write_text(json.dumps(facts, indent=1))
    write_foam_marker(case_dir)     # ParaView opens the case by this file
    return facts


def _absolute_frame_dict(omega: str) -> str:
    """rotatingFrameProperties of the absolute formulation: the frame of MRFProperties (omega [rad/s])."""
    return ("FoamFile { version 2.0; format ascii; class dictionary; object rotatingFrameProperties; }\n"
            "// rotatingFramePimpleFoam, absolute velocity U (docs/solver.md): the equations of\n"
            "// pimpleFoam + MRF over every cell; the container walls are at rest, the vehicle's\n"
            "// walls turn with the frame (U = Omega x r)\n"
            "formulation     absolute;\n"
            "origin          (0 0 0);\n"
            "axis            (0 0 1);\n"
            f"omega           constant {omega};\n"
            f"nonRotatingPatches ({' '.join(FAR_PATCHES)});\n")


def time_step(spec: CaseSpec, lev: mesh3d.MeshLevel, dom: mesh3d.Domain, swept_radius: float) -> float:
    """Fixed time step [s]: Courant number max_co at the vehicle's smallest cells moving at Omega r_max.

    pimpleFoam's adjustable time step uses the absolute flux, not the relative
    one, so MRF cases use this step; at most 1/40 revolution, a whole number of steps
    per revolution.
    """
    h_min = 2 * dom.core_half / lev.n_core / 2 ** max(lev.wing_level[1], lev.disc_level[1])
    dt_max = min(spec.max_co * h_min / (spec.omega * swept_radius), spec.period / 40)
    # a whole number of steps per revolution, whatever the run's length: a run extended to more
    # revolutions resumes with the step it started with
    return spec.period / math.ceil(spec.period / dt_max - 1e-9)


def end_time(spec: CaseSpec, dt: float | None) -> float:
    """The run's end time [s]: `revolutions`, rounded up to a whole number of fixed steps dt
    (OpenFOAM stops at the step nearest the end time), or exact for an adjustable step (None)."""
    end = spec.revolutions * spec.period
    return end if dt is None else math.ceil(end / dt - 1e-3) * dt   # dt is written with 6 digits


def _run(app: list[str], case_dir: Path, log: str, nice: int = 10, timeout: float | None = None) -> None:
    exe = solver_path(app[0])
    if exe is None:
        raise FileNotFoundError(f"OpenFOAM application '{app[0]}' not found")
    cmd = (["nice", "-n", str(nice)] if nice else []) + [str(exe)] + app[1:]
    with open(case_dir / f"log.{log}", "w") as fh:
        res = subprocess.run(cmd, cwd=case_dir, env=foam_env(), stdout=fh, stderr=subprocess.STDOUT,
                             timeout=timeout)
    if res.returncode != 0:
        raise RuntimeError(f"{app[0]} failed (exit {res.returncode}), see {case_dir / ('log.' + log)}")


def _mpirun(app: list[str], case_dir: Path, log: str, nprocs: int, nice: int = 10,
            timeout: float | None = None) -> None:
    exe = solver_path(app[0])
    if exe is None:
        raise FileNotFoundError(f"OpenFOAM application '{app[0]}' not found")
    cmd = (["nice", "-n", str(nice)] if nice else []) + ["mpirun", "-np", str(nprocs), str(exe), "-parallel"] + app[1:]
    with open(case_dir / f"log.{log}", "w") as fh:
        res = subprocess.run(cmd, cwd=case_dir, env=foam_env(), stdout=fh, stderr=subprocess.STDOUT,
                             timeout=timeout)
    if res.returncode != 0:
        raise RuntimeError(f"mpirun {app[0]} failed (exit {res.returncode}), see {case_dir / ('log.' + log)}")


def n_cells(case_dir: Path) -> int:
    """Cell count of the case's mesh, from the owner file's header note."""
    head = (Path(case_dir) / "constant" / "polyMesh" / "owner").read_bytes()[:2000].decode("latin-1")
    m = re.search(r"nCells:\s*(\d+)", head)
    if not m:
        raise RuntimeError(f"no cell count in {case_dir}/constant/polyMesh/owner")
    return int(m.group(1))


def _read_vector_field(path: Path) -> np.ndarray:
    """internalField of an ASCII volVectorField (nonuniform List<vector>)."""
    txt = Path(path).read_text()
    i = txt.index("internalField")
    m = re.search(r"nonuniform\s+List<vector>\s*(\d+)\s*\(", txt[i:])
    n = int(m.group(1))
    body = txt[i + m.end():]
    nums = np.array(re.findall(r"[-+0-9.eE]+", body[: body.index(")\n)") + 2]), dtype=float)
    return nums[: 3 * n].reshape(n, 3)


def write_initial_velocity(case_dir: Path, omega: float, solver: str = "pimpleFoam-MRF") -> None:
    """The velocity at t = 0: air at rest in the inertial frame.

    pimpleFoam-MRF and rotatingFramePimpleFoam-absolute: U = 0 (absolute velocity),
    the vehicle's walls turn with the frame (the solver sets them to Omega x r), the
    container's walls are at rest.
    Relative-velocity solvers: Urel = -Omega x r at every cell centre, noSlip on the
    vehicle, -Omega x r on the container's walls (at rest in the inertial frame).
    """
    case_dir = Path(case_dir)
    head = "FoamFile {{ version 2.0; format ascii; class volVectorField; object {}; }}\ndimensions [0 1 -1 0 0 0 0];\n"
    if solver in ABSOLUTE_SOLVERS:
        if solver == "pimpleFoam-MRF":
            _run(["topoSet"], case_dir, "topoSet")   # the MRF zone: every cell
        (case_dir / "0" / "U").write_text(
            head.format("U") + "internalField uniform (0 0 0);\nboundaryField\n{\n"
            '    "(wing.*|disc)" { type fixedValue; value uniform (0 0 0); }\n'
            '    "(side|top|bottom)" { type noSlip; }\n}\n')
        return
    _run(["postProcess", "-func", "writeCellCentres", "-time", "0"], case_dir, "writeCellCentres")
    C = _read_vector_field(case_dir / "0" / "C")
    U = np.stack([omega * C[:, 1], -omega * C[:, 0], np.zeros(len(C))], axis=1)  # -(w z) x r
    for extra in ("C", "Cx", "Cy", "Cz", "V"):
        (case_dir / "0" / extra).unlink(missing_ok=True)
    walls = '    "(wing.*|disc)" { type noSlip; }'
    # the container's walls are at rest in the inertial frame: Urel = -Omega x r on them
    far_bc = ("type rotatingFrameFarfield; value uniform (0 0 0);" if solver == "rotatingFramePimpleFoam"
              else "type SRFVelocity; inletValue uniform (0 0 0); relative no; value uniform (0 0 0);")
    far = "\n".join(f"    {p} {{ {far_bc} }}" for p in FAR_PATCHES)
    vals = "\n".join(f"({u[0]:.8g} {u[1]:.8g} {u[2]:.8g})" for u in U)
    (case_dir / "0" / "Urel").write_text(
        head.format("Urel") + f"internalField nonuniform List<vector> {len(U)}\n(\n{vals}\n)\n;\n"
        f"boundaryField\n{{\n{walls}\n{far}\n}}\n")


def mesh_case(case_dir: Path, timeout: float | None = None, nice: int = 10) -> int:
    """blockMesh + snappyHexMesh; returns the cell count."""
    case_dir = Path(case_dir)
    _run(["blockMesh"], case_dir, "blockMesh", nice=nice, timeout=timeout)
    _run(["snappyHexMesh", "-overwrite"], case_dir, "snappyHexMesh", nice=nice, timeout=timeout)
    for stray in case_dir.glob("constant/polyMesh/*Level"):
        stray.unlink()
    return n_cells(case_dir)


# spec fields a resumed run may change: a longer run, another process count
RESUME_FREE = ("revolutions", "nprocs")
CASE_FACTS = "case3d.json"


def _whole(time_dir: Path) -> bool:
    """Every file of a written time is whole: OpenFOAM ends each with a '// ***... //' line
    (a run killed while writing leaves a truncated file)."""
    files = [f for f in time_dir.rglob("*") if f.is_file()]
    if not any(f.name == "p" for f in files):
        return False
    for f in files:
        with open(f, "rb") as fh:
            fh.seek(max(0, f.stat().st_size - 200))
            if not fh.read().rstrip().endswith(b"//"):
                return False
    return True


def _written_times(folder: Path) -> dict[float, Path]:
    """{time: folder} of the times after 0 written whole in a case (or processor) folder."""
    from ..foam.times import time_dirs
    return {t: d for t, d in time_dirs(folder) if t > 0 and _whole(d)}


def _restart_points(case_dir: Path) -> tuple[list[float], list[float]]:
    """Times written whole at the top level, and in every processor folder, increasing."""
    procs = sorted(case_dir.glob("processor*"))
    top = sorted(_written_times(case_dir))
    if not procs:
        return top, []
    common = set(_written_times(procs[0]))
    for pdir in procs[1:]:
        common &= set(_written_times(pdir))
    return top, sorted(common)


def resume_time(spec: CaseSpec, case_dir: Path, vehicle_sha256: str, start: str = "rest") -> float | None:
    """The time a run of `spec` can restart from in case_dir, or None (build afresh).

    A run resumes when the folder holds a run of the same spec (all fields but
    RESUME_FREE equal), the same vehicle definition and the same start (`rest` or
    `steady`, run_case), with its mesh and fields written at a time after 0 and not
    after the new end time.
    """
    case_dir = Path(case_dir)
    try:
        old = json.loads((case_dir / CASE_FACTS).read_text())
        old_spec = old["spec"]
    except (OSError, ValueError, KeyError, TypeError):
        return None
    new_spec = asdict(spec)
    same = all(_same(old_spec.get(k), v) for k, v in new_spec.items() if k not in RESUME_FREE)
    if not same or old.get("vehicle_sha256") != vehicle_sha256 or (old.get("start") or {}).get("from", "rest") != start:
        return None
    procs = sorted(case_dir.glob("processor*"))
    top, par = _restart_points(case_dir)
    t = max(top[-1:] + par[-1:], default=0.0)
    has_mesh = (case_dir / "constant" / "polyMesh" / "owner").is_file() or (
        bool(procs) and all((d / "constant" / "polyMesh" / "owner").is_file() for d in procs))
    if t <= 0.0 or not has_mesh or t > spec.revolutions * spec.period * (1 + 1e-3):
        return None
    return t


def _same(a, b) -> bool:
    """Spec values equal after a JSON round trip (tuples come back as lists)."""
    return json.loads(json.dumps(a)) == json.loads(json.dumps(b))


def _set_entry(path: Path, key: str, value: str) -> None:
    """Replace the value of a top-level `key value;` entry of an OpenFOAM dictionary."""
    text, n = re.subn(rf"(?m)^{key}\s+[^;\n]*;", f"{key} {value};", path.read_text())
    if n != 1:
        raise RuntimeError(f"{path}: no single '{key}' entry to set")
    path.write_text(text)


def _prepare_resume(spec: CaseSpec, case_dir: Path, t_resume: float) -> None:
    """Point the case at the new end time and put the fields of t_resume where the solver reads them.

    Times after t_resume (written in part by a killed run) are removed, and all but
    the two latest written times before it.  Serial runs read <case>/<time>, parallel
    runs processor*/<time>: a run decomposed into the asked number of processes
    restarts from its processor folders; otherwise the time is reconstructed and,
    for a parallel run, decomposed anew.
    """
    from ..foam.times import time_dirs
    ctl = case_dir / "system" / "controlDict"
    fixed = re.search(r"(?m)^adjustTimeStep\s+no\b", ctl.read_text())
    dt = float(re.search(r"(?m)^deltaT\s+([-+0-9.eE]+);", ctl.read_text()).group(1))
    _set_entry(ctl, "endTime", f"{end_time(spec, dt if fixed else None):.8g}")
    procs = sorted(case_dir.glob("processor*"))
    top, par = _restart_points(case_dir)
    for folder, whole in [(case_dir, top)] + [(d, par) for d in procs]:
        keep = set([t for t in whole if t <= t_resume * (1 + 1e-9)][-2:])
        for t, d in time_dirs(folder):
            if t > 0 and t not in keep:
                shutil.rmtree(d)
    n = int(spec.nprocs)
    from_procs = bool(par) and par[-1] == t_resume
    if n > 1 and len(procs) == n and from_procs:
        return
    if from_procs and not (top and top[-1] == t_resume):
        _run(["reconstructPar", "-time", f"{t_resume:.8g}"], case_dir, "reconstructPar")
    if n > 1:
        nx, ny = _split(n)
        dpd = case_dir / "system" / "decomposeParDict"
        _set_entry(dpd, "numberOfSubdomains", str(n))
        dpd.write_text(re.sub(r"n \(\d+ \d+ 1\)", f"n ({nx} {ny} 1)", dpd.read_text()))
        _run(["decomposePar", "-force", "-time", f"{t_resume:.8g}"], case_dir, "decomposePar")


def map_start_fields(case_dir: Path, source_case: Path) -> float:
    """Put the flow of a steady solve of the same case (steady3d, the same mesh) into case_dir's
    time 0: mapFields -consistent -mapMethod mapNearest (exact on the same mesh) from the source's latest written time.
    The time 0 boundary conditions stay the case's own.  Returns the source time (iterations)."""
    from ..foam.times import time_dirs
    source_case = Path(source_case).resolve()

    def flow_times():
        return [t for t, d in time_dirs(source_case) if t > 0 and (d / "U").is_file() and (d / "p").is_file()]

    times = flow_times()
    if not times and list(source_case.glob("processor*")):
        _run(["reconstructPar", "-latestTime"], source_case, "reconstructPar-start")
        times = flow_times()
    if not times:
        raise RuntimeError(f"{source_case}: no written U and p to start the transient from")
    _run(["mapFields", str(source_case), "-consistent", "-mapMethod", "mapNearest", "-sourceTime", f"{times[-1]:.8g}"],
         case_dir, "mapFields")
    return times[-1]


def run_case(spec: CaseSpec, case_dir: Path, timeout: float | None = None, vehicle_sha256: str | None = None,
             start_from: Path | None = None) -> dict:
    """Build, mesh, initialise and run one case; returns run facts (wall time, cells, errors).

    start_from: a steady solve of the same state on the same mesh (steady3d.solve's folder):
    the run starts from its flow instead of from rest (map_start_fields), so it is periodic
    sooner; facts["start"] records which.

    A folder holding an unfinished run of the same case (resume_time) is not rebuilt:
    the solver restarts from its latest written time (`resumed_from_s`), and the
    force history spans the runs (foam.forces merges restarts).  Any other folder
    is wiped and built afresh.

    Errors of the solver run (crash, NaN trap, timeout) are caught and returned as
    {"error": ...} so that the caller records the case as failed.
    """
    case_dir = Path(case_dir)
    if vehicle_sha256 is None:
        from ..vehicle import vehicle_fingerprint
        vehicle_sha256 = vehicle_fingerprint(spec.vehicle)
    t0 = time.time()
    t_resume = resume_time(spec, case_dir, vehicle_sha256, "steady" if start_from else "rest")
    if t_resume is None:
        facts = build_case(spec, case_dir)
        facts["vehicle_sha256"] = vehicle_sha256
        facts["cells"] = mesh_case(case_dir, timeout=timeout)
        write_initial_velocity(case_dir, spec.omega, spec.solver)
        facts["start"] = {"from": "rest"}
        if start_from is not None:
            if spec.solver not in ABSOLUTE_SOLVERS:
                raise InputError("case", "solver", f"'{spec.solver}' solves the relative velocity",
                                 "an absolute-velocity solver to start from a steady MRF solve")
            it = map_start_fields(case_dir, start_from)
            facts["start"] = {"from": "steady", "case": str(start_from), "iterations": it}
        facts["resumed_from_s"] = None
        log = "solver"
    else:
        spec.check()
        facts = json.loads((case_dir / CASE_FACTS).read_text())
        facts["spec"] = asdict(spec)
        _prepare_resume(spec, case_dir, t_resume)
        facts["resumed_from_s"] = t_resume
        log = f"solver-from-{t_resume:.8g}"     # the earlier runs' logs stay
    (case_dir / CASE_FACTS).write_text(json.dumps(facts, indent=1))   # before the solver: a killed run resumes by it
    app = APPLICATIONS[spec.solver][0]
    facts["error"] = None
    try:
        if spec.nprocs > 1:
            if t_resume is None:
                _run(["decomposePar", "-force"], case_dir, "decomposePar")
            _mpirun([app], case_dir, log, spec.nprocs, timeout=timeout)
        else:
            _run([app], case_dir, log, timeout=timeout)
    except (RuntimeError, subprocess.TimeoutExpired) as exc:
        facts["error"] = str(exc)
    facts["wall_time_s"] = time.time() - t0
    (case_dir / CASE_FACTS).write_text(json.dumps(facts, indent=1))
    return facts

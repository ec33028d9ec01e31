# Shared helpers: the fidelity level, result folders, and the case lists, taken from
# the same package functions the per-case commands use (so the DAG and the
# commands can never disagree about which cases exist).
import sys
from pathlib import Path

import yaml

from monocopter.cfd2d import sweep2d as _sweep2d
from monocopter.cfd2d.case2d import CaseSpec as _CaseSpec
from monocopter.cfd3d import sweep3d as _sweep3d
from monocopter.schema import NAME_PATTERN as _NAME_PATTERN
from monocopter.errors import MonocopterError as _MonocopterError
from monocopter.schema import check_name as _check_name
from monocopter.vehicle import load_vehicle as _load_vehicle
from snakemake.exceptions import WorkflowError as _WorkflowError



def _checked(fn, *args):
    """A package reader's error as one line (file, field, allowed range), no traceback."""
    try:
        return fn(*args)
    except _MonocopterError as exc:
        raise _WorkflowError(f"bad configuration: {exc}") from None


FID = config["fidelity"]
PY = sys.executable
RESULTS = config["results"]
LOGS = f"{RESULTS}/logs/{FID}"
BENCH = f"{RESULTS}/benchmarks/{FID}"
RES2D = f"{RESULTS}/cfd2d/{FID}"
RES3D = f"{RESULTS}/cfd3d/{FID}"
TABLES = f"{RESULTS}/tables/{FID}"
VALID = f"{RESULTS}/validation/{FID}"
FLIGHTS = f"{RESULTS}/flights/{FID}"
REPORT = f"{RESULTS}/report_{FID}.md"
SOLVER_STAMP = f"{RESULTS}/solver.built"

CFG2D = _checked(_sweep2d.load_config, config["cfd2d_settings"])
CASES2D = {_CaseSpec(**c).name: c for c in _checked(_sweep2d.sweep_cases, CFG2D, FID)}
SECTIONS = sorted({c["section"] for c in CASES2D.values()})
LEVEL2D = int(CFG2D["fidelity"][FID]["mesh_level"])

CFG3D = _checked(_sweep3d.load_config, config["cfd3d_settings"])
# A level of cfd2d_settings alone (the maple seed's `samara`) is a 2-D-only level: it builds
# and ships section tables (its default target: the tables; ship_tables), and has no 3-D
# cases, calibration, flights or report, whose rules need the level in cfd3d_settings.
HAS3D = FID in CFG3D.get("fidelities", {})
CASES3D = _checked(_sweep3d.expand_cases, CFG3D, FID) if HAS3D else {}
# 3-D cases wait for the project's solver build only when they run it (stock solvers come
# with OpenFOAM), so a solver change does not make finished stock-solver cases stale.
SOLVER3D = _checked(_sweep3d.fidelity_solver, CFG3D, FID) if HAS3D else None
CFD3D_SOLVER_INPUT = [SOLVER_STAMP] if SOLVER3D in _sweep3d.PROJECT_SOLVERS else []
if HAS3D and not (FID in config["mpi_processes"] and FID in config["flights"]):
    raise _WorkflowError(f"bad configuration: config/config.yaml: mpi_processes and flights need a '{FID}' "
                         f"entry (a level with 3-D cases in {config['cfd3d_settings']})")
MPI_NP = int(config["mpi_processes"].get(FID, 1))
FLIGHT_SET = config["flights"].get(FID, {"scenarios": [], "duration_s": 0.0})
# the vehicle's name names its calibration file (checked like every name that becomes a path)
VEHICLE_NAME = _checked(_check_name, _checked(_load_vehicle, config["vehicle"]).name, config["vehicle"], "name")
CALIBRATION = f"{TABLES}/calibration/{VEHICLE_NAME}.json"

# Every name that becomes a path or a command argument is checked here, when the Snakefile is
# parsed: a bad one stops the workflow before any job or shell command exists.  (Section names
# are checked by load_config against the section catalogue.)
for _name in CASES2D:
    _checked(_check_name, _name, config["cfd2d_settings"], "case name")
for _name in CASES3D:
    _checked(_check_name, _name, config["cfd3d_settings"], "case name")
for _name in FLIGHT_SET["scenarios"]:
    _checked(_check_name, _name, "config/config.yaml", f"flights.{FID}.scenarios")


wildcard_constraints:
    section=_NAME_PATTERN.pattern,
    case=_NAME_PATTERN.pattern,
    case3d=_NAME_PATTERN.pattern,
    scenario=_NAME_PATTERN.pattern,


def cases2d_of(section):
    return [name for name, c in CASES2D.items() if c["section"] == section]


def parent_dir(name=0, up=1, of="output"):
    """A folder above a rule's input/output file (lint: no hard-coded path prefixes)."""

    def get(wildcards, input, output):
        files = input if of == "input" else output
        f = files[name] if isinstance(name, int) else getattr(files, name)
        if isinstance(f, list):
            f = f[0]
        return str(Path(f).parents[up - 1])

    return get

"""OpenFOAM function-object output (forceCoeffs, forces): one parser, one restart-merge rule.

A function object writes postProcessing/<name>/<start time>/<file>.dat, one
folder per run start.  A file has '#' comment lines, the last of which (starting
'# Time') names the columns, then one line of numbers per time step; v1912
brackets vector columns, '(x y z)', which are read as three numbers.

A run that starts at a time that already has a folder writes <file>_<start time>.dat
beside the earlier run's <file>.dat.

Restarts (merge_restarts): a run restarted from time t_s continues the fields
written at t_s, so an earlier run's samples after t_s belong to a trajectory
that was abandoned, and a sample the restart itself writes at a time the
earlier run also wrote replaces it.  Each later segment therefore cuts the
merged record at min(t_s, its first sample time): earlier samples after t_s,
or at and after its first sample, are dropped.

forceCoeffs column layouts seen (names matched by header, never by position):
- v1912:  ``# Time Cd Cs Cl CmRoll CmPitch CmYaw Cd(f) Cd(r) Cs(f) Cs(r) Cl(f) Cl(r)``
- v2006+: ``# Time Cd Cd(f) Cd(r) Cl Cl(f) Cl(r) CmPitch CmRoll CmYaw Cs Cs(f) Cs(r)``
- v1812 and openfoam.org: ``# Time Cm Cd Cl Cl(f) Cl(r)`` (file forceCoeffs.dat)
forces (force.dat, moment.dat): ``# Time (total_x total_y total_z) (pressure_x ...) (viscous_x ...)``
(v1912) or the same names unbracketed; the totals come first in both.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import numpy as np

from .times import time_dirs

# our name -> accepted forceCoeffs column names, in order of preference
COEFFICIENT_ALIASES = {
    "time": ("Time",),
    "cl": ("Cl",),
    "cd": ("Cd",),
    "cm": ("CmPitch", "Cm"),
}
COEFFICIENT_STEMS = ("coefficient", "forceCoeffs")   # v1912+, older versions
# relative precision of a written time (OpenFOAM's default timePrecision is 6 digits)
_TIME_TOL = 1e-6


class ForceFileError(ValueError):
    """A function-object file has no usable header or data."""


class NoOutputError(ForceFileError):
    """A function object wrote no file (the run did not get to its first step)."""


@dataclass
class ForceHistory:
    """Force-coefficient histories (time in s, or iteration for SIMPLE)."""

    time: np.ndarray
    cl: np.ndarray
    cd: np.ndarray
    cm: np.ndarray

    def __len__(self) -> int:
        return len(self.time)

    def tail(self, t0: float) -> "ForceHistory":
        m = self.time >= t0
        return ForceHistory(self.time[m], self.cl[m], self.cd[m], self.cm[m])


def parse_header(line: str) -> list[str]:
    """Column names of a '# Time ...' header line (tab or space separated).

    The brackets that group vector columns, '(total_x total_y total_z)', are
    dropped; those inside a name, 'Cd(f)', are kept.
    """
    names = []
    for tok in line.lstrip("#").split():
        tok = tok[1:] if tok.startswith("(") else tok
        tok = tok[:-1] if tok.endswith(")") and "(" not in tok else tok
        if tok:
            names.append(tok)
    if not names or names[0] != "Time":
        raise ForceFileError(f"not a column header: {line!r}")
    return names


def read_table(path: str | Path) -> tuple[list[str], np.ndarray]:
    """(column names, rows) of one function-object .dat file.

    Rows with another number of values than the header names (the truncated
    last line of a killed run) or with a non-number are dropped.
    """
    header = None
    data = []
    for line in Path(path).read_text().splitlines():
        s = line.strip()
        if not s:
            continue
        if s.startswith("#"):
            try:
                header = parse_header(s)
            except ForceFileError:
                pass
            continue
        data.append(s.replace("(", " ").replace(")", " ").split())
    if header is None:
        raise ForceFileError(f"{path}: no '# Time ...' header line")
    rows = []
    for r in data:
        if len(r) != len(header):
            continue
        try:
            rows.append([float(x) for x in r])
        except ValueError:
            continue
    return header, np.array(rows, dtype=float).reshape(-1, len(header))


def merge_restarts(segments: list[tuple[float, np.ndarray]]) -> np.ndarray:
    """One record from (start time, rows with time in column 0) per run, in start order (see module doc)."""
    if not segments:
        raise ValueError("merge_restarts: no segments")
    width = segments[0][1].shape[1]
    merged = np.zeros((0, width))
    for t_start, rows in segments:
        t = merged[:, 0]
        keep = t <= t_start + _TIME_TOL * max(abs(t_start), 1e-12)
        if len(rows):
            keep &= t < rows[0, 0] - _TIME_TOL * max(abs(rows[0, 0]), 1e-12)
        merged = np.vstack([merged[keep], rows])
    return merged


def run_files(folder: Path, stem: str) -> list[Path]:
    """The <stem>.dat files of the runs that started at one folder's time, in run order."""
    first = folder / f"{stem}.dat"
    later = sorted(folder.glob(f"{stem}_*.dat"))
    return ([first] if first.is_file() else []) + later


def read_restarts(post_dir: str | Path, read_runs: Callable[[Path], list[np.ndarray]]) -> np.ndarray:
    """Rows (time first) of every run of one function object, merged by merge_restarts.

    read_runs(start-time folder) -> the rows of each run started there, in run order.
    Raises NoOutputError if no run wrote a file.
    """
    segments = [(t, rows) for t, d in time_dirs(post_dir) for rows in read_runs(d)]
    if not segments:
        raise NoOutputError(f"no function-object output under {post_dir}")
    return merge_restarts(segments)


# ---------------------------------------------------------------- forceCoeffs

def coefficient_columns(names: list[str]) -> dict[str, int]:
    """Index of time, cl, cd, cm in a forceCoeffs header's column names."""
    out = {}
    for key, aliases in COEFFICIENT_ALIASES.items():
        for a in aliases:
            if a in names:
                out[key] = names.index(a)
                break
        else:
            raise ForceFileError(f"forceCoeffs header has no {'/'.join(aliases)} column: {names}")
    return out


def _coefficient_rows(path: Path) -> np.ndarray:
    names, rows = read_table(path)
    cols = coefficient_columns(names)
    return rows[:, [cols[k] for k in COEFFICIENT_ALIASES]]


def _history(rows: np.ndarray) -> ForceHistory:
    return ForceHistory(rows[:, 0], rows[:, 1], rows[:, 2], rows[:, 3])


def read_coefficient_file(path: str | Path) -> ForceHistory:
    """Parse one coefficient.dat / forceCoeffs.dat file."""
    return _history(_coefficient_rows(Path(path)))


def read_coefficient_history(post_dir: str | Path) -> ForceHistory:
    """cl, cd, cm of postProcessing/<forceCoeffs name>, restarts merged."""
    def runs(folder: Path) -> list[np.ndarray]:
        return [_coefficient_rows(f) for stem in COEFFICIENT_STEMS for f in run_files(folder, stem)]
    return _history(read_restarts(post_dir, runs))


# ---------------------------------------------------------------- forces

def read_force_moment_history(post_dir: str | Path) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(t [s], F [N] (n, 3), M [N m] (n, 3)): total force and moment of postProcessing/<forces name>,
    restarts merged; empty arrays if the function object wrote nothing."""
    def runs(folder: Path) -> list[np.ndarray]:
        out = []
        for force in run_files(folder, "force"):
            moment = force.with_name("moment" + force.name[len("force"):])
            if not moment.is_file():
                raise ForceFileError(f"{force}: no {moment.name} beside it")
            f, m = read_table(force)[1], read_table(moment)[1]
            n = min(len(f), len(m))         # a killed run may have written one more line to one file
            if not np.array_equal(f[:n, 0], m[:n, 0]):
                raise ForceFileError(f"{force}: {moment.name} has other times")
            out.append(np.hstack([f[:n, :4], m[:n, 1:4]]))
        return out
    try:
        rows = read_restarts(post_dir, runs)
    except NoOutputError:
        rows = np.zeros((0, 7))
    return rows[:, 0], rows[:, 1:4], rows[:, 4:7]


def _bin_edges(path: Path) -> np.ndarray:
    """The bin edges of a forceBin.dat (v1912 header '# bins : n', '# start : a', '# delta : d')."""
    head = {}
    for line in Path(path).read_text().splitlines():
        if not line.startswith("#"):
            break
        key, sep, val = line.lstrip("#").partition(":")
        if sep and key.strip() in ("bins", "start", "delta"):
            head[key.strip()] = float(val.split()[0])
    if set(head) != {"bins", "start", "delta"}:
        raise ForceFileError(f"{path}: no bins / start / delta in its header")
    return head["start"] + head["delta"] * np.arange(int(head["bins"]) + 1)


def read_force_bins(post_dir: str | Path) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(t (n,), bin edges (nbin + 1,) along the bin direction [m], total force per bin [N] (n, nbin, 3))
    of the forces function object's binData (forceBin.dat), restarts merged; each bin's columns
    are (total, pressure, viscous) vectors, the total first."""
    edges = []

    def runs(folder: Path) -> list[np.ndarray]:
        files = run_files(folder, "forceBin")
        edges.extend(_bin_edges(f) for f in files)
        return [read_table(f)[1] for f in files]
    rows = read_restarts(post_dir, runs)
    if any(len(e) != len(edges[0]) or not np.allclose(e, edges[0]) for e in edges):
        raise ForceFileError(f"{post_dir}: the runs' forceBin.dat have other bins")
    nbin = len(edges[0]) - 1
    if rows.shape[1] != 1 + 9 * nbin:
        raise ForceFileError(f"{post_dir}: forceBin.dat rows have {rows.shape[1]} values, not 1 + 9 x {nbin}")
    total = rows[:, 1:].reshape(len(rows), nbin, 9)[:, :, :3]
    return rows[:, 0], edges[0], total

"""Put freshly built tables into the shipped tables/ folders, never leaving a broken one.

    python -m monocopter.tables.ship --from results/tables/default [--to tables]
    python -m monocopter.tables.ship --cfd3d results/cfd3d/default/table/cfd3d_default.csv [--to tables/cfd3d]

Each table is checked where it was built (format.load_table: grid and source hashes), then
its source polars, grid and metadata are copied beside their targets and put in place as one
set (atomic.replace_together): if anything fails, tables/ holds the old table exactly as
before.  The accuracy report files (report_<section>/) are copied into tables/reports/.
A 3-D CFD table and its provenance (validate.compare.load_cfd_table checks them) move
the same way.
"""
from __future__ import annotations

import argparse
import shutil
import sys
from pathlib import Path

from ..atomic import atomic_path, replace_together, temp_beside
from ..errors import MonocopterError, TableError
from .format import TABLE_FORMAT, load_table, read_metadata


def _is_table(path: Path) -> bool:
    try:
        return read_metadata(path)["format"] == TABLE_FORMAT
    except TableError:
        return False


def ship_table(meta_path: Path, dest: Path) -> list[Path]:
    """Copy one checked table (metadata, grid, sources) into ``dest`` as one set; returns the targets."""
    model = load_table(meta_path)                  # refuses a table that does not check out
    meta = model.meta
    src_dir = meta_path.parent
    files = [(src_dir / s["path"], dest / s["path"]) for s in meta["sources"]]
    files += [(src_dir / meta["grid"]["file"], dest / meta["grid"]["file"]), (meta_path, dest / meta_path.name)]
    _copy_as_one_set(files)
    load_table(dest / meta_path.name, section=meta["section"])    # and it loads where it now lives
    return [t for _, t in files]


def ship_cfd3d(csv: Path, dest: Path) -> list[Path]:
    """Copy a checked 3-D CFD table and its provenance into ``dest`` as one set."""
    from ..validate.compare import load_cfd_table
    csv = Path(csv)
    load_cfd_table(csv)
    files = [(csv, Path(dest) / csv.name), (csv.with_suffix(".json"), Path(dest) / csv.with_suffix(".json").name)]
    _copy_as_one_set(files)
    load_cfd_table(Path(dest) / csv.name)
    return [t for _, t in files]


def _copy_as_one_set(files: list[tuple[Path, Path]]) -> None:
    """Copy each source beside its target, then replace all targets together (or none)."""
    pairs = []
    try:
        for src, target in files:
            target.parent.mkdir(parents=True, exist_ok=True)
            tmp = temp_beside(target)
            pairs.append((tmp, target))
            shutil.copyfile(src, tmp)
        replace_together(pairs)
    except BaseException:
        for tmp, _ in pairs:
            tmp.unlink(missing_ok=True)
        raise


def ship(src: Path, dest: Path) -> list[Path]:
    tables = sorted(p for p in Path(src).glob("*.json") if _is_table(p))
    if not tables:
        raise TableError(f"{src}: no section tables ({TABLE_FORMAT}) to ship")
    out = []
    for t in tables:
        out += ship_table(t, Path(dest))
        section = read_metadata(t)["section"]
        report = Path(src) / f"report_{section}"
        if report.is_dir():
            for f in sorted(report.iterdir()):
                if f.is_file() and not f.name.startswith("."):      # not snakemake's directory stamp
                    with atomic_path(Path(dest) / "reports" / f.name) as tmp:
                        shutil.copyfile(f, tmp)
                    out.append(Path(dest) / "reports" / f.name)
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m monocopter.tables.ship", description=__doc__.split("\n")[0])
    what = ap.add_mutually_exclusive_group(required=True)
    what.add_argument("--from", dest="src", help="folder of built section tables (results/tables/FIDELITY)")
    what.add_argument("--cfd3d", help="a 3-D CFD table CSV (its provenance .json beside it)")
    ap.add_argument("--to", dest="dest", default=None,
                    help="destination (default: the project's tables/, or tables/cfd3d/ with --cfd3d)")
    args = ap.parse_args(argv)
    from ..paths import project_root
    try:
        if args.cfd3d:
            shipped = ship_cfd3d(Path(args.cfd3d), Path(args.dest) if args.dest else project_root() / "tables" / "cfd3d")
        else:
            shipped = ship(Path(args.src), Path(args.dest) if args.dest else project_root() / "tables")
        for p in shipped:
            print(p)
    except MonocopterError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""The one way the project writes a file: a temporary file in the same folder, then rename.

A reader (or a crash, Ctrl-C, a full disk) sees either the old file or the whole new one,
never a half-written file.  ``replace_together`` puts several files in place as a set
(a table's grid and metadata) and restores the old ones if any step fails.
"""
from __future__ import annotations

import contextlib
import os
import tempfile
from pathlib import Path
from typing import Iterator


def temp_beside(path: Path) -> Path:
    """An empty temporary file beside ``path`` (same folder, so a rename is atomic)."""
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    os.close(fd)
    os.chmod(tmp, 0o644)          # mkstemp makes 0600; results are shared files
    return Path(tmp)


@contextlib.contextmanager
def atomic_path(path) -> Iterator[Path]:
    """Yields a temporary path beside ``path``; on success it replaces ``path``, on an
    exception it is removed and ``path`` is untouched.  For writers that want a file name
    (numpy.savetxt, pandas.to_csv, matplotlib.savefig: keep the suffix in mind)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = temp_beside(path)
    try:
        yield tmp
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def write_text(path, text: str) -> Path:
    """Write ``text`` (UTF-8) to ``path`` atomically."""
    with atomic_path(path) as tmp:
        with open(tmp, "w", encoding="utf-8") as f:
            f.write(text)
            f.flush()
            os.fsync(f.fileno())
    return Path(path)


def write_bytes(path, data: bytes) -> Path:
    with atomic_path(path) as tmp:
        with open(tmp, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
    return Path(path)


def save_png(fig, path, dpi: int = 120) -> Path:
    """Save a matplotlib figure as PNG at ``path`` atomically, and close it."""
    import matplotlib.pyplot as plt
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=dpi, format="png")
    plt.close(fig)
    return Path(path)


def replace_together(pairs: list[tuple[Path, Path]]) -> None:
    """Move each finished temporary file onto its target, in order; if a move fails, put the
    targets already replaced back to their old content and remove the temporary files."""
    backups: list[tuple[Path, Path | None]] = []
    try:
        for tmp, target in pairs:
            target = Path(target)
            old = None
            if target.exists():
                old = temp_beside(target)
                try:
                    os.replace(target, old)
                except BaseException:
                    old.unlink(missing_ok=True)
                    raise
            backups.append((target, old))
            os.replace(tmp, target)
    except BaseException:
        for target, old in reversed(backups):
            if old is not None:
                os.replace(old, target)
            else:
                target.unlink(missing_ok=True)
        for tmp, _ in pairs:
            Path(tmp).unlink(missing_ok=True)
        raise
    for _, old in backups:
        if old is not None:
            old.unlink(missing_ok=True)


def check_writable_folder(folder, source: str = "--out") -> Path:
    """Create ``folder`` if needed and prove a file can be written in it, before any long
    computation; InputError naming the folder otherwise."""
    from .errors import InputError, shown

    folder = Path(folder)
    if folder.exists() and not folder.is_dir():
        raise InputError(source, source.lstrip("-"), f"'{shown(folder)}' exists and is not a folder", "a folder path")
    try:
        folder.mkdir(parents=True, exist_ok=True)
        probe = temp_beside(folder / "probe")
        probe.unlink()
    except OSError as exc:
        raise InputError(source, source.lstrip("-"), f"cannot write in '{shown(folder)}' ({exc.strerror or exc})",
                         "a writable folder") from None
    return folder

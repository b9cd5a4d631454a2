"""Files that must survive a crash: the one fsync of a folder both journals need."""

from __future__ import annotations

import os
from pathlib import Path


def fsync_dir(path: Path) -> None:
    """Flush a folder's entries to disk, so that files made or renamed in it survive a crash."""
    fd = os.open(path, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


def write_atomic(path: Path, data: str | bytes) -> None:
    """Replace ``path`` with ``data`` all at once; a crash leaves the old file or the new one.

    The data go to a synced temporary file beside it, which is renamed over ``path``; then the
    folder is synced.
    """
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    with tmp.open("wb") as f:
        f.write(data.encode() if isinstance(data, str) else data)
        f.flush()
        os.fsync(f.fileno())
    tmp.replace(path)
    fsync_dir(path.parent)


def check_out(path: str | Path, flag: str = "--out") -> Path:
    """Make the output folder ``path``, or fail in one line if it cannot be written to.

    A file, a path under a file, or a folder this process cannot write to are refused before
    any work starts.
    """
    import tempfile

    from colourgym.utils._errors import ColourGymError

    path = Path(path)
    if path.exists() and not path.is_dir():
        raise ColourGymError(
            f"{flag} {str(path)!r} is a file; give a folder (it is made if absent)"
        )
    parent = path.absolute()
    while not parent.exists() and parent != parent.parent:
        parent = parent.parent
    if not parent.is_dir():
        raise ColourGymError(f"{flag} {str(path)!r} lies under {str(parent)!r}, which is a file; "
                             "give a folder")  # fmt: skip
    try:
        path.mkdir(parents=True, exist_ok=True)
        with tempfile.TemporaryFile(dir=path):
            pass
    except OSError as exc:
        raise ColourGymError(
            f"{flag} {str(path)!r} cannot be written to ({exc.strerror or exc}); give a folder "
            "you can write to"
        ) from None
    return path

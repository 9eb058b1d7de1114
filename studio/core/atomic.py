"""Saving without ever leaving a half-written file: temporary file, flush, fsync, rename.

The previous version of the file is kept beside it as `NAME~` (a backup copy made the same
atomic way), so a crash or a full disk during a save loses at most the save in progress.
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from pathlib import Path

BACKUP_SUFFIX = "~"


def backup_path(path: Path) -> Path:
    return path.with_name(path.name + BACKUP_SUFFIX)


def _fsync_dir(directory: Path) -> None:
    # A rename is durable only once the directory entry is on disk; not every OS allows this.
    try:
        fd = os.open(directory, os.O_RDONLY)
    except OSError:
        return
    try:
        with contextlib.suppress(OSError):
            os.fsync(fd)
    finally:
        os.close(fd)


def _write_replace(path: Path, data: bytes, mode: int) -> None:
    directory = path.parent
    fd, tmp_name = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=directory)
    tmp = Path(tmp_name)
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
        os.chmod(tmp, mode)
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            tmp.unlink()
        raise
    _fsync_dir(directory)


def atomic_write_bytes(path: Path | str, data: bytes, *, keep_backup: bool = True) -> None:
    """Replace `path` with `data` atomically; the old content (if any) becomes `path~`.

    Raises OSError (disk full, no permission, missing folder) with `path` untouched.
    """
    target = Path(path)
    mode = 0o644
    if target.exists():
        mode = target.stat().st_mode & 0o777
        if keep_backup:
            _write_replace(backup_path(target), target.read_bytes(), mode)
    _write_replace(target, data, mode)

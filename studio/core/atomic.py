"""Saving without ever leaving a half-written file: temporary file, flush, fsync, rename.

The previous version of the file is kept beside it as `NAME~` (a backup copy made the same
atomic way), so a crash or a full disk during a save loses at most the save in progress. A save
killed half-way leaves its temporary file `.NAME.XXXXXXXX.tmp`; the next save of NAME removes it.
"""

from __future__ import annotations

import contextlib
import os
import re
import tempfile
import time
from pathlib import Path

BACKUP_SUFFIX = "~"

STALE_TEMP_AGE_S = 10.0
"""A temporary file of ours older than this belongs to a save that died (a save writes, fsyncs
and renames in well under a second); a younger one may be another process's save in progress."""

# tempfile.mkstemp's random part: 8 characters of its alphabet (letters, digits, _).
_RANDOM_PART = r"[a-z0-9_]{8}"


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


def temp_prefix(path: Path) -> str:
    return f".{path.name}."


def remove_stale_temps(path: Path, max_age_s: float = STALE_TEMP_AGE_S) -> list[Path]:
    """Remove what killed saves of `path` left: only files named as `_write_replace` names
    them (`.NAME.XXXXXXXX.tmp`, beside `path`) and older than `max_age_s`. Returns them."""
    prefix = temp_prefix(path)
    pattern = re.compile(re.escape(prefix) + _RANDOM_PART + r"\.tmp")
    now_s = time.time()
    removed: list[Path] = []
    try:
        entries = list(os.scandir(path.parent))
    except OSError:
        return removed
    for entry in entries:
        # startswith first: an assets folder of many WAVs is scanned on every WAV saved.
        if not (entry.name.startswith(prefix) and pattern.fullmatch(entry.name)):
            continue
        with contextlib.suppress(OSError):
            # Only plain files: a link or a folder that happens to carry the name stays.
            if entry.is_file(follow_symlinks=False) and (
                now_s - entry.stat(follow_symlinks=False).st_mtime > max_age_s
            ):
                os.unlink(entry.path)
                removed.append(Path(entry.path))
    return removed


def _write_replace(path: Path, data: bytes, mode: int) -> None:
    directory = path.parent
    remove_stale_temps(path)
    try:
        fd, tmp_name = tempfile.mkstemp(prefix=temp_prefix(path), suffix=".tmp", dir=directory)
    except OSError as e:
        # Name the file the user asked for, not the temporary one that could not be made.
        raise OSError(e.errno, e.strerror, str(path)) from e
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

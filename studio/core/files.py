"""Reading a user's file: its bytes, or an InputError that says why not (at line 1, column 1);
writing one: every OSError on the way becomes a WriteError, `cannot write PATH: reason`."""

from __future__ import annotations

import os
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

from studio.core.errors import InputError, WriteError


def size_text(n: int) -> str:
    for unit, size in (("GB", 1 << 30), ("MB", 1 << 20), ("KB", 1 << 10)):
        if n >= size:
            return f"{n / size:.1f} {unit}"
    return f"{n} bytes"


def read_input_bytes(path: Path | str, limit_bytes: int) -> bytes:
    """The bytes of `path`; a file over `limit_bytes` is refused before it is read."""
    name = str(path)
    try:
        size = os.stat(path).st_size
        if size > limit_bytes:
            raise InputError.at(
                name, 1, 1, f"file is {size_text(size)}, over the {size_text(limit_bytes)} limit"
            )
        return Path(path).read_bytes()
    except FileNotFoundError:
        raise InputError.at(name, 1, 1, "no such file") from None
    except IsADirectoryError:
        raise InputError.at(name, 1, 1, "is a folder, not a file") from None
    except PermissionError:
        raise InputError.at(name, 1, 1, "permission denied") from None


@contextmanager
def writing(path: Path | str) -> Iterator[None]:
    """Run the block that writes `path` (and the files beside it); an OSError in it becomes a
    WriteError naming the file the OS refused (its own filename, else `path`).

    The command line sends every write through here, so a read-only folder, a full disk or a
    file where a folder should be reads `cannot write …: reason` with exit 2, never a traceback.
    """
    try:
        yield
    except OSError as e:
        where = e.filename if isinstance(e.filename, str | bytes | os.PathLike) else path
        reason = e.strerror or str(e) or type(e).__name__
        raise WriteError(os.fsdecode(where), reason) from None

"""Reading a user's file: its bytes, or an InputError that says why not (at line 1, column 1)."""

from __future__ import annotations

import os
from pathlib import Path

from studio.core.errors import InputError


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

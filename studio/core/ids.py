"""Stable ids: what a valid id looks like, and how new ones are chosen without clashing."""

from __future__ import annotations

import re
from collections.abc import Container

ID_PATTERN = r"[A-Za-z_][A-Za-z0-9_.\-]*"
_ID_RE = re.compile(rf"^{ID_PATTERN}$")


def is_valid_id(text: str) -> bool:
    """Ids are XML names without a colon: a letter or `_`, then letters, digits, `_ . -`."""
    return bool(_ID_RE.match(text))


def slug(text: str, default: str = "x") -> str:
    """An id made from a display name: `Mary Ann` -> `mary_ann`."""
    s = re.sub(r"[^a-z0-9_]+", "_", text.strip().lower()).strip("_")
    if not s:
        return default
    return s if s[0].isalpha() or s[0] == "_" else f"{default}_{s}"


def next_id(prefix: str, taken: Container[str]) -> str:
    """The first of `prefix1`, `prefix2`, ... that is not taken."""
    n = 1
    while f"{prefix}{n}" in taken:
        n += 1
    return f"{prefix}{n}"


def unique_id(wanted: str, taken: Container[str]) -> str:
    """`wanted` if free, else `wanted_2`, `wanted_3`, ..."""
    if wanted not in taken:
        return wanted
    n = 2
    while f"{wanted}_{n}" in taken:
        n += 1
    return f"{wanted}_{n}"

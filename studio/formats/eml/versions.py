"""EML dialect versions: the one this studio writes, and the table of steps that bring an older
file up to it, in place, before the reader and the schema (which know only the current dialect)
see it; so every file an earlier studio wrote opens here (docs/eml.md, section 6)."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from lxml import etree

SCHEMA_VERSION = 2
"""The EML dialect version this studio writes (`<eml version="2">`)."""
FIRST_VERSION = 1
"""What a file without `version` is written in (the paper's "Hello World" example has none)."""


@dataclass(frozen=True)
class Upgrade:
    """One step: rewrites a document of `from_version` into one of `from_version + 1`."""

    from_version: int
    summary: str
    rewrite: Callable[[etree._Element], None]


def _version_1_to_2(root: etree._Element) -> None:
    # The same dialect: every version-1 element and attribute, omitted ones included, means the
    # same in version 2. The new number is there so that a version-1 reader, which would keep
    # a recorded take's <meta> without looking and synthesise over it, refuses the file.
    del root


UPGRADES: tuple[Upgrade, ...] = (
    Upgrade(
        1,
        "nothing to rewrite: the same dialect, numbered so older studios refuse voice takes",
        _version_1_to_2,
    ),
)
"""The steps in order; `UPGRADES[i]` takes version i + 1 to version i + 2."""


def file_version(root: etree._Element) -> int | None:
    """The version a document says it is written in; None when `version` is not a whole number
    (the reader reports that)."""
    text = root.get("version")
    if text is None:
        return FIRST_VERSION
    try:
        return int(text.strip())
    except ValueError:
        return None


def upgrade(root: etree._Element) -> int | None:
    """Bring an EML document older than SCHEMA_VERSION up to it, in place; the version it was
    written in. A document that is not EML, newer than this studio (the reader refuses it) or
    without a readable version is left as it is."""
    if root.tag != "eml":
        return None
    version = file_version(root)
    if version is None or not FIRST_VERSION <= version < SCHEMA_VERSION:
        return version
    for step in UPGRADES[version - FIRST_VERSION :]:
        step.rewrite(root)
    root.set("version", str(SCHEMA_VERSION))
    return version

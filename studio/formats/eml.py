"""EML projects on disk: `read(path)` and `write(project, path)`.

Every load is checked twice: by the reader, for meaning and with plain messages, and by the
RELAX NG schema that ships in studio/data/eml.rng. Saving is atomic and keeps a backup.
"""

from __future__ import annotations

import functools
from importlib import resources
from pathlib import Path

from lxml import etree

from studio.core.atomic import atomic_write_bytes
from studio.core.errors import InputError, Problem, Severity, errors_only
from studio.formats.eml_read import LoadResult, read_source
from studio.formats.eml_write import to_bytes
from studio.formats.xml_source import XmlSource, parse_bytes, read_file
from studio.model.project import Project

SCHEMA_RESOURCE = "eml.rng"


@functools.cache
def schema() -> etree.RelaxNG:
    """The EML schema (RELAX NG), loaded once from the package's data."""
    text = resources.files("studio.data").joinpath(SCHEMA_RESOURCE).read_bytes()
    return etree.RelaxNG(etree.fromstring(text))


def schema_problems(source: XmlSource) -> list[Problem]:
    """What the RELAX NG schema finds wrong with the document, each at its element."""
    rng = schema()
    if rng.validate(source.root.getroottree()):
        return []
    problems: list[Problem] = []
    seen: set[tuple[int, str]] = set()
    for entry in rng.error_log:
        found = source.root.getroottree().xpath(entry.path) if entry.path else []
        element = found[0] if isinstance(found, list) and found else None
        if isinstance(element, etree._Element):
            location = source.location(element)
        else:
            location = source.location_of_offset(0)
        key = (location.line, entry.message)
        if key not in seen:
            seen.add(key)
            problems.append(Problem(location, f"schema: {entry.message}"))
    return problems


def load(source: XmlSource, default_title: str = "Untitled") -> LoadResult:
    """Read a parsed document; raise InputError with every problem if it is not a valid project."""
    result = read_source(source, default_title)
    result.warnings.sort(key=lambda p: p.location)
    errors = errors_only(result.warnings)
    if not errors:
        errors = schema_problems(source)
    if errors:
        raise InputError(errors)
    return result


def read(path: Path | str) -> LoadResult:
    """Load an EML project file; InputError lists each problem as `FILE:LINE:COL: message`."""
    return load(read_file(path), Path(path).stem or "Untitled")


def read_bytes(data: bytes, name: str = "<memory>") -> LoadResult:
    return load(parse_bytes(data, name))


def write(project: Project, path: Path | str) -> None:
    """Save atomically; the file that was there before is kept as `path~`."""
    atomic_write_bytes(Path(path), to_bytes(project))


def warnings_of(result: LoadResult) -> list[Problem]:
    return [p for p in result.warnings if p.severity is Severity.WARNING]


__all__ = ["LoadResult", "load", "read", "read_bytes", "schema", "to_bytes", "warnings_of", "write"]

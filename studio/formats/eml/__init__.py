"""EML projects on disk: `read(path)` and `write(project, path)`.

Every load is checked twice: by the reader, for meaning and with plain messages, and by the
RELAX NG schema that ships in studio/data/eml.rng. Saving is atomic and keeps a backup.
"""

from __future__ import annotations

import dataclasses
import functools
from importlib import resources
from pathlib import Path

from lxml import etree

from studio.core.atomic import atomic_write_bytes
from studio.core.errors import InputError, Problem, Severity, SourceLocation, errors_only
from studio.engine.library import builtin_library
from studio.engine.motion_json import read_motion_text
from studio.formats.eml.reader import LoadResult, read_source
from studio.formats.eml.writer import to_bytes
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
        element = _element_at(source, entry.path)
        if element is not None:
            location = source.location(element)
        elif entry.line > 0:
            location = SourceLocation(source.name, entry.line, max(entry.column, 1))
        else:
            location = source.location_of_offset(0)
        key = (location.line, entry.message)
        if key not in seen:
            seen.add(key)
            problems.append(Problem(location, f"schema: {entry.message}"))
    return problems


def _element_at(source: XmlSource, path: str | None) -> etree._Element | None:
    """The element a schema error's path names; None where there is none or the path cannot be
    evaluated (it holds a prefix the document declares but XPath does not know, as
    `xi:include` does)."""
    if not path:
        return None
    try:
        found = source.root.getroottree().xpath(path)
    except etree.XPathError:
        return None
    element = found[0] if isinstance(found, list) and found else None
    return element if isinstance(element, etree._Element) else None


def _load_motions(result: LoadResult, base: Path) -> None:
    """Read the project's imported motion files (paths relative to the project file)."""
    motions = []
    problems = []
    for ref in result.project.motions:
        place = result.motion_locations[ref.name]
        path = base / ref.src
        try:
            motion = read_motion_text(path.read_text(encoding="utf-8"), str(path))
        except OSError as e:
            problems.append(Problem(place, f"cannot read motion file {path}: {e.strerror}"))
            continue
        except InputError as e:
            problems.extend(Problem(place, f"motion file {p.format()}") for p in e.problems)
            continue
        motions.append(dataclasses.replace(motion, name=ref.name))
    if problems:
        raise InputError(problems)
    result.library = builtin_library().with_motions(motions)


def load(
    source: XmlSource, default_title: str = "Untitled", base: Path | None = None
) -> LoadResult:
    """Read a parsed document; raise InputError with every problem if it is not a valid project.

    With `base` (the project file's folder) the project's imported motions are read too;
    without it their names are taken on trust.
    """
    known = frozenset(builtin_library())
    result = read_source(source, default_title, known)
    result.warnings.sort(key=lambda p: p.location)
    errors = errors_only(result.warnings)
    if not errors:
        errors = schema_problems(source)
    if errors:
        raise InputError(errors)
    if base is not None:
        _load_motions(result, base)
    else:
        result.library = builtin_library()
    return result


def read(path: Path | str) -> LoadResult:
    """Load an EML project file; InputError lists each problem as `FILE:LINE:COL: message`."""
    return load(read_file(path), Path(path).stem or "Untitled", Path(path).resolve().parent)


def read_bytes(data: bytes, name: str = "<memory>") -> LoadResult:
    return load(parse_bytes(data, name))


def write(project: Project, path: Path | str) -> None:
    """Save atomically; the file that was there before is kept as `path~`."""
    atomic_write_bytes(Path(path), to_bytes(project))


def warnings_of(result: LoadResult) -> list[Problem]:
    return [p for p in result.warnings if p.severity is Severity.WARNING]


__all__ = ["LoadResult", "load", "read", "read_bytes", "schema", "to_bytes", "warnings_of", "write"]

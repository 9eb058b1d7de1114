"""Reading XML safely, and knowing the line and column of every element and attribute.

Safe: a size limit checked before reading, no DTD (so no entity expansion and no XML bomb), no
network, no external entities. Places: lxml knows only an element's line, so the start tags of
the raw text are indexed once and matched with the elements in document order.
"""

from __future__ import annotations

import bisect
import re
from dataclasses import dataclass
from pathlib import Path

from lxml import etree

from studio.core.errors import InputError, Problem, Severity, SourceLocation
from studio.core.files import read_input_bytes, size_text

MAX_FILE_BYTES = 32 * 1024 * 1024
"""Projects larger than this are refused before reading (a 10,000-clip project is ~0.7 MB)."""
MAX_ELEMENTS = 40_000
"""Projects of more elements than this are refused after parsing (which takes ~0.5 s even for
32 MB) and before the RELAX NG check, whose time grows faster than the file: 40,000 clips load
in about 4 s on two shared cores, 10,000 in 0.7 s; the paper's projects hold a few hundred."""

_TAG_SCAN = re.compile(
    r"<!--.*?-->|<!\[CDATA\[.*?\]\]>|<\?.*?\?>|<!.*?>|<([A-Za-z_][\w.\-:]*)",
    re.DOTALL,
)


_DOCTYPE = re.compile(rb"<!--.*?-->|(<!DOCTYPE)", re.DOTALL)


@dataclass
class XmlSource:
    """A parsed document, its raw text, and where each element starts."""

    name: str
    text: str
    root: etree._Element
    _line_starts: list[int]
    _element_offsets: dict[etree._Element, int]

    def location_of_offset(self, offset: int) -> SourceLocation:
        line = bisect.bisect_right(self._line_starts, offset)
        return SourceLocation(self.name, line, offset - self._line_starts[line - 1] + 1)

    def location(self, element: etree._Element, attribute: str | None = None) -> SourceLocation:
        offset = self._element_offsets.get(element)
        if offset is None:
            line: int | None = getattr(element, "sourceline", None)
            return SourceLocation(self.name, line or 1, 1)
        if attribute is not None:
            tag_end = self.text.find(">", offset)
            found = re.compile(rf"\s({re.escape(attribute)})\s*=").search(
                self.text, offset, tag_end if tag_end >= 0 else len(self.text)
            )
            if found:
                offset = found.start(1)
        return self.location_of_offset(offset)

    def problem(
        self,
        element: etree._Element,
        message: str,
        attribute: str | None = None,
        severity: Severity = Severity.ERROR,
    ) -> Problem:
        return Problem(self.location(element, attribute), message, severity)


def index_elements(text: str, root: etree._Element) -> dict[etree._Element, int]:
    starts = [m.start() for m in _TAG_SCAN.finditer(text) if m.group(1)]
    elements = list(root.iter(tag=etree.Element))
    if len(starts) != len(elements):
        return {}
    return dict(zip(elements, starts, strict=True))


def _decode(data: bytes, encoding: str | None) -> str:
    try:
        return data.decode(encoding or "utf-8")
    except (LookupError, UnicodeDecodeError):
        return data.decode("utf-8", errors="replace")


def parse_bytes(data: bytes, name: str) -> XmlSource:
    """Parse `data` (named `name` in messages); raise InputError for anything unsafe or broken."""
    if len(data) > MAX_FILE_BYTES:
        raise InputError.at(
            name,
            1,
            1,
            f"file is {size_text(len(data))}, over the {size_text(MAX_FILE_BYTES)} limit",
        )
    doctype = next((m for m in _DOCTYPE.finditer(data) if m.group(1)), None)
    if doctype:
        # Refused before lxml sees it: an external subset would otherwise be read from disk.
        line = data.count(b"\n", 0, doctype.start(1)) + 1
        column = doctype.start(1) - (data.rfind(b"\n", 0, doctype.start(1)) + 1) + 1
        raise InputError.at(
            name, line, column, "DOCTYPE declarations are not allowed in EML (no DTDs, no entities)"
        )
    parser = etree.XMLParser(
        resolve_entities=False,
        no_network=True,
        load_dtd=False,
        dtd_validation=False,
        huge_tree=False,
        remove_comments=False,
    )
    try:
        root = etree.fromstring(data, parser)
    except etree.XMLSyntaxError as e:
        line, column = e.position if e.position else (1, 1)
        msg = e.msg or "malformed XML"
        msg = re.sub(r", line \d+, column \d+$", "", msg)
        raise InputError.at(
            name, max(line, 1), max(column, 1), f"not well-formed XML: {msg}"
        ) from None
    if root is None:
        raise InputError.at(name, 1, 1, "not XML: the file is empty")
    _check_element_count(root, name)
    docinfo = root.getroottree().docinfo
    text = _decode(data, docinfo.encoding)
    line_starts = [0] + [m.end() for m in re.finditer("\n", text)]
    source = XmlSource(name, text, root, line_starts, index_elements(text, root))
    if docinfo.internalDTD is not None or docinfo.doctype:
        offset = text.find("<!DOCTYPE")
        raise InputError(
            [
                Problem(
                    source.location_of_offset(max(offset, 0)),
                    "DOCTYPE declarations are not allowed in EML (no DTDs, no entities)",
                )
            ]
        )
    return source


def _check_element_count(root: etree._Element, name: str) -> None:
    """InputError at the first element past MAX_ELEMENTS (comments and processing instructions
    count too: each costs the schema check as much)."""
    for count, element in enumerate(root.iter(), start=1):
        if count > MAX_ELEMENTS:
            line = getattr(element, "sourceline", None)
            raise InputError.at(
                name,
                max(line, 1) if isinstance(line, int) else 1,
                1,
                f"the project holds more than {MAX_ELEMENTS:,} elements, more than the studio"
                " loads in a few seconds",
            )


def read_file(path: Path | str) -> XmlSource:
    return parse_bytes(read_input_bytes(path, MAX_FILE_BYTES), str(path))

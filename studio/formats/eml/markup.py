"""Speech markup inside `voice-text`: from lxml elements to studio.model.markup and back.

White space is normalised on reading (runs become one space, the ends are trimmed), so what is
written reads back the same. Element and attribute names are kept in lower case, as EML writes
SABLE's elements.
"""

from __future__ import annotations

import re

from lxml import etree

from studio.core.time import TIME_ID_PATTERN
from studio.formats.eml.values import Values
from studio.model.markup import (
    MARKER_ELEMENT,
    SABLE_ELEMENTS,
    MarkerEvent,
    Markup,
    MarkupElement,
    MarkupNode,
    normalize_space,
)

_TIME_ID_RE = re.compile(rf"^{TIME_ID_PATTERN}$")


def _join(nodes: list[MarkupNode]) -> list[MarkupNode]:
    out: list[MarkupNode] = []
    for n in nodes:
        if isinstance(n, str):
            n = normalize_space(n)
            if not n:
                continue
            if out and isinstance(out[-1], str):
                out[-1] = normalize_space(out[-1] + n)
                continue
        out.append(n)
    return out


def _children(
    el: etree._Element, values: Values, markers: list[etree._Element]
) -> list[MarkupNode]:
    nodes: list[MarkupNode] = []
    if el.text:
        nodes.append(el.text)
    for child in el:
        if isinstance(child.tag, str):
            nodes.append(_element(child, values, markers))
        if child.tail:
            nodes.append(child.tail)
    return _join(nodes)


def _element(el: etree._Element, values: Values, markers: list[etree._Element]) -> MarkupElement:
    tag = str(el.tag).lower()
    attrs = tuple(sorted((str(k).lower(), str(v)) for k, v in el.attrib.items()))
    if tag == MARKER_ELEMENT:
        markers.append(el)
        _check_marker(el, values)
    elif tag not in SABLE_ELEMENTS:
        values.warn(
            el, f"unknown speech markup <{el.tag}>: its text is spoken, the element ignored"
        )
    return MarkupElement(tag, attrs, tuple(_children(el, values, markers)))


def _check_marker(el: etree._Element, values: Values) -> None:
    values.check_attributes(el, required=("name",), optional=("event",))
    name = el.get("name")
    if name is not None and not _TIME_ID_RE.match(name):
        values.error(el, f"time marker name '{name}' is not a valid time id", "name")
    values.enum(el, "event", MarkerEvent)
    if len(el):
        values.error(el, "a <tm> marker holds nothing")


def read_markup(el: etree._Element, values: Values) -> tuple[Markup, list[etree._Element]]:
    """The markup of a `voice-text` element and its `tm` marker elements, in order."""
    markers: list[etree._Element] = []
    nodes = _children(el, values, markers)
    if nodes and isinstance(nodes[0], str):
        nodes[0] = nodes[0].lstrip()
    if nodes and isinstance(nodes[-1], str):
        nodes[-1] = nodes[-1].rstrip()
    return Markup(tuple(n for n in nodes if n != "")), markers


def write_markup(parent: etree._Element, markup: Markup) -> None:
    """Append `markup` as the text and children of `parent`."""
    last: etree._Element | None = None
    for node in markup.children:
        if isinstance(node, str):
            if last is None:
                parent.text = (parent.text or "") + node
            else:
                last.tail = (last.tail or "") + node
            continue
        last = etree.SubElement(parent, node.tag, dict(node.attrs))
        write_markup(last, Markup(node.children))

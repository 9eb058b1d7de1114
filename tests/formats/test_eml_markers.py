"""Markers in EML: written under <markers> only when there are some, read back exactly, and
every mistake in them reported at its place."""

from __future__ import annotations

import pytest

from studio.core.errors import InputError, Severity
from studio.formats.eml import read_bytes
from studio.formats.eml.writer import to_bytes
from studio.model.project import Marker, Project


def errors(text: str) -> str:
    with pytest.raises(InputError) as refused:
        read_bytes(text.encode("utf-8"), "m.eml")
    return str(refused.value)


def test_markers_round_trip_exactly_and_validate() -> None:
    project = Project(
        markers=[Marker("mk1", 0.0, "Start"), Marker("mk2", 2.125, "Mary & John <enter>")]
    )
    data = to_bytes(project)
    assert b'<marker id="mk2" time="2.125s" name="Mary &amp; John &lt;enter&gt;"/>' in data
    result = read_bytes(data, "m.eml")
    assert [p for p in result.warnings if p.severity is Severity.ERROR] == []
    assert result.project.markers == project.markers
    assert to_bytes(result.project) == data


def test_a_project_without_markers_writes_no_markers_element() -> None:
    assert b"marker" not in to_bytes(Project())


def test_markers_are_read_in_time_order() -> None:
    text = (
        '<eml version="2"><markers><marker id="b" time="3" name="late"/>'
        '<marker id="a" time="1s" name="early"/></markers></eml>'
    )
    result = read_bytes(text.encode(), "m.eml")
    assert [m.name for m in result.project.markers] == ["early", "late"]


def test_mistakes_in_markers_are_reported() -> None:
    def one(marker: str) -> str:
        return errors(f'<eml version="2"><markers>{marker}</markers></eml>')

    assert "m.eml:1:" in one('<marker id="a" time="1" name="x"/><marker id="a" time="2" name="y"/>')
    assert "marker id 'a' is used twice" in one(
        '<marker id="a" time="1" name="x"/><marker id="a" time="2" name="y"/>'
    )
    assert "a marker needs a name" in one('<marker id="a" time="1" name=" "/>')
    assert "negative" in one('<marker id="a" time="-1" name="x"/>')
    assert "needs the attribute 'name'" in one('<marker id="a" time="1"/>')
    assert "unknown element <clip> in <markers>" in one("<clip/>")
    assert "not a valid id" in one('<marker id="1a" time="1" name="x"/>')

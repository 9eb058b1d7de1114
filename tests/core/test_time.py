"""SMIL clock values and EML time references."""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

from studio.core.time import TimeExpr, TimeRange, TimeSyntaxError, format_number, parse_duration


@pytest.mark.parametrize(
    ("text", "seconds"),
    [
        ("0", 0.0),
        ("0.1s", 0.1),
        ("2", 2.0),
        ("300ms", 0.3),
        ("2min", 120.0),
        ("1h", 3600.0),
        ("00:00:01.5", 1.5),
        ("01:02:03", 3723.0),
        ("01:30", 90.0),
        ("-0.5s", -0.5),
    ],
)
def test_clock_values(text: str, seconds: float) -> None:
    e = TimeExpr.parse(text)
    assert e.ref is None and e.offset_s == pytest.approx(seconds)


@pytest.mark.parametrize(
    ("text", "ref", "offset"),
    [
        ("t1", "t1", 0.0),
        ("t1-0.1s", "t1", -0.1),
        ("t2+0.2s", "t2", 0.2),
        ("w.3 + 200ms", "w.3", 0.2),
    ],
)
def test_references_with_offsets(text: str, ref: str, offset: float) -> None:
    e = TimeExpr.parse(text)
    assert (e.ref, e.offset_s) == (ref, pytest.approx(offset))


@pytest.mark.parametrize("text", ["", "soon!", "t1*2", "1.5 s s", "00:61:00", "1e3s", "t1-", "--1"])
def test_bad_times_are_refused(text: str) -> None:
    with pytest.raises(TimeSyntaxError):
        TimeExpr.parse(text)


def test_durations_cannot_be_negative() -> None:
    with pytest.raises(TimeSyntaxError, match="negative"):
        parse_duration("-0.2")
    assert parse_duration("0.2") == 0.2


@given(st.one_of(st.none(), st.sampled_from(["t1", "word_3", "a.b"])), st.floats(-1e6, 1e6))
def test_time_expressions_print_and_parse_back_exactly(ref: str | None, offset: float) -> None:
    e = TimeExpr(ref, offset)
    assert TimeExpr.parse(str(e)) == e


@given(st.floats(allow_nan=False, allow_infinity=False))
def test_numbers_are_written_shortest_and_exact(x: float) -> None:
    text = format_number(x)
    assert "e" not in text and float(text) == x


def test_time_range() -> None:
    r = TimeRange(1.0, 2.0)
    assert r.end_s == 3.0 and r.contains(3.0) and not r.contains(3.1)
    assert r.overlaps(TimeRange(2.5, 1)) and not r.overlaps(TimeRange(3.0, 1))
    with pytest.raises(ValueError):
        TimeRange(0, -1)

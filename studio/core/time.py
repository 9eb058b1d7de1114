"""Time in the studio: seconds as floats, one tolerance, ranges, and EML's SMIL-style time values.

EML times follow SMIL 2.0 clock values (`0`, `0.1s`, `300ms`, `2min`, `00:00:01.5`), optionally
relative to a named time id (`t1`, `t1-0.1s`, `t2+0.2s`). A `TimeExpr` holds one such value
unresolved; the schedule (studio.model.schedule) turns it into seconds.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from decimal import Decimal

TIME_TOLERANCE_S = 1e-6
"""Two times closer than this are the same instant (one microsecond)."""


def times_equal(a_s: float, b_s: float) -> bool:
    return abs(a_s - b_s) <= TIME_TOLERANCE_S


@dataclass(frozen=True)
class TimeRange:
    """A stretch of time: where a clip sits, in seconds."""

    start_s: float
    duration_s: float

    def __post_init__(self) -> None:
        if self.duration_s < 0:
            raise ValueError(f"negative duration {self.duration_s} s")

    @property
    def end_s(self) -> float:
        return self.start_s + self.duration_s

    def contains(self, t_s: float) -> bool:
        return self.start_s - TIME_TOLERANCE_S <= t_s <= self.end_s + TIME_TOLERANCE_S

    def overlaps(self, other: TimeRange) -> bool:
        """True when the two share more than an instant."""
        return (
            self.start_s < other.end_s - TIME_TOLERANCE_S
            and other.start_s < self.end_s - TIME_TOLERANCE_S
        )

    def shifted(self, delta_s: float) -> TimeRange:
        return TimeRange(self.start_s + delta_s, self.duration_s)


class TimeSyntaxError(ValueError):
    """A time value that is not a SMIL clock value or time reference; `offset` is where."""

    def __init__(self, text: str, reason: str, offset: int = 0) -> None:
        # A hostile value may be thousands of characters long: the message shows its ends.
        shown = text if len(text) <= 40 else f"{text[:24]}…{text[-8:]}"
        super().__init__(f"bad time value {shown!r}: {reason}")
        self.text = text
        self.reason = reason
        self.offset = offset


TIME_ID_PATTERN = r"[A-Za-z_][A-Za-z0-9_.]*"
"""Time ids: letters, digits, `_` and `.`; no `-` or `+`, which separate an offset (`t1-0.1s`)."""

_TIME_ID_RE = re.compile(TIME_ID_PATTERN)
_NUMBER = r"(?:\d+(?:\.\d*)?|\.\d+)"
_TIMECOUNT_RE = re.compile(rf"^({_NUMBER})(h|min|s|ms)?$")
_FULL_CLOCK_RE = re.compile(r"^(\d+):([0-5]\d):([0-5]\d(?:\.\d+)?)$")
_PARTIAL_CLOCK_RE = re.compile(r"^([0-5]?\d):([0-5]\d(?:\.\d+)?)$")
_UNIT_S = {"h": 3600.0, "min": 60.0, "s": 1.0, "ms": 0.001, None: 1.0}


MAX_CLOCK_VALUE_S = 1_000_000.0
"""The longest clock value read (about 11.5 days): longer is a typo or a hostile file, and every
sum of such times stays finite and exact to the tolerance."""


def _bounded(text: str, seconds: float) -> float:
    # float() turns 400 nines into inf without complaint; refuse it here, where the text is known.
    if not math.isfinite(seconds) or seconds > MAX_CLOCK_VALUE_S:
        raise TimeSyntaxError(
            text, f"over the longest time the studio takes ({format_number(MAX_CLOCK_VALUE_S)} s)"
        )
    return seconds


def parse_clock_value(text: str) -> float:
    """Seconds of an unsigned SMIL clock value: `1.5`, `1.5s`, `300ms`, `2min`, `1h`, `01:02.5`.

    At most MAX_CLOCK_VALUE_S; anything longer (or too long to be a number) is a TimeSyntaxError.
    """
    t = text.strip()
    m = _TIMECOUNT_RE.match(t)
    if m:
        return _bounded(text, float(m.group(1)) * _UNIT_S[m.group(2)])
    m = _FULL_CLOCK_RE.match(t)
    if m:
        # float, not int: int() refuses more than 4,300 digits with a ValueError.
        hours = float(m.group(1))
        return _bounded(text, hours * 3600.0 + int(m.group(2)) * 60.0 + float(m.group(3)))
    m = _PARTIAL_CLOCK_RE.match(t)
    if m:
        return int(m.group(1)) * 60.0 + float(m.group(2))
    raise TimeSyntaxError(text, "expected a clock value such as 0.5s, 300ms or 00:00:01.5")


def format_number(x: float) -> str:
    """The shortest text that reads back as exactly `x` (`2` for 2.0, `0.1` for 0.1)."""
    if not math.isfinite(x):
        raise ValueError(f"not a finite number: {x}")
    if x == int(x) and abs(x) < 1e15:
        return str(int(x))
    text = repr(x)
    if "e" in text:
        # EML's clock values have no exponent: write the same shortest digits positionally.
        text = format(Decimal(text), "f")
    return text


def format_seconds(x_s: float) -> str:
    """A time as EML writes it: `1.5s`."""
    return f"{format_number(x_s)}s"


@dataclass(frozen=True)
class TimeExpr:
    """An EML time value, unresolved: `offset_s` seconds after time id `ref` (or after 0)."""

    ref: str | None = None
    offset_s: float = 0.0

    @staticmethod
    def at(seconds: float) -> TimeExpr:
        return TimeExpr(None, float(seconds))

    @property
    def is_absolute(self) -> bool:
        return self.ref is None

    def shifted(self, delta_s: float) -> TimeExpr:
        """Moved by `delta_s`, rounded to whole microseconds (the studio's tolerance), so a drag
        of 0.3 s from `t1-0.1s` saves as `t1+0.2s`, not `t1+0.19999999999999998s`."""
        return TimeExpr(self.ref, round(self.offset_s + delta_s, 6))

    def __str__(self) -> str:
        if self.ref is None:
            return format_seconds(self.offset_s)
        if self.offset_s == 0:
            return self.ref
        sign = "+" if self.offset_s > 0 else "-"
        return f"{self.ref}{sign}{format_seconds(abs(self.offset_s))}"

    @staticmethod
    def parse(text: str) -> TimeExpr:
        """Parse `0`, `-0.5s`, `00:00:01.5`, `t1`, `t1-0.1s`, `t2+200ms`."""
        t = text.strip()
        if not t:
            raise TimeSyntaxError(text, "empty time value")
        if t[0] in "+-":
            sign = -1.0 if t[0] == "-" else 1.0
            return TimeExpr(None, sign * parse_clock_value(t[1:]))
        if t[0].isdigit() or t[0] == ".":
            return TimeExpr(None, parse_clock_value(t))
        m = _TIME_ID_RE.match(t)
        if m is None:
            raise TimeSyntaxError(text, "expected a clock value or a time id such as t1")
        ref, rest = m.group(0), t[m.end() :].strip()
        if not rest:
            return TimeExpr(ref, 0.0)
        if rest[0] not in "+-":
            raise TimeSyntaxError(text, "after a time id, expected + or - and an offset", m.end())
        sign = -1.0 if rest[0] == "-" else 1.0
        try:
            return TimeExpr(ref, sign * parse_clock_value(rest[1:]))
        except TimeSyntaxError as e:
            raise TimeSyntaxError(text, e.reason, m.end() + 1) from None


def parse_duration(text: str) -> float:
    """A duration: an unsigned clock value (`0.2`, `0.2s`, `200ms`)."""
    t = text.strip()
    if t.startswith("-"):
        raise TimeSyntaxError(text, "a duration cannot be negative")
    return parse_clock_value(t)

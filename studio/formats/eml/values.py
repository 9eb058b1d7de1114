"""Reading attribute values of EML elements, each problem reported at its attribute's place."""

from __future__ import annotations

import math
from collections.abc import Iterable
from enum import StrEnum
from typing import TypeVar

from lxml import etree

from studio.core.errors import Problem, Severity
from studio.core.time import TimeExpr, TimeSyntaxError, parse_duration
from studio.formats.xml_source import XmlSource

E = TypeVar("E", bound=StrEnum)


class Values:
    """Collects problems while reading values; each reader returns None when the value is bad."""

    def __init__(self, source: XmlSource) -> None:
        self.source = source
        self.problems: list[Problem] = []

    def error(self, el: etree._Element, message: str, attribute: str | None = None) -> None:
        self.problems.append(self.source.problem(el, message, attribute))

    def warn(self, el: etree._Element, message: str, attribute: str | None = None) -> None:
        self.problems.append(self.source.problem(el, message, attribute, Severity.WARNING))

    # -- structure -----------------------------------------------------------------------
    def check_attributes(
        self, el: etree._Element, required: Iterable[str], optional: Iterable[str] = ()
    ) -> bool:
        """Report unknown and missing attributes; True when all is well."""
        req = tuple(required)
        allowed = set(req) | set(optional)
        ok = True
        for name in [str(n) for n in el.attrib]:
            if name not in allowed:
                hint = ", ".join(sorted(allowed)) or "none"
                self.error(el, f"unknown attribute '{name}' on <{el.tag}> (allowed: {hint})", name)
                ok = False
        for name in req:
            if name not in el.attrib:
                self.error(el, f"<{el.tag}> needs the attribute '{name}'")
                ok = False
        return ok

    def unknown_element(self, el: etree._Element, parent: str, allowed: Iterable[str]) -> None:
        hint = ", ".join(f"<{a}>" for a in allowed)
        self.error(el, f"unknown element <{el.tag}> in <{parent}> (allowed here: {hint})")

    # -- values --------------------------------------------------------------------------
    def text(self, el: etree._Element, name: str, default: str | None = None) -> str | None:
        value = el.get(name)
        return default if value is None else value

    def number(
        self,
        el: etree._Element,
        name: str,
        default: float | None = None,
        low: float | None = None,
        high: float | None = None,
        low_open: bool = False,
    ) -> float | None:
        raw = el.get(name)
        if raw is None:
            return default
        try:
            x = float(raw.strip())
        except ValueError:
            self.error(el, f"'{name}' must be a number, not '{raw}'", name)
            return None
        if not math.isfinite(x):
            self.error(el, f"'{name}' must be a finite number, not '{raw}'", name)
            return None
        if (low is not None and (x < low or (low_open and x == low))) or (
            high is not None and x > high
        ):
            self.error(
                el, f"'{name}' = {raw} is out of range ({_range_text(low, high, low_open)})", name
            )
            return None
        return x

    def integer(
        self,
        el: etree._Element,
        name: str,
        default: int | None = None,
        low: int | None = None,
        high: int | None = None,
    ) -> int | None:
        raw = el.get(name)
        if raw is None:
            return default
        try:
            x = int(raw.strip())
        except ValueError:
            self.error(el, f"'{name}' must be a whole number, not '{raw}'", name)
            return None
        if (low is not None and x < low) or (high is not None and x > high):
            self.error(el, f"'{name}' = {raw} is out of range ({_range_text(low, high)})", name)
            return None
        return x

    def boolean(self, el: etree._Element, name: str, default: bool = False) -> bool:
        raw = el.get(name)
        if raw is None:
            return default
        if raw in ("true", "1"):
            return True
        if raw in ("false", "0"):
            return False
        self.error(el, f"'{name}' must be true or false, not '{raw}'", name)
        return default

    def enum(
        self, el: etree._Element, name: str, kind: type[E], default: E | None = None
    ) -> E | None:
        raw = el.get(name)
        if raw is None:
            return default
        for member in kind:
            if member.value == raw:
                return member
        allowed = ", ".join(m.value for m in kind)
        self.error(el, f"'{name}' = '{raw}' is not one of: {allowed}", name)
        return None

    def time(
        self, el: etree._Element, name: str, default: TimeExpr | None = None
    ) -> TimeExpr | None:
        raw = el.get(name)
        if raw is None:
            return default
        try:
            return TimeExpr.parse(raw)
        except TimeSyntaxError as e:
            self.error(el, f"'{name}': {e}", name)
            return None

    def duration(self, el: etree._Element, name: str) -> float | None:
        raw = el.get(name)
        if raw is None:
            return None
        try:
            return parse_duration(raw)
        except TimeSyntaxError as e:
            self.error(el, f"'{name}': {e}", name)
            return None

    def vector(
        self,
        el: etree._Element,
        name: str,
        size: int,
        default: tuple[float, ...] | None = None,
        low: float | None = None,
        high: float | None = None,
    ) -> tuple[float, ...] | None:
        raw = el.get(name)
        if raw is None:
            return default
        parts = raw.replace(",", " ").split()
        try:
            xs = tuple(float(p) for p in parts)
        except ValueError:
            xs = ()
        if len(xs) != size or not all(math.isfinite(x) for x in xs):
            self.error(
                el, f"'{name}' must be {size} numbers separated by spaces, not '{raw}'", name
            )
            return None
        if any((low is not None and x < low) or (high is not None and x > high) for x in xs):
            self.error(el, f"'{name}' = '{raw}' is out of range ({_range_text(low, high)})", name)
            return None
        return xs


def _range_text(low: float | None, high: float | None, low_open: bool = False) -> str:
    if low is not None and high is not None:
        return f"{low} to {high}"
    if low is not None:
        return f"above {low}" if low_open else f"at least {low}"
    return f"at most {high}"

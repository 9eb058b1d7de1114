"""The content of a speech clip: SABLE-style markup (`div`, `emph`, `break`, ...) with `tm` markers.

Kept as a small immutable tree so that edits can swap it whole. Words are split at white space
and at element boundaries, as in the EML paper's example, where `Hello<emph>world!</emph>` is
the two words "Hello" and "world!".
"""

from __future__ import annotations

import math
import re
from collections.abc import Iterator
from dataclasses import dataclass, field
from enum import StrEnum

SABLE_ELEMENTS = frozenset(
    {
        "div",
        "emph",
        "break",
        "pitch",
        "rate",
        "volume",
        "audio",
        "engine",
        "marker",
        "pron",
        "sayas",
        "language",
        "speaker",
        "bc",
    }
)
"""The elements of SABLE 0.2 (lower case, as EML writes them)."""

MARKER_ELEMENT = "tm"


class MarkerEvent(StrEnum):
    """A `tm` marker names the start of the word after it, or the end of the word before it."""

    ON_START = "onStart"
    ON_END = "onEnd"


@dataclass(frozen=True)
class MarkupElement:
    tag: str
    attrs: tuple[tuple[str, str], ...] = ()
    children: tuple[MarkupNode, ...] = ()

    def attr(self, name: str, default: str | None = None) -> str | None:
        for k, v in self.attrs:
            if k == name:
                return v
        return default


MarkupNode = str | MarkupElement


@dataclass(frozen=True)
class Markup:
    """The children of a `voice-text` element."""

    children: tuple[MarkupNode, ...] = ()

    @staticmethod
    def plain(text: str) -> Markup:
        return Markup((normalize_space(text),)) if text.strip() else Markup()


@dataclass(frozen=True)
class SpeechWord:
    text: str
    pause_before_s: float = 0.0
    emphasis: bool = False


@dataclass(frozen=True)
class Marker:
    """A time marker placed in speech: `name` is the time id, `word` the index it refers to."""

    name: str
    event: MarkerEvent
    word: int


@dataclass(frozen=True)
class SpeechLayout:
    """What markup says: the words in order and where each marker stands among them."""

    words: tuple[SpeechWord, ...] = ()
    markers: tuple[Marker, ...] = ()
    unknown_elements: tuple[str, ...] = field(default=())

    @property
    def text(self) -> str:
        return " ".join(w.text for w in self.words)


_WS = re.compile(r"\s+")


def normalize_space(text: str) -> str:
    return _WS.sub(" ", text)


def _event(raw: str | None) -> MarkerEvent:
    try:
        return MarkerEvent(raw or MarkerEvent.ON_START.value)
    except ValueError:
        return MarkerEvent.ON_START


MAX_BREAK_S = 60.0
"""The longest pause a `<break msec>` gives; longer ones are cut to this."""


def _break_pause_s(el: MarkupElement) -> float:
    msec = el.attr("msec")
    if msec is not None:
        try:
            pause_s = float(msec) / 1000.0
        except ValueError:
            return 0.3
        # `msec="1e400"` is inf and `msec="nan"` is nan: neither may reach the schedule.
        return min(max(0.0, pause_s), MAX_BREAK_S) if math.isfinite(pause_s) else 0.3
    level = (el.attr("level") or "medium").lower()
    return {"none": 0.0, "small": 0.15, "medium": 0.3, "large": 0.6}.get(level, 0.3)


class _LayoutBuilder:
    def __init__(self) -> None:
        self.words: list[SpeechWord] = []
        self.markers: list[tuple[str, MarkerEvent]] = []
        self.placed: list[Marker] = []
        self.unknown: list[str] = []
        self.pause_s = 0.0

    def add_text(self, text: str, emphasis: bool) -> None:
        for token in text.split():
            self.words.append(SpeechWord(token, self.pause_s, emphasis))
            self.pause_s = 0.0
            self._place_pending_starts()

    def _place_pending_starts(self) -> None:
        index = len(self.words) - 1
        for name, event in self.markers:
            self.placed.append(Marker(name, event, index))
        self.markers.clear()

    def add_marker(self, name: str, event: MarkerEvent) -> None:
        if event is MarkerEvent.ON_END:
            self.placed.append(Marker(name, event, max(len(self.words) - 1, -1)))
        else:
            self.markers.append((name, event))

    def walk(self, nodes: tuple[MarkupNode, ...], emphasis: bool) -> None:
        for node in nodes:
            if isinstance(node, str):
                self.add_text(node, emphasis)
                continue
            if node.tag == MARKER_ELEMENT:
                name = node.attr("name") or ""
                self.add_marker(name, _event(node.attr("event")))
                continue
            if node.tag == "break":
                self.pause_s += _break_pause_s(node)
            elif node.tag not in SABLE_ELEMENTS:
                self.unknown.append(node.tag)
            self.walk(node.children, emphasis or node.tag == "emph")

    def finish(self) -> SpeechLayout:
        # Markers after the last word refer to the end of speech: index = number of words.
        for name, event in self.markers:
            self.placed.append(Marker(name, event, len(self.words)))
        return SpeechLayout(tuple(self.words), tuple(self.placed), tuple(self.unknown))


def layout(markup: Markup) -> SpeechLayout:
    builder = _LayoutBuilder()
    builder.walk(markup.children, emphasis=False)
    return builder.finish()


def iter_elements(nodes: tuple[MarkupNode, ...]) -> Iterator[MarkupElement]:
    for node in nodes:
        if isinstance(node, MarkupElement):
            yield node
            yield from iter_elements(node.children)

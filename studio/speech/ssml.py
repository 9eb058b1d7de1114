"""A speech clip's SABLE markup as SSML for eSpeak NG, with a `<mark name="w:N"/>` before word N.

The word marks number words exactly as `studio.model.markup.layout` does, so the times eSpeak
reports come back keyed by the studio's own word indices; `tm` markers become `<mark>`s of
their own names. SABLE's elements map onto their SSML kin (emph → emphasis, break → break,
pitch/rate/volume → prosody, div → s/p, speaker/language → voice); what SSML cannot say is kept
as plain text with a warning naming the element.
"""

from __future__ import annotations

import re
import unicodedata
from dataclasses import dataclass
from xml.sax.saxutils import escape, quoteattr

from studio.model.markup import MARKER_ELEMENT, SABLE_ELEMENTS, Markup, MarkupElement, MarkupNode

WORD_MARK_PREFIX = "w:"
_WORD_MARK = re.compile(r"^w:(\d+)$")

_BREAK_LEVEL_MS = {"none": 0, "small": 150, "medium": 300, "large": 600}
"""SABLE break levels in ms, the pauses `studio.model.markup.layout` counts for them."""
_EMPH_LEVELS = {"strong": "strong", "moderate": "moderate", "none": "none", "reduced": "reduced"}
_VOLUME_WORDS = {"silent", "x-soft", "soft", "medium", "loud", "x-loud", "default"}
_PITCH_WORDS = {"x-low", "low", "medium", "high", "x-high", "default"}
_RATE_WORDS = {"x-slow", "slow", "medium", "fast", "x-fast", "default"}
_SPEAKER_AGES = {"child": 8, "teen": 15, "younger": 25, "middle": 45, "older": 70}
_UNSAID_CATEGORIES = {"So", "Cs", "Co", "Cn", "Cf"}
"""Unicode categories the voices cannot say: emoji and other symbols, format and private chars."""


def word_mark_index(name: str) -> int | None:
    """N for a word mark `w:N`, None for any other mark name."""
    m = _WORD_MARK.match(name)
    return int(m.group(1)) if m else None


def speakable(text: str) -> tuple[str, str]:
    """`text` without the characters a voice cannot say (control characters become spaces),
    and the dropped characters themselves."""
    kept: list[str] = []
    dropped: list[str] = []
    for ch in text:
        cat = unicodedata.category(ch)
        if cat == "Cc":
            kept.append(" ")
            if not ch.isspace():
                dropped.append(ch)
        elif cat in _UNSAID_CATEGORIES:
            dropped.append(ch)
        else:
            kept.append(ch)
    return "".join(kept), "".join(dropped)


def dropped_warning(dropped: str) -> str:
    shown = ", ".join(f"{ch!r} (U+{ord(ch):04X})" for ch in dict.fromkeys(dropped))
    return f"dropped characters the voice cannot say: {shown}"


@dataclass(frozen=True)
class SsmlDocument:
    """SSML for one line of speech, and what was set aside while writing it."""

    text: str
    word_count: int
    shared_words: tuple[tuple[int, int], ...] = ()
    """Word index ranges (first, last) spoken as one (a `pron` with `sub`): they share a span."""
    warnings: tuple[str, ...] = ()


def _attr(el: MarkupElement, name: str) -> str | None:
    for k, v in el.attrs:
        if k.lower() == name:
            return v.strip()
    return None


def _percent(raw: str) -> float | None:
    m = re.fullmatch(r"([+-]?\d+(?:\.\d+)?)\s*%?", raw)
    return float(m.group(1)) if m else None


def _relative_percent(raw: str | None, words: set[str]) -> str | None:
    """SABLE's change in percent ("+20%", "-10%", "0%") as SSML's absolute "120%", or a keyword."""
    if raw is None:
        return None
    if raw.lower() in words:
        return raw.lower()
    change = _percent(raw)
    if change is None or change == 0:
        return None
    return f"{max(10.0, 100.0 + change):g}%"


def break_ms(el: MarkupElement) -> int:
    msec = _attr(el, "msec")
    if msec is not None:
        value = _percent(msec)
        return max(0, round(value)) if value is not None else _BREAK_LEVEL_MS["medium"]
    level = (_attr(el, "level") or "medium").lower()
    return _BREAK_LEVEL_MS.get(level, _BREAK_LEVEL_MS["medium"])


def _emphasis_level(el: MarkupElement) -> str:
    raw = (_attr(el, "level") or "moderate").lower()
    if raw in _EMPH_LEVELS:
        return _EMPH_LEVELS[raw]
    number = _percent(raw)
    if number is None:
        return "moderate"
    if number <= 0:
        return "reduced" if number < 0 else "none"
    return "strong" if number > 1.5 else "moderate"


def _prosody_attrs(el: MarkupElement) -> dict[str, str]:
    out: dict[str, str] = {}
    if el.tag == "pitch":
        base = _relative_percent(_attr(el, "base") or _attr(el, "middle"), _PITCH_WORDS)
        spread = _relative_percent(_attr(el, "range"), _PITCH_WORDS)
        if base:
            out["pitch"] = base
        if spread:
            out["range"] = spread
    elif el.tag == "rate":
        speed = _relative_percent(_attr(el, "speed"), _RATE_WORDS)
        if speed:
            out["rate"] = speed
    elif el.tag == "volume":
        level = _relative_percent(_attr(el, "level"), _VOLUME_WORDS)
        if level:
            out["volume"] = level
    return out


def _voice_attrs(el: MarkupElement) -> dict[str, str]:
    out: dict[str, str] = {}
    if el.tag == "language":
        code = _attr(el, "code") or _attr(el, "id") or ""
        if re.fullmatch(r"[A-Za-z]{2,3}(-[A-Za-z0-9]{1,8})*", code):
            out["xml:lang"] = code
    else:
        gender = (_attr(el, "gender") or "").lower()
        if gender in ("male", "female"):
            out["gender"] = gender
        age = _SPEAKER_AGES.get((_attr(el, "age") or "").lower())
        if age is not None:
            out["age"] = str(age)
    return out


def _open(tag: str, attrs: dict[str, str]) -> str:
    return f"<{tag}" + "".join(f" {k}={quoteattr(v)}" for k, v in attrs.items()) + ">"


def _plain_text(nodes: tuple[MarkupNode, ...]) -> str:
    return " ".join(
        n if isinstance(n, str) else _plain_text(n.children)
        for n in nodes
        if isinstance(n, str) or n.tag != MARKER_ELEMENT
    )


class _SsmlWriter:
    def __init__(self) -> None:
        self.parts: list[str] = []
        self.words = 0
        self.shared: list[tuple[int, int]] = []
        self.warnings: list[str] = []
        self.dropped: list[str] = []

    def mark(self, name: str) -> None:
        self.parts.append(f"<mark name={quoteattr(name)}/>")

    def text(self, text: str) -> None:
        # One mark per word, as layout() splits words: at white space and element boundaries.
        for token in text.split():
            self.mark(f"{WORD_MARK_PREFIX}{self.words}")
            self.words += 1
            self.parts.append(escape(self.say(token)) + " ")

    def say(self, text: str) -> str:
        kept, dropped = speakable(text)
        self.dropped.append(dropped)
        return kept

    def walk(self, nodes: tuple[MarkupNode, ...]) -> None:
        for node in nodes:
            if isinstance(node, str):
                self.text(node)
            else:
                self.element(node)

    def element(self, el: MarkupElement) -> None:
        mark = _attr(el, "mark")
        if mark and el.tag != MARKER_ELEMENT:
            self.mark(mark)
        if el.tag == MARKER_ELEMENT:
            self.mark(_attr(el, "name") or "")
        elif el.tag == "marker":
            self.walk(el.children)
        elif el.tag == "break":
            self.parts.append(f'<break time="{break_ms(el)}ms"/> ')
            self.walk(el.children)
        elif el.tag == "audio":
            self.warnings.append(
                "<audio> is not played by the synthesiser: place the sound on a track"
            )
            self.walk(el.children)
        elif el.tag == "pron":
            self.pron(el)
        else:
            self.wrapped(el)

    def wrapped(self, el: MarkupElement) -> None:
        tag, attrs = self._ssml_for(el)
        if tag:
            self.parts.append(_open(tag, attrs))
        self.walk(el.children)
        if tag:
            self.parts.append(f"</{tag}> ")

    def _ssml_for(self, el: MarkupElement) -> tuple[str | None, dict[str, str]]:
        if el.tag == "emph":
            return "emphasis", {"level": _emphasis_level(el)}
        if el.tag in ("pitch", "rate", "volume"):
            attrs = _prosody_attrs(el)
            return ("prosody", attrs) if attrs else (None, {})
        if el.tag == "div":
            return ("p" if (_attr(el, "type") or "").lower() == "paragraph" else "s"), {}
        if el.tag in ("speaker", "language"):
            attrs = _voice_attrs(el)
            return ("voice", attrs) if attrs else (None, {})
        if el.tag == "sayas" and (_attr(el, "mode") or "").lower() == "literal":
            return "say-as", {"interpret-as": "characters"}
        if el.tag not in SABLE_ELEMENTS:
            self.warnings.append(f"unknown element <{el.tag}>: its text is spoken without it")
        return None, {}

    def pron(self, el: MarkupElement) -> None:
        sub = _attr(el, "sub")
        if not sub:
            if _attr(el, "ipa"):
                self.warnings.append(
                    "<pron ipa=...> is not supported by eSpeak NG: its text is said"
                )
            self.walk(el.children)
            return
        # The alias replaces the words; they all get marks here and share its time.
        first = self.words
        for _ in _plain_text(el.children).split():
            self.mark(f"{WORD_MARK_PREFIX}{self.words}")
            self.words += 1
        if self.words - first > 1:
            self.shared.append((first, self.words - 1))
        self.parts.append(escape(self.say(sub)) + " ")


def markup_to_ssml(markup: Markup) -> SsmlDocument:
    """SSML (`<speak>`) for a voice-text's markup; warnings name what could not be kept."""
    writer = _SsmlWriter()
    writer.walk(markup.children)
    warnings = list(dict.fromkeys(writer.warnings))
    dropped = "".join(writer.dropped)
    if dropped:
        warnings.append(dropped_warning(dropped))
    body = re.sub(r" +", " ", "".join(writer.parts)).strip()
    return SsmlDocument(
        f"<speak>{body}</speak>", writer.words, tuple(writer.shared), tuple(warnings)
    )

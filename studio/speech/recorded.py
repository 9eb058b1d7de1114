"""A recorded line's timing, kept in the project: what `speak_project` uses instead of eSpeak.

A speech clip is a recorded line when the project's `<meta name="voice-take:CLIP">` holds its
alignment (studio.speech.voice writes it): the transcript it was aligned for, the take's length,
how the times were found, and the words and phonemes in milliseconds from the clip's start.
Keeping it in the EML file means a project carries its recorded lines whole (the WAV lies in
NAME.assets/, as a synthesised line's does) and opening one never needs the aligner. When the
clip's text has been edited since, the words are spread over the span the old ones took, with a
warning, until the take is aligned again.
"""

from __future__ import annotations

import json
from dataclasses import dataclass

from studio.model.content import SpeechContent
from studio.model.markup import layout
from studio.model.project import Clip, Project
from studio.model.speech_timing import SpeechTiming, TimedUnit
from studio.speech.alignment import even_spread
from studio.speech.fallback import marker_times
from studio.speech.ssml import speakable

META_PREFIX = "voice-take:"
FORMAT = 1


@dataclass(frozen=True)
class RecordedLine:
    """A take's alignment: `text` is the transcript it was aligned for."""

    text: str
    words: tuple[TimedUnit, ...]
    phonemes: tuple[TimedUnit, ...]
    duration_s: float
    method: str
    """"forced", "recognised", "even" (an estimate) or the tool it was imported from."""
    source: str = "pocketsphinx"


def meta_key(clip_id: str) -> str:
    return META_PREFIX + clip_id


def _ms(units: tuple[TimedUnit, ...]) -> list[list[object]]:
    return [[u.text, round(u.start_s * 1000), round(u.end_s * 1000)] for u in units]


def _units(raw: object) -> tuple[TimedUnit, ...]:
    assert isinstance(raw, list)
    return tuple(TimedUnit(str(t), float(a) / 1000, float(b) / 1000) for t, a, b in raw)


def to_meta(line: RecordedLine) -> str:
    """The line as the compact JSON the project's meta element holds."""
    data = {
        "format": FORMAT, "text": line.text, "duration_ms": round(line.duration_s * 1000),
        "method": line.method, "source": line.source,
        "words": _ms(line.words), "phonemes": _ms(line.phonemes),
    }  # fmt: skip
    return json.dumps(data, ensure_ascii=False, separators=(",", ":"))


def from_meta(content: str) -> RecordedLine | None:
    """The line a meta element holds; None if it is not one (or is damaged)."""
    try:
        data = json.loads(content)
        return RecordedLine(
            str(data["text"]),
            _units(data["words"]),
            _units(data["phonemes"]),
            float(data["duration_ms"]) / 1000,
            str(data["method"]),
            str(data.get("source", "")),
        )
    except (ValueError, KeyError, TypeError, AssertionError):
        return None


def recorded_line(project: Project, clip_id: str) -> RecordedLine | None:
    content = project.meta.get(meta_key(clip_id))
    return from_meta(content) if content is not None else None


def recorded_timing(project: Project, clip: Clip) -> tuple[SpeechTiming, list[str]] | None:
    """The timing of a recorded speech clip (None for a line the synthesiser speaks), and
    warnings about it."""
    if not isinstance(clip.content, SpeechContent):
        return None
    line = recorded_line(project, clip.id)
    if line is None:
        return None
    plan = layout(clip.content.markup)
    texts = [w.text for w in plan.words]
    words, phonemes, warnings = line.words, line.phonemes, []
    if [w.text for w in line.words] != texts:
        spoken = [w for w in line.words if w.end_s > w.start_s]
        span = (spoken[0].start_s, spoken[-1].end_s) if spoken else None
        guess = even_spread([speakable(t)[0] for t in texts], line.duration_s, span)
        words = tuple(
            TimedUnit(t, w.start_s, w.end_s) for t, w in zip(texts, guess.words, strict=True)
        )
        phonemes = guess.phonemes
        warnings.append(
            f"{clip.id}: the text was edited after the take was aligned; its words are spread"
            " evenly until it is aligned again (studio voice)"
        )
    elif line.method == "even":
        warnings.append(f"{clip.id}: the take's word times are an estimate (it was not aligned)")
    timing = SpeechTiming(
        words=words,
        phonemes=phonemes,
        marks=marker_times(plan, list(words), line.duration_s),
        duration_s=line.duration_s,
        audio=clip.content.audio,
        estimated=False,
        source=f"recorded ({line.source} {line.method})",
    )
    return timing, warnings

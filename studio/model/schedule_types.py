"""The schedule's types: what a resolved schedule holds (`Schedule`), its problems and
warnings, speech word times (estimated before synthesis), and the per-clip rules both the full
solve (schedule.py) and the incremental one (schedule_cache.py) apply.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from studio.core.time import MAX_CLOCK_VALUE_S, TimeRange
from studio.model.allen import relation_between
from studio.model.markup import MarkerEvent, SpeechLayout, SpeechWord
from studio.model.project import Clip, Relation
from studio.model.speech_timing import SpeechTiming

Subject = tuple[str, ...]
"""What a problem is about: ("clip", id), ("key", track id, index) or ("marker", name)."""


MAX_PROJECT_S = MAX_CLOCK_VALUE_S
"""No clip may start or end further than this from the project's start (a clip of 1e6 s looped
1e5 times would ask export for terabytes of frames)."""


@dataclass(frozen=True)
class TimingProblem:
    subject: Subject
    attribute: str
    message: str
    unknown_ref: str | None = None
    """For an unknown time id: the id."""


@dataclass(frozen=True)
class WordTime:
    text: str
    start_s: float
    end_s: float


# The estimate used before synthesis: seconds per letter, shortest word, pauses after punctuation.
SECONDS_PER_LETTER = 0.06
SHORTEST_WORD_S = 0.18
EMPHASIS_STRETCH = 1.2
PAUSE_AFTER_S = {",": 0.2, ";": 0.25, ":": 0.25, ".": 0.4, "!": 0.4, "?": 0.4}


def estimate_word_times(words: tuple[SpeechWord, ...]) -> list[tuple[float, float]]:
    """(start, end) seconds from the start of speech, for text nobody has synthesised yet."""
    times: list[tuple[float, float]] = []
    t = 0.0
    for w in words:
        t += w.pause_before_s
        letters = sum(ch.isalnum() for ch in w.text)
        d = max(SHORTEST_WORD_S, SECONDS_PER_LETTER * letters)
        if w.emphasis:
            d *= EMPHASIS_STRETCH
        times.append((t, t + d))
        t += d + PAUSE_AFTER_S.get(w.text[-1:], 0.0)
    return times


@dataclass
class SpeechTimes:
    layout: SpeechLayout
    word_offsets: list[tuple[float, float]]
    estimated: bool = True
    words: list[str] = field(default_factory=list)
    mark_offsets: dict[str, float] = field(default_factory=dict)
    length_s: float | None = None

    @staticmethod
    def of(lay: SpeechLayout, timing: SpeechTiming | None) -> SpeechTimes:
        """Synthesised times where there are some, else the estimate from the text."""
        if timing is None:
            return SpeechTimes(
                lay, estimate_word_times(lay.words), True, [w.text for w in lay.words]
            )
        return SpeechTimes(
            lay,
            [(w.start_s, w.end_s) for w in timing.words],
            timing.estimated,
            [w.text for w in timing.words],
            dict(timing.marks),
            timing.duration_s,
        )

    @property
    def duration_s(self) -> float:
        if self.length_s is not None:
            return self.length_s
        return self.word_offsets[-1][1] if self.word_offsets else 0.0

    def marker_time(self, name: str, word: int, event: MarkerEvent) -> float:
        if name in self.mark_offsets:
            return self.mark_offsets[name]
        return self.marker_offset(word, event)

    def marker_offset(self, word: int, event: MarkerEvent) -> float:
        if not self.word_offsets or word < 0:
            return 0.0
        if word >= len(self.word_offsets):
            return self.duration_s
        start, end = self.word_offsets[word]
        return start if event is MarkerEvent.ON_START else end


@dataclass
class Schedule:
    origin_s: float = 0.0
    time_ids: dict[str, float] = field(default_factory=dict)
    clip_ranges: dict[str, TimeRange] = field(default_factory=dict)
    key_times: dict[tuple[str, int], float] = field(default_factory=dict)
    words: dict[str, list[WordTime]] = field(default_factory=dict)
    marks: dict[str, dict[str, float]] = field(default_factory=dict)
    problems: list[TimingProblem] = field(default_factory=list)
    warnings: list[TimingProblem] = field(default_factory=list)

    def place_speech(self, clip_id: str, start_s: float, times: SpeechTimes) -> None:
        """A speech clip's words and markers, at its start: what `words` and `marks` hold."""
        self.words[clip_id] = [
            WordTime(text, start_s + a, start_s + b)
            for text, (a, b) in zip(times.words, times.word_offsets, strict=True)
        ]
        self.marks[clip_id] = {
            m.name: start_s + times.marker_time(m.name, m.word, m.event)
            for m in times.layout.markers
        }

    @property
    def duration_s(self) -> float:
        ends = [r.end_s for r in self.clip_ranges.values()] + list(self.key_times.values())
        return max(ends, default=0.0)

    def to_project_time(self, document_s: float) -> float:
        return document_s - self.origin_s

    def to_document_time(self, project_s: float) -> float:
        return project_s + self.origin_s


def clip_pass_s(clip: Clip, speech: SpeechTimes | None) -> float:
    if clip.duration_s is not None:
        return clip.duration_s
    return speech.duration_s if speech is not None else 0.0


def too_long(start_s: float, length_s: float) -> bool:
    end_s = start_s + length_s
    return not (math.isfinite(end_s) and abs(start_s) <= MAX_PROJECT_S and end_s <= MAX_PROJECT_S)


def speech_warning(clip_id: str) -> TimingProblem:
    return TimingProblem(
        ("clip", clip_id),
        "time",
        f"speech {clip_id} is not synthesised yet: its word and marker times are"
        " estimated from the text",
    )


def relation_warning(index: int, rel: Relation, a: TimeRange, b: TimeRange) -> TimingProblem | None:
    """The warning that relation `index` does not hold between ranges `a` and `b`, or None."""
    actual = relation_between(a, b)
    if actual is rel.relation:
        return None
    return TimingProblem(
        ("relation", str(index)),
        "type",
        f"relation '{rel.a} {rel.relation.value} {rel.b}' does not hold:"
        f" the clips stand '{actual.value}'",
    )

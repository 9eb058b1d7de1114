"""When everything happens: EML time values resolved to seconds on the project's clock.

Times may refer to time ids (`timeId` on a clip, `tm` markers in speech) with offsets. Until a
line of speech has been synthesised, its word times are estimated from the text (documented in
docs/eml.md), and the schedule says so in its warnings.

The project's clock starts at its earliest event: a document whose first gesture is at `t1-0.1s`
with `t1` at 0 has `origin_s = -0.1`, and every reported time is document time minus origin.
"""

from __future__ import annotations

from collections.abc import Mapping

from studio.core.time import TimeExpr, TimeRange, format_number
from studio.model.content import SpeechContent
from studio.model.markup import MarkerEvent, layout
from studio.model.project import Clip, Project
from studio.model.schedule_cache import cached_resolve
from studio.model.schedule_types import (
    EMPHASIS_STRETCH,
    MAX_PROJECT_S,
    PAUSE_AFTER_S,
    SECONDS_PER_LETTER,
    SHORTEST_WORD_S,
    Schedule,
    SpeechTimes,
    Subject,
    TimingProblem,
    WordTime,
    clip_pass_s,
    estimate_word_times,
    relation_warning,
    speech_warning,
    too_long,
)
from studio.model.speech_timing import SpeechTiming

__all__ = [
    "EMPHASIS_STRETCH",
    "MAX_PROJECT_S",
    "PAUSE_AFTER_S",
    "SECONDS_PER_LETTER",
    "SHORTEST_WORD_S",
    "Schedule",
    "SpeechTimes",
    "Subject",
    "TimingProblem",
    "WordTime",
    "clip_pass_s",
    "estimate_word_times",
    "resolve",
    "resolve_full",
]


class _Resolver:
    """Resolves time ids on demand, in document time, finding unknown ids and cycles."""

    def __init__(self, project: Project, timings: Mapping[str, SpeechTiming]) -> None:
        self.clips: dict[str, Clip] = {c.id: c for _, c in project.clips()}
        self.speech: dict[str, SpeechTimes] = {}
        self.defs: dict[str, tuple[str, str, int, MarkerEvent]] = {}
        self.problems: list[TimingProblem] = []
        for clip in self.clips.values():
            if clip.time_id:
                self.defs[clip.time_id] = ("clip", clip.id, 0, MarkerEvent.ON_START)
            if isinstance(clip.content, SpeechContent):
                lay = layout(clip.content.markup)
                self.speech[clip.id] = SpeechTimes.of(lay, timings.get(clip.id))
                for m in lay.markers:
                    self.defs[m.name] = ("marker", clip.id, m.word, m.event)
        self.values: dict[str, float | None] = {}
        self.starts: dict[str, float | None] = {}
        self.active: list[str] = []

    def time_id(self, name: str, subject: Subject, attribute: str) -> float | None:
        if name in self.values:
            return self.values[name]
        if name in self.active:
            chain = " -> ".join([*self.active[self.active.index(name) :], name])
            self.problems.append(
                TimingProblem(subject, attribute, f"time '{name}' depends on itself: {chain}")
            )
            return None
        definition = self.defs.get(name)
        if definition is None:
            known = ", ".join(sorted(self.defs)) or "none defined"
            self.problems.append(
                TimingProblem(
                    subject, attribute, f"unknown time id '{name}' (known: {known})", name
                )
            )
            self.values[name] = None
            return None
        self.active.append(name)
        what, clip_id, word, event = definition
        start = self.clip_start(clip_id)
        self.active.pop()
        value = None
        if start is not None:
            value = start
            if what == "marker":
                value += self.speech[clip_id].marker_time(name, word, event)
        self.values[name] = value
        return value

    def expr(self, e: TimeExpr, subject: Subject, attribute: str) -> float | None:
        if e.ref is None:
            return e.offset_s
        base = self.time_id(e.ref, subject, attribute)
        return None if base is None else base + e.offset_s

    def clip_start(self, clip_id: str) -> float | None:
        # No provisional memo: re-entering a clip in a cycle evaluates its time again, which
        # meets the time id still being resolved, and time_id() reports the cycle there.
        if clip_id not in self.starts:
            clip = self.clips[clip_id]
            self.starts[clip_id] = self.expr(clip.start, ("clip", clip_id), "time")
        return self.starts[clip_id]


def _too_long_problem(clip: Clip, end_s: float) -> TimingProblem:
    attribute = "loops" if clip.loops > 1 else "duration"
    return TimingProblem(
        ("clip", clip.id),
        attribute,
        f"clip {clip.id} would end at {end_s:.6g} s, past the longest project the studio plays"
        f" ({format_number(MAX_PROJECT_S)} s, about 11.5 days)",
    )


def resolve(project: Project, timings: Mapping[str, SpeechTiming] | None = None) -> Schedule:
    """Every clip's range, key's time and time id's value, in project time.

    `timings` are synthesised speech timings by clip id; speech without one is estimated.
    After an edit of a few clips only what depends on them is solved again (schedule_cache.py:
    the result is the one `resolve_full` gives, which solves everything)."""
    return cached_resolve(project, timings or {}, resolve_full)


def resolve_full(project: Project, timings: Mapping[str, SpeechTiming] | None = None) -> Schedule:
    """`resolve`, every time value solved afresh (the baseline the incremental path equals)."""
    r = _Resolver(project, timings or {})
    doc_ranges: dict[str, TimeRange] = {}
    for _, clip in project.clips():
        start = r.clip_start(clip.id)
        if start is not None:
            length = clip_pass_s(clip, r.speech.get(clip.id)) * clip.loops - clip.offset_s
            if too_long(start, length):  # an error; the range is kept for those who edit it
                r.problems.append(_too_long_problem(clip, start + length))
            doc_ranges[clip.id] = TimeRange(start, length)
    doc_keys: dict[tuple[str, int], float] = {}
    for track in project.tracks:
        for i, key in enumerate(track.keys):
            t = r.expr(key.time, ("key", track.id, str(i)), "time")
            if t is not None:
                doc_keys[(track.id, i)] = t
    for name in r.defs:
        r.time_id(name, ("marker", name), "name")

    earliest = min([*(x.start_s for x in doc_ranges.values()), *doc_keys.values()], default=0.0)
    origin = min(0.0, earliest)
    s = Schedule(origin_s=origin, problems=r.problems)
    s.clip_ranges = {k: v.shifted(-origin) for k, v in doc_ranges.items()}
    s.key_times = {k: v - origin for k, v in doc_keys.items()}
    s.time_ids = {k: v - origin for k, v in r.values.items() if v is not None}
    _speech_report(project, r, s)
    # Until a line is synthesised its length is a guess: relations tied to it are not judged.
    guessed = {cid for cid, times in r.speech.items() if times.estimated}
    _relation_report(project, s, guessed)
    return s


def _speech_report(project: Project, r: _Resolver, s: Schedule) -> None:
    for clip_id, times in r.speech.items():
        span = s.clip_ranges.get(clip_id)
        if span is None:
            continue
        s.place_speech(clip_id, span.start_s, times)
        if times.estimated and times.layout.words:
            s.warnings.append(speech_warning(clip_id))


def _relation_report(project: Project, s: Schedule, guessed: set[str]) -> None:
    for i, rel in enumerate(project.relations):
        if rel.a in guessed or rel.b in guessed:
            continue
        a, b = s.clip_ranges.get(rel.a), s.clip_ranges.get(rel.b)
        if a is None or b is None:
            continue
        warning = relation_warning(i, rel, a, b)
        if warning is not None:
            s.warnings.append(warning)

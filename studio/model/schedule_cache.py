"""The schedule solved again only where an edit reached (`resolve` calls `cached_resolve`).

The last schedule resolved for each open project is kept with what it was solved from: each
clip's timing fields in project order, each track's key times, the relations and the speech
timings. The next `resolve` of that project compares those (a cheap pass over the clips, no
solving) and, where only some clips or key tracks differ, solves again just those, the clips
whose starts refer (through time ids or speech markers) to the ones that moved, the keys that
refer to them, and the relations that touch them. Anything else (clips added, removed or
reordered, relations or time ids changed, a timing problem anywhere, a clip before the
project's start, so that the origin would move) is solved in full. Either way the result
equals `resolve_full`'s; tests/model/test_schedule_incremental.py checks that on random edits.
"""

from __future__ import annotations

import weakref
from collections.abc import Callable, Iterator, Mapping
from contextlib import contextmanager
from dataclasses import dataclass, field
from operator import attrgetter
from typing import Any

from studio.core.time import TimeExpr, TimeRange
from studio.model.content import SpeechContent
from studio.model.markup import MarkerEvent, layout
from studio.model.project import Clip, Project, Relation
from studio.model.schedule_types import (
    Schedule,
    SpeechTimes,
    TimingProblem,
    clip_pass_s,
    relation_warning,
    speech_warning,
    too_long,
)
from studio.model.speech_timing import SpeechTiming

FIELDS = ("id", "start", "duration_s", "loops", "time_id", "content", "offset_s")
"""What the schedule reads of a clip (of its content, only the words of speech)."""
_READ = tuple(attrgetter(name) for name in FIELDS)
Columns = tuple[list[Any], ...]
"""Each field of FIELDS, as a list over the project's clips in order."""
Definition = tuple[str, int, MarkerEvent, bool]
"""A time id's clip, marker word and event, and whether it is a marker (else the clip's start)."""

MAX_PROJECTS = 8
"""How many projects' last schedules are kept (the studio has one open; tests make many)."""


def _columns(objects: list[Clip]) -> Columns:
    # A list per field, read in C (map + attrgetter) and compared in C against the last one
    # (identical objects compare at once): this is most of what an unchanged project costs.
    return tuple(list(map(read, objects)) for read in _READ)


@dataclass
class _Index:
    """How the times of a project without timing problems depend on each other."""

    position: dict[str, int]
    defs: dict[str, Definition]
    names_of: dict[str, tuple[str, ...]]
    dependents: dict[str, set[str]]  # time id -> clips whose start refers to it
    key_dependents: dict[str, set[str]]  # time id -> tracks with a key that refers to it
    relations_of: dict[str, list[int]]
    speech: dict[str, SpeechTimes]
    speech_order: list[str]
    guessed: set[str]  # speech timed by the estimate: its relations are not judged
    speech_warnings: dict[str, TimingProblem] = field(default_factory=dict)
    relation_warnings: dict[int, TimingProblem] = field(default_factory=dict)


@dataclass
class _Entry:
    project: weakref.ref[Project]
    clips: Columns
    keys: dict[str, tuple[TimeExpr, ...]]
    relations: tuple[Relation, ...]
    timings: dict[str, SpeechTiming]
    schedule: Schedule  # never handed out: callers get copies
    index: _Index | None  # None: solved in full next time too


_CACHE: dict[int, _Entry] = {}
_ENABLED = [True]
solves = {"full": 0, "incremental": 0}
"""How many solves took each path (the tests check the incremental one is taken)."""


@contextmanager
def full_solves() -> Iterator[None]:
    """Within this, every `resolve` solves everything (the benchmarks' baseline)."""
    _ENABLED[0] = False
    try:
        yield
    finally:
        _ENABLED[0] = True


FullSolve = Callable[[Project, Mapping[str, SpeechTiming]], Schedule]
"""schedule.resolve_full (passed in: that module builds on this one)."""


def cached_resolve(
    project: Project, timings: Mapping[str, SpeechTiming], resolve_full: FullSolve
) -> Schedule:
    """`resolve`: the last schedule of `project` brought up to date, or `resolve_full`'s."""
    if not _ENABLED[0]:
        return resolve_full(project, timings)
    objects = [c for track in project.tracks for c in track.clips]  # project.clips() order
    clips = _columns(objects)
    keys = {t.id: tuple(k.time for k in t.keys) for t in project.tracks if t.keys}
    relations, timings = tuple(project.relations), dict(timings)
    entry = _CACHE.get(id(project))
    if entry is not None and entry.project() is not project:
        entry = None
    schedule = None
    if entry is not None and entry.index is not None:
        try:
            schedule = _Update(entry, project, objects, clips, keys, relations, timings).run()
        except Exception:  # a project the full solve refuses too: it says why, below
            schedule, entry = None, None
            _CACHE.pop(id(project), None)
    if schedule is None or entry is None:
        schedule = resolve_full(project, timings)
        index = _build_index(project, objects, schedule, timings)
        entry = _Entry(weakref.ref(project), clips, keys, relations, timings, schedule, index)
        if len(_CACHE) >= MAX_PROJECTS and id(project) not in _CACHE:
            del _CACHE[next(iter(_CACHE))]
        _CACHE[id(project)] = entry
        solves["full"] += 1
    else:
        solves["incremental"] += 1
        entry.clips, entry.keys, entry.timings, entry.schedule = clips, keys, timings, schedule
    return _copy(entry.schedule)


def _copy(s: Schedule) -> Schedule:
    return Schedule(
        s.origin_s,
        dict(s.time_ids),
        dict(s.clip_ranges),
        dict(s.key_times),
        dict(s.words),
        dict(s.marks),
        list(s.problems),
        list(s.warnings),
    )


def _names(clip: Clip) -> dict[str, Definition]:
    found: dict[str, Definition] = {}
    if clip.time_id:
        found[clip.time_id] = (clip.id, 0, MarkerEvent.ON_START, False)
    if isinstance(clip.content, SpeechContent):
        for m in layout(clip.content.markup).markers:
            found[m.name] = (clip.id, m.word, m.event, True)
    return found


def _build_index(
    project: Project, objects: list[Clip], s: Schedule, timings: Mapping[str, SpeechTiming]
) -> _Index | None:
    """The dependencies of `s`'s times, or None where the next solve must be full anyway."""
    if s.problems or s.origin_s != 0.0:
        return None
    index = _Index({}, {}, {}, {}, {}, {}, {}, [], set())
    for n, clip in enumerate(objects):
        index.position[clip.id] = n
        names = _names(clip)
        if names.keys() & index.defs.keys():
            return None  # a time id defined twice: the full solve says which one wins
        index.defs.update(names)
        if names:
            index.names_of[clip.id] = tuple(names)
        if clip.start.ref is not None:
            index.dependents.setdefault(clip.start.ref, set()).add(clip.id)
        if isinstance(clip.content, SpeechContent):
            index.speech_order.append(clip.id)
            times = SpeechTimes.of(layout(clip.content.markup), timings.get(clip.id))
            index.speech[clip.id] = times
            if times.estimated:
                index.guessed.add(clip.id)
    for track in project.tracks:
        for key in track.keys:
            if key.time.ref is not None:
                index.key_dependents.setdefault(key.time.ref, set()).add(track.id)
    for i, rel in enumerate(project.relations):
        index.relations_of.setdefault(rel.a, []).append(i)
        index.relations_of.setdefault(rel.b, []).append(i)
    for w in s.warnings:
        if w.subject[0] == "clip":
            index.speech_warnings[w.subject[1]] = w
        elif w.subject[0] == "relation":
            index.relation_warnings[int(w.subject[1])] = w
    return index


class _Unsolvable(Exception):
    """The incremental pass met something only the full solve reports (or an origin move)."""


class _Update:
    """One incremental solve: from the entry's schedule to the project as it is now."""

    def __init__(
        self,
        entry: _Entry,
        project: Project,
        objects: list[Clip],
        clips: Columns,
        keys: dict[str, tuple[TimeExpr, ...]],
        relations: tuple[Relation, ...],
        timings: dict[str, SpeechTiming],
    ) -> None:
        assert entry.index is not None
        self.entry, self.index, self.project, self.objects = entry, entry.index, project, objects
        self.clips, self.keys, self.relations, self.timings = clips, keys, relations, timings
        self.old = entry.schedule
        self.starts: dict[str, float] = {}
        self.values: dict[str, float] = {}
        self.active: set[str] = set()

    def run(self) -> Schedule | None:
        """The new schedule, the old one where nothing it reads changed, None: solve in full."""
        try:
            changed = self._changed_clips()
        except _Unsolvable:
            return None
        key_tracks = {
            t
            for t in self.keys.keys() | self.entry.keys.keys()
            if self.keys.get(t) != self.entry.keys.get(t)
        }
        if not changed and not key_tracks:
            return self.old
        try:
            return self._solve(changed, key_tracks)
        except _Unsolvable:
            return None

    def _changed_clips(self) -> set[str]:
        old, new = self.entry.clips, self.clips
        if new[0] != old[0] or self.relations != self.entry.relations:
            raise _Unsolvable  # clips added, removed or reordered, or relations changed
        ids = new[0]
        changed = {
            ids[i]
            for now, was in zip(new[1:], old[1:], strict=True)
            if now != was
            for i, (a, b) in enumerate(zip(now, was, strict=True))
            if a is not b and a != b
        }
        for cid in changed:
            n = self.index.position[cid]
            if isinstance(old[5][n], SpeechContent) != isinstance(new[5][n], SpeechContent):
                raise _Unsolvable  # a clip became speech, or stopped being speech
            if tuple(_names(self.objects[n])) != self.index.names_of.get(cid, ()):
                raise _Unsolvable  # its time ids changed
        timed = self.timings.keys() | self.entry.timings.keys()
        changed |= {
            c
            for c in timed
            if c in self.index.speech and self.timings.get(c) != self.entry.timings.get(c)
        }
        return changed

    def _solve(self, changed: set[str], key_tracks: set[str]) -> Schedule:
        index, old = self.index, self.entry.clips
        for cid in changed:  # keep "who refers to what" up to date
            n = index.position[cid]
            was, now = old[1][n].ref, self.clips[1][n].ref
            if was != now:
                if was is not None:
                    index.dependents[was].discard(cid)
                if now is not None:
                    index.dependents.setdefault(now, set()).add(cid)
        affected = self._reach(changed, key_tracks)
        s = _copy(self.old)
        for cid in affected:
            clip = self.objects[index.position[cid]]
            if isinstance(clip.content, SpeechContent):
                times = SpeechTimes.of(layout(clip.content.markup), self.timings.get(cid))
                index.speech[cid] = times
        for cid in affected:
            self._place(cid, s)
        for cid in affected:
            for name in index.names_of.get(cid, ()):
                s.time_ids[name] = self._value(name)
        for tid in key_tracks:
            self._keys(tid, s)
        self._report(affected, s)
        return s

    def _reach(self, changed: set[str], key_tracks: set[str]) -> set[str]:
        """The changed clips and every clip and key track whose times follow from theirs."""
        affected, queue = set(changed), list(changed)
        while queue:
            cid = queue.pop()
            for name in self.index.names_of.get(cid, ()):
                key_tracks |= self.index.key_dependents.get(name, set())
                for dependent in self.index.dependents.get(name, ()):
                    if dependent not in affected:
                        affected.add(dependent)
                        queue.append(dependent)
        return affected

    def _start(self, cid: str) -> float:
        if cid in self.starts:
            return self.starts[cid]
        n = self.index.position[cid]
        if cid in self.active:
            raise _Unsolvable  # a cycle: the full solve names it
        self.active.add(cid)
        start = self._expr(self.clips[1][n])
        self.active.discard(cid)
        self.starts[cid] = start
        return start

    def _expr(self, e: TimeExpr) -> float:
        if e.ref is None:
            return e.offset_s
        return self._value(e.ref) + e.offset_s

    def _value(self, name: str) -> float:
        if name in self.values:
            return self.values[name]
        definition = self.index.defs.get(name)
        if definition is None:
            raise _Unsolvable  # an unknown time id: the full solve reports it
        cid, word, event, marker = definition
        start = self._start(cid)
        value = start
        if marker:
            value += self.index.speech[cid].marker_time(name, word, event)
        self.values[name] = value
        return value

    def _place(self, cid: str, s: Schedule) -> None:
        start = self._start(cid)
        clip = self.objects[self.index.position[cid]]
        length = clip_pass_s(clip, self.index.speech.get(cid)) * clip.loops - clip.offset_s
        if start < 0.0 or too_long(start, length):
            raise _Unsolvable  # the origin would move, or a problem to report
        s.clip_ranges[cid] = TimeRange(start, length)

    def _keys(self, track_id: str, s: Schedule) -> None:
        for k in [k for k in s.key_times if k[0] == track_id]:
            del s.key_times[k]
        for i, key in enumerate(self.project.track(track_id).keys):
            t = self._expr(key.time)
            if t < 0.0:
                raise _Unsolvable
            s.key_times[(track_id, i)] = t
            if key.time.ref is not None:
                self.index.key_dependents.setdefault(key.time.ref, set()).add(track_id)

    def _report(self, affected: set[str], s: Schedule) -> None:
        """Words, marks and warnings of the affected clips, in the full solve's order."""
        index = self.index
        for cid in affected:
            times = index.speech.get(cid)
            if times is None:
                continue
            span = s.clip_ranges[cid]
            s.place_speech(cid, span.start_s, times)
            index.speech_warnings.pop(cid, None)
            index.guessed.discard(cid)
            if times.estimated:
                index.guessed.add(cid)
                if times.layout.words:
                    index.speech_warnings[cid] = speech_warning(cid)
        touched = {i for cid in affected for i in index.relations_of.get(cid, ())}
        for i in touched:
            index.relation_warnings.pop(i, None)
            rel = self.relations[i]
            if rel.a in index.guessed or rel.b in index.guessed:
                continue
            a, b = s.clip_ranges.get(rel.a), s.clip_ranges.get(rel.b)
            warning = None if a is None or b is None else relation_warning(i, rel, a, b)
            if warning is not None:
                index.relation_warnings[i] = warning
        s.warnings = [
            index.speech_warnings[c] for c in index.speech_order if c in index.speech_warnings
        ] + [index.relation_warnings[i] for i in sorted(index.relation_warnings)]

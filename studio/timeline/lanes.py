"""Lane layout: which track each row of the timeline shows, grouped per character, and what each
lane draws (its clips' spans, a speech clip's words, a key track's curves). Pure Python, no Qt;
the commands the gestures on a lane make are in studio.timeline.lane_edits.

A speech clip's span carries its synthesised audio's waveform envelope where there is one.

Lane i covers y in [i, i + 1). Per character: a header row, then (unless collapsed) its body
channels and its speech, viseme, expression and gesture tracks; then camera, light and music.
"""

from __future__ import annotations

import bisect
from collections.abc import Iterable, Iterator, Mapping
from dataclasses import dataclass, field

import numpy as np

from studio.engine.library import MotionLibrary
from studio.engine.registration import (
    Conflict,
    find_conflicts,
)
from studio.model.kinds import TrackKind
from studio.model.project import (
    ExpressionKey,
    Project,
    Track,
    VisemeKey,
)
from studio.model.schedule import Schedule
from studio.timeline.waveform import WaveformEnvelope


@dataclass(frozen=True)
class Lane:
    """One row: a track, or a character's header (track_id None)."""

    label: str
    track_id: str | None
    character_id: str | None
    kind: TrackKind | None
    level: int = 0
    """Which of its track's rows this is: a track whose clips overlap in time (the key, fill
    and back lights) takes a row for each stacked level, so each reads at a lane's height."""
    stack: int = 1
    """How many rows the track takes (its stacked levels)."""


@dataclass
class ClipSpan:
    clip_id: str
    name: str
    start_s: float
    end_s: float
    loops: int = 1
    words: list[tuple[str, float, float]] = field(default_factory=list)
    waveform: WaveformEnvelope | None = None
    """A speech clip's audio (its first sample at `start_s`), or None."""
    cut_passes: float = 0.0
    """How much of its first pass a start trim cut off (0 to 1): where the pass lines fall."""


@dataclass(frozen=True)
class KeyPoint:
    """A key drawn on a key lane: its index in the track's keys, the curve it is on, its time
    (project seconds) and its weight (or an emotion's intensity), 0-1."""

    index: int
    name: str
    t: float
    weight: float


@dataclass
class LaneContent:
    """A lane's clips sorted by start (with the running maximum of their ends, so that the
    clips visible in a time window are found by bisection), and its key curves. The same
    times are kept as numpy arrays (`start_arr`, `end_arr`, and `fancy`: the spans that loop,
    carry words or a waveform), for painting a window of thousands of clips without a Python
    loop."""

    spans: list[ClipSpan] = field(default_factory=list)
    starts: list[float] = field(default_factory=list)
    max_end: list[float] = field(default_factory=list)
    curves: dict[str, list[tuple[float, float]]] = field(default_factory=dict)
    keys: list[KeyPoint] = field(default_factory=list)
    start_arr: np.ndarray = field(default_factory=lambda: np.empty(0), compare=False, repr=False)
    end_arr: np.ndarray = field(default_factory=lambda: np.empty(0), compare=False, repr=False)
    fancy: np.ndarray = field(
        default_factory=lambda: np.empty(0, dtype=bool), compare=False, repr=False
    )
    level_arr: np.ndarray = field(
        default_factory=lambda: np.empty(0, dtype=np.int64), compare=False, repr=False
    )
    """The row within the lane each span is drawn on: clips that overlap in time (the key,
    fill and back lights) are stacked, at most MAX_LEVELS high."""
    levels: int = 1

    def set_spans(self, spans: Iterable[ClipSpan]) -> None:
        self.spans = sorted(spans, key=lambda s: s.start_s)
        self.starts = [s.start_s for s in self.spans]
        self.start_arr = np.array(self.starts, dtype=np.float64)
        self.end_arr = np.array([s.end_s for s in self.spans], dtype=np.float64)
        self.level_arr, self.levels = stack_levels(self.start_arr, self.end_arr)
        self.max_end = np.maximum.accumulate(self.end_arr).tolist() if self.spans else []
        self.fancy = np.array(
            [s.loops > 1 or bool(s.words) or s.waveform is not None for s in self.spans],
            dtype=bool,
        )

    def visible(self, t0: float, t1: float) -> range:
        """Indices of the spans that may overlap [t0, t1]."""
        hi = bisect.bisect_right(self.starts, t1)
        lo = bisect.bisect_left(self.max_end, t0, 0, hi)
        return range(lo, hi)

    def at(self, t: float, tolerance_s: float = 0.0, level: int | None = None) -> ClipSpan | None:
        """The top-most (latest-starting) span under time `t` (on row `level` of a stacked
        lane, when given)."""
        for i in reversed(self.visible(t - tolerance_s, t + tolerance_s)):
            s = self.spans[i]
            if level is not None and self.levels > 1 and int(self.level_arr[i]) != level:
                continue
            if s.start_s - tolerance_s <= t <= s.end_s + tolerance_s:
                return s
        return None


MAX_LEVELS = 3
"""Overlapping clips stack at most this many rows high in one lane (then they share rows)."""


def stack_levels(starts: np.ndarray, ends: np.ndarray) -> tuple[np.ndarray, int]:
    """Each clip's row (the clips sorted by start: the first row free when it starts, at most
    MAX_LEVELS rows, then the one that frees first), and the rows used."""
    levels = np.zeros(len(starts), dtype=np.int64)
    if len(starts) < 2:
        return levels, 1
    if not (starts[1:] < np.maximum.accumulate(ends)[:-1] - 1e-9).any():
        return levels, 1  # nothing overlaps: one row (the common case, without a Python loop)
    row_ends: list[float] = []
    for i, (start, end) in enumerate(zip(starts.tolist(), ends.tolist(), strict=True)):
        free = [r for r, row_end in enumerate(row_ends) if row_end <= start + 1e-9]
        if free:
            row = free[0]
        elif len(row_ends) < MAX_LEVELS:
            row_ends.append(0.0)
            row = len(row_ends) - 1
        else:
            row = min(range(len(row_ends)), key=row_ends.__getitem__)
        row_ends[row] = max(row_ends[row], end)
        levels[i] = row
    return levels, len(row_ends)


def _sorted_times(schedule: Schedule, track: Track) -> tuple[list[str], np.ndarray, np.ndarray]:
    """`track`'s scheduled clips sorted by start (ties in the track's order, as
    LaneContent.set_spans sorts them): their ids, starts and ends."""
    ranges = schedule.clip_ranges
    timed = [(c.id, ranges[c.id]) for c in track.clips if c.id in ranges]
    starts = np.fromiter((r.start_s for _, r in timed), np.float64, len(timed))
    ends = np.fromiter((r.end_s for _, r in timed), np.float64, len(timed))
    order = np.argsort(starts, kind="stable")
    return [timed[i][0] for i in order.tolist()], starts[order], ends[order]


def track_levels(schedule: Schedule, track: Track) -> dict[str, int]:
    """Each scheduled clip of `track` -> the stacked row its lane draws it on."""
    ids, starts, ends = _sorted_times(schedule, track)
    levels, _ = stack_levels(starts, ends)
    return dict(zip(ids, levels.tolist(), strict=True))


def track_stack(schedule: Schedule, track: Track) -> int:
    """How many stacked rows `track`'s clips take (1 where none overlap): as many as overlap
    at once, at most MAX_LEVELS (what stack_levels' first free row comes to, without its
    loop)."""
    if len(track.clips) < 2:
        return 1
    ranges = schedule.clip_ranges
    timed = [ranges[c.id] for c in track.clips if c.id in ranges]
    starts = np.fromiter((r.start_s for r in timed), np.float64, len(timed))
    ends = np.fromiter((r.end_s for r in timed), np.float64, len(timed))
    # A clip's row is free again for one starting within 1e-9 s of its end.
    times = np.concatenate([ends - 1e-9, starts])
    steps = np.concatenate([np.full(len(ends), -1), np.ones(len(starts), np.int64)])
    order = np.lexsort((steps, times))  # by time, and an end before a start at the same time
    depth = int(np.cumsum(steps[order]).max(initial=1))
    return max(1, min(MAX_LEVELS, depth))


def character_name(project: Project, character_id: str) -> str:
    try:
        return project.character(character_id).name
    except KeyError:
        return character_id


def track_name(track: Track) -> str:
    if track.kind is TrackKind.BODY and track.channel is not None:
        return track.channel.value.replace("_", " ")
    return track.kind.value


HIDEABLE = (TrackKind.BODY, TrackKind.GESTURE)
"""The tracks View ▸ Show Empty Lanes hides while they hold nothing (an animation dropped on a
character's header, or on any of its lanes, still goes to the channel its joints call for)."""


def layout_lanes(
    project: Project,
    collapsed: frozenset[str] = frozenset(),
    schedule: Schedule | None = None,
    hide_empty: bool = False,
) -> list[Lane]:
    """The rows of the timeline: per character a header, then (unless collapsed) its tracks;
    then the scene's. With `schedule`, a track whose clips overlap takes a row per stacked
    level (the first one named), so that its clips read at a lane's height. With `hide_empty`,
    a character's body and gesture tracks that hold no clip and no key are left out, and its
    header says how many ("▾ Mary · 7 empty")."""
    lanes: list[Lane] = []
    for character in project.characters:
        tracks = project.tracks_of(character.id)
        shown = [t for t in tracks if not (hide_empty and empty_hideable(t))]
        hidden = f" · {len(tracks) - len(shown)} empty" if len(shown) < len(tracks) else ""
        lanes.append(Lane(f"▾ {character.name}{hidden}", None, character.id, None))
        if character.id in collapsed:
            lanes[-1] = Lane(f"▸ {character.name}", None, character.id, None)
            continue
        for track in shown:
            lanes += _track_rows(f"    {track_name(track)}", track, character.id, schedule)
    for track in project.tracks:
        if track.kind.is_scene:
            lanes += _track_rows(track.kind.value, track, None, schedule)
    return lanes


def empty_hideable(track: Track) -> bool:
    """A body or gesture track with nothing on it (what hide_empty leaves out)."""
    return track.kind in HIDEABLE and not track.clips and not track.keys


def _track_rows(
    label: str, track: Track, character_id: str | None, schedule: Schedule | None
) -> list[Lane]:
    stack = track_stack(schedule, track) if schedule is not None else 1
    return [
        Lane(label if level == 0 else "", track.id, character_id, track.kind, level, stack)
        for level in range(stack)
    ]


def row_content(content: LaneContent, lane: Lane) -> LaneContent:
    """What row `lane` of its track shows of the track's `content`: all of it on a track of one
    row; else the clips stacked on its level, as one row (and the keys on the first)."""
    if lane.stack <= 1:
        return content
    row = LaneContent()
    row.set_spans(
        s
        for s, level in zip(content.spans, content.level_arr.tolist(), strict=True)
        if level == lane.level
    )
    # More clips overlap than there are rows: they share this one, drawn over each other.
    row.level_arr, row.levels = np.zeros(len(row.spans), dtype=np.int64), 1
    if lane.level == 0:
        row.curves, row.keys = content.curves, content.keys
    return row


def lane_content(
    project: Project,
    schedule: Schedule,
    track: Track,
    waveforms: Mapping[str, WaveformEnvelope] | None = None,
) -> LaneContent:
    """What `track`'s lane shows: its clips where the schedule puts them (speech with its words
    and, where `waveforms` has one, its waveform), and its keys as curves."""
    content = LaneContent()
    spans = []
    ranges, all_words, waves = schedule.clip_ranges, schedule.words, waveforms or {}
    for clip in track.clips:
        r = ranges.get(clip.id)
        if r is None:
            continue
        timed = all_words.get(clip.id)
        words = [(w.text, w.start_s, w.end_s) for w in timed] if timed else []
        cut = clip.offset_s / clip.duration_s if clip.offset_s and clip.duration_s else 0.0
        spans.append(
            ClipSpan(
                clip.id, clip.name, r.start_s, r.end_s, clip.loops, words, waves.get(clip.id), cut
            )
        )
    content.set_spans(spans)
    for i, key in enumerate(track.keys):
        t = schedule.key_times.get((track.id, i))
        if t is None:
            continue
        if isinstance(key, VisemeKey):
            name, weight = key.viseme, key.weight
        elif isinstance(key, ExpressionKey):
            name, weight = key.expression.value, key.weight
        else:
            name, weight = str(key.emotion), key.intensity
        content.curves.setdefault(name, []).append((t, weight))
        content.keys.append(KeyPoint(i, name, t, weight))
    for points in content.curves.values():
        points.sort()
    return content


def header_content(
    project: Project,
    schedule: Schedule,
    character_id: str,
    waveforms: Mapping[str, WaveformEnvelope] | None = None,
) -> LaneContent:
    """A collapsed character's header shows all its clips on one row."""
    content = LaneContent()
    spans = []
    for track in project.tracks_of(character_id):
        spans.extend(lane_content(project, schedule, track, waveforms).spans)
    content.set_spans(spans)
    return content


class ConflictTexts(Mapping[str, str]):
    """Clip id -> what its tooltip says of the registration conflicts it is in (its name, and
    each clip it conflicts with on which joints). Each text is written when it is asked for:
    a project where every clip conflicts has tens of thousands, and a tooltip shows one."""

    def __init__(self, project: Project, conflicts: Iterable[Conflict]) -> None:
        self._project = project
        self._of: dict[str, list[Conflict]] = {}
        for c in conflicts:
            self._of.setdefault(c.a, []).append(c)
            self._of.setdefault(c.b, []).append(c)

    def __getitem__(self, clip_id: str) -> str:
        found = self._of[clip_id]
        parts = [
            f"conflicts with {c.b if c.a == clip_id else c.a} on {', '.join(c.joints)}"
            for c in found
        ]
        try:
            name = self._project.clip(clip_id).name
        except KeyError:  # removed since (the view rebuilds after every change)
            name = clip_id
        return f"{name} ({clip_id}): " + "; ".join(parts)

    def __contains__(self, clip_id: object) -> bool:
        return clip_id in self._of

    def __iter__(self) -> Iterator[str]:
        return iter(self._of)

    def __len__(self) -> int:
        return len(self._of)


def conflict_texts(project: Project, library: MotionLibrary, schedule: Schedule) -> ConflictTexts:
    """The registration conflicts of `project`, as each clip's tooltip text."""
    return ConflictTexts(project, find_conflicts(project, library, schedule))


def relation_links(
    project: Project, schedule: Schedule, lanes: list[Lane]
) -> list[tuple[tuple[float, float], tuple[float, float], str]]:
    """Each Allen relation between two shown clips as a link from the middle of one clip's
    block (seconds, lane row) to the other's, with the relation's name."""
    if not project.relations:
        return []
    rows: dict[tuple[str, int], int] = {}
    for i, lane in enumerate(lanes):
        if lane.track_id:
            rows.setdefault((lane.track_id, lane.level), i)
    level_of: dict[str, int] = {}  # a clip on a stacked track: the row it is drawn on
    for track in {lane.track_id for lane in lanes if lane.stack > 1}:
        level_of.update(track_levels(schedule, project.track(track or "")))
    row_of = {
        c.id: rows.get((t.id, level_of.get(c.id, 0)), rows[(t.id, 0)])
        for t, c in project.clips()
        if (t.id, 0) in rows
    }
    links = []
    for r in project.relations:
        ra, rb = schedule.clip_ranges.get(r.a), schedule.clip_ranges.get(r.b)
        la, lb = row_of.get(r.a), row_of.get(r.b)
        if ra is None or rb is None or la is None or lb is None:
            continue
        a = ((ra.start_s + ra.end_s) / 2, la + 0.5)
        b = ((rb.start_s + rb.end_s) / 2, lb + 0.5)
        links.append((a, b, r.relation.value))
    return links


MUSIC_FADE_S = 1.0
"""How long a piece dropped from the library fades in and out."""


DEFAULT_MUSIC_S = 30.0
"""The length of a dropped piece whose length the library does not know."""

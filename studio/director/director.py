"""The environment director: at each instant it focuses the highest-priority point of interest
and writes the camera, light and music tracks that present it, as one undoable edit.

Focus (rules table `timing`): priorities are sampled at `sample_hz` (10 Hz). What opens a span
(the first shot between pinned ones, a span's first light cue, the first music) is decided
`settle_s` (0.5 s) in, so that an emotion elicited at the very start shapes it. Just after an
onset (a line or a body clip starts, within `onset_window_s`) the camera goes to whom it
concerns at once: a cut if the shot playing has lasted `min_cut_s`, else that young shot
becomes the new one. Otherwise a shot lasts at least `min_shot_s` (2 s); after that, a
challenger takes the focus when its priority beats the current focus's by `switch_margin`
(0.15), so near-equal priorities never flicker, and within the focus a new shot starts when
the focused point's strongest emotion calls for another distance or angle. A shot films a character: the character itself, a dialogue's current speaker, the
scenery's first character (always a long shot). Pinned shots on the camera track stay, and the
director fills only the time between them. Each shot is then framed where its target is
while it plays, cut where the target turns far, widened where its head would leave the picture
(studio/director/placing.py), and where a prop, a set's wall or another character would hide
the filmed figure, its camera films from the nearest clear place instead
(studio/director/occlusion.py); the shot's rule says so.

Lights: a cue (key, fill and back clip) per shot, and a new one within a shot when the filmed
point's strongest emotion changes or its intensity moves by `light_step`, at most one per
`light_min_cue_s`. Music: the filmed point's mood valence (docs/director.md), a change at most
every `music_min_segment_s`, each piece faded in and out over `music_fade_s`.
"""

from __future__ import annotations

import bisect
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from studio.core.time import TimeExpr
from studio.director.emotion import (
    EmotionTimeline,
    TimedEmotion,
    emotion_at,
    project_emotion_keys,
    strongest,
)
from studio.director.lighting import light_contents
from studio.director.music import MusicLibrary, project_seed
from studio.director.placing import placed_shots
from studio.director.poi import POIKind, SampledPOIs, sample_points
from studio.director.rules import DirectorRules, rules_for
from studio.edit import Command, InsertClip, Macro, RemoveClip
from studio.edit.base import time_refs
from studio.model.content import CameraShotContent, ClipContent, MusicContent
from studio.model.kinds import CameraAngle, ShotDistance, TrackKind, Valence
from studio.model.project import Clip, Project
from studio.model.schedule import Schedule

Float = NDArray[np.float64]
EPS = 1e-9
SHOT_WORDS = {
    ShotDistance.LONG: "long shot",
    ShotDistance.MEDIUM: "medium shot",
    ShotDistance.CLOSE_UP: "close-up",
    ShotDistance.EXTREME_CLOSE_UP: "extreme close-up",
}


@dataclass(frozen=True)
class Shot:
    start_s: float
    end_s: float
    poi: int
    """Index of the filmed point of interest in the sampled points."""
    target: str
    shot: ShotDistance
    angle: CameraAngle
    rule: str
    pinned: bool = False


@dataclass(frozen=True)
class Cue:
    """What a scene track plays from `start_s` to `end_s` (project seconds)."""

    start_s: float
    end_s: float
    content: ClipContent


@dataclass(frozen=True)
class DirectorPlan:
    shots: tuple[Shot, ...]
    lights: tuple[Cue, ...]
    music: tuple[Cue, ...]
    points: SampledPOIs
    kept: frozenset[str]
    """Scene clips the director keeps: pinned shots and clips whose time others refer to."""


class _Samples:
    """The sampled points as plain Python lists, for the per-sample decisions."""

    def __init__(self, sp: SampledPOIs, rules: DirectorRules) -> None:
        self.sp, self.rules = sp, rules
        self.times: list[float] = sp.times.tolist()
        self.priority: list[list[float]] = sp.priority.T.tolist()
        self.best: list[int] = np.argmax(sp.priority, axis=0).tolist() if len(sp.pois) else []
        index, value = zip(
            *(strongest(sp.intensity[p], rules.emotion_threshold) for p in range(len(sp.pois))),
            strict=True,
        )
        self.emotion: list[list[int]] = np.array(index).reshape(len(sp.pois), -1).T.tolist()
        self.level: list[list[float]] = np.array(value).reshape(len(sp.pois), -1).T.tolist()
        self.target: list[list[int]] = sp.target.T.tolist()
        self.settle = round(rules.timing.get("settle_s", 0.0) * rules.timing["sample_hz"])
        window = rules.timing.get("onset_window_s", 0.0)
        onsets = sp.onsets_s
        # A sample is just after an onset when a line or body clip began within the window.
        after = np.searchsorted(onsets, sp.times + EPS, side="right")
        before = np.searchsorted(onsets, sp.times - window + EPS, side="right")
        self.recent: list[bool] = (after > before).tolist()

    def settled(self, ks: range) -> int:
        """The sample whose state opens a span: `settle_s` in, so that what is elicited at its
        very start (the paper's joy on "Hello") shapes it."""
        return min(ks[0] + self.settle, ks[-1])

    def framing(
        self, poi: int, k: int, cast: list[str]
    ) -> tuple[str, ShotDistance, CameraAngle, str]:
        """(target, distance, angle, rule) for filming point `poi` at sample `k`."""
        r, point = self.rules, self.sp.pois[poi]
        emotion = emotion_at(self.emotion[k][poi])
        level = self.level[k][poi] if emotion is not None else 0.0
        angle = r.angle_for(emotion.value if emotion else None)
        shot = r.distance_for(level)
        if point.kind is POIKind.SCENERY:
            shot = ShotDistance.LONG
        why = f"{emotion.value} {level:.1f}" if emotion else "neutral"
        rule = f"{why}: {angle.value} angle, {SHOT_WORDS[shot]}"
        target = self.target[k][poi]
        if point.kind is not POIKind.CHARACTER:
            rule += f" ({point.kind.value} {point.id})"
        return (cast[target] if target >= 0 else point.id), shot, angle, rule


def _sample_range(times: list[float], a: float, b: float) -> range:
    lo = bisect.bisect_left(times, a - EPS)
    hi = bisect.bisect_left(times, b - EPS)
    lo = min(lo, len(times) - 1)
    return range(lo, max(hi, lo + 1))


def _shots_between(
    s: _Samples, a: float, b: float, cast: list[str], focus_at: list[int]
) -> list[Shot]:
    """The director's shots from `a` to `b`, with the documented hysteresis; writes the point
    in focus at each sample into `focus_at`."""
    timing = s.rules.timing
    min_shot, margin = timing["min_shot_s"], timing["switch_margin"]
    min_cut = timing.get("min_cut_s", min_shot)
    ks = _sample_range(s.times, a, b)
    focus = s.best[ks[0]]
    frame, start, shot_focus = s.framing(focus, s.settled(ks), cast), a, focus
    shots: list[Shot] = []
    focus_at[ks[0]] = focus
    for k in ks[1:]:
        t = s.times[k]
        best, p = s.best[k], s.priority[k]
        onset = _onset_framing(s, k, focus, frame[0], cast)
        if onset is not None:
            # A line or a body clip just began and moves the camera to whom it concerns: at
            # once. A shot too young to cut from becomes the new one (no flash cut).
            focus, new = onset
            if t - start >= min_cut - EPS:
                shots.append(Shot(start, t, shot_focus, *frame))
                start = t
            else:
                for j in _sample_range(s.times, start, t):
                    focus_at[j] = focus
            frame, shot_focus = new, focus
        elif t - start >= min_shot - EPS:
            if best != focus and p[best] >= p[focus] + margin - EPS:
                focus = best
            new = s.framing(focus, k, cast)
            if new[:3] != frame[:3]:
                shots.append(Shot(start, t, shot_focus, *frame))
                frame, start, shot_focus = new, t, focus
        focus_at[k] = focus
    shots.append(Shot(start, b, shot_focus, *frame))
    return shots


def _onset_framing(
    s: _Samples, k: int, focus: int, target: str, cast: list[str]
) -> tuple[int, tuple[str, ShotDistance, CameraAngle, str]] | None:
    """Just after an onset: the point to film and its framing when they film someone else
    than `target` (the highest point when it is above the focus at all, else the focus's new
    target, as a dialogue's next speaker); None otherwise."""
    if not s.recent[k]:
        return None
    best, p = s.best[k], s.priority[k]
    chosen = best if best != focus and p[best] > p[focus] + EPS else focus
    new = s.framing(chosen, k, cast)
    return (chosen, new) if new[0] != target else None


def free_spans(duration_s: float, pinned: list[tuple[float, float]]) -> list[tuple[float, float]]:
    """[0, duration] without the pinned spans."""
    spans, at = [], 0.0
    for start, end in sorted(pinned):
        if start - at > EPS:
            spans.append((at, min(start, duration_s)))
        at = max(at, end)
    if duration_s - at > EPS:
        spans.append((at, duration_s))
    return [(a, b) for a, b in spans if b - a > EPS]


def kept_clips(project: Project) -> frozenset[str]:
    """Pinned shots, and scene clips whose time id other times refer to (removing those would
    leave the references dangling)."""
    refs = time_refs(project, frozenset())
    kept = set()
    for track in project.tracks:
        if not track.kind.is_scene:
            continue
        for c in track.clips:
            pinned = isinstance(c.content, CameraShotContent) and c.content.pinned
            if pinned or (c.time_id is not None and c.time_id in refs):
                kept.add(c.id)
    return frozenset(kept)


def directed_duration(project: Project, schedule: Schedule, kept: frozenset[str]) -> float:
    """The end of everything but the scene clips the director replaces (project seconds)."""
    replaced = {
        c.id for t in project.tracks if t.kind.is_scene for c in t.clips if c.id not in kept
    }
    ends = [r.end_s for cid, r in schedule.clip_ranges.items() if cid not in replaced]
    return max([*ends, *schedule.key_times.values()], default=0.0)


def _pinned_shots(
    project: Project, schedule: Schedule, s: _Samples, kept: frozenset[str], focus_at: list[int]
) -> list[Shot]:
    ids = [p.id for p in s.sp.pois]
    shots = []
    for clip in project.track(TrackKind.CAMERA.value).clips:
        span = schedule.clip_ranges.get(clip.id)
        c = clip.content
        if clip.id not in kept or span is None or not isinstance(c, CameraShotContent):
            continue
        poi = ids.index(c.target) if c.target in ids else 0
        shots.append(Shot(span.start_s, span.end_s, poi, c.target, c.shot, c.angle, c.rule, True))
        for k in _sample_range(s.times, span.start_s, span.end_s):
            focus_at[k] = poi
    return shots


def _light_cues(s: _Samples, spans: list[tuple[float, float]], focus_at: list[int]) -> list[Cue]:
    timing = s.rules.timing
    min_cue, step = timing["light_min_cue_s"], timing["light_step"]
    cues: list[Cue] = []

    def emit(a: float, b: float, emotion: int, level: float) -> None:
        for content in light_contents(s.rules, emotion_at(emotion), level):
            cues.append(Cue(a, b, content))

    for a, b in spans:
        ks = _sample_range(s.times, a, b)
        k0 = s.settled(ks)
        start, emotion = a, s.emotion[k0][focus_at[k0]]
        level = s.level[k0][focus_at[k0]] if emotion >= 0 else 0.0
        for k in ks[1:]:
            t, poi = s.times[k], focus_at[k]
            e = s.emotion[k][poi]
            lv = s.level[k][poi] if e >= 0 else 0.0
            if t - start >= min_cue - EPS and (e != emotion or abs(lv - level) >= step - EPS):
                emit(start, t, emotion, level)
                start, emotion, level = t, e, lv
        emit(start, b, emotion, level)
    return cues


def _music_cues(
    s: _Samples, duration_s: float, focus_at: list[int], library: MusicLibrary, seed: int
) -> list[Cue]:
    r = s.rules
    n = len(s.times)
    moods = s.sp.mood[np.array(focus_at, np.intp), np.arange(n)] if n else np.zeros(0)
    threshold = r.mood_valence_threshold
    sign = np.where(moods > threshold, 1, np.where(moods < -threshold, -1, 0)).tolist()
    segments: list[tuple[float, int]] = [(0.0, sign[s.settled(range(n))])] if n else []
    for k in range(1, n):
        t = s.times[k]
        if sign[k] != segments[-1][1] and t - segments[-1][0] >= r.timing["music_min_segment_s"]:
            segments.append((t, sign[k]))
    names = {1: Valence.POSITIVE, 0: Valence.NEUTRAL, -1: Valence.NEGATIVE}
    cues: list[Cue] = []
    for i, (start, v) in enumerate(segments):
        end = segments[i + 1][0] if i + 1 < len(segments) else duration_s
        valence = names[v]
        rule = r.music.get(valence)
        piece = library.choose(
            valence, seed, rule.modes if rule else (), rule.tempo_bpm if rule else None
        )
        if piece is None or end - start <= EPS:
            continue
        content = MusicContent(piece.name, valence, piece.tempo_bpm, r.timing["music_fade_s"])
        if cues and cues[-1].content == content:
            cues[-1] = Cue(cues[-1].start_s, end, content)
        else:
            cues.append(Cue(start, end, content))
    return cues


def plan(
    project: Project,
    schedule: Schedule,
    rules: DirectorRules | Mapping[str, Any] | None = None,
    library: MusicLibrary | None = None,
    extra_keys: Iterable[TimedEmotion] = (),
) -> DirectorPlan:
    """What the director would put on the scene tracks (nothing is changed)."""
    r = rules if isinstance(rules, DirectorRules) else rules_for(project, rules)
    kept = kept_clips(project)
    duration = directed_duration(project, schedule, kept)
    hz = r.timing["sample_hz"]
    times = np.arange(int(np.floor(duration * hz + EPS)) + 1) / hz
    keys = [*project_emotion_keys(project, schedule), *extra_keys]
    timeline = EmotionTimeline(project, schedule, keys)
    sp = sample_points(project, schedule, timeline, r, times)
    if duration <= EPS:
        return DirectorPlan((), (), (), sp, kept)
    s = _Samples(sp, r)
    focus_at = [0] * len(times)
    shots = _pinned_shots(project, schedule, s, kept, focus_at)
    cast = [c.id for c in project.characters]
    if cast:
        for a, b in free_spans(duration, [(x.start_s, x.end_s) for x in shots]):
            shots += _shots_between(s, a, b, cast, focus_at)
    shots.sort(key=lambda x: x.start_s)
    shots = placed_shots(project, schedule, shots, r)
    spans = [(x.start_s, x.end_s) for x in shots] or [(0.0, duration)]
    lights = _light_cues(s, spans, focus_at)
    lib = library if library is not None else MusicLibrary.catalogue()
    music = _music_cues(s, duration, focus_at, lib, project_seed(project))
    return DirectorPlan(tuple(shots), tuple(lights), tuple(music), sp, kept)


class _Ids:
    def __init__(self, taken: set[str]) -> None:
        self.taken, self.counters = taken, dict[str, int]()

    def fresh(self, prefix: str) -> str:
        n = self.counters.get(prefix, 0) + 1
        while f"{prefix}{n}" in self.taken:
            n += 1
        self.counters[prefix] = n
        self.taken.add(f"{prefix}{n}")
        return f"{prefix}{n}"


def direct(
    project: Project,
    schedule: Schedule,
    rules: DirectorRules | Mapping[str, Any] | None = None,
    library: MusicLibrary | None = None,
    extra_keys: Iterable[TimedEmotion] = (),
) -> Macro:
    """One edit that replaces the scene tracks' clips (all but the kept ones) with the plan's.

    `schedule` is the project's resolved schedule; `rules` a whole table or a partial one over
    the project's; `library` the music to choose from (the built-in catalogue by default)."""
    p = plan(project, schedule, rules, library, extra_keys)
    removed = [
        c.id for t in project.tracks if t.kind.is_scene for c in t.clips if c.id not in p.kept
    ]
    commands: list[Command] = [RemoveClip(cid) for cid in removed]
    ids = _Ids(project.ids() - set(removed))
    new = [
        (TrackKind.CAMERA, "cam", Cue(x.start_s, x.end_s, _shot_content(x)))
        for x in p.shots
        if not x.pinned
    ]
    new += [(TrackKind.LIGHT, "l", c) for c in p.lights]
    new += [(TrackKind.MUSIC, "m", c) for c in p.music]
    for kind, prefix, cue in new:
        start = round(schedule.to_document_time(cue.start_s), 6)
        length = round(cue.end_s - cue.start_s, 6)
        if length > 0:
            clip = Clip(ids.fresh(prefix), TimeExpr.at(start), cue.content, length)
            commands.append(InsertClip(kind.value, clip))
    return Macro("Direct camera, lights and music", commands)


def _shot_content(shot: Shot) -> CameraShotContent:
    return CameraShotContent(shot.target, shot.shot, shot.angle, shot.rule)

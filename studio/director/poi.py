"""Points of interest: what competes for the audience's attention (characters, dialogues, the
scenery), each with a priority and an emotional state over time.

Priorities (weights from the rules table's `priority` section, docs/director.md):
- scenery: `scenery`, constant: the lowest base, it wins only when nobody else is there;
- character: `character` + `speaking` while one of its speech clips plays + `acting` while one
  of its body clips plays (walks, waves, sits) + `newest_action` while the latest-started body
  clip still playing is its own + `emotion` × the intensity of its strongest emotion. `speaking`
  outweighs all the others together, so a speaker is always the strongest character. In a
  scene with rooms (interior sets), a character outside all of them is off stage: priority 0,
  below the scenery (someone gone out of the door, or waiting to come in);
- dialogue: while active (from its first line's start to its last line's end), the highest of
  its participants' priorities + `dialogue_bonus`, so it stays above them; 0 outside.

A dialogue is a stretch of speech between characters: speech clips that follow one another
within `timing.dialogue_gap_s` form a stretch, and a stretch with two or more speakers is a
dialogue. It films whoever speaks (shot/reverse-shot); between its lines, the participant with
the highest priority (the one who reacts: looks, gestures, feels), the next speaker on a tie.
A dialogue's or the scenery's emotional state (intensities and mood) is the average of its
participants'.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum

import numpy as np
from numpy.typing import NDArray

from studio.director.emotion import EMOTIONS, EmotionTimeline, mood, valence
from studio.director.rules import DirectorRules
from studio.director.sets import filmed_sets
from studio.director.tracking import tracks_for
from studio.model.content import AnimationContent, SpeechContent
from studio.model.kinds import TrackKind
from studio.model.project import Project
from studio.model.schedule import Schedule

Float = NDArray[np.float64]
Index = NDArray[np.intp]
Bool = NDArray[np.bool_]

SCENERY_ID = "scenery"


class POIKind(StrEnum):
    CHARACTER = "character"
    DIALOGUE = "dialogue"
    SCENERY = "scenery"


@dataclass(frozen=True)
class SpeechTurn:
    """One speech clip: who speaks, from when to when (project seconds)."""

    clip_id: str
    character_id: str
    start_s: float
    end_s: float


@dataclass(frozen=True)
class PointOfInterest:
    id: str
    kind: POIKind
    participants: tuple[str, ...]
    """Character ids: the character itself, the dialogue's speakers, or the whole cast."""
    turns: tuple[SpeechTurn, ...] = ()
    """A dialogue's lines, in order."""

    @property
    def active(self) -> tuple[float, float] | None:
        """A dialogue's span (first line's start, last line's end); None for the others."""
        if not self.turns:
            return None
        return self.turns[0].start_s, max(t.end_s for t in self.turns)


@dataclass(frozen=True)
class Action:
    """One body clip of a character (a walk, a wave, a sit): from when to when (project s)."""

    clip_id: str
    character_id: str
    start_s: float
    end_s: float


def body_actions(project: Project, schedule: Schedule) -> list[Action]:
    """Every scheduled body clip of the cast, by start time."""
    actions = []
    for track in project.tracks:
        if track.character_id is None or track.kind is not TrackKind.BODY:
            continue
        for clip in track.clips:
            span = schedule.clip_ranges.get(clip.id)
            if isinstance(clip.content, AnimationContent) and span is not None:
                actions.append(Action(clip.id, track.character_id, span.start_s, span.end_s))
    return sorted(actions, key=lambda a: (a.start_s, a.end_s, a.clip_id))


def speech_turns(project: Project, schedule: Schedule) -> list[SpeechTurn]:
    """Every scheduled speech clip of the cast, by start time."""
    turns = []
    for track in project.tracks:
        if track.character_id is None:
            continue
        for clip in track.clips:
            span = schedule.clip_ranges.get(clip.id)
            if isinstance(clip.content, SpeechContent) and span is not None:
                turns.append(SpeechTurn(clip.id, track.character_id, span.start_s, span.end_s))
    return sorted(turns, key=lambda t: (t.start_s, t.end_s, t.clip_id))


def find_dialogues(turns: list[SpeechTurn], gap_s: float) -> list[PointOfInterest]:
    """Stretches of speech (gaps of at most `gap_s`) with two or more speakers."""
    stretches: list[list[SpeechTurn]] = []
    end = -np.inf
    for turn in turns:
        if stretches and turn.start_s - end <= gap_s:
            stretches[-1].append(turn)
            end = max(end, turn.end_s)
        else:
            stretches.append([turn])
            end = turn.end_s
    dialogues: list[PointOfInterest] = []
    for stretch in stretches:
        speakers = tuple(dict.fromkeys(t.character_id for t in stretch))
        if len(speakers) >= 2:
            n = len(dialogues) + 1
            dialogues.append(
                PointOfInterest(f"dialogue{n}", POIKind.DIALOGUE, speakers, tuple(stretch))
            )
    return dialogues


def points_of_interest(
    project: Project, schedule: Schedule, rules: DirectorRules
) -> list[PointOfInterest]:
    """The scenery, then each character, then each dialogue."""
    cast = tuple(c.id for c in project.characters)
    pois = [PointOfInterest(SCENERY_ID, POIKind.SCENERY, cast)]
    pois += [PointOfInterest(c, POIKind.CHARACTER, (c,)) for c in cast]
    gap = rules.timing["dialogue_gap_s"]
    pois += find_dialogues(speech_turns(project, schedule), gap)
    return pois


@dataclass(frozen=True)
class SampledPOIs:
    """Points of interest sampled at `times`: P points, E emotions, N samples."""

    times: Float
    pois: tuple[PointOfInterest, ...]
    priority: Float
    """(P, N)"""
    intensity: Float
    """(P, E, N) emotion intensities, EMOTIONS order."""
    mood: Float
    """(P, N) running valence average."""
    target: Index
    """(P, N) index in the cast of the character to film for each point (-1: nobody)."""
    onsets_s: Float
    """Start times of every line and body clip (sorted): moments the audience looks at."""

    def index(self, poi_id: str) -> int:
        for i, p in enumerate(self.pois):
            if p.id == poi_id:
                return i
        raise KeyError(poi_id)


def _spans(times: Float, spans: list[tuple[float, float]]) -> NDArray[np.bool_]:
    """(N,) True at the samples inside any [start, end) span."""
    inside = np.zeros(len(times), np.bool_)
    for start, end in spans:
        inside[np.searchsorted(times, start) : np.searchsorted(times, end)] = True
    return inside


def _dialogue_target(
    poi: PointOfInterest, cast: list[str], times: Float, char_priority: Float
) -> Index:
    """Whoever speaks (the latest-started line playing); between lines, the participant with
    the highest priority, the last speaker on a tie (the first speaker before any line)."""
    starts = np.array([t.start_s for t in poi.turns])
    speaker = np.array([cast.index(t.character_id) for t in poi.turns], np.intp)
    last = np.clip(np.searchsorted(starts, times, side="right") - 1, 0, len(starts) - 1)
    members = np.array([cast.index(c) for c in poi.participants], np.intp)
    p = char_priority[members]  # (M, N)
    # A tie keeps the last speaker: its row wins by a hair.
    p = p + 1e-6 * (members[:, None] == speaker[last][None, :])
    target: Index = members[np.argmax(p, axis=0)]
    for turn, who in zip(poi.turns, speaker.tolist(), strict=True):
        target[_spans(times, [(turn.start_s, turn.end_s)])] = who
    return target


def _action_priority(
    actions: list[Action], cast: list[str], times: Float, w: dict[str, float]
) -> Float:
    """(C, N) what acting adds to each character: `acting` while one of its body clips plays,
    `newest_action` more while the latest-started clip playing anywhere is its own."""
    latest = np.full((len(cast), len(times)), -np.inf)
    for a in actions:
        playing = _spans(times, [(a.start_s, a.end_s)])
        row = cast.index(a.character_id)
        latest[row] = np.where(playing, np.maximum(latest[row], a.start_s), latest[row])
    acting = np.isfinite(latest)
    newest = acting & (latest >= latest.max(axis=0, initial=-np.inf) - 1e-9)
    out: Float = w.get("acting", 0.0) * acting + w.get("newest_action", 0.0) * newest
    return out


def _off_stage(project: Project, schedule: Schedule, cast: list[str], times: Float) -> Bool:
    """(C, N) whether each character stands outside every interior set of a scene that has
    some (none is off stage in a scene without rooms)."""
    rooms = filmed_sets(project)
    out = np.zeros((len(cast), len(times)), np.bool_)
    if not rooms or not len(times):
        return out
    tracks = tracks_for(project, schedule)
    for row, ident in enumerate(cast):
        roots = tracks.root(ident, times)
        inside = np.zeros(len(times), np.bool_)
        for room in rooms:
            inside |= room.holds(roots)
        out[row] = ~inside
    return out


def sample_points(
    project: Project,
    schedule: Schedule,
    timeline: EmotionTimeline,
    rules: DirectorRules,
    times: Float,
) -> SampledPOIs:
    """Priorities, emotions, moods and targets of every point of interest at `times`."""
    pois = points_of_interest(project, schedule, rules)
    cast = [c.id for c in project.characters]
    w = rules.priority
    n, e = len(times), len(EMOTIONS)
    chars = np.array([timeline.intensities(c, times) for c in cast]).reshape(len(cast), e, n)
    turns = speech_turns(project, schedule)
    speaking = np.array(
        [_spans(times, [(t.start_s, t.end_s) for t in turns if t.character_id == c]) for c in cast]
    ).reshape(len(cast), n)
    actions = body_actions(project, schedule)
    char_priority = (
        w["character"]
        + w["speaking"] * speaking
        + w["emotion"] * chars.max(axis=1)
        + _action_priority(actions, cast, times, dict(w))
    )
    # Someone outside every room of the scene (gone out through the door, waiting to come
    # in) is behind a wall: below the scenery, so the camera stays with those in the room.
    char_priority = np.where(_off_stage(project, schedule, cast, times), 0.0, char_priority)
    tau = rules.mood_time_constant_s
    char_mood = np.array([mood(valence(i), times, tau) for i in chars]).reshape(len(cast), n)
    empty = np.zeros((e, n))
    priority, intensity, moods, targets = [], [], [], []
    for poi in pois:
        members = [cast.index(c) for c in poi.participants]
        intensity.append(chars[members].mean(axis=0) if members else empty)
        moods.append(char_mood[members].mean(axis=0) if members else np.zeros(n))
        first = members[0] if members else -1
        if poi.kind is POIKind.CHARACTER:
            priority.append(char_priority[first])
            targets.append(np.full(n, first, np.intp))
        elif poi.kind is POIKind.DIALOGUE:
            span = poi.active
            assert span is not None
            on = _spans(times, [span]) | (times == span[1])
            best = char_priority[members].max(axis=0) + w["dialogue_bonus"]
            priority.append(np.where(on, best, 0.0))
            targets.append(_dialogue_target(poi, cast, times, char_priority))
        else:
            priority.append(np.full(n, w["scenery"]))
            targets.append(np.full(n, first, np.intp))
    return SampledPOIs(
        times,
        tuple(pois),
        np.array(priority).reshape(len(pois), n),
        np.array(intensity).reshape(len(pois), e, n),
        np.array(moods).reshape(len(pois), n),
        np.array(targets, np.intp).reshape(len(pois), n),
        np.array(sorted([t.start_s for t in turns] + [a.start_s for a in actions]), np.float64),
    )

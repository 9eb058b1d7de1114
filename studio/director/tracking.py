"""Where each figure really is while the project plays: its root's travel on the floor, which
way it faces and where its head is, sampled from the evaluator (once per project state and
grid point, and only at the grid points read), so that every shot is framed where its target
is during the shot (not where it was placed).

`heading_deg` is the one function that says which way a figure faces at a time (the
evaluator's `heading_deg`: the placement plus the turns of `turn_deg` clips). The tables are read between samples (`TRACK_HZ`), as the occlusion check's walks are.
"""

from __future__ import annotations

import math
from collections import OrderedDict
from dataclasses import replace

import numpy as np
from numpy.typing import NDArray

from studio.engine.evaluate import Evaluator
from studio.engine.humanoid import Skeleton
from studio.engine.library import builtin_library
from studio.model.content import AnimationContent
from studio.model.project import Character, Project
from studio.model.schedule import Schedule

Float = NDArray[np.float64]

TRACK_HZ = 20.0
HEAD_JOINT = "skullbase"
KEPT = 4
"""Project states whose tracks are kept (the preview asks for each shot of one state)."""


def heading_deg(evaluator: Evaluator, character: Character, times_s: Float) -> Float:
    """Which way the figure faces at each of `times_s` (degrees about +Y, 0 facing +Z): its
    placement's heading plus the turns its clips (`turn_deg`) have done by then. The one
    place that asks (without the engine's turns: `character.heading_deg` at every time)."""
    found: Float = np.asarray(evaluator.heading_deg(character.id, times_s), np.float64)
    return found.reshape(-1)


class FigureTracks:
    """Every figure's root, head and heading over a project's time, worked out on demand."""

    def __init__(self, project: Project, schedule: Schedule) -> None:
        self.project, self.schedule = project, schedule
        self._evaluator: Evaluator | None = None
        self._tables: dict[str, tuple[Float, Float, Float]] = {}
        count = math.ceil(schedule.duration_s * TRACK_HZ) + 2
        self.grid_s: Float = np.arange(count) / TRACK_HZ
        self.actors = actors(project)
        """Who has body clips: only they are ever anywhere but where they were placed."""

    @property
    def evaluator(self) -> Evaluator:
        if self._evaluator is None:
            self._evaluator = Evaluator(self.project, builtin_library(), self.schedule)
        return self._evaluator

    def _tables_of(self, character_id: str) -> tuple[Float, Float, Float]:
        """(root (G, 3), head (G, 3), heading (G,) deg as evaluated) on the grid, NaN where
        not yet evaluated: only the grid points that reads fall between are evaluated, so a
        long project costs what is read of it, not its length."""
        if character_id not in self._tables:
            g = len(self.grid_s)
            self._tables[character_id] = (
                np.full((g, 3), np.nan),
                np.full((g, 3), np.nan),
                np.full(g, np.nan),
            )
        return self._tables[character_id]

    def _fill(self, character_id: str, index: NDArray[np.int64]) -> None:
        roots, heads, turns = self._tables_of(character_id)
        missing = index[np.isnan(turns[index])]
        if missing.size == 0:
            return
        ev = self.evaluator
        times = self.grid_s[missing]
        pose = ev.pose(character_id, times)
        skeleton = pose.skeleton
        head = skeleton.index(HEAD_JOINT) if skeleton.has(HEAD_JOINT) else len(skeleton) - 1
        joints = skeleton.global_transforms(pose.rotations, pose.root_translation).joint_positions
        character = ev.plans[character_id].character
        roots[missing] = np.asarray(pose.root_translation, np.float64).reshape(-1, 3)
        heads[missing] = np.asarray(joints[:, head], np.float64).reshape(-1, 3)
        turns[missing] = heading_deg(ev, character, times)

    def _read(self, character_id: str, which: int, times_s: Float) -> Float:
        """The table `which` (0 root, 1 head, 2 heading) at `times_s`, linear between grid
        points and held beyond its ends (as np.interp). Headings are unwrapped over the grid
        points read, in time order: turns add up within what is read."""
        t = np.atleast_1d(np.asarray(times_s, np.float64))
        last = len(self.grid_s) - 1
        position = np.clip(t * TRACK_HZ, 0.0, float(last))
        below = np.floor(position).astype(np.int64)
        above = np.minimum(below + 1, last)
        frac = position - below
        need = np.unique(np.concatenate([below, above]))
        self._fill(character_id, need)
        table = self._tables_of(character_id)[which]
        if which == 2:
            unwrapped = np.degrees(np.unwrap(np.radians(table[need])))
            a = unwrapped[np.searchsorted(need, below)]
            b = unwrapped[np.searchsorted(need, above)]
            turned: Float = a + (b - a) * frac
            return turned
        lo, hi = table[below], table[above]
        read: Float = lo + (hi - lo) * frac[:, None]
        return read

    def root(self, character_id: str, times_s: Float) -> Float:
        """(K, 3) the root's world translation (placement included), metres."""
        return self._read(character_id, 0, times_s)

    def head(self, character_id: str, times_s: Float) -> Float:
        """(K, 3) the head's (skullbase's) world centre, metres."""
        return self._read(character_id, 1, times_s)

    def heading(self, character_id: str, times_s: Float) -> Float:
        """(K,) which way the figure faces, degrees (unwrapped: turns add up)."""
        return self._read(character_id, 2, times_s)

    def travel(self, character: Character, times_s: Float) -> Float:
        """(K, 3) how far the root has gone on the floor from the placement (y 0): what the
        preview and the exports add to a shot's camera while it plays."""
        d = self.root(character.id, times_s) - np.asarray(character.position, np.float64)
        d[:, 1] = 0.0
        return d


_KEPT: OrderedDict[tuple[int, int], FigureTracks] = OrderedDict()


def tracks_for(project: Project, schedule: Schedule) -> FigureTracks:
    """The tracks of one project state (the project and the schedule resolved from it), kept
    for the few latest states: placing each shot of a scene asks for the same tables."""
    key = (id(project), id(schedule))
    found = _KEPT.get(key)
    if found is not None and found.project is project and found.schedule is schedule:
        _KEPT.move_to_end(key)
        return found
    tracks = FigureTracks(project, schedule)
    _KEPT[key] = tracks
    while len(_KEPT) > KEPT:
        _KEPT.popitem(last=False)
    return tracks


LIFT_MIN_M = 0.1
"""A head this much higher or lower than standing (sitting, kneeling, lying) moves the framing;
less (a nod, a step) does not."""
TURN_MIN_DEG = 1.0
SAMPLE_STEP_S = 0.25


def actors(project: Project) -> frozenset[str]:
    """The characters with body clips (the others stand where they were placed)."""
    return frozenset(
        track.character_id
        for track in project.tracks
        if track.character_id is not None
        and any(isinstance(clip.content, AnimationContent) for clip in track.clips)
    )


def figure_during(
    tracks: FigureTracks, character: Character, span_s: tuple[float, float] | None
) -> tuple[Character, float]:
    """The character as a shot over `span_s` frames it: turned to its mean heading over the
    span, and how far (m) the middle of its head's heights is above (+) or below (-) its
    standing height (0 within `LIFT_MIN_M`). Unchanged without a span or body clips."""
    if span_s is None or character.id not in tracks.actors:
        return character, 0.0
    a, b = span_s
    times = np.linspace(a, b, max(2, math.ceil((b - a) / SAMPLE_STEP_S) + 1))
    turns = np.radians(tracks.heading(character.id, times))
    mean = math.degrees(math.atan2(float(np.sin(turns).mean()), float(np.cos(turns).mean())))
    figure = character
    if abs((mean - character.heading_deg + 180.0) % 360.0 - 180.0) > TURN_MIN_DEG:
        figure = replace(character, heading_deg=round(mean, 3))
    skeleton = Skeleton.standard(character.loa, character.scale)
    rest_y = character.position[1] + float(skeleton.center(HEAD_JOINT)[1])
    heights = tracks.head(character.id, times)[:, 1]
    lift = 0.5 * float(heights.min() + heights.max()) - rest_y
    return figure, (round(lift, 2) if abs(lift) >= LIFT_MIN_M else 0.0)

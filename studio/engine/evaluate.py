"""Evaluation: every character's pose at any times, after looping, easing, merging and pace.

The players of the EML paper's deterministic expression are one mechanism here. Every active
body clip gives each joint it registers a rotation and a weight (its `weight` times a short
ease at its edges); per joint, clips are folded from the lowest rank to the highest by slerp,
where rank = (registration value, priority, start). So disjoint joint sets play independently
(body-group animation), a 2 replaces a 1 (the registration table's merge, Fig. 5), and weights
below 1 mix layers (weighted combined animation). A one-key motion is a stance (pose animation).

Clip time: a clip plays `loops` passes of `duration_s` seconds each; within a pass the motion
runs at `speed` times its natural pace from its start, holding its last pose if the pass is
longer (OTIO's source range and time scalar). A clip's in-point `offset_s` cuts its first pass:
it starts that far into the pass (a trimmed start), and root travel counts from there. Root travel (walk, run) accumulates over cycle
passes and stays after the clip ends; the root's height returns to rest.

Turns and postures (studio.engine.heading, docs/motions.md): a clip's `turn_deg` turns the
figure over the clip, and a clip travels along the heading the figure has when it starts. A
clip whose motion ends seated, lying or kneeling holds its last pose (root height and all)
until the character's next clip that holds a leg joint at 2 starts, then cross-fades into it;
upper-body clips in between play over the held pose by rank.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from studio.engine import quaternion as quat
from studio.engine.clip_plan import (
    CharacterPlan,
    ClipPlan,
    Layout,
    PoseFrames,
    nlerp,
)
from studio.engine.face_keys import face_weights
from studio.engine.heading import Turn, turned_at_rad, turned_rad, yaw
from studio.engine.humanoid import Skeleton
from studio.engine.library import MotionLibrary, builtin_library
from studio.engine.motion import Motion, Posture
from studio.engine.registration import registration_row
from studio.model.content import AnimationContent
from studio.model.project import Character, Clip, Project
from studio.model.schedule import Schedule, resolve

if TYPE_CHECKING:
    from studio.engine.cast import CastEvaluator

Float = NDArray[np.float64]
BLEND_S = 0.2
"""Ease-in/out time at clip edges (at most a quarter of the clip), so clips do not pop."""
HOLD_GAP_S = 1.0
"""A clip followed within this gap by another on shared joints holds its last pose until the
next one starts, and cross-fades into it (gesture keys in a phrase, walk then run)."""
LEG_JOINTS = frozenset({"l_hip", "r_hip", "l_knee", "r_knee"})
"""A clip holding one of these at 2 ends a held posture (the legs are needed to get up)."""


def _successor(
    plan_end: float, joints: set[str], others: Iterable[tuple[float, set[str]]]
) -> float | None:
    """How long after `plan_end` the next clip on shared joints starts (None: no such clip)."""
    gaps = [
        max(0.0, start - plan_end)
        for start, js in others
        if -BLEND_S <= start - plan_end <= HOLD_GAP_S and joints & js
    ]
    return min(gaps) if gaps else None


ProceduralMotion = Callable[[Clip, Character], "Motion | None"]
"""Makes the Motion of a clip that is not a library animation (a gesture key), or None."""


@dataclass(frozen=True)
class _Playing:
    """A clip's playback parameters, whatever made its motion."""

    speed: float = 1.0
    weight: float = 1.0
    priority: int = 0
    turn_deg: float = 0.0


def _motions(
    project: Project,
    library: MotionLibrary,
    character: Character,
    procedural: ProceduralMotion | None,
) -> list[tuple[Clip, Motion, dict[str, int], _Playing]]:
    """The clips of a character that move its body, with their motions and registration rows."""
    found = []
    for track in project.tracks_of(character.id):
        for clip in track.clips:
            content = clip.content
            if isinstance(content, AnimationContent):
                motion = library.get(content.animation)
                playing = _Playing(
                    content.speed, content.weight, content.priority, content.turn_deg
                )
                overrides = project.registration.get(content.animation)
            elif procedural is not None:
                motion, playing, overrides = procedural(clip, character), _Playing(), None
            else:
                continue
            if motion is not None:
                found.append((clip, motion, registration_row(motion, overrides), playing))
    return found


def _posture_hold(
    order: int, end_s: float, starts: list[tuple[float, set[str]]], legs: list[bool]
) -> float:
    """How long after `end_s` a held posture lasts: until the next clip that drives the legs
    starts (infinite when none does)."""
    for later in range(order + 1, len(starts)):
        if legs[later]:
            return max(0.0, starts[later][0] - end_s)
    return math.inf


def _compile(
    project: Project,
    library: MotionLibrary,
    schedule: Schedule,
    character: Character,
    procedural: ProceduralMotion | None = None,
) -> CharacterPlan:
    skeleton = Skeleton.standard(character.loa, character.scale)
    raw = [
        r
        for r in _motions(project, library, character, procedural)
        if r[0].id in schedule.clip_ranges and r[0].duration_s is not None
    ]
    raw.sort(key=lambda r: schedule.clip_ranges[r[0].id].start_s)
    starts = [(schedule.clip_ranges[c.id].start_s, set(row)) for c, _, row, _ in raw]
    legs = [any(row.get(j) == 2 for j in LEG_JOINTS) for _, _, row, _ in raw]
    turns = tuple(
        Turn(start, start + c.duration_s * c.loops - c.offset_s, math.radians(playing.turn_deg))
        for (start, _), (c, _, _, playing) in zip(starts, raw, strict=True)
        if playing.turn_deg != 0.0 and c.duration_s is not None
    )
    plans = []
    for order, (clip, motion, row, playing) in enumerate(raw):
        assert clip.duration_s is not None
        span = schedule.clip_ranges[clip.id]
        kept = [(skeleton.index(j), m) for m, j in enumerate(motion.joints) if skeleton.has(j)]
        rank = np.full(len(skeleton), -np.inf)
        for j, value in row.items():
            if skeleton.has(j):
                rank[skeleton.index(j)] = value * 1e9 + playing.priority * 1e4 + order
        if motion.ends_in is not Posture.STANDING:
            hold: float | None = _posture_hold(order, span.end_s, starts, legs)
        else:
            hold = _successor(span.end_s, set(row), starts[:order] + starts[order + 1 :])
        plans.append(
            ClipPlan(
                clip.id,
                motion,
                span.start_s,
                clip.duration_s,
                clip.loops,
                playing.speed,
                playing.weight,
                np.array([k[0] for k in kept], np.int64),
                np.array([k[1] for k in kept], np.int64),
                rank,
                max(1e-3, min(BLEND_S, 0.25 * span.duration_s)),
                hold,
                turned_at_rad(turns, span.start_s),
                clip.offset_s,
            )
        )
    heading = quat.from_axis_angle((0.0, 1.0, 0.0), np.radians(character.heading_deg))
    return CharacterPlan(character, skeleton, plans, heading, turns=turns)


class Evaluator:
    """Compiled evaluation of one project state; rebuild it after the project changes."""

    def __init__(
        self,
        project: Project,
        library: MotionLibrary | None = None,
        schedule: Schedule | None = None,
        procedural: ProceduralMotion | None = None,
    ) -> None:
        """`procedural` makes motions for clips that are not library animations: the layer
        above (studio.gesture) passes its gesture-key player here."""
        self.project = project
        self.library = library if library is not None else builtin_library()
        self.schedule = schedule if schedule is not None else resolve(project)
        self.plans = {
            c.id: _compile(project, self.library, self.schedule, c, procedural)
            for c in project.characters
        }
        self._cast: CastEvaluator | None = None

    def poses(self, times: Float | float) -> dict[str, PoseFrames]:
        """Every character's pose at each of `times`, batched across the cast (array
        operations over all characters' clips and joints at once): what `pose` gives each."""
        if self._cast is None:
            from studio.engine.cast import CastEvaluator  # batches this evaluator's plans

            self._cast = CastEvaluator(self.plans)
        return self._cast.poses(times)

    def pose(self, character_id: str, times: Float | float) -> PoseFrames:
        """The character's pose at each of `times` (seconds, project time)."""
        plan = self.plans[character_id]
        if isinstance(times, int | float):
            return self._pose_at(plan, float(times))
        t = np.atleast_1d(np.asarray(times, np.float64))
        joints = len(plan.skeleton)
        rotations = quat.identity((len(t), joints))
        active = [
            p for p in plan.clips if p.start_s <= t.max() + 1e-9 and p.active_until_s >= t.min()
        ]
        if active:
            rotations = _fold(active, t, joints)
        travel = np.zeros((len(t), 3))
        for p in plan.clips:
            if p.motion.translation is None or p.start_s > t.max():
                continue
            offset = p.root_offset(t)
            offset[:, 1] *= p.influence(t)
            travel += _along_start_heading(p, offset)
        rotations[:, 0] = quat.multiply(plan.facing(t), rotations[:, 0])
        world = np.asarray(plan.character.position, np.float64) + quat.rotate(plan.heading, travel)
        return PoseFrames(plan.skeleton, rotations, world)

    def heading_deg(self, character_id: str, times: Float | float) -> Float:
        """Which way the character faces at each of `times` (F,): degrees about +Y from +Z, its
        placement's heading plus the turns its clips have done by then (not wrapped)."""
        plan = self.plans[character_id]
        t = np.atleast_1d(np.asarray(times, np.float64))
        return np.degrees(plan.heading_rad + turned_rad(plan.turns, t))

    def _pose_at(self, plan: CharacterPlan, t: float) -> PoseFrames:
        """One frame, with plain-float time arithmetic: a few numpy calls per clip."""
        active = tuple(p for p in plan.clips if p.start_s <= t <= p.active_until_s)
        joints = len(plan.skeleton)
        rotations = quat.identity((1, joints))
        if active:
            used, cols, order, unused = _layout(plan, active)
            q = np.zeros((len(active), len(used), 4))
            q[..., 3] = 1.0
            w = np.zeros((len(active), len(used)))
            for c, p in enumerate(active):
                mt, _ = p.motion_time_at(t)
                rot, _ = p.motion.table.sample_at(mt)
                q[c, cols[c]] = rot[p.motion_columns]
                w[c, cols[c]] = p.influence_at(t)
            idx = np.arange(len(used))
            result = quat.identity((len(used),))
            for k in range(len(active)):
                wk = np.where(unused[k], 0.0, w[order[k], idx])
                result = nlerp(result, q[order[k], idx], wk)
            result *= np.where(result[..., 3:] < 0, -1.0, 1.0)
            rotations[0, used] = result
        travel = np.zeros(3)
        for p in plan.clips:
            if p.motion.translation is not None and t >= p.start_s:
                offset = p.root_offset(np.array([t]))[0]
                offset[1] *= p.influence_at(t)
                travel += _along_start_heading(p, offset)
        rotations[0, 0] = quat.multiply(plan.facing_at(t), rotations[0, 0])
        world = np.asarray(plan.character.position, np.float64) + quat.rotate(plan.heading, travel)
        return PoseFrames(plan.skeleton, rotations, world[None, :])

    def face(self, character_id: str, t: float) -> dict[str, dict[str, float]]:
        return face_weights(self.project, self.schedule, character_id, t)


def _along_start_heading(p: ClipPlan, offset: Float) -> Float:
    """A clip's root offset (..., 3) in the placement's frame: its travel goes along the
    heading the figure had when the clip started (turns in it do not bend it)."""
    if p.travel_turn_rad == 0.0:
        return offset
    return quat.rotate(yaw(p.travel_turn_rad), offset)


def _layout(plan: CharacterPlan, active: tuple[ClipPlan, ...]) -> Layout:
    """For a set of simultaneous clips: the joints they drive, each clip's columns among them,
    and per joint the order to fold the clips in (cached: the set changes only at clip edges)."""
    key = tuple(p.clip_id for p in active)
    found = plan.layouts.get(key)
    if found is None:
        used = np.unique(np.concatenate([p.columns for p in active]))
        cols = [np.searchsorted(used, p.columns) for p in active]
        ranks = np.stack([p.rank[used] for p in active])
        order = np.argsort(ranks, axis=0, kind="stable")
        unused = np.take_along_axis(ranks, order, axis=0) == -np.inf
        found = (used, cols, order, unused)
        plan.layouts[key] = found
    return found


def _fold(active: list[ClipPlan], t: Float, joints: int) -> Float:
    """Blend the clips' rotations per joint from the lowest rank to the highest."""
    used = np.unique(np.concatenate([p.columns for p in active]))
    count, frames, n = len(active), len(t), len(used)
    # Joint-major layout (C, N, F, 4): the per-joint gathers below read contiguous blocks.
    q = np.zeros((count, n, frames, 4))
    q[..., 3] = 1.0
    w = np.zeros((count, n, frames))
    ranks = np.full((count, n), -np.inf)
    for c, p in enumerate(active):
        cols = np.searchsorted(used, p.columns)
        mt, _ = p.motion_time(t)
        sampled, _ = p.motion.sample(mt)
        q[c, cols] = sampled[:, p.motion_columns].transpose(1, 0, 2)
        w[c, cols] = p.influence(t)
        ranks[c] = p.rank[used]
    order = np.argsort(ranks, axis=0, kind="stable")  # (C, N): per joint, lowest rank first
    unused = np.take_along_axis(ranks, order, axis=0) == -np.inf
    idx = np.arange(n)
    result = quat.identity((n, frames))
    for k in range(count):
        wk = np.where(unused[k][:, None], 0.0, w[order[k], idx])
        result = nlerp(result, q[order[k], idx], wk)
    # One sign per rotation (w >= 0), so equal poses compare equal.
    result *= np.where(result[..., 3:] < 0, -1.0, 1.0)
    out = quat.identity((frames, joints))
    out[:, used] = result.transpose(1, 0, 2)
    return out


def evaluate(
    project: Project, t: float, library: MotionLibrary | None = None
) -> dict[str, PoseFrames]:
    """Every character's pose at time `t` (one frame each), batched across the cast."""
    return Evaluator(project, library).poses(t)

"""Gesture keys as clips the evaluator plays: the `ProceduralMotion` studio.engine.evaluate takes.

Each gesture clip becomes the Motion `gesture_to_motion` makes for its character's skeleton,
cached by content. Gesture keys that follow one another on a track form a phrase: a key that
starts within `HOLD_GAP_S` of the previous one's end prepares from that key's last pose, not
from rest (the evaluator holds the earlier key's pose until then), so the hand of the paper's
Hello World stays raised between its salutation and its beat.
"""

from __future__ import annotations

import dataclasses
import functools
import itertools

import numpy as np

from studio.engine import quaternion as quat
from studio.engine.evaluate import HOLD_GAP_S
from studio.engine.humanoid import Skeleton
from studio.engine.motion import Motion, RotationCurve
from studio.gesture.gesture_motion import gesture_to_motion
from studio.model.content import GestureContent
from studio.model.kinds import TrackKind
from studio.model.project import Character, Clip, Project
from studio.model.schedule import Schedule


@functools.lru_cache(maxsize=512)
def _motion(
    content: GestureContent,
    duration_s: float,
    loa: int,
    scale: float,
    name: str,
    position: tuple[float, float, float],
    heading_deg: float,
) -> Motion:
    character = Character("_", "_", loa, scale, position, heading_deg)
    return gesture_to_motion(content, duration_s, Skeleton.standard(loa, scale), name, character)


def _first_key_s(content: GestureContent, duration_s: float) -> float:
    """When the hand reaches its first position: the end of the preparation."""
    return min((k.time.seconds(duration_s) for k in content.motion), default=0.0)


def _prepare_from(motion: Motion, start: dict[str, np.ndarray], until_s: float) -> Motion:
    """`motion` with its preparation (before `until_s`) a slerp from the `start` pose."""
    if until_s <= 0.0:
        return motion
    curves = {}
    for joint, curve in motion.rotations.items():
        q0 = start.get(joint)
        times = curve.times_s
        if q0 is None or not np.any(times < until_s):
            curves[joint] = curve
            continue
        target = motion.sample(np.array([until_s]))[0][0, motion.joints.index(joint)]
        u = np.clip(times / until_s, 0.0, 1.0)
        prepared = quat.slerp(np.broadcast_to(q0, curve.rotations.shape), target, u)
        rotations = np.where((times < until_s)[:, None], prepared, curve.rotations)
        curves[joint] = RotationCurve(times, rotations, curve.interpolation)
    return dataclasses.replace(motion, rotations=curves)


class GesturePlayer:
    """Makes the motions of a project's gesture clips, phrase by phrase."""

    def __init__(self, project: Project, schedule: Schedule) -> None:
        self.schedule = schedule
        self.previous: dict[str, Clip] = {}
        for track in project.tracks:
            if track.kind is not TrackKind.GESTURE:
                continue
            timed = sorted(
                (c for c in track.clips if c.id in schedule.clip_ranges),
                key=lambda c: schedule.clip_ranges[c.id].start_s,
            )
            for before, after in itertools.pairwise(timed):
                gap = schedule.clip_ranges[after.id].start_s - schedule.clip_ranges[before.id].end_s
                if -1e-9 <= gap <= HOLD_GAP_S:
                    self.previous[after.id] = before
        self.made: dict[str, Motion] = {}

    def __call__(self, clip: Clip, character: Character) -> Motion | None:
        if not isinstance(clip.content, GestureContent) or clip.duration_s is None:
            return None
        if clip.id in self.made:
            return self.made[clip.id]
        motion = _motion(
            clip.content,
            clip.duration_s,
            character.loa,
            character.scale,
            f"gesture {clip.id}",
            character.position,
            character.heading_deg,
        )
        before = self.previous.get(clip.id)
        if before is not None:
            earlier = self(before, character)
            if earlier is not None:
                rot, _ = earlier.sample(np.array([earlier.duration_s]))
                last = {j: rot[0, i] for i, j in enumerate(earlier.joints)}
                motion = _prepare_from(motion, last, _first_key_s(clip.content, clip.duration_s))
        self.made[clip.id] = motion
        return motion

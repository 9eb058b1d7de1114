"""The animation registration table (Table 4 of the CONFUCIUS paper) and what follows from it:
which body channel a clip lands on, which simultaneous clips conflict, who drives each joint.

Every library animation registers, per joint, 0 (unused), 1 (used, may be disabled when another
animation needs the joint) or 2 (used, cannot be disabled). A project may override values per
animation (`Project.registration`). Two clips of one character that overlap in time and both
hold a joint at 2 conflict. Otherwise, per joint, the clip with the higher value drives it;
between equal values the clip's priority decides, then the later start (documented in
docs/motions.md).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

from studio.core.time import TIME_TOLERANCE_S
from studio.engine.humanoid import Skeleton
from studio.engine.library import MotionLibrary
from studio.engine.motion import Motion
from studio.model.content import AnimationContent
from studio.model.kinds import BodyChannel
from studio.model.project import Clip, Project
from studio.model.schedule import Schedule

CHANNEL_REGIONS: dict[BodyChannel, frozenset[str]] = {
    BodyChannel.RIGHT_ARM: frozenset({"right_arm", "right_hand"}),
    BodyChannel.LEFT_ARM: frozenset({"left_arm", "left_hand"}),
    BodyChannel.HEAD: frozenset({"neck", "head"}),
    BodyChannel.LOWER_BODY: frozenset({"pelvis", "left_leg", "right_leg"}),
    BodyChannel.UPPER_BODY: frozenset(
        {"spine", "neck", "head", "left_arm", "left_hand", "right_arm", "right_hand"}
    ),
    BodyChannel.WHOLE_BODY: frozenset(
        {
            "pelvis",
            "left_leg",
            "right_leg",
            "spine",
            "neck",
            "head",
            "left_arm",
            "left_hand",
            "right_arm",
            "right_hand",
        }
    ),
}
"""The body regions each channel covers; the first (smallest) that covers a motion is its channel."""


def registration_row(motion: Motion, overrides: Mapping[str, int] | None = None) -> dict[str, int]:
    """The motion's registration values with the project's overrides applied (0s dropped)."""
    row = dict(motion.registration)
    row.update(overrides or {})
    return {j: v for j, v in row.items() if v > 0}


def channel_for(row: Mapping[str, int], skeleton: Skeleton | None = None) -> BodyChannel:
    """The body channel a motion's clips go on: the smallest channel holding its joints at 2
    (or, if it holds none at 2, all the joints it uses)."""
    body = skeleton or Skeleton.standard(2)
    essential = [j for j, v in row.items() if v == 2] or [j for j, v in row.items() if v >= 1]
    regions = {body.regions[body.index(j)] for j in essential if body.has(j)}
    for channel, covered in CHANNEL_REGIONS.items():
        if regions <= covered:
            return channel
    return BodyChannel.WHOLE_BODY


@dataclass(frozen=True)
class Conflict:
    """Two simultaneous clips of one character that both hold `joints` at 2."""

    character: str
    a: str
    b: str
    joints: tuple[str, ...]


def body_clips(project: Project, character_id: str) -> list[Clip]:
    return [
        c
        for t in project.tracks_of(character_id)
        for c in t.clips
        if isinstance(c.content, AnimationContent)
    ]


def rows_of(
    project: Project, library: MotionLibrary, clips: list[Clip]
) -> dict[str, dict[str, int]]:
    """Clip id -> effective registration row, for the clips whose animation the library has."""
    rows = {}
    for c in clips:
        assert isinstance(c.content, AnimationContent)
        motion = library.get(c.content.animation)
        if motion is not None:
            rows[c.id] = registration_row(motion, project.registration.get(motion.name))
    return rows


def find_conflicts(project: Project, library: MotionLibrary, schedule: Schedule) -> list[Conflict]:
    """Every pair of overlapping clips of one character holding a joint at 2 in both rows.

    A sweep over the clips sorted by start compares each clip only with those that begin
    before it ends, so a long timeline costs its overlaps, not all its pairs; each animation's
    held joints are worked out once."""
    found: list[Conflict] = []
    held: dict[str, frozenset[str]] = {}  # by animation: the joints its row holds at 2
    for character in project.characters:
        clips = body_clips(project, character.id)
        timed: list[tuple[float, float, int, frozenset[str]]] = []
        for n, clip in enumerate(clips):
            span = schedule.clip_ranges.get(clip.id)
            assert isinstance(clip.content, AnimationContent)
            name = clip.content.animation
            if span is None or library.get(name) is None:
                continue
            if name not in held:
                row = rows_of(project, library, [clip])[clip.id]
                held[name] = frozenset(j for j, v in row.items() if v == 2)
            timed.append((span.start_s, span.end_s, n, held[name]))
        timed.sort(key=lambda x: x[0])
        pairs: list[tuple[int, int, tuple[str, ...]]] = []
        count = len(timed)
        for i in range(count):
            start_a, end_a, na, joints_a = timed[i]
            j = i + 1
            while j < count and timed[j][0] < end_a:
                start_b, end_b, nb, joints_b = timed[j]
                j += 1
                # TimeRange.overlaps: they share more than an instant.
                if not (start_a < end_b - TIME_TOLERANCE_S and start_b < end_a - TIME_TOLERANCE_S):
                    continue
                shared = joints_a & joints_b
                if shared:
                    pairs.append((min(na, nb), max(na, nb), tuple(sorted(shared))))
        for first, second, joints in sorted(pairs):
            found.append(Conflict(character.id, clips[first].id, clips[second].id, joints))
    return found

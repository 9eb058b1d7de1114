"""The compiled form of a project's body clips that both evaluators play: a `ClipPlan` per
clip (where it plays, what it drives, how it eases and holds), a `CharacterPlan` per character
(its skeleton, clips, heading and turns), and the `PoseFrames` they produce. studio.engine.evaluate
compiles them; studio.engine.cast batches them across the cast.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from studio.engine import quaternion as quat
from studio.engine.heading import Turn, turned_at_rad, turned_rad, yaw
from studio.engine.humanoid import Skeleton
from studio.engine.motion import LoopMode, Motion, Posture
from studio.model.project import Character

Float = NDArray[np.float64]
Layout = tuple[NDArray[np.int64], list[NDArray[np.int64]], NDArray[np.int64], NDArray[np.bool_]]
"""For a set of simultaneous clips: the joints they drive, each clip's columns among them, and
per joint the order to fold the clips in."""


def smooth1(x: float) -> float:
    x = 0.0 if x < 0.0 else 1.0 if x > 1.0 else x
    return x * x * (3.0 - 2.0 * x)


def smoothstep(x: Float) -> Float:
    x = np.clip(x, 0.0, 1.0)
    return x * x * (3.0 - 2.0 * x)


@dataclass(frozen=True)
class ClipPlan:
    """One body clip, compiled for a skeleton: where it plays and what it drives."""

    clip_id: str
    motion: Motion
    start_s: float
    pass_s: float
    loops: int
    speed: float
    weight: float
    columns: NDArray[np.int64]  # skeleton joints driven, one per motion column kept
    motion_columns: NDArray[np.int64]
    rank: Float  # (J,) rank per skeleton joint; -inf where unused
    blend_s: float
    hold_s: float | None  # a successor starts this long after the end: hold, then cross-fade
    travel_turn_rad: float = 0.0  # the turns done before the clip starts: it travels that way
    offset_s: float = 0.0  # the in-point: how far into its first pass the clip starts

    @property
    def length_s(self) -> float:
        """How long the clip plays: its passes less the part of the first cut by the in-point."""
        return self.pass_s * self.loops - self.offset_s

    @property
    def end_s(self) -> float:
        return self.start_s + self.length_s

    @property
    def in_point_s(self) -> float:
        """Where in the motion the clip starts playing (motion seconds)."""
        return min(self.offset_s * self.speed, self.motion.duration_s)

    @property
    def active_until_s(self) -> float:
        """When the clip's influence is gone: after its end, its hold and its ease-out
        (never, for a posture held to the end of the project)."""
        return self.end_s + (self.hold_s or 0.0) + self.blend_s

    def moving_spans(self) -> list[tuple[float, float]]:
        """The spans in which the clip's contribution changes; during a hold it is still."""
        if self.hold_s is None:
            return [(self.start_s, self.active_until_s)]
        spans = [(self.start_s, self.end_s)]
        if math.isfinite(self.hold_s):
            spans.append((self.end_s + self.hold_s, self.active_until_s))
        return spans

    def motion_time(self, t: Float) -> tuple[Float, Float]:
        """(time into the motion, completed passes) at project times `t`: the clip's time runs
        from its in-point, `offset_s` into the first pass."""
        u = np.clip(t - self.start_s, 0.0, self.length_s) + self.offset_s
        k = np.minimum(np.floor(u / self.pass_s), self.loops - 1) if self.pass_s > 0 else 0 * u
        within = u - k * self.pass_s
        return np.minimum(within * self.speed, self.motion.duration_s), k

    def motion_time_at(self, t: float) -> tuple[float, int]:
        """`motion_time` for one time, in plain floats (the one-frame path)."""
        u = min(max(t - self.start_s, 0.0), self.length_s) + self.offset_s
        k = min(int(u // self.pass_s), self.loops - 1) if self.pass_s > 0 else 0
        return min((u - k * self.pass_s) * self.speed, self.motion.duration_s), k

    def influence_at(self, t: float) -> float:
        ease_in = smooth1((t - self.start_s) / self.blend_s)
        if self.hold_s is not None:
            ease_out = 1.0 - smooth1((t - self.end_s - self.hold_s) / self.blend_s)
        else:
            ease_out = smooth1((self.end_s - t) / self.blend_s)
        return self.weight * ease_in * ease_out

    def influence(self, t: Float) -> Float:
        """Weight (F,) of the clip at times `t`: eased in at its start, out at its end."""
        ease_in = smoothstep((t - self.start_s) / self.blend_s)
        if self.hold_s is not None:
            ease_out = 1.0 - smoothstep((t - self.end_s - self.hold_s) / self.blend_s)
        else:
            ease_out = smoothstep((self.end_s - t) / self.blend_s)
        return self.weight * ease_in * ease_out

    def root_offset(self, t: Float) -> Float:
        """Root translation (F, 3) this clip adds: travel since its start, its own bob."""
        out = np.zeros((len(t), 3))
        started = t >= self.start_s
        if self.motion.translation is None or not started.any():
            return out
        mt, k = self.motion_time(t[started])
        table = self.motion.table
        first = in_point_translation(self.motion, self.in_point_s)
        offset = table.sample_translation(mt) - first
        if self.motion.loop is LoopMode.CYCLE:
            offset = offset + k[:, None] * self.motion.advance_m
        out[started] = offset
        return out


def in_point_translation(motion: Motion, in_point_s: float) -> Float:
    """Where a clip's root travel counts from: across, the motion's root at the clip's in-point
    (a trimmed walk does not jump ahead by what was cut); up, its height at the first frame, or
    none when it starts low (its height as keyed)."""
    table = motion.table
    first: Float = table.sample_translation(np.array([in_point_s]))[0].copy()
    first[1] = 0.0 if motion.starts_in is not Posture.STANDING else table.translation[0, 1]
    return first


@dataclass
class CharacterPlan:
    character: Character
    skeleton: Skeleton
    clips: list[ClipPlan]
    heading: Float = field(default_factory=lambda: quat.identity())
    layouts: dict[tuple[str, ...], Layout] = field(default_factory=dict)
    turns: tuple[Turn, ...] = ()

    @property
    def heading_rad(self) -> float:
        """The heading the character is placed with (before any turn)."""
        return math.radians(self.character.heading_deg)

    def facing(self, t: Float) -> Float:
        """The figure's heading (F, 4) about +Y at times `t`: placement plus turns done."""
        if not self.turns:
            return self.heading
        return yaw(self.heading_rad + turned_rad(self.turns, t))

    def facing_at(self, t: float) -> Float:
        """`facing` at one time (4,)."""
        if not self.turns:
            return self.heading
        return yaw(self.heading_rad + turned_at_rad(self.turns, t))


@dataclass(frozen=True)
class PoseFrames:
    """A character's pose at F times: local joint rotations (F, J, 4), root translation (F, 3)
    in world metres (character placement included), and the root's world rotation (F, 4)."""

    skeleton: Skeleton
    rotations: Float
    root_translation: Float


def nlerp(a: Float, b: Float, w: Float) -> Float:
    """Normalised lerp from `a` towards `b` by `w` (exact at 0 and 1; blends are short)."""
    dot = np.einsum("...i,...i->...", a, b)
    b = np.where((dot < 0)[..., None], -b, b)
    out = a + (b - a) * w[..., None]
    norm: Float = np.sqrt(np.einsum("...i,...i->...", out, out))[..., None]
    return out / norm

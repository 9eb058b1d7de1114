"""A keyframed body motion (walk, wave, ...): per-joint rotation keys, root translation keys,
its registration row (0/1/2 per joint) and how it repeats; sampled through a dense table.

Keys are interpolated smoothly (Catmull-Rom on unit quaternions, or linearly by slerp), then
resampled once at `TABLE_RATE_HZ` into one (T, J, 4) array, so sampling any number of times is
a few numpy operations for all joints at once.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from enum import StrEnum
from functools import cached_property
from typing import Any

import numpy as np
from numpy.typing import NDArray

from studio.engine import quaternion as quat

Float = NDArray[np.float64]
TABLE_RATE_HZ = 120.0
"""Rate of the dense table every motion is resampled into (keys are exact at any rate)."""


class LoopMode(StrEnum):
    """What a clip does when it plays more than one pass of its motion."""

    CYCLE = "cycle"  # seamless: the last pose is the first (walk, run); root travel accumulates
    REPEAT = "repeat"  # starts again from its first pose each pass (knock, clap, nod)
    ONCE = "once"  # one pass is the whole event (sit down, bow); more loops replay it


class Posture(StrEnum):
    """The posture a motion starts or ends in. A clip ending in anything but standing holds its
    last pose until a clip that drives the legs takes over (see studio.engine.evaluate)."""

    STANDING = "standing"
    SEATED = "seated"
    LYING = "lying"
    KNEELING = "kneeling"


class KeyInterpolation(StrEnum):
    SMOOTH = "smooth"
    LINEAR = "linear"


@dataclass(frozen=True)
class RotationCurve:
    """Rotation keys of one joint: `times_s` (K,) ascending in [0, duration], `rotations` (K, 4)."""

    times_s: Float
    rotations: Float
    interpolation: KeyInterpolation = KeyInterpolation.SMOOTH


@dataclass(frozen=True)
class TranslationCurve:
    """HumanoidRoot translation keys (metres, 0 = the rest position)."""

    times_s: Float
    values: Float


@dataclass(frozen=True, eq=False)
class Motion:
    """One library animation, as Table 4 of the CONFUCIUS paper registers it, plus its keys."""

    name: str
    duration_s: float
    rotations: Mapping[str, RotationCurve]
    registration: Mapping[str, int]
    translation: TranslationCurve | None = None
    loop: LoopMode = LoopMode.REPEAT
    bounded: bool = True
    repeatable: bool = True
    category: str = "general"
    description: str = ""
    loa: int = 1
    source: str = "library"
    extra: Mapping[str, Any] = field(default_factory=dict)
    ends_in: Posture = Posture.STANDING
    """The posture of the last pose: a seated or lying end lasts after the clip."""
    starts_in: Posture = Posture.STANDING
    """The posture of the first pose: a motion that starts seated or lying (stand_up, sleep)
    plays its root height as keyed, from the floor, instead of from standing height."""

    @property
    def joints(self) -> tuple[str, ...]:
        """The joints this motion has keys for, in a fixed order (the table's columns)."""
        return tuple(self.rotations)

    @property
    def advance_m(self) -> Float:
        """How far the root travels in one pass (metres); cycles accumulate it loop after loop."""
        if self.translation is None or len(self.translation.values) < 2:
            return np.zeros(3)
        return np.asarray(self.translation.values[-1] - self.translation.values[0], np.float64)

    @cached_property
    def table(self) -> MotionTable:
        return MotionTable.build(self)

    def sample(self, local_t_s: NDArray[np.float64] | float) -> tuple[Float, Float]:
        """Rotations (..., J, 4) of `joints` and root translation (..., 3) at times into one pass."""
        return self.table.sample(np.asarray(local_t_s, np.float64))


def _neighbours(q: Float, cyclic: bool) -> tuple[Float, Float]:
    """The keys before and after each key (for Catmull-Rom), wrapping for cycles."""
    if cyclic and len(q) > 2:
        # A cycle's last key repeats its first: neighbours skip the duplicate.
        core = q[:-1]
        before = np.roll(core, 1, axis=0)
        after = np.roll(core, -1, axis=0)
        return np.concatenate([before, before[:1]]), np.concatenate([after, after[:1]])
    before = np.concatenate([q[:1], q[:-1]])
    after = np.concatenate([q[1:], q[-1:]])
    return before, after


def _same_hemisphere(q: Float) -> Float:
    """Flip signs so each key is within 90 degrees of the one before (q and -q are one rotation)."""
    out = q.copy()
    for k in range(1, len(out)):
        if np.dot(out[k - 1], out[k]) < 0:
            out[k] = -out[k]
    return out


def sample_curve(curve: RotationCurve, t_s: Float, cyclic: bool = False) -> Float:
    """Rotations (F, 4) of one curve at times (F,), clamped to its first and last keys."""
    times, q = curve.times_s, _same_hemisphere(curve.rotations)
    if len(times) == 1:
        return np.broadcast_to(q[0], (len(t_s), 4)).copy()
    t = np.clip(t_s, times[0], times[-1])
    i = np.clip(np.searchsorted(times, t, side="right") - 1, 0, len(times) - 2)
    span = times[i + 1] - times[i]
    u = np.where(span > 0, (t - times[i]) / np.where(span > 0, span, 1.0), 0.0)
    if curve.interpolation is KeyInterpolation.LINEAR:
        return quat.slerp(q[i], q[i + 1], u)
    before, after = _neighbours(q, cyclic)
    p0, p1, p2, p3 = before[i], q[i], q[i + 1], after[i + 1]
    p0 = np.where((np.sum(p0 * p1, -1) < 0)[:, None], -p0, p0)
    p3 = np.where((np.sum(p3 * p2, -1) < 0)[:, None], -p3, p3)
    u2, u3 = u * u, u * u * u
    w0 = -0.5 * u3 + u2 - 0.5 * u
    w1 = 1.5 * u3 - 2.5 * u2 + 1.0
    w2 = -1.5 * u3 + 2.0 * u2 + 0.5 * u
    w3 = 0.5 * u3 - 0.5 * u2
    mixed = w0[:, None] * p0 + w1[:, None] * p1 + w2[:, None] * p2 + w3[:, None] * p3
    return quat.normalize(mixed)


def sample_translation(curve: TranslationCurve, t_s: Float) -> Float:
    values = np.asarray(curve.values, np.float64)
    return np.stack([np.interp(t_s, curve.times_s, values[:, axis]) for axis in range(3)], axis=-1)


@dataclass(frozen=True)
class MotionTable:
    """A motion resampled at TABLE_RATE_HZ: rotations (T, J, 4), root translation (T, 3)."""

    duration_s: float
    rotations: Float
    translation: Float

    @staticmethod
    def build(motion: Motion) -> MotionTable:
        frames = max(2, math.ceil(motion.duration_s * TABLE_RATE_HZ) + 1)
        t = np.linspace(0.0, motion.duration_s, frames)
        cyclic = motion.loop is LoopMode.CYCLE
        if motion.rotations:
            columns = [sample_curve(c, t, cyclic) for c in motion.rotations.values()]
            rotations = np.stack(columns, axis=1)
        else:
            rotations = np.zeros((frames, 0, 4))
        if motion.translation is not None:
            translation = sample_translation(motion.translation, t)
        else:
            translation = np.zeros((frames, 3))
        return MotionTable(motion.duration_s, rotations, translation)

    def sample_at(self, local_t_s: float) -> tuple[Float, Float]:
        """One time: rotations (J, 4) and translation (3,), with plain-float index arithmetic."""
        frames = len(self.rotations)
        x = 0.0 if self.duration_s <= 0 else min(max(local_t_s / self.duration_s, 0.0), 1.0)
        x *= frames - 1
        i0 = min(int(x), frames - 2)
        u = x - i0
        r0, r1 = self.rotations[i0], self.rotations[i0 + 1]
        r1 = np.where((np.einsum("ij,ij->i", r0, r1) < 0)[:, None], -r1, r1)
        rot = r0 + (r1 - r0) * u
        rot /= np.sqrt(np.einsum("ij,ij->i", rot, rot))[:, None]
        tr = self.translation[i0] + (self.translation[i0 + 1] - self.translation[i0]) * u
        return rot, tr

    def _frames(self, local_t_s: Float) -> tuple[NDArray[np.int64], Float]:
        """The table frame before each time and how far (0..1) towards the next, as (..., 1)."""
        frames = len(self.rotations)
        if self.duration_s <= 0:
            x = np.zeros_like(local_t_s)
        else:
            x = np.clip(local_t_s / self.duration_s, 0.0, 1.0) * (frames - 1)
        i0 = np.minimum(np.floor(x).astype(np.int64), frames - 2)
        return i0, (x - i0)[..., None]

    def sample_translation(self, local_t_s: Float) -> Float:
        """Only the root translation (..., 3) at times into one pass (as `sample` gives it)."""
        i0, u = self._frames(local_t_s)
        return self.translation[i0] + (self.translation[i0 + 1] - self.translation[i0]) * u

    def sample(self, local_t_s: Float) -> tuple[Float, Float]:
        i0, u = self._frames(local_t_s)
        r0, r1 = self.rotations[i0], self.rotations[i0 + 1]
        # Neighbouring table frames are close, so a normalised lerp equals slerp to ~1e-6.
        dots = np.sum(r0 * r1, axis=-1, keepdims=True)
        r1 = np.where(dots < 0, -r1, r1)
        rot = quat.normalize(r0 + (r1 - r0) * u[..., None])
        tr = self.translation[i0] + (self.translation[i0 + 1] - self.translation[i0]) * u
        return rot, tr

"""Evaluation batched across the cast: every character's pose at one time or at many, as array
operations over all clips, joints and characters at once (no loop over characters).

`CastEvaluator` compiles an `Evaluator`'s per-character plans into flat arrays: one row per
clip (where and how it plays), one row per (clip, joint) it drives (its column in one shared
table of every motion), one slot per (character, joint). A frame is then a few dozen numpy
calls, whatever the size of the cast: the clips' motion times and weights, one gather from the
shared table, a rank-ordered fold per slot (as deep as the most clips on one joint), root travel
and turns summed per character. It gives what `Evaluator.pose` gives, to float rounding.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from studio.engine import quaternion as quat
from studio.engine.cast_plan import CastLayout, ClipArrays, compile_cast, fold_layout
from studio.engine.clip_plan import CharacterPlan, PoseFrames, nlerp
from studio.engine.heading import yaw

Float = NDArray[np.float64]
Int = NDArray[np.int64]
CHUNK_FRAMES = 512
"""Many times are evaluated this many at a time, so memory stays bounded for long spans."""


def _smoothstep(x: Float) -> Float:
    x = np.clip(x, 0.0, 1.0)
    return x * x * (3.0 - 2.0 * x)


@dataclass(frozen=True)
class CastPoses:
    """Every character's pose at F times: rotations (F, S, 4) over all characters' joint slots
    (character c owns slots `bounds[c]:bounds[c + 1]`), root translations (C, F, 3)."""

    rotations: Float
    root_translation: Float


class CastEvaluator:
    """The batched evaluation of one project state (rebuild it with its Evaluator)."""

    def __init__(self, plans: dict[str, CharacterPlan]) -> None:
        self.ids = tuple(plans)
        self.skeletons = tuple(plans[c].skeleton for c in self.ids)
        self.arrays: ClipArrays = compile_cast([plans[c] for c in self.ids])
        self._layouts: dict[bytes, CastLayout] = {}

    def poses(self, times: Float | float) -> dict[str, PoseFrames]:
        """Every character's pose at each of `times` (seconds, project time), as
        `Evaluator.pose` gives it: one time gives one frame, an array one frame per time."""
        batch = self.evaluate(times)
        bounds = self.arrays.bounds
        return {
            cid: PoseFrames(
                self.skeletons[c],
                batch.rotations[:, bounds[c] : bounds[c + 1]],
                batch.root_translation[c],
            )
            for c, cid in enumerate(self.ids)
        }

    def evaluate(self, times: Float | float) -> CastPoses:
        """The whole cast at `times`, as flat arrays (see `CastPoses`)."""
        if isinstance(times, int | float):
            return self._chunk(np.array([float(times)]), one_frame=True)
        t = np.atleast_1d(np.asarray(times, np.float64))
        if len(t) <= CHUNK_FRAMES:
            return self._chunk(t, one_frame=False)
        parts = [
            self._chunk(t[i : i + CHUNK_FRAMES], one_frame=False)
            for i in range(0, len(t), CHUNK_FRAMES)
        ]
        return CastPoses(
            np.concatenate([p.rotations for p in parts]),
            np.concatenate([p.root_translation for p in parts], axis=1),
        )

    def _chunk(self, t: Float, one_frame: bool) -> CastPoses:
        a = self.arrays
        if one_frame:
            active = (a.start_s <= t[0]) & (t[0] <= a.active_until_s)
        else:
            active = (a.start_s <= t.max() + 1e-9) & (a.active_until_s >= t.min())
        weight = self._influence(t)  # (P, F)
        rotations = quat.identity((len(t), a.slots))
        if active.any():
            rotations[:] = self._fold(self._layout(active), t, weight, one_frame)
        roots = a.bounds[:-1]
        rotations[:, roots] = quat.multiply(self._facing(t).transpose(1, 0, 2), rotations[:, roots])
        travel = self._travel(t, weight)
        world = a.position_m[:, None, :] + quat.rotate(a.heading[:, None, :], travel)
        return CastPoses(rotations, world)

    def _layout(self, active: NDArray[np.bool_]) -> CastLayout:
        """The fold order for a set of playing clips (cached: it changes only at clip edges)."""
        key = np.packbits(active).tobytes()
        found = self._layouts.get(key)
        if found is None:
            found = fold_layout(self.arrays, np.flatnonzero(active))
            self._layouts[key] = found
        return found

    def _motion_time(self, t: Float, exact_passes: bool) -> tuple[Float, Float]:
        """(time into the motion, completed passes), each (P, F). `exact_passes` counts passes
        by floor division as the one-frame path does (at a pass boundary it can differ from
        floor(u / pass) by one)."""
        a = self.arrays
        length = (a.pass_s * a.loops - a.offset_s)[:, None]
        u = np.clip(t[None, :] - a.start_s[:, None], 0.0, length) + a.offset_s[:, None]
        safe = np.where(a.pass_s > 0, a.pass_s, 1.0)[:, None]
        passes = np.floor_divide(u, safe) if exact_passes else np.floor(u / safe)
        k = np.where(a.pass_s[:, None] > 0, np.minimum(passes, (a.loops - 1)[:, None]), 0.0)
        within = u - k * a.pass_s[:, None]
        return np.minimum(within * a.speed[:, None], a.duration_s[:, None]), k

    def _table_frames(self, mt: Float, clips: Int) -> tuple[Int, Float]:
        """The table frame before each of the `clips`' motion times `mt` (len(clips), F) and
        how far towards the next."""
        duration_s, rows = self.arrays.duration_s[clips, None], self.arrays.frames[clips, None]
        safe = np.where(duration_s > 0, duration_s, 1.0)
        x: Float = np.where(duration_s > 0, np.clip(mt / safe, 0.0, 1.0), 0.0) * (rows - 1)
        i0: Int = np.minimum(np.floor(x).astype(np.int64), rows - 2)
        within: Float = x - i0
        return i0, within

    def _influence(self, t: Float) -> Float:
        """Each clip's weight (P, F): eased in at its start, out at its end or after its hold."""
        a = self.arrays
        tt = t[None, :]
        blend = a.blend_s[:, None]
        ease_in = _smoothstep((tt - a.start_s[:, None]) / blend)
        held = 1.0 - _smoothstep((tt - (a.end_s + a.hold_s)[:, None]) / blend)
        ending = _smoothstep((a.end_s[:, None] - tt) / blend)
        ease_out = np.where(a.holds[:, None], held, ending)
        weight: Float = a.weight[:, None] * ease_in * ease_out
        return weight

    def _fold(self, layout: CastLayout, t: Float, weight: Float, one_frame: bool) -> Float:
        """The folded rotations (F, S, 4) of every slot: per slot, its clips' sampled rotations
        blended from the lowest rank to the highest (padding steps have weight 0)."""
        a = self.arrays
        clips = a.entry_clip[layout.entries]
        mt, _ = self._motion_time(t, exact_passes=one_frame)
        i0, u = self._table_frames(mt[layout.clips], layout.clips)
        stride = a.entry_stride[layout.entries][:, None]
        row = a.entry_base[layout.entries][:, None] + i0[layout.local] * stride
        r0, r1 = a.table[row], a.table[row + stride]
        r1 = np.where((np.einsum("efi,efi->ef", r0, r1) < 0)[..., None], -r1, r1)
        q = r0 + (r1 - r0) * u[layout.local][..., None]
        q /= np.sqrt(np.einsum("efi,efi->ef", q, q))[..., None]
        frames = len(t)
        q = np.concatenate([q, quat.identity((1, frames))])  # the padding entry
        w = np.concatenate([weight[clips], np.zeros((1, frames))])
        result = quat.identity((len(layout.slots), frames))
        for step in layout.order:
            result = nlerp(result, q[step], w[step])
        result *= np.where(result[..., 3:] < 0, -1.0, 1.0)
        out = quat.identity((frames, a.slots))
        out[:, layout.slots] = result.transpose(1, 0, 2)
        return out

    def _facing(self, t: Float) -> Float:
        """Each character's heading (C, F, 4): its placement plus the turns done by `t`."""
        a = self.arrays
        angle = np.broadcast_to(a.heading_rad[:, None], (len(a.heading_rad), len(t))).copy()
        if len(a.turns.character):
            np.add.at(angle, a.turns.character, a.turns.done_rad(t))
        return yaw(angle)

    def _travel(self, t: Float, weight: Float) -> Float:
        """Root travel (C, F, 3) in each placement's frame: every travelling clip's offset
        since its start, along the heading it started with, its bob eased by its weight."""
        a, tr = self.arrays, self.arrays.travel
        out = np.zeros((len(a.bounds) - 1, len(t), 3))
        if not len(tr.clip):
            return out
        mt, k = self._motion_time(t, exact_passes=False)
        i0, u = self._table_frames(mt[tr.clip], tr.clip)
        row = tr.base[:, None] + i0
        sampled = a.translation[row] + (a.translation[row + 1] - a.translation[row]) * u[..., None]
        offset = sampled - tr.first[:, None, :] + k[tr.clip][..., None] * tr.advance[:, None, :]
        offset[..., 1] *= weight[tr.clip]
        offset = np.where(
            tr.turned[:, None, None], quat.rotate(tr.turn[:, None, :], offset), offset
        )
        offset *= (t[None, :] >= a.start_s[tr.clip][:, None])[..., None]
        np.add.at(out, tr.character, offset)
        return out

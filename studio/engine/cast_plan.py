"""The compiled form of a whole cast for batched evaluation (studio.engine.cast): flat arrays of
every character's clips, the (clip, joint) entries they drive, one shared table of every motion
they play, and per set of playing clips the order in which each joint folds them.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from studio.engine.clip_plan import CharacterPlan, ClipPlan, in_point_translation
from studio.engine.heading import CastTurns, yaw
from studio.engine.motion import LoopMode, Motion

Float = NDArray[np.float64]
Int = NDArray[np.int64]
Bool = NDArray[np.bool_]


@dataclass(frozen=True)
class TravelArrays:
    """The clips that move the root (R,): their clip row, their motion's first translation row
    in the shared table, the start they travel from, the advance of one cycle pass (zero unless
    the motion cycles), the start heading they travel along, and whose they are."""

    clip: Int
    base: Int
    first: Float
    advance: Float
    turn: Float
    turned: Bool
    character: Int


@dataclass(frozen=True)
class ClipArrays:
    """Every clip of the cast as one row (P,), every (clip, joint) it drives as one entry (E,),
    every character's joints as slots `bounds[c]:bounds[c + 1]` of S, C characters."""

    start_s: Float
    pass_s: Float
    offset_s: Float  # the in-point: how far into its first pass each clip starts
    loops: Float
    speed: Float
    duration_s: Float  # of the motion's one pass at its natural pace
    frames: Int  # rows of the motion's dense table
    weight: Float
    blend_s: Float
    end_s: Float
    hold_s: Float  # 0 where the clip does not hold
    holds: Bool
    active_until_s: Float
    entry_clip: Int
    entry_base: Int  # the entry's column in its motion's first table row of `table`
    entry_stride: Int  # columns per table row of the entry's motion
    entry_slot: Int
    entry_rank: Float
    table: Float  # (R, 4): every motion's table rotations, row after row
    translation: Float  # (R', 3): every motion's table root translations
    bounds: Int  # (C + 1,)
    position_m: Float  # (C, 3)
    heading: Float  # (C, 4) the placement's rotation
    heading_rad: Float  # (C,)
    turns: CastTurns
    travel: TravelArrays

    @property
    def slots(self) -> int:
        return int(self.bounds[-1])


@dataclass(frozen=True)
class CastLayout:
    """For one set of playing clips: their entries, the clips (sorted) and each entry's place
    among them, the slots they drive, and the fold order (K, N): step k blends in, for each
    slot, the entry `order[k]` (an index into `entries`; `len(entries)` pads with weight 0)."""

    entries: Int
    clips: Int
    local: Int
    slots: Int
    order: Int


class _Tables:
    """Collects each distinct motion's dense table once, row after row."""

    def __init__(self) -> None:
        self.rotations: list[Float] = []
        self.translations: list[Float] = []
        self.found: dict[int, tuple[int, int]] = {}
        self.rows = 0
        self.translation_rows = 0

    def add(self, motion: Motion) -> tuple[int, int]:
        """(first rotation row, first translation row) of the motion's table."""
        key = id(motion)
        if key not in self.found:
            table = motion.table
            self.found[key] = (self.rows, self.translation_rows)
            flat = table.rotations.reshape(-1, 4)
            self.rotations.append(flat)
            self.translations.append(table.translation)
            self.rows += len(flat)
            self.translation_rows += len(table.translation)
        return self.found[key]


def _clip_rows(clips: Sequence[ClipPlan]) -> dict[str, Float]:
    def column(values: list[float]) -> Float:
        return np.array(values, np.float64)

    return {
        "start_s": column([p.start_s for p in clips]),
        "pass_s": column([p.pass_s for p in clips]),
        "offset_s": column([p.offset_s for p in clips]),
        "loops": column([float(p.loops) for p in clips]),
        "speed": column([p.speed for p in clips]),
        "duration_s": column([p.motion.duration_s for p in clips]),
        "weight": column([p.weight for p in clips]),
        "blend_s": column([p.blend_s for p in clips]),
        "end_s": column([p.end_s for p in clips]),
        "hold_s": column([p.hold_s if p.hold_s is not None else 0.0 for p in clips]),
        "active_until_s": column([p.active_until_s for p in clips]),
    }


def _travel(clips: Sequence[ClipPlan], owner: Sequence[int], rows: Sequence[int]) -> TravelArrays:
    moving = [i for i, p in enumerate(clips) if p.motion.translation is not None]
    first, advance = np.zeros((len(moving), 3)), np.zeros((len(moving), 3))
    for r, i in enumerate(moving):
        motion = clips[i].motion
        first[r] = in_point_translation(motion, clips[i].in_point_s)
        if motion.loop is LoopMode.CYCLE:
            advance[r] = motion.advance_m
    turn_rad = np.array([clips[i].travel_turn_rad for i in moving], np.float64)
    return TravelArrays(
        np.array(moving, np.int64),
        np.array([rows[i] for i in moving], np.int64),
        first,
        advance,
        yaw(turn_rad).reshape(-1, 4),
        turn_rad != 0.0,
        np.array([owner[i] for i in moving], np.int64),
    )


def compile_cast(plans: Sequence[CharacterPlan]) -> ClipArrays:
    """Flattens the characters' compiled plans (in this order) into one `ClipArrays`."""
    sizes = [len(plan.skeleton) for plan in plans]
    bounds = np.concatenate([[0], np.cumsum(sizes)]).astype(np.int64)
    clips = [p for plan in plans for p in plan.clips]
    owner = [c for c, plan in enumerate(plans) for _ in plan.clips]
    tables = _Tables()
    placed = [tables.add(p.motion) for p in clips]
    entries: list[tuple[int, int, int, int, float]] = []
    for i, p in enumerate(clips):
        stride = p.motion.table.rotations.shape[1]
        for joint, column in zip(p.columns, p.motion_columns, strict=True):
            rank = float(p.rank[joint])
            if rank != -np.inf:  # a keyed joint outside the registration row is not driven
                slot = int(bounds[owner[i]] + joint)
                entries.append((i, placed[i][0] + int(column), stride, slot, rank))
    e: list[tuple[float, ...]] = list(zip(*entries, strict=True)) if entries else [()] * 5
    return ClipArrays(
        **_clip_rows(clips),
        frames=np.array([len(p.motion.table.rotations) for p in clips], np.int64),
        holds=np.array([p.hold_s is not None for p in clips], np.bool_),
        entry_clip=np.array(e[0], np.int64),
        entry_base=np.array(e[1], np.int64),
        entry_stride=np.array(e[2], np.int64),
        entry_slot=np.array(e[3], np.int64),
        entry_rank=np.array(e[4], np.float64),
        table=np.concatenate(tables.rotations) if tables.rotations else np.zeros((0, 4)),
        translation=(
            np.concatenate(tables.translations) if tables.translations else np.zeros((0, 3))
        ),
        bounds=bounds,
        position_m=np.array([plan.character.position for plan in plans], np.float64).reshape(-1, 3),
        heading=np.array([plan.heading for plan in plans], np.float64).reshape(-1, 4),
        heading_rad=np.array([plan.heading_rad for plan in plans], np.float64),
        turns=CastTurns.of([plan.turns for plan in plans]),
        travel=_travel(clips, owner, [r[1] for r in placed]),
    )


def fold_layout(arrays: ClipArrays, active: Int) -> CastLayout:
    """The fold order of the entries of the `active` clips (sorted clip rows): per slot its
    entries by rank, lowest first, padded to the deepest slot."""
    playing = np.zeros(len(arrays.start_s), np.bool_)
    playing[active] = True
    entries = np.flatnonzero(playing[arrays.entry_clip])
    local = np.searchsorted(active, arrays.entry_clip[entries])
    slot, rank = arrays.entry_slot[entries], arrays.entry_rank[entries]
    by_slot = np.lexsort((rank, slot))
    slots, first, counts = np.unique(slot[by_slot], return_index=True, return_counts=True)
    depth = int(counts.max()) if len(counts) else 0
    order = np.full((depth, len(slots)), len(entries), np.int64)
    step = np.arange(len(by_slot)) - np.repeat(first, counts)
    order[step, np.repeat(np.arange(len(slots)), counts)] = by_slot
    return CastLayout(entries, active.astype(np.int64), local, slots, order)

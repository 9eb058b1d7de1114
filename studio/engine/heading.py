"""Which way a figure faces over time: its placement's heading plus the turns its clips make.

A body clip with `turn_deg` turns the whole figure about +Y by that much over its whole span
(all loops), eased by a smoothstep so it starts and ends at rest; a finished turn stays. The
heading at a time is the character's `heading_deg` plus every turn done by then, so turns add
up. Headings are in radians here, unwrapped (two quarter turns make pi, not -pi).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from studio.engine import quaternion as quat

Float = NDArray[np.float64]
UP = (0.0, 1.0, 0.0)


@dataclass(frozen=True)
class Turn:
    """One clip's turn: `turn_rad` about +Y, eased from `start_s` to `end_s`."""

    start_s: float
    end_s: float
    turn_rad: float

    def done(self, t: Float) -> Float:
        """The part of the turn done by times `t` (F,), radians."""
        span = self.end_s - self.start_s
        if span <= 0:
            return np.where(t >= self.start_s, self.turn_rad, 0.0)
        x = np.clip((t - self.start_s) / span, 0.0, 1.0)
        return self.turn_rad * (x * x * (3.0 - 2.0 * x))

    def done_at(self, t: float) -> float:
        """`done` for one time, in plain floats (the one-frame path)."""
        span = self.end_s - self.start_s
        if span <= 0:
            return self.turn_rad if t >= self.start_s else 0.0
        x = min(max((t - self.start_s) / span, 0.0), 1.0)
        return self.turn_rad * (x * x * (3.0 - 2.0 * x))


def turned_rad(turns: Sequence[Turn], t: Float) -> Float:
    """The sum of the turns done by each of times `t` (F,), radians."""
    out = np.zeros(len(t))
    for turn in turns:
        out += turn.done(t)
    return out


def turned_at_rad(turns: Sequence[Turn], t: float) -> float:
    """`turned_rad` for one time (summed in the same order, so the two paths agree)."""
    total = 0.0
    for turn in turns:
        total += turn.done_at(t)
    return total


def yaw(angle_rad: Float | float) -> Float:
    """Rotations about +Y by `angle_rad` (..., 4)."""
    return quat.from_axis_angle(UP, angle_rad)


@dataclass(frozen=True)
class CastTurns:
    """Every character's turns as flat arrays (U,), for evaluating a whole cast at once:
    turn u belongs to character `character[u]`, in each character's own order."""

    start_s: Float
    end_s: Float
    turn_rad: Float
    character: NDArray[np.int64]

    @staticmethod
    def of(turns_per_character: Sequence[Sequence[Turn]]) -> CastTurns:
        flat = [(c, turn) for c, turns in enumerate(turns_per_character) for turn in turns]
        return CastTurns(
            np.array([turn.start_s for _, turn in flat], np.float64),
            np.array([turn.end_s for _, turn in flat], np.float64),
            np.array([turn.turn_rad for _, turn in flat], np.float64),
            np.array([c for c, _ in flat], np.int64),
        )

    def done_rad(self, t: Float) -> Float:
        """The part of each turn done by times `t` (U, F), radians, as `Turn.done` gives it
        (a turn of no length is done at once at its start)."""
        span = (self.end_s - self.start_s)[:, None]
        tt = t[None, :]
        x = np.clip((tt - self.start_s[:, None]) / np.where(span > 0, span, 1.0), 0.0, 1.0)
        eased = self.turn_rad[:, None] * (x * x * (3.0 - 2.0 * x))
        step = np.where(tt >= self.start_s[:, None], self.turn_rad[:, None], 0.0)
        done: Float = np.where(span > 0, eased, step)
        return done

"""Sets the director films in: an interior set (a room of the prop catalogue, class `stage`,
`set` "interior": a floor and walls on three sides, open at its front, +Z of its own frame) is
filmed from its open side, never from behind or beside its walls.

Everything here is read from the catalogue's geometry: a set's floor boxes say who stands in
it (`PropEntry.on_floor`), its wall boxes bound the region a camera may stand in — between
its side walls and in front of its back wall, from inside the room out past its open front.
The walls themselves are occluders like any other box (studio/director/occlusion.py).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from studio.engine.props import (
    PropEntry,
    RigidTransform,
    catalogued,
    rest_transform,
)
from studio.model.project import Project

Float = NDArray[np.float64]
Bool = NDArray[np.bool_]

FLOOR_MARGIN_M = 0.05
"""A figure this close to a set's floor edge is in the set (a foot on the threshold)."""
FRONT_TURNS_DEG = (0.0, 30.0, -30.0, 60.0, -60.0)
"""Around the set's front direction, the camera places tried (nearest the front first)."""
CLOSER_SHARES = (0.75, 0.55)
"""When no place at the shot's distance is clear, the camera comes this much closer."""


@dataclass(frozen=True)
class FilmedSet:
    """An interior set placed in the scene, and the region of its frame a camera may use."""

    name: str
    entry: PropEntry
    place: RigidTransform
    """The set's frame in the world."""
    x_range_m: tuple[float, float]
    """Between the inner faces of its side walls (its frame's x)."""
    back_z_m: float
    """The inner face of its back wall (its frame's z); the camera stays in front of it."""

    def local(self, points_m: Float) -> Float:
        """World points (..., 3) in the set's frame."""
        inverse = self.place.inverse()
        out: Float = inverse.apply(points_m)
        return out

    def holds(self, points_m: Float) -> Bool:
        """(...,) whether figures at these world points stand on the set's floor."""
        local = self.local(points_m).reshape(-1, 3)
        inside = [self.entry.on_floor(p, FLOOR_MARGIN_M) for p in local]
        return np.array(inside, np.bool_).reshape(np.shape(points_m)[:-1])

    def filmable_from(self, eyes_m: Float) -> Bool:
        """(...,) whether cameras at these world points stand in front of the back wall and
        between the side walls (inside the room, or out past its open front)."""
        local = self.local(eyes_m)
        lo, hi = self.x_range_m
        ok: Bool = (local[..., 0] >= lo) & (local[..., 0] <= hi) & (local[..., 2] >= self.back_z_m)
        return ok

    def front_azimuth_rad(self) -> float:
        """Which way the open front faces in the world (about +Y, 0 along +Z)."""
        front = self.place.apply(np.array([0.0, 0.0, 1.0])) - self.place.translation
        return math.atan2(float(front[0]), float(front[2]))


def _bounds(entry: PropEntry) -> tuple[tuple[float, float], float] | None:
    """(inner x range, inner back z) of a set's walls (its floor's edges where a side has no
    wall); None for a set without a floor or walls."""
    floors, walls = entry.floors(), entry.walls()
    if not floors or not walls:
        return None
    lo = min(f.offset_m[0] - f.size_m[0] / 2 for f in floors)
    hi = max(f.offset_m[0] + f.size_m[0] / 2 for f in floors)
    back = min(f.offset_m[2] - f.size_m[2] / 2 for f in floors)
    for w in walls:
        (x, _, z), (sx, _, sz) = w.offset_m, w.size_m
        if sx < sz:  # a side wall, long along z
            if x < 0.0:
                lo = max(lo, x + sx / 2)
            else:
                hi = min(hi, x - sx / 2)
        elif z < 0.0:  # a back wall, long along x
            back = max(back, z + sz / 2)
    return (lo, hi), back


def filmed_sets(project: Project) -> tuple[FilmedSet, ...]:
    """The project's interior sets, each with the region a camera filming in it may use."""
    out = []
    for prop, entry in catalogued(project.props):
        if not (entry.is_set and entry.is_interior):
            continue
        bounds = _bounds(entry)
        if bounds is not None:
            x_range, back = bounds
            name = f"the {prop.name or prop.kind}"
            out.append(FilmedSet(name, entry, rest_transform(prop), x_range, back))
    return tuple(out)


def front_turn_deg(filmed: FilmedSet, eye_m: Float, look_m: Float) -> float:
    """How far to turn a camera at `eye_m` about the vertical through `look_m` (positive to
    its left, as `occlusion.orbited` turns) to stand on the set's open-front side."""
    offset = np.asarray(eye_m, np.float64) - look_m
    now = math.atan2(float(offset[0]), float(offset[2]))
    turn = math.degrees(now - filmed.front_azimuth_rad())
    return (turn + 180.0) % 360.0 - 180.0

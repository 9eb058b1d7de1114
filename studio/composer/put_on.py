"""Putting a held prop on another one ("put the cup on the table"): which set-down motion's hand
gets nearest the surface's top, where a new surface stands, and how many walk passes take the
character to it first.

The engine (studio.engine.prop_motion) settles a set-down prop on the top under its base, so
the composer's part is staging: the hand must let go over the top, at about its height. A new
surface goes straight ahead, as far as its x_front site says a figure stands from it (nearer if
the hand would fall short of its edge); if that would cover a prop lying on the floor (the cup
before it was picked up) it goes one walk pass further, and the character walks there first.
For a surface already placed, the character walks the fewest passes straight ahead after which
the hand is over its top without the body standing in it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from studio.engine import quaternion as quat
from studio.engine.humanoid import Skeleton
from studio.engine.library import MotionLibrary
from studio.engine.prop_motion import SET_DOWN, SUPPORT_MARGIN_M, release_point
from studio.engine.props import PropEntry, TopSurface, UnknownPurposeError

Float = NDArray[np.float64]

WALK = "walk"
MAX_WALK_PASSES = 4
"""The farthest a character walks, in passes, to reach a surface it was told to put a prop on."""
CLEARANCE_M = 0.1
"""Room kept between a new surface's top and a prop lying on the floor."""
BODY_RADIUS_M = 0.15
"""How far the figure's body reaches out from its ground point: it must not stand in a top."""
_Y = np.array([0.0, 1.0, 0.0])


@dataclass(frozen=True)
class Floor:
    """A prop lying on the floor that a new surface must not stand over."""

    position_m: Float
    radius_m: float


@dataclass(frozen=True)
class PutOn:
    """How a put on a surface is staged.

    `animation` is the set-down motion; `walk_passes` the walk before it; `surface_at` where a
    new surface goes (None for one already placed); `release_m` where the hand lets go in the
    world; `over_top` whether that is over the surface's top (else the prop lands beside it).
    """

    animation: str
    walk_passes: int
    surface_at: Float | None
    release_m: Float
    over_top: bool


def grasp_height_m(held: PropEntry | None) -> float:
    """How high above its base a prop is held for picking up (a cup by its handle)."""
    if held is None:
        return 0.0
    try:
        return float(held.site(held.grasp("pick_up").site)[1])
    except UnknownPurposeError:
        return 0.0


def set_down_motion(library: MotionLibrary, skeleton: Skeleton, hand_height_m: float) -> str:
    """The set-down motion of the library whose hand lets go nearest `hand_height_m`."""
    names = [n for n in SET_DOWN if n in library]
    return min(names, key=lambda n: abs(release_point(library[n], skeleton)[1] - hand_height_m))


def _turn(heading_deg: float) -> Float:
    return quat.from_axis_angle(_Y, math.radians(heading_deg))


def _depth_ahead(top: TopSurface, forward: Float) -> float:
    """Half the top's extent along the horizontal direction `forward` (an unturned prop)."""
    return float(abs(forward[0]) * top.half_m[0] + abs(forward[2]) * top.half_m[1])


def stage_put_on(
    *,
    ground_m: Float,
    heading_deg: float,
    surface: PropEntry,
    surface_at: Float | None,
    held: PropEntry | None,
    floor: list[Floor],
    library: MotionLibrary,
    skeleton: Skeleton,
) -> PutOn:
    """Stage putting `held` on `surface` (at `surface_at`, or new) for a character standing on
    `ground_m` facing `heading_deg`."""
    top = surface.top_surface()
    assert top is not None  # the caller only puts props on surfaces with a top
    base = 0.0 if surface_at is None else float(surface_at[1])
    animation = set_down_motion(library, skeleton, base + top.height_m + grasp_height_m(held))
    turn = _turn(heading_deg)
    forward = quat.rotate(turn, np.array([0.0, 0.0, 1.0]))
    reach = quat.rotate(turn, release_point(library[animation], skeleton))
    stride = float(np.linalg.norm(library[WALK].advance_m)) if WALK in library else 0.0
    inset = held.base_radius_m if held is not None else 0.0
    if surface_at is None:
        return _new_surface(ground_m, forward, reach, stride, top, surface, inset, floor, animation)
    return _placed_surface(ground_m, forward, reach, stride, top, surface_at, animation)


def _new_surface(
    ground: Float,
    forward: Float,
    reach: Float,
    stride: float,
    top: TopSurface,
    surface: PropEntry,
    inset: float,
    floor: list[Floor],
    animation: str,
) -> PutOn:
    left = np.array([forward[2], 0.0, -forward[0]])
    ahead, aside = float(np.dot(reach, forward)), float(np.dot(reach, left))
    depth = _depth_ahead(top, forward)
    room = max(depth - inset, 0.0)
    # Stand where a figure stands at it, unless the hand would then miss its top or the body
    # stand in it; the hand wins.
    nearest = max(ahead - room, depth + BODY_RADIUS_M)
    distance = min(max(abs(float(surface.site("x_front")[2])), nearest), ahead + room)
    # A top too narrow to reach out to the hand at the side (a box) moves over under it.
    room_aside = max(_depth_ahead(top, left) - inset, 0.0)
    shift = math.copysign(max(abs(aside) - room_aside, 0.0), aside)
    passes = 0
    for passes in range(MAX_WALK_PASSES + 1):
        centre = ground + forward * (distance + passes * stride) + left * shift
        if not any(top.covers(f.position_m - centre, f.radius_m + CLEARANCE_M) for f in floor):
            break
    stand = ground + forward * passes * stride
    release = stand + reach
    return PutOn(animation, passes, centre, release, top.covers(release - centre))


def _placed_surface(
    ground: Float,
    forward: Float,
    reach: Float,
    stride: float,
    top: TopSurface,
    surface_at: Float,
    animation: str,
) -> PutOn:
    best: tuple[int, Float, bool] | None = None
    for margin in (0.0, SUPPORT_MARGIN_M):
        for passes in range(MAX_WALK_PASSES + 1 if stride > 0 else 1):
            stand = ground + forward * passes * stride
            if passes and top.covers(stand - surface_at, BODY_RADIUS_M):
                break  # walking on would go through the surface
            if top.covers(stand + reach - surface_at, margin):
                best = (passes, stand + reach, True)
                break
        if best is not None:
            break
    if best is None:
        best = (0, ground + reach, False)
    passes, release, over = best
    return PutOn(animation, passes, None, release, over)

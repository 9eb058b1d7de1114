"""Where a taking motion's hand closes, so that a prop the story has not placed yet can stand
exactly there: the cup "John picked up" from the table he walked to goes where `take` grips.
The frames, the heading that turns the handle to the hand, and the numbers for the reference
figure are in docs/motions.md ("Taking a prop from a table").
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np
from numpy.typing import ArrayLike, NDArray

from studio.engine import quaternion as quat
from studio.engine.grasp import site_transform
from studio.engine.hand_postures import posture
from studio.engine.humanoid import Skeleton, map_to_loa
from studio.engine.motion import Motion
from studio.engine.prop_motion import GRASP_EVENTS
from studio.engine.props import PropEntry, RigidTransform

Float = NDArray[np.float64]

TAKE = "take"
"""The library motion that takes a prop from a table-high top."""
PURPOSE = "pick_up"
"""The catalogue purpose whose grasp site the hand closes on (a cup's handle)."""
_PALM = np.array([1.0, 0.0, 0.0])
"""Which way the right palm faces in its hand's frame (at rest, towards the thigh: +X)."""
_Y = np.array([0.0, 1.0, 0.0])


def figure_frame(skeleton: Skeleton, ground_m: ArrayLike, heading_deg: float) -> RigidTransform:
    """The frame of a figure standing with its ground point at `ground_m` (world, m: its
    position, plus what its walks carried it) facing `heading_deg` (about +Y from +Z, turns
    included), in the world: maps points of its frame (`take_point`) to where the evaluator
    puts them."""
    turn = quat.from_axis_angle(_Y, math.radians(heading_deg))
    axis = skeleton.center("HumanoidRoot") * np.array([1.0, 0.0, 1.0])
    return RigidTransform(turn, np.asarray(ground_m, np.float64) + axis - quat.rotate(turn, axis))


def take_grip(library: Mapping[str, Motion], skeleton: Skeleton) -> RigidTransform:
    """The right grip site's frame when `take` closes its hand (its attach in `GRASP_EVENTS`),
    the motion played alone: the hand's turn and the site's position (3,) m, figure's frame."""
    motion = library[TAKE]
    action, fraction = GRASP_EVENTS[TAKE]
    if action != "attach":
        raise ValueError(f"{TAKE!r} takes nothing")
    t_s = np.array([fraction * motion.duration_s])
    rotations, translation = motion.sample(t_s)
    local = map_to_loa(motion.joints, skeleton).retarget(rotations)
    # The root as the motion moves it from where it starts (take itself keeps it still).
    root = None if translation is None else translation - motion.sample(np.zeros(1))[1]
    site = posture("grip").site_for("right")
    assert site is not None
    frame = site_transform(skeleton, skeleton.global_transforms(local, root), site)
    return RigidTransform(frame.rotation[0], frame.translation[0])


def take_point(library: Mapping[str, Motion], skeleton: Skeleton) -> Float:
    """Where `take`'s grip site closes: (3,) m in the figure's frame from its ground point (+Z
    ahead, +X its left). A prop's grasp site for "pick_up" stood there goes into the hand
    without a jump; for the built-in motion it is a cup's handle on a 0.75 m top 0.45 m ahead."""
    point: Float = take_grip(library, skeleton).translation
    return point


def take_heading_deg(library: Mapping[str, Motion], skeleton: Skeleton, entry: PropEntry) -> float:
    """The turn (degrees about +Y, from the figure's own heading: add the character's) that
    points `entry`'s "pick_up" grasp site from its origin away from the palm of `take`'s hand,
    so that the prop's body lies on the palm's side of the grip: a cup's handle faces the hand.
    """
    palm = quat.rotate(take_grip(library, skeleton).rotation, _PALM)
    site = entry.site(entry.grasp(PURPOSE).site)
    if math.hypot(site[0], site[2]) < 1e-9:
        return 0.0  # a grasp site over the origin (a ball's top) points nowhere
    # Heading h takes the prop's direction (x, z) to angle atan2(x, z) + h: put the site's
    # direction on the palm's reverse.
    toward_deg = math.degrees(math.atan2(-palm[0], -palm[2]) - math.atan2(site[0], site[2]))
    return round(math.remainder(toward_deg, 360.0), 3) + 0.0  # + 0.0: no -0.0


def take_placement(
    library: Mapping[str, Motion], skeleton: Skeleton, entry: PropEntry
) -> RigidTransform:
    """Where to stand `entry` (its frame in the figure's, from the ground point) for `take` to
    take it: turned `take_heading_deg`, its "pick_up" grasp site on `take_point`. Its base is
    then at the top `take` reaches (0.75 m for a cup on a table)."""
    turn = quat.from_axis_angle(_Y, math.radians(take_heading_deg(library, skeleton, entry)))
    site = entry.site(entry.grasp(PURPOSE).site)
    return RigidTransform(turn, take_point(library, skeleton) - quat.rotate(turn, site))

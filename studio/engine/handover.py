"""Handing a prop over: where giver and receiver stand and when the receiver starts, so that the
receive's grip meets the give's release point at the moment the give lets go. How the two
reaches are measured and what the plan gives for two reference figures: docs/motions.md
("Handing a prop over").
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from studio.engine.humanoid import Skeleton
from studio.engine.motion import Motion
from studio.engine.prop_motion import GRASP_EVENTS, grip_point

Float = NDArray[np.float64]

HANDOVER_LAG_S = 0.005
"""How long after the give lets go the receive takes hold. Events at one instant play in the
order their characters are listed, so a receiver listed first would take the prop before the
giver let go of it; a few milliseconds (well under a frame, far over the studio's time
tolerance) keep the order without a visible gap."""


@dataclass(frozen=True)
class Handover:
    """How a give and a receive fit together.

    `distance_m`: position to position, the two facing each other; `receive_offset_s`: when the receive
    clip starts after the give clip starts; `mismatch_m`: how far apart the two grip sites are
    when the prop changes hands. `release_m` and `attach_m` (3,) are the two grip sites in
    their own figure's frames.
    """

    distance_m: float
    receive_offset_s: float
    mismatch_m: float
    release_m: Float
    attach_m: Float


def event_time_s(motion: Motion, action: str) -> float:
    """When, from its start, `motion`'s hand does `action` ("attach" or "release") to its prop."""
    event = GRASP_EVENTS.get(motion.name)
    if event is None or event[0] != action:
        raise ValueError(f"{motion.name!r} does not {action} a prop")
    return event[1] * motion.duration_s


def plan_handover(
    giver: Skeleton,
    receiver: Skeleton,
    library: Mapping[str, Motion],
    give: str = "give",
    receive: str = "receive",
) -> Handover:
    """How far apart `giver` and `receiver` stand, face to face, and when the receive starts
    after the give, so the receiver's grip takes the prop where and when the giver lets go."""
    giving, receiving = library[give], library[receive]
    release_s = event_time_s(giving, "release")
    attach_s = event_time_s(receiving, "attach")
    release = grip_point(giving, giver, release_s)
    attach = grip_point(receiving, receiver, attach_s)
    # Each reach measured from the axis its figure turns about; the receiver faces back along
    # the giver's +Z, so its left (+X) is the giver's right.
    out = release - _turning_axis(giver)
    back = attach - _turning_axis(receiver)
    across_m = float(out[0] + back[0])
    height_m = float(out[1] - back[1])
    return Handover(
        distance_m=float(out[2] + back[2]),
        receive_offset_s=release_s - attach_s + HANDOVER_LAG_S,
        mismatch_m=math.hypot(across_m, height_m),
        release_m=release,
        attach_m=attach,
    )


def _turning_axis(skeleton: Skeleton) -> Float:
    """The foot (3,) of the vertical a placed figure turns about: under its HumanoidRoot centre
    (the heading turns the root there), in the figure's frame."""
    axis: Float = skeleton.center("HumanoidRoot") * np.array([1.0, 0.0, 1.0])
    return axis


def facing_place(
    position: tuple[float, float, float], heading_deg: float, distance_m: float
) -> tuple[tuple[float, float, float], float]:
    """Where a figure stands `distance_m` ahead of one at `position` facing `heading_deg` (about
    +Y from +Z), and its heading, turned back to face it."""
    heading_rad = math.radians(heading_deg)
    x, y, z = position
    ahead = (x + distance_m * math.sin(heading_rad), y, z + distance_m * math.cos(heading_rad))
    return ahead, (heading_deg + 180.0) % 360.0

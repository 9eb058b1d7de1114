"""receive: the other half of give. The right hand reaches, palm turned up, to where give lets go,
closes on what it is handed, and brings it back in front of the chest.

The meeting point is give's own release point (studio/engine/prop_motion.release_point, the give
motion built here) seen from a receiver who faces the giver: its height, and its side mirrored
(the giver's right hand is on the receiver's left). How far ahead the receiver takes it is
`REACH_AHEAD_M`; studio/engine/handover.py adds the giver's reach to it for the distance the two
stand apart.
"""

from __future__ import annotations

from collections.abc import Sequence
from functools import cache

import numpy as np

from studio.engine import quaternion as quat
from studio.engine.motion_json import motion_from_json
from studio.engine.prop_motion import GRASP_EVENTS, release_point

from .manipulation import _site_aim, give
from .poses import right_hand
from .rig import REST, SK, SPINE, Float, Pose
from .spec import Spec
from .squat import reach_turned
from .write import build

RECEIVE_S = 2.0
TAKE_S = GRASP_EVENTS["receive"][1] * RECEIVE_S
"""When the hand takes what it is handed: where the engine attaches it (1.0 s)."""
REACH_AHEAD_M = 0.34
"""How far ahead of its ground point the receiver's grip site takes the prop (m): with the lean
below, the elbow still bent."""
LEAN = (12.0, 18.0, 0.0)
"""The lumbar lean (Euler XYZ degrees) of the reach: forward, and turned to the left, which
brings the right shoulder towards a hand held out on the receiver's left."""
PALM_UP_DEG = 60.0
"""How far the open hand is turned from palm-inward towards palm-up (supination) as it reaches."""
FINGERS_AHEAD_DEG = 75.0
"""How far the fingers are swung from hanging down towards pointing ahead."""
APPROACH_M = (0.0, -0.05, -0.07)
"""Where the grip site is, relative to the meeting point, before it closes the last few cm: a
little under and short of it, so the hand comes up and onto what it is given."""
CHEST_M = (-0.08, 1.12, 0.30)
"""Where the grip site holds what it took at the end (m, ahead of the chest)."""


@cache
def meeting_point() -> tuple[float, float, float]:
    """give's release point in the receiver's frame (m, from its ground point, +Z ahead),
    `REACH_AHEAD_M` ahead: the giver's height, its side mirrored."""
    motion = motion_from_json(build(give()), "give")
    x, y, _ = (float(v) for v in release_point(motion, SK))
    return (round(-x, 4), round(y, 4), REACH_AHEAD_M)


def _turn() -> Float:
    """The receiving hand's world turn: fingers swung ahead, then the palm rolled up."""
    ahead = quat.from_axis_angle(np.array([1.0, 0.0, 0.0]), -np.deg2rad(FINGERS_AHEAD_DEG))
    up = quat.from_axis_angle(np.array([0.0, 0.0, 1.0]), np.deg2rad(PALM_UP_DEG))
    turned: Float = quat.multiply(up, ahead)
    return turned


def _arm(body: Pose, grip_m: Sequence[float]) -> Pose:
    return reach_turned(body, grip_m, _turn())


def _receive(aim: Sequence[float]) -> Spec:
    """The receive spec with the grip site aimed at `aim` from just before the take to after it;
    the hand keeps its turn from the take to the end, so what it holds does not tip."""
    lean = {"vl5": LEAN}
    near = tuple(a + d for a, d in zip(aim, APPROACH_M, strict=True))
    at, below = {**lean, **_arm(lean, aim)}, {**lean, **_arm(lean, near)}
    upright = {"vl5": (0.0, 0.0, 0.0)}
    rest = {**upright, **REST, "r_wrist": (0.0, 0.0, 0.0)}
    rest = {k: v for k, v in rest.items() if not k.startswith("l_")}
    held = {**upright, **_arm(upright, CHEST_M), **right_hand(0.6)}
    keys = [
        (0.0, {**rest, **right_hand(0.1)}),
        (0.6, {**below, **right_hand(0.0)}),
        (0.85, {**at, **right_hand(0.05)}),
        (TAKE_S - 0.03, {**at, **right_hand(0.6)}),
        (TAKE_S + 0.08, at),
        (RECEIVE_S, held),
    ]
    return Spec(
        "receive",
        "manipulation",
        RECEIVE_S,
        "once",
        repeatable=True,
        description=(
            "Reaches out with the right hand, palm up, takes what someone facing hands over,"
            " and brings it back in front of the chest."
        ),
        at2=["r_shoulder", "r_elbow", "r_wrist"],
        at1=[*SPINE, *right_hand(0)],
    ).keys(keys)


def receive() -> Spec:
    return _receive(_site_aim(_receive, meeting_point(), TAKE_S))

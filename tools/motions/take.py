"""take: reaching forward and down for a prop standing on a table-high top (a cup by its handle)
and lifting it to in front of the chest, standing; only the right arm and the lumbar spine move.

The hand arrives and leaves turned one way (`_held_turn`), the turn it holds the cup at in front
of the chest, so the cup the engine attaches upright stays upright while it is carried up.
"""

from __future__ import annotations

from collections.abc import Sequence
from functools import cache

import numpy as np

from studio.engine.prop_motion import GRASP_EVENTS
from studio.engine.sites import site_position

from .manipulation import ABOVE_M, TAKE_CURL, _between, _site_aim
from .poses import fist, right_hand
from .rig import R_ARM, REST, SK, Float, Pose
from .solve import reach
from .spec import Spec
from .squat import GRIP_SITE, hand_turn, pose_of, reach_turned

TABLE_REACH = (-0.15, 0.80, 0.42)
"""Where take's right grip site closes (m, from the ground point, +Z ahead): a cup's handle,
5 cm up, standing on a top 0.75 m high (a table's, studio/data/props.json) 0.42 m ahead, the
cup 3 cm inside the near edge of a table stood at from its x_front."""
TAKE_S = 2.0
GRASP_S = GRASP_EVENTS["take"][1] * TAKE_S
"""When take closes its hand on the prop: where the engine attaches it (1.05 s)."""
LEAN = (28.0, 18.0, 0.0)
"""The lumbar bend at the reach (Euler XYZ degrees): forward, and turned left so the right
shoulder comes forward; upright, the grip site would fall 17 cm short of TABLE_REACH."""
TABLE_WRIST = (-10.0, 0.0, 0.0)
"""The wrist at the grasp, bent a little towards the thumb (Euler XYZ degrees)."""
TABLE_SUPINATION_DEG = 45.0
"""How far the forearm turns the palm up from facing in at the grasp. Facing in, the knuckles
stand in a vertical line below the index's and the little finger's go 3 cm into the top; turned
so, they stay above it, and the hand keeps this turn up to the chest within the wrist's limits."""
CLEAR = (-0.17, 0.93, 0.28)
"""Where the grip site passes on the way (m): above the top, before the table's near edge."""
CHEST = (-0.15, 1.10, 0.37)
"""Where the grip site holds what take lifted (m): in front of the chest."""
RIGHT_REST = {j: a for j, a in REST.items() if j.startswith("r_")}
"""The right arm's rest pose: take keys no joint of the left arm."""


@cache
def _held_turn() -> Float:
    """The hand's world turn (4,) at the grasp, kept from over the top to the chest, so what it
    takes is carried as it stood: the arm reaching TABLE_REACH, supinated TABLE_SUPINATION_DEG, the
    wrist at TABLE_WRIST."""
    # The right elbow's y is pronation, mirrored: negative turns the palm up.
    elbow = (-30.0, -TABLE_SUPINATION_DEG, 0.0)
    body = {**_leaning(1.0), "r_elbow": elbow, "r_wrist": TABLE_WRIST}
    goal = np.asarray(TABLE_REACH)
    wrist = goal.copy()
    for _ in range(6):  # the reach places the wrist; move it by what the grip site misses
        arm = reach(body, "r", tuple(wrist))
        wrist = wrist + goal - site_position(SK, pose_of(arm), GRIP_SITE)[0]
    return hand_turn(arm)


def _leaning(w: float) -> Pose:
    """The right arm at rest with `w` of the lumbar LEAN (the left arm is not take's)."""
    x, y, z = (w * a for a in LEAN)
    return {**RIGHT_REST, "vl5": (x, y, z)}


def _arm(body: Pose, grip_m: Sequence[float]) -> Pose:
    """`body` with the right arm putting its grip site on `grip_m`, the hand turned `_held_turn`."""
    return {**body, **reach_turned(body, grip_m, _held_turn())}


def _take(grip_m: Sequence[float]) -> Spec:
    """take with the grip site aimed at `grip_m`, which the hand comes down onto from ABOVE_M
    over it, having passed over the table's edge at CLEAR."""
    rest = {**RIGHT_REST, "vl5": (0.0, 0.0, 0.0), "r_wrist": (0.0, 0.0, 0.0)}
    over = (grip_m[0], grip_m[1] + ABOVE_M, grip_m[2])
    at, above = _arm(_leaning(1.0), grip_m), _arm(_leaning(1.0), over)
    # Index and middle finger round the handle; the ring and little finger curl under it.
    under = {k: v for k, v in fist("r", 0.9).items() if "ring" in k or "pinky" in k}
    closed = {**right_hand(TAKE_CURL), **under}
    chest = _arm(_leaning(0.0), CHEST)
    keys = [
        (0.0, {**rest, **right_hand(0.1)}),
        (0.45, {**_arm(_leaning(0.5), CLEAR), **right_hand(0.0)}),
        (0.85, {**above, **right_hand(0.3)}),
        (GRASP_S - 0.05, {**at, **closed}),
        (GRASP_S + 0.06, at),
        (1.5, _between(at, chest, 0.45)),
        (TAKE_S, chest),
    ]
    return Spec(
        "take",
        "manipulation",
        TAKE_S,
        "once",
        repeatable=True,
        description=(
            "Reaches forward and down to a table-high top 0.42 m ahead, leaning a little, takes"
            " something standing there in the right hand (a cup by its handle), lifts it to in"
            " front of the chest."
        ),
        at2=R_ARM,
        at1=["vl5", *closed],
    ).keys(keys)


@cache
def _aim() -> tuple[float, ...]:
    """The aim that puts take's grip site on TABLE_REACH at its grasp (the wrist clamps and the
    interpolated hand shift it a few mm)."""
    return _site_aim(_take, TABLE_REACH, GRASP_S)


def take() -> Spec:
    return _take(_aim())

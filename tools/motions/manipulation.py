"""Motions that handle objects: drink, hammer, pick_up, put_down, put_on, give, push, pull and
throw."""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np

from studio.engine.motion_json import motion_from_json
from studio.engine.prop_motion import GRASP_EVENTS
from studio.engine.sites import site_position

from .poses import arm_keys, fist, legs, right_hand
from .rig import ARM2, BODY, L_ARM, REST, SK, SPINE, Float, Pose
from .solve import crouch_target, planted, reach
from .spec import Spec
from .write import build

MOUTH = (-0.04, 1.47, 0.17)


def drink() -> Spec:
    grip = right_hand(0.55)
    keys = arm_keys(
        "r",
        [
            (0.0, None, {"r_wrist": (0, 0, 0), "skullbase": (0, 0, 0), **grip}),
            (0.5, (-0.16, 1.05, 0.30), {"r_wrist": (0, 0, 0)}),
            (1.0, MOUTH, {"r_wrist": (0, 0, 15), "skullbase": (0, 0, 0)}),
            (1.6, MOUTH, {"r_wrist": (0, 0, 35), "skullbase": (-15, 0, 0)}),
            (2.0, (-0.16, 1.05, 0.30), {"r_wrist": (0, 0, 0), "skullbase": (0, 0, 0)}),
            (2.4, None, {"r_wrist": (0, 0, 0)}),
        ],
        twist=20,
    )
    return Spec(
        "drink",
        "manipulation",
        2.4,
        "once",
        repeatable=True,
        description="Lifts a cup in the right hand to the mouth, tips the head back.",
        at2=ARM2,
        at1=["skullbase", *grip],
    ).keys(keys)


def hammer() -> Spec:
    raised, struck = (-0.22, 1.52, 0.18), (-0.2, 1.02, 0.42)
    f = right_hand(1.0)
    keys = arm_keys(
        "r",
        [
            (0.0, None, {"r_wrist": (0, 0, 0), "vl5": (0, 0, 0), **f}),
            (0.4, raised, {"r_wrist": (-10, 0, -40), "vl5": (-3, 0, 0)}),
            (0.6, struck, {"r_wrist": (10, 0, 30), "vl5": (10, 0, 0)}),
            (0.9, raised, {"r_wrist": (-10, 0, -40), "vl5": (-3, 0, 0)}),
            (1.1, struck, {"r_wrist": (10, 0, 30), "vl5": (10, 0, 0)}),
            (1.6, None, {"r_wrist": (0, 0, 0), "vl5": (0, 0, 0)}),
        ],
        twist=0,
    )
    return Spec(
        "hammer",
        "action",
        1.6,
        "repeat",
        repeatable=True,
        description="Swings a hammer in the right fist down onto something in front, twice.",
        at2=ARM2,
        at1=[*SPINE, *f],
    ).keys(keys)


def _floor_reach(name: str, picking: bool) -> Spec:
    low = {
        **legs(-75, 95, 38),
        "skullbase": (-10, 0, 0),
        "l_shoulder": (-35, 0, 12),
        "l_elbow": (-30, 0, 0),
    }
    stand_p = {**legs(0, 0, 0), "skullbase": (0, 0, 0), **REST}
    floor, carry = (-0.16, 0.17, 0.42), (-0.18, 0.95, 0.28)
    open_h, grip = right_hand(0.1), right_hand(0.6)
    body_low = dict(low)
    # The reach is solved for the crouched body, so it starts from that body's pose.
    arm_low = reach(body_low, "r", crouch_target(body_low, floor))
    arm_low = {k: v for k, v in arm_low.items() if k.startswith("r_")}
    carry_p = reach({}, "r", carry, twist=10)
    if picking:
        keys = [
            (0.0, {**stand_p, **open_h}),
            (1.0, {**low, **arm_low, **open_h}),
            (1.3, grip),
            (2.4, {**stand_p, **carry_p}),
        ]
        description = "Squats, takes something from the floor in the right hand, stands holding it."
    else:
        keys = [
            (0.0, {**stand_p, **carry_p, **grip}),
            (1.1, {**low, **arm_low}),
            (1.4, open_h),
            (2.4, {**stand_p, **REST}),
        ]
        description = "Squats holding something in the right hand, sets it on the floor, stands."
    return planted(
        Spec(
            name,
            "manipulation",
            2.4,
            "once",
            repeatable=True,
            description=description,
            at2=[*BODY],
            at1=list(grip),
        ).keys(keys)
    )


def pick_up() -> Spec:
    return _floor_reach("pick_up", True)


def put_down() -> Spec:
    return _floor_reach("put_down", False)


SURFACE_REACH = (-0.16, 0.80, 0.50)
"""Where put_on's right grip site lets go (m, from the ground point it started on, +Z ahead): a
cup's handle on a table top 0.75 m high, 0.15 m beyond the near edge of a table stood at from its
x_front (studio/data/props.json)."""
SURFACE_S = 2.4
SURFACE_RELEASE_S = GRASP_EVENTS["put_on"][1] * SURFACE_S
"""When put_on opens its hand: where the engine lets the prop go (1.35 s)."""


def _grip_site(spec: Spec, t: float) -> Float:
    """Where the right grip site is at `t` as the engine plays the built motion (root included)."""
    doc = build(spec)
    motion = motion_from_json(doc, spec.name)
    rotations, translation = motion.sample(np.array([t]))
    local = SK.rest_rotations((1,))
    local[:, [SK.index(j) for j in motion.joints]] = rotations
    start = motion.sample(np.zeros(1))[1]
    root = None if translation is None or start is None else translation - start
    posed = SK.global_transforms(local, root)
    site: Float = site_position(SK, posed, "r_metacarpal_pha2_pt")[0]
    return site


def _site_reach(make: Callable[[Sequence[float]], Spec], goal: Sequence[float], t: float) -> Spec:
    """The spec `make` builds for the wrist target that puts the grip site on `goal` at `t`.

    The arm is solved for the wrist centre; the hand beyond it and the planted root shift the
    site, so the target is corrected by what the played motion misses (a few passes).
    """
    aim = np.asarray(goal, float)
    target = aim.copy()
    spec = make(tuple(target))
    for _ in range(5):
        miss = aim - _grip_site(spec, t)
        if np.linalg.norm(miss) < 2e-3:
            break
        target = target + miss
        spec = make(tuple(np.round(target, 4)))
    return spec


def _surface_reach(target: Sequence[float]) -> Spec:
    """Leans from the hips over a table-high surface and reaches the right hand to `target`."""
    low = {
        **legs(-10, 15, 20),
        "HumanoidRoot": (20, 0, 0),
        "sacroiliac": (-20, 0, 0),
        "skullbase": (-10, 0, 0),
        "l_shoulder": (-15, 0, 10),
        "l_elbow": (-20, 0, 0),
    }
    upright = {"HumanoidRoot": (0, 0, 0), "sacroiliac": (0, 0, 0)}
    stand_p = {**legs(0, 0, 0), **upright, "skullbase": (0, 0, 0), **REST}
    carry = (-0.18, 0.95, 0.28)
    open_h, grip = right_hand(0.1), right_hand(0.6)
    arm = reach(dict(low), "r", crouch_target(low, target))
    arm = {k: v for k, v in arm.items() if k.startswith("r_")}
    carry_p = reach({}, "r", carry, twist=10)
    keys = [
        (0.0, {**stand_p, **carry_p, **grip}),
        (1.0, {**low, **arm}),
        (1.15, grip),
        (SURFACE_RELEASE_S, {**low, **arm, **open_h}),
        (SURFACE_S, {**stand_p, **REST}),
    ]
    return planted(
        Spec(
            "put_on",
            "manipulation",
            SURFACE_S,
            "once",
            repeatable=True,
            description=(
                "Leans over a table-high surface in front, sets down what the right hand holds"
                " on it, straightens up."
            ),
            at2=[*BODY],
            at1=list(grip),
        ).keys(keys)
    )


def put_on() -> Spec:
    return _site_reach(_surface_reach, SURFACE_REACH, SURFACE_RELEASE_S)


def give() -> Spec:
    offer = (-0.12, 1.12, 0.50)
    keys = arm_keys(
        "r",
        [
            (0.0, None, {"r_wrist": (0, 0, 0), "vl5": (0, 0, 0), **right_hand(0.5)}),
            (0.7, offer, {"r_wrist": (0, 0, -10), "vl5": (8, 0, 0)}),
            (1.2, offer, {**right_hand(0.1)}),
            (2.0, None, {"r_wrist": (0, 0, 0), "vl5": (0, 0, 0)}),
        ],
        twist=30,
    )
    return Spec(
        "give",
        "manipulation",
        2.0,
        "once",
        repeatable=True,
        description="Holds the right hand out in front, offering, and lets go.",
        at2=ARM2,
        at1=[*SPINE, *right_hand(0)],
    ).keys(keys)


def _both_arms(
    name: str, near: float, far: float, lean: tuple[float, float], pulling: bool, description: str
) -> Spec:
    def hands(z: float, y: float) -> Pose:
        pose: Pose = {}
        for side, s in (("l", 1.0), ("r", -1.0)):
            pose.update(reach(pose, side, (s * 0.19, y, z), twist=-s * 10))
            pose[f"{side}_wrist"] = (0, 0, s * 40 if not pulling else 0)
        return pose

    rest = {**REST, "l_wrist": (0, 0, 0), "r_wrist": (0, 0, 0), "vl5": (0, 0, 0)}
    first, second = (near, far) if not pulling else (far, near)
    keys = [
        (0.0, rest),
        (0.45, {**hands(first, 1.22), "vl5": (lean[0], 0, 0)}),
        (1.0, {**hands(second, 1.2), "vl5": (lean[1], 0, 0)}),
        (1.3, {**hands(second, 1.2), "vl5": (lean[1], 0, 0)}),
        (1.8, rest),
    ]
    if pulling:
        for _, pose in keys[1:4]:
            pose.update(fist("r", 0.9) | fist("l", 0.9))
    return Spec(
        name,
        "manipulation",
        1.8,
        "once",
        repeatable=True,
        description=description,
        at2=ARM2,
        at1=[*L_ARM, *SPINE],
    ).keys(keys)


def push() -> Spec:
    return _both_arms(
        "push",
        0.22,
        0.50,
        (2, 12),
        False,
        "Pushes something away with both hands at chest height, leaning in.",
    )


def pull() -> Spec:
    return _both_arms(
        "pull",
        0.20,
        0.50,
        (8, -8),
        True,
        "Grips something in front with both fists and pulls it in, leaning back.",
    )


def throw() -> Spec:
    f = right_hand(0.6)
    keys = [
        (0.0, {**REST, "r_wrist": (0, 0, 0), "vl5": (0, 0, 0), "l_elbow": REST["l_elbow"], **f}),
        (
            0.6,
            {
                "r_shoulder": (-120, 20, -85),
                "r_elbow": (-95, 0, 0),
                "r_wrist": (0, 0, -30),
                "vl5": (-6, -25, 0),
                "l_shoulder": (-70, 0, 15),
                "l_elbow": (-20, 0, 0),
            },
        ),
        (
            0.85,
            {
                "r_shoulder": (-100, 0, -25),
                "r_elbow": (-20, 0, 0),
                "r_wrist": (0, 0, 20),
                "vl5": (10, 15, 0),
                "l_shoulder": (-10, 0, 15),
                "l_elbow": (-40, 0, 0),
                **right_hand(0),
            },
        ),
        (1.1, {"r_shoulder": (-40, 0, 8), "r_elbow": (-15, 0, 0), "vl5": (20, 20, 0)}),
        (1.7, {**REST, "r_wrist": (0, 0, 0), "vl5": (0, 0, 0), "l_elbow": REST["l_elbow"]}),
    ]
    return Spec(
        "throw",
        "action",
        1.7,
        "once",
        repeatable=True,
        description="Winds the right arm back over the shoulder and throws overarm.",
        at2=ARM2,
        at1=[*SPINE, *L_ARM, *f],
    ).keys(keys)

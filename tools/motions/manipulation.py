"""Motions that handle objects: drink, hammer, pick_up, put_down, put_on, give, push, pull and
throw."""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from functools import cache

import numpy as np

from studio.engine import quaternion as quat
from studio.engine.motion_json import motion_from_json
from studio.engine.prop_motion import GRASP_EVENTS
from studio.engine.props import RigidTransform, catalogue
from studio.engine.sites import NEAR_DISTANCE_M, site_position

from .poses import arm_keys, fist, legs, right_hand
from .rig import ARM2, BODY, L_ARM, REST, SK, SPINE, Float, Pose
from .solve import crouch_target, planted, reach
from .spec import Spec
from .squat import hand_turn, look_at, open_knees, open_knees_keyed, pose_of, reach_turned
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


def _floor_grasp() -> tuple[float, float, float]:
    """Where the right grip site takes a cup from the floor (m, from the ground point, +Z ahead):
    the cup's pick_up grasp site (its handle, studio/data/props.json) with the cup stood
    NEAR_DISTANCE_M ahead, its user side turned to the figure, as the composer places it."""
    cup = catalogue()["cup"]
    side = cup.site(cup.user_side)
    turn = quat.from_axis_angle(np.array([0.0, 1.0, 0.0]), math.pi - math.atan2(side[0], side[2]))
    placed = RigidTransform(turn, np.array([0.0, 0.0, NEAR_DISTANCE_M]))
    x, y, z = (round(float(v), 4) for v in placed.apply(cup.site(cup.grasp("pick_up").site)))
    return (x, y, z)


FLOOR_REACH = _floor_grasp()
FLOOR_S = 2.4
PICK_S = GRASP_EVENTS["pick_up"][1] * FLOOR_S
"""When pick_up closes its hand on the prop: where the engine attaches it (1.32 s)."""
PUT_S = GRASP_EVENTS["put_down"][1] * FLOOR_S
"""When put_down lets the prop go (1.44 s)."""
CARRY = (-0.18, 0.95, 0.28)
"""Where the right wrist holds what pick_up took (m): the start of put_down and put_on."""
CROUCH_LEGS = (-92.0, 115.0, 28.0)
"""The crouch's hip flexion, knee flexion and knees' turn outward (degrees, see open_knees)."""
CROUCH_TRUNK = {"HumanoidRoot": (32.0, 0.0, 0.0), "sacroiliac": (-25.0, 0.0, 0.0)}
"""The crouch's root pitched forward (the trunk leans with it) and its pelvis tipped back on
it, nearly level: the hips can flex far enough for the thighs to come up towards level."""
CROUCH_VL5 = (62.0, 22.0, 0.0)
"""The lumbar bend of the crouch, turned to the left: the right shoulder comes forward and
down, within reach of a cup 0.6 m ahead with the elbow still bent."""
LEFT_HANG = (0.03, -0.45, 0.12)
"""Where the crouch's left wrist hangs from the left shoulder (m): in front of the left knee."""
GRASP_TIP = (18.0, 0.0, 18.0)
"""How far (Euler XYZ degrees, world) the hand at the floor is tipped from its carrying turn.
Held as it carries, its fingers would go 4 cm into the floor; tipped, they clear it, and what
it takes is carried tilted by about 25°."""
TAKE_CURL = 0.75
"""How far the fingers close on the handle (1: a fist); the ring and little finger, under it,
curl further, off the floor."""
ABOVE_M = 0.07
"""How high over the grasp point the hand comes down from, and goes back up to."""


@cache
def _crouch() -> Pose:
    """The squat both floor reaches bottom out in, the right arm not yet placed: knees open so
    the trunk leans down between them, feet flat, the centre of mass over the feet, the left
    arm hanging in front of the left knee, the eyes on the grasp point."""
    body = open_knees(dict(CROUCH_TRUNK), *CROUCH_LEGS)
    body["vl5"] = CROUCH_VL5
    shoulder = pose_of(body).joint_positions[0, SK.index("l_shoulder")]
    body.update(reach(body, "l", crouch_target(body, shoulder + np.array(LEFT_HANG))))
    body["skullbase"] = look_at(body, FLOOR_REACH)
    return body


@cache
def _carry() -> Pose:
    """The right arm holding at CARRY: where pick_up ends and put_down and put_on start."""
    return reach({}, "r", CARRY, twist=10)


def _crouched_arm(grip_m: Sequence[float]) -> Pose:
    """The right arm of the crouch with its grip site on `grip_m`, the hand tipped GRASP_TIP
    from how it carries."""
    carrying = hand_turn({**_carry(), "r_wrist": (0.0, 0.0, 0.0)})
    tip = quat.from_euler(np.array(GRASP_TIP), "XYZ")
    return reach_turned(_crouch(), grip_m, quat.multiply(tip, carrying))


def _between(a: Pose, b: Pose, w: float) -> Pose:
    """The pose `w` of the way from `a` to `b` (the same joints), angle by angle."""
    return {j: _part(p, b[j], w) for j, p in a.items()}


def _part(a: Sequence[float], b: Sequence[float], w: float) -> tuple[float, float, float]:
    x, y, z = (p + w * (q - p) for p, q in zip(a, b, strict=True))
    return (x, y, z)


Keys = list[tuple[float, Pose, tuple[float, float, float]]]
"""Key poses with the (hip, knee, swivel) of their legs (see open_knees_keyed)."""


def _pick_keys(stand: Pose, at: Pose, above: Pose, take: Pose, carried: Pose) -> Keys:
    """Down to half-open over the handle, onto it closing, held round the grasp, up carrying;
    a key part way up keeps the rise at an even pace (the cup moves under 2.5 cm a frame)."""
    up, down = (0.0, 0.0, 0.0), CROUCH_LEGS
    return [
        (0.0, {**stand, **right_hand(0.1)}, up),
        (0.95, {**above, **right_hand(0.3)}, down),
        (PICK_S - 0.05, {**at, **take}, down),
        (PICK_S + 0.06, at, down),
        (1.89, _between({**at, **take}, carried, 0.42), _part(down, up, 0.42)),
        (FLOOR_S, carried, up),
    ]


def _put_keys(stand: Pose, at: Pose, above: Pose, take: Pose, carried: Pose) -> Keys:
    """A moment still, down over the floor, the last few cm slowly, held round the release, the
    hand up opening, standing; a key part way down keeps the pace even."""
    up, down = (0.0, 0.0, 0.0), CROUCH_LEGS
    lowered = {**above, **take}
    return [
        (0.0, carried, up),
        (0.15, carried, up),
        (0.75, _between(carried, lowered, 0.62), _part(up, down, 0.62)),
        (1.2, lowered, down),
        (PUT_S - 0.06, at, down),
        (PUT_S + 0.05, at, down),
        (PUT_S + 0.3, {**above, **right_hand(0.3)}, down),
        (FLOOR_S, {**stand, **REST, **right_hand(0.1)}, up),
    ]


def _floor_reach(picking: bool, grip_m: Sequence[float]) -> Spec:
    """pick_up (`picking`) or put_down, crouched with the right grip site aimed at `grip_m`,
    which the hand comes down onto from ABOVE_M over it."""
    upright = {"HumanoidRoot": (0, 0, 0), "sacroiliac": (0, 0, 0), "r_wrist": (0, 0, 0)}
    stand = {**legs(0, 0, 0), **upright, "skullbase": (0, 0, 0), **REST}
    at = {**_crouch(), **_crouched_arm(grip_m)}
    over = (grip_m[0], grip_m[1] + ABOVE_M, grip_m[2])
    above = {**_crouch(), **_crouched_arm(over)}
    # Index and middle finger round the handle; the ring and little finger curl under it.
    under = {k: v for k, v in fist("r", 0.9).items() if "ring" in k or "pinky" in k}
    take, grip = {**right_hand(TAKE_CURL), **under}, right_hand(0.6)
    carried = {**stand, **_carry(), **grip}
    if picking:
        keys = _pick_keys(stand, at, above, take, carried)
        description = (
            "Squats, knees apart, and takes something from the floor 0.6 m ahead in the right"
            " hand (a cup by its handle), stands holding it."
        )
    else:
        keys = _put_keys(stand, at, above, take, carried)
        description = (
            "Squats holding something in the right hand, sets it on the floor 0.6 m ahead"
            " (where pick_up takes it from), stands."
        )
    spec = Spec(
        "pick_up" if picking else "put_down",
        "manipulation",
        FLOOR_S,
        "once",
        repeatable=True,
        description=description,
        at2=[*BODY],
        at1=list(grip),
    ).keys([(t, pose) for t, pose, _ in keys])
    return planted(open_knees_keyed(spec, [(t, knees) for t, _, knees in keys]))


@cache
def _floor_aim() -> tuple[float, ...]:
    """The aim that puts pick_up's grip site on FLOOR_REACH at its grasp; put_down shares it, so
    a cup taken from the floor goes back down where it stood, as it stood."""
    return _site_aim(lambda aim: _floor_reach(True, aim), FLOOR_REACH, PICK_S)


def pick_up() -> Spec:
    return _floor_reach(True, _floor_aim())


def put_down() -> Spec:
    return _floor_reach(False, _floor_aim())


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


def _site_aim(
    make: Callable[[Sequence[float]], Spec], goal: Sequence[float], t: float
) -> tuple[float, ...]:
    """The target for which `make` builds a spec whose grip site is on `goal` at `t`.

    The arm is solved for where its target says (put_on: the wrist centre); the hand beyond it
    and the planted root shift the site, so the target is corrected by what the played motion
    misses (a few passes).
    """
    aim = np.asarray(goal, float)
    target = aim.copy()
    used: tuple[float, ...] = tuple(target)
    spec = make(used)
    for _ in range(5):
        miss = aim - _grip_site(spec, t)
        if np.linalg.norm(miss) < 2e-3:
            break
        target = target + miss
        used = tuple(np.round(target, 4))
        spec = make(used)
    return used


def _site_reach(make: Callable[[Sequence[float]], Spec], goal: Sequence[float], t: float) -> Spec:
    """The spec `make` builds for the wrist target that puts the grip site on `goal` at `t`."""
    return make(_site_aim(make, goal, t))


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

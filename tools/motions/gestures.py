"""Arm gestures: wave, point, scratch_head, clap and knock."""

from __future__ import annotations

from .poses import arm_keys, fist, right_hand
from .rig import ARM2, L_ARM, R_ARM, REST, Pose
from .solve import reach
from .spec import Spec


def wave() -> Spec:
    up = (-90.0, 30.0, -90.0)  # abducted, turned out: the elbow hinge points forward

    def at(elbow: float) -> Pose:
        return {"r_shoulder": up, "r_elbow": (elbow, 0, 0), "r_wrist": (0, 0, -10)}

    keys = [
        (0.0, {"r_shoulder": REST["r_shoulder"], "r_elbow": REST["r_elbow"], "r_wrist": (0, 0, 0)}),
        (0.35, at(-60)),
        (0.5, at(-35)),
        (0.68, at(-95)),
        (0.86, at(-35)),
        (1.04, at(-95)),
        (1.2, at(-60)),
        (1.5, {"r_shoulder": REST["r_shoulder"], "r_elbow": REST["r_elbow"], "r_wrist": (0, 0, 0)}),
    ]
    return Spec(
        "wave",
        "gesture",
        1.5,
        "repeat",
        repeatable=True,
        description="Raises the right hand above the head and waves the forearm side to side.",
        at2=ARM2,
    ).keys(keys)


def point() -> Spec:
    hand = {"r_index1": (0, 0, 0), "r_index2": (0, 0, 0), "r_index3": (0, 0, 0)}
    curled = fist("r", 1.0, 0.8)
    pointing = {
        **curled,
        **hand,
        "r_shoulder": (-88, 0, -6),
        "r_elbow": (-4, 0, 0),
        "r_wrist": (0, 0, 0),
    }
    rest = {
        **fist("r", 0.0, 0.0),
        "r_shoulder": REST["r_shoulder"],
        "r_elbow": REST["r_elbow"],
        "r_wrist": (0, 0, 0),
    }
    keys = [(0.0, rest), (0.5, pointing), (1.2, pointing), (1.7, rest)]
    return Spec(
        "point",
        "gesture",
        1.7,
        "once",
        repeatable=True,
        description="Points straight ahead at shoulder height with the index finger.",
        at2=ARM2,
        at1=list(curled),
    ).keys(keys)


def scratch_head() -> Spec:
    top = (-0.13, 1.72, 0.0)
    wrist_a, wrist_b = (-20, 0, 25), (-20, 0, 45)
    keys = arm_keys(
        "r",
        [
            (0.0, None, {"r_wrist": (0, 0, 0), "skullbase": (0, 0, 0), **right_hand(0)}),
            (0.6, top, {"r_wrist": wrist_a, "skullbase": (5, 0, 8), **right_hand(0.4)}),
            (0.8, top, {"r_wrist": wrist_b}),
            (1.0, top, {"r_wrist": wrist_a}),
            (1.2, top, {"r_wrist": wrist_b}),
            (1.4, top, {"r_wrist": wrist_a}),
            (2.0, None, {"r_wrist": (0, 0, 0), "skullbase": (0, 0, 0), **right_hand(0)}),
        ],
        twist=-30,
    )
    return Spec(
        "scratch_head",
        "gesture",
        2.0,
        "once",
        repeatable=True,
        description="Brings the right hand to the side of the head and scratches.",
        at2=ARM2,
        at1=["skullbase", *right_hand(0)],
    ).keys(keys)


def clap() -> Spec:
    def both(t: float, gap: float | None) -> tuple[float, Pose]:
        if gap is None:
            return t, {**REST, "l_wrist": (0, 0, 0), "r_wrist": (0, 0, 0)}
        pose: Pose = {}
        for side, s in (("l", 1.0), ("r", -1.0)):
            pose.update(reach(pose, side, (s * gap, 1.22, 0.30), twist=-s * 20))
            pose[f"{side}_wrist"] = (0, 0, s * 15)
        return t, pose

    keys = [
        both(0.0, None),
        both(0.35, 0.2),
        both(0.5, 0.035),
        both(0.68, 0.2),
        both(0.83, 0.035),
        both(1.0, 0.2),
        both(1.15, 0.035),
        both(1.6, None),
    ]
    return Spec(
        "clap",
        "gesture",
        1.6,
        "repeat",
        repeatable=True,
        description="Claps three times in front of the chest.",
        at2=[*L_ARM, *R_ARM],
    ).keys(keys)


def knock() -> Spec:
    ready, hit = (-0.16, 1.27, 0.30), (-0.16, 1.29, 0.41)
    f = right_hand(1.0)
    keys = arm_keys(
        "r",
        [
            (0.0, None, {"r_wrist": (0, 0, 0), **right_hand(0)}),
            (0.4, ready, {"r_wrist": (0, 0, -10), **f}),
            (0.55, hit, {}),
            (0.7, ready, {}),
            (0.85, hit, {}),
            (1.0, ready, {}),
            (1.15, hit, {}),
            (1.3, ready, {}),
            (1.7, None, {"r_wrist": (0, 0, 0), **right_hand(0)}),
        ],
        twist=10,
    )
    return Spec(
        "knock",
        "action",
        1.7,
        "repeat",
        repeatable=True,
        description="Knocks three times on a door in front, right fist at chest height.",
        at2=ARM2,
        at1=list(f),
    ).keys(keys)

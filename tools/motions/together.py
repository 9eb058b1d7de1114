"""Motions towards someone in front: hug, kiss and look (attending to them).

Like the feelings, they leave the legs free, so they play standing or seated.
"""

from __future__ import annotations

from .poses import fist
from .rig import L_ARM, NECK, R_ARM, REST, SPINE, Pose
from .solve import reach
from .spec import Spec

HUG_WRISTS = ((0.05, 1.22, 0.40), (-0.05, 1.22, 0.40))
"""Where the hugging wrists meet (left, right; m): round the back of someone whose chest is
about 0.35 m in front, at chest height."""
HUG_TWIST_DEG = 65.0
"""How far the upper arms turn in as they reach: the elbows go out to the sides, round."""


def hug() -> Spec:
    hold: Pose = {"vl5": (6, 0, 0), "vc4": (4, 0, 0), "skullbase": (-4, 25, 0)}
    for side, target, sign in (("l", HUG_WRISTS[0], -1.0), ("r", HUG_WRISTS[1], 1.0)):
        hold.update(reach(dict(hold), side, target, twist=sign * HUG_TWIST_DEG))
    # The hands lie flat on the other's back, a little curled round it.
    hold.update({"l_wrist": (0, 0, -20), "r_wrist": (0, 0, 20)})
    hands = {**fist("l", 0.25, 0.1), **fist("r", 0.25, 0.1)}
    # Halfway: arms forward and open, about to close round the other.
    opening: Pose = {"vl5": (3, 0, 0), "vc4": (2, 0, 0), "skullbase": (-2, 10, 0)}
    for side, sign in (("l", 1.0), ("r", -1.0)):
        opening.update(
            reach(dict(opening), side, (sign * 0.3, 1.25, 0.42), twist=-sign * HUG_TWIST_DEG)
        )
    rest = {
        **REST,
        "l_wrist": (0, 0, 0),
        "r_wrist": (0, 0, 0),
        **fist("l", 0.0, 0.0),
        **fist("r", 0.0, 0.0),
        "vl5": (0, 0, 0),
        "vc4": (0, 0, 0),
        "skullbase": (0, 0, 0),
    }
    keys = [
        (0.0, rest),
        (0.45, opening),
        (0.8, {**hold, **hands}),
        (1.8, {**hold, "vl5": (7, 0, 0)}),
        (2.1, opening),
        (2.5, rest),
    ]
    return Spec(
        "hug",
        "communication",
        2.5,
        "once",
        repeatable=True,
        description="Hugs someone standing 0.35 m in front: both arms go round them, hold, let go.",
        at2=[*L_ARM, *R_ARM],
        at1=[*SPINE, "vc4", "skullbase", *hands],
    ).keys(keys)


def kiss() -> Spec:
    lean: Pose = {
        "vl5": (16, 0, 0),
        # The neck carries the head forward; the head tips back so the face stays level.
        "vc4": (10, 0, 0),
        "vc2": (6, 0, 0),
        "skullbase": (-24, 0, 10),
    }
    rest: Pose = {"vl5": (0, 0, 0), "vc4": (0, 0, 0), "vc2": (0, 0, 0), "skullbase": (0, 0, 0)}
    keys = [(0.0, rest), (0.55, lean), (0.95, lean), (1.5, rest)]
    return Spec(
        "kiss",
        "communication",
        1.5,
        "once",
        repeatable=True,
        description="Kisses someone in front: leans in from the waist, head forward, and back.",
        at2=[*SPINE, *NECK],
    ).keys(keys)


def look() -> Spec:
    def head(up_deg: float) -> Pose:
        return {"skullbase": (-up_deg, 0, 0), "vc4": (-up_deg / 4, 0, 0), "vc2": (0, 0, 0)}

    # It ends in the attending pose: a clip longer than one pass holds it.
    keys = [(0.0, head(0)), (0.4, head(8)), (1.5, head(8))]
    return Spec(
        "look",
        "head",
        1.5,
        "once",
        repeatable=True,
        description="Looks at someone in front: lifts the head a little, eyes ahead, and holds.",
        at2=NECK,
    ).keys(keys)

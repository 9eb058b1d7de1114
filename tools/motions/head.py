"""Head motions: nod, shake_head and look_around."""

from __future__ import annotations

from .rig import NECK, SPINE, Pose
from .spec import Spec


def nod() -> Spec:
    def head(x: float) -> Pose:
        return {"skullbase": (x, 0, 0), "vc4": (x / 4, 0, 0), "vc2": (x / 4, 0, 0)}

    keys = [(0.0, head(0)), (0.2, head(18)), (0.4, head(-3)), (0.6, head(15)), (0.8, head(0))]
    return Spec(
        "nod",
        "head",
        0.8,
        "repeat",
        repeatable=True,
        description="Nods twice: chin down and back up.",
        at2=NECK,
    ).keys(keys)


def shake_head() -> Spec:
    def head(y: float) -> Pose:
        return {"skullbase": (0, y, 0), "vc4": (0, y / 5, 0), "vc2": (0, y / 5, 0)}

    keys = [(0.0, head(0)), (0.2, head(30)), (0.45, head(-30)), (0.7, head(25)), (1.0, head(0))]
    return Spec(
        "shake_head",
        "head",
        1.0,
        "repeat",
        repeatable=True,
        description="Shakes the head: turns left, right, left and back.",
        at2=NECK,
    ).keys(keys)


def look_around() -> Spec:
    def head(y: float, x: float = 0.0) -> Pose:
        return {
            "skullbase": (x, y, 0),
            "vc4": (0, y / 7, 0),
            "vc2": (0, y / 7, 0),
            "vl5": (0, y / 6, 0),
        }

    keys = [
        (0.0, head(0)),
        (1.0, head(55, -4)),
        (1.6, head(55, -4)),
        (2.6, head(-55, -4)),
        (3.2, head(-55, -4)),
        (4.0, head(0)),
    ]
    return Spec(
        "look_around",
        "head",
        4.0,
        "cycle",
        bounded=False,
        repeatable=True,
        description="Turns the head to the left, then to the right, and back.",
        at2=NECK,
        at1=SPINE,
    ).keys(keys)

"""Turning on the spot: `turn`, a step in place that a clip's `turn_deg` turns the figure with.

The motion itself does not rotate: the engine turns the whole figure by the clip's turn_deg
over the clip (docs/motions.md), and this motion gives the feet something to do meanwhile —
each foot lifts and sets down again while the weight shifts onto the other one.
"""

from __future__ import annotations

import numpy as np

from studio.engine.motion import Motion

from .curves import key_times
from .poses import legs
from .rig import CHECK_RATE_HZ, LEGS, Float
from .solve import planted_root_motion
from .spec import Spec

TURN_S = 1.0
"""One pass: the left foot steps, then the right."""


def _legs() -> dict[str, tuple[float, float, float]]:
    """Straight legs, feet flat; the spine is left to whatever else plays."""
    pose = legs(0, 0, 0)
    del pose["vl5"]
    return pose


def _lifted(side: str) -> dict[str, tuple[float, float, float]]:
    """Standing legs with one foot lifted a hand's width, the sole kept level."""
    pose = _legs()
    hip, knee = -22.0, 40.0
    pose[f"{side}_hip"] = (hip, 0, 0)
    pose[f"{side}_knee"] = (knee, 0, 0)
    pose[f"{side}_ankle"] = (-(hip + knee), 0, 0)
    # The pelvis dips a little toward the stance leg's side as the lifted side rises.
    pose["sacroiliac"] = (0, 0, 2.0 if side == "l" else -2.0)
    return pose


def _stance_root(motion: Motion) -> Float:
    """The root that keeps the standing foot planted: the right while the left steps, then
    the left (both stand at rest half-way, so the two meet there)."""
    tt = key_times(motion.duration_s, CHECK_RATE_HZ)
    right = planted_root_motion(motion, "r_ankle")
    left = planted_root_motion(motion, "l_ankle")
    return np.where((tt < 0.5 * motion.duration_s)[:, None], right, left)


def turn() -> Spec:
    standing = {**_legs(), "sacroiliac": (0, 0, 0)}
    keys = [
        (0.0, standing),
        (0.25, _lifted("l")),
        (0.5, standing),
        (0.75, _lifted("r")),
        (1.0, standing),
    ]
    spec = Spec(
        "turn",
        "locomotion",
        TURN_S,
        "repeat",
        repeatable=True,
        description=(
            "Steps in place, left foot then right, lifting each and setting it down; the "
            "clip's turn (turn_deg) turns the figure meanwhile."
        ),
        at2=["HumanoidRoot", *LEGS],
    ).keys(keys)
    spec.root = _stance_root
    return spec

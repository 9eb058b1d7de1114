"""Key pose helpers: hands, symmetric leg poses with flat feet, and arm keys that reach targets."""

from __future__ import annotations

from collections.abc import Sequence

from .rig import FINGERS, REST, Pose
from .solve import reach


def fist(side: str, curl: float = 1.0, thumb: float = 1.0) -> Pose:
    """Fingers of one hand curled (1 = a fist, 0 = open); right flexion is +z, left -z."""
    s = 1.0 if side == "r" else -1.0
    pose: Pose = {}
    for f in FINGERS:
        pose[f"{side}_{f}1"] = (0, 0, s * 80 * curl)
        pose[f"{side}_{f}2"] = (0, 0, s * 95 * curl)
        pose[f"{side}_{f}3"] = (0, 0, s * 60 * curl)
    pose[f"{side}_thumb2"] = (0, 0, s * 40 * thumb)
    pose[f"{side}_thumb3"] = (0, 0, s * 45 * thumb)
    return pose


def stand_pose(**extra: tuple[float, float, float]) -> Pose:
    pose = dict(REST)
    pose.update(extra)
    return pose


def legs(hip: float, knee: float, lean: float = 0.0, **extra: tuple[float, float, float]) -> Pose:
    """Both legs symmetric with the feet flat: the ankle undoes hip and knee."""
    pose: Pose = {}
    for s in "lr":
        pose[f"{s}_hip"] = (hip, 0, 0)
        pose[f"{s}_knee"] = (knee, 0, 0)
        pose[f"{s}_ankle"] = (-(hip + knee), 0, 0)
    pose["vl5"] = (lean, 0, 0)
    pose.update(extra)
    return pose


def right_hand(curl: float) -> Pose:
    return fist("r", curl, curl)


def arm_keys(
    side: str, targets: Sequence[tuple[float, Sequence[float] | None, Pose]], twist: float = 0.0
) -> list[tuple[float, Pose]]:
    """Keys that put one wrist at each target (None = the rest pose), plus extra joints."""
    keys = []
    for t, target, extra in targets:
        if target is None:
            pose = {
                f"{side}_shoulder": REST[f"{side}_shoulder"],
                f"{side}_elbow": REST[f"{side}_elbow"],
            }
        else:
            pose = reach(
                {f"{side}_shoulder": (0, twist, 0), f"{side}_elbow": (-30, 0, 0)},
                side,
                target,
                twist,
            )
        keys.append((t, {**pose, **extra}))
    return keys

"""CONFUCIUS' four hand postures for handling objects (Fig. 11), as finger rotations, either hand:
the right hand's from studio/data/hand_postures.json, the left one its mirror image. The file's
axes and angles, and the site each posture attaches at, are in docs/props.md ("Hand postures").
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from dataclasses import dataclass
from functools import lru_cache
from importlib import resources
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from studio.core.errors import UsageError
from studio.engine import quaternion as quat
from studio.engine.humanoid import Skeleton, reference_joints

Float = NDArray[np.float64]

HANDS = ("left", "right")
_MIRROR = np.array([1.0, -1.0, -1.0, 1.0])


class UnknownPostureError(UsageError):
    """A hand posture name the studio does not know."""


@dataclass(frozen=True)
class HandPosture:
    """A hand shape: right-hand finger joint -> local rotation (4,), and the site it holds at.

    `attach_site` is the paper's site name without its side ("metacarpal_pha2"); None for open.
    """

    name: str
    attach_site: str | None
    description: str
    rotations: Mapping[str, Float]

    def site_for(self, hand: str) -> str | None:
        """The hand's own site name ("r_metacarpal_pha2"), None if the posture holds nothing."""
        return None if self.attach_site is None else f"{_side(hand)}_{self.attach_site}"


class PostureResult(NamedTuple):
    """Local rotations (..., J, 4) with a posture applied, which joints took it, which it lacked."""

    local_rotations: Float
    applied: tuple[str, ...]
    skipped: tuple[str, ...]


def _side(hand: str) -> str:
    if hand not in HANDS:
        raise UsageError(f"a hand is 'left' or 'right', not {hand!r}")
    return hand[0]


@lru_cache(maxsize=1)
def _data() -> Mapping[str, Any]:
    text = resources.files("studio.data").joinpath("hand_postures.json").read_text("utf-8")
    data: Mapping[str, Any] = json.loads(text)
    return data


def hand_joints(hand: str) -> tuple[str, ...]:
    """The finger joints of one hand on the LOA2 reference figure, parents first."""
    region = f"{hand}_hand" if hand in HANDS else "?"
    return tuple(j.name for j in reference_joints() if j.region == region)


def _posture(name: str, raw: Mapping[str, Any]) -> HandPosture:
    joints = set(hand_joints("right"))
    rotations: dict[str, Float] = {}
    for joint, (x, y, z, angle_deg) in raw.get("joints", {}).items():
        if joint not in joints:
            raise ValueError(f"hand_postures.json: {name}: {joint!r} is not a right-hand joint")
        rotation = quat.from_axis_angle(np.array([x, y, z], float), np.deg2rad(angle_deg))
        rotation.setflags(write=False)
        rotations[joint] = rotation
    return HandPosture(name, raw.get("attach_site"), raw.get("description", ""), rotations)


@lru_cache(maxsize=1)
def postures() -> Mapping[str, HandPosture]:
    """Every posture of studio/data/hand_postures.json, by name."""
    return {name: _posture(name, raw) for name, raw in _data()["postures"].items()}


def posture(name: str) -> HandPosture:
    """A posture by its name or an alias ("point", "pincer", "push", "relaxed")."""
    key = name.strip().lower().replace(" ", "_").replace("-", "_")
    key = _data().get("aliases", {}).get(key, key)
    try:
        return postures()[key]
    except KeyError:
        known = ", ".join(postures())
        raise UnknownPostureError(f"no hand posture {name!r} (known: {known})") from None


def mirror(rotation: ArrayLike) -> Float:
    """A rotation (..., 4) reflected across the sagittal (YZ) plane: (x, y, z, w) -> (x, -y, -z, w)."""
    mirrored: Float = np.asarray(rotation, np.float64) * _MIRROR
    return mirrored


def hand_rotations(name: str, hand: str) -> dict[str, Float]:
    """Local rotation (4,) of every finger joint of `hand` in a posture (rest where it says none)."""
    side = _side(hand)
    shape = posture(name)
    result = {}
    for joint in hand_joints("right"):
        rotation = shape.rotations.get(joint, quat.identity())
        own = f"{side}{joint[1:]}"
        result[own] = rotation if side == "r" else mirror(rotation)
    return result


def apply_posture(
    skeleton: Skeleton,
    local_rotations: ArrayLike,
    name: str,
    hand: str,
    weight: ArrayLike = 1.0,
) -> PostureResult:
    """Set one hand's finger rotations (..., J, 4) to a posture, `weight` of the way from theirs.

    `weight` (...) in [0, 1] broadcasts over the frames (0 keeps them, 1 is the posture), so a
    grip can close over time. A skeleton without finger joints (LOA1) takes nothing: every
    joint is reported in `skipped`, which is not an error.
    """
    result = np.array(local_rotations, dtype=np.float64)
    weight = np.asarray(weight, np.float64)
    applied, skipped = [], []
    for joint, rotation in hand_rotations(name, hand).items():
        if not skeleton.has(joint):
            skipped.append(joint)
            continue
        j = skeleton.index(joint)
        result[..., j, :] = quat.slerp(result[..., j, :], rotation, weight)
        applied.append(joint)
    return PostureResult(result, tuple(applied), tuple(skipped))

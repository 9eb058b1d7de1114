"""The numbered hand shapes of gesticulation keys (after the Portuguese Sign Language shapes) as
finger-joint rotations, for either hand, and blends of two shapes.

studio/data/hand_shapes.json gives each shape for the right hand in the axis conventions of
studio/data/hand_postures.json (fingers 2-5 flex about +Z of the hand's rest frame); the left
hand is its mirror image across the sagittal plane, by `studio.engine.hand_postures.mirror`.
A shape lists only the joints it moves; every other finger joint of the hand is at rest.
"""

from __future__ import annotations

import json
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from functools import lru_cache
from importlib import resources
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from studio.core.errors import UsageError
from studio.engine import quaternion as quat
from studio.engine.hand_postures import HANDS, hand_joints, mirror
from studio.model.content import HandShapeKey

Float = NDArray[np.float64]
HandPose = dict[str, Float]
"""Finger joint name (of one hand) -> local rotation (..., 4)."""


class UnknownHandShapeError(UsageError):
    """A hand shape number the library does not have."""


@dataclass(frozen=True)
class HandShape:
    """One numbered shape: right-hand finger joint -> local rotation (4,)."""

    id: int
    name: str
    letter: str
    description: str
    rotations: Mapping[str, Float]


def _rotation(joint: str, parts: Sequence[Sequence[float]]) -> Float:
    """The product R1 * R2 * ... of a joint's listed [x, y, z, degrees] rotations."""
    result = quat.identity()
    for part in parts:
        if len(part) != 4:
            raise ValueError(f"hand_shapes.json: {joint}: a rotation is [x, y, z, degrees]")
        x, y, z, angle_deg = (float(v) for v in part)
        result = quat.multiply(result, quat.from_axis_angle((x, y, z), np.deg2rad(angle_deg)))
    result.setflags(write=False)
    return result


def _shape(key: str, raw: Mapping[str, Any]) -> HandShape:
    joints = set(hand_joints("right"))
    rotations: dict[str, Float] = {}
    for joint, parts in raw.get("joints", {}).items():
        if joint not in joints:
            raise ValueError(f"hand_shapes.json: shape {key}: {joint!r} is not a right-hand joint")
        rotations[joint] = _rotation(joint, parts)
    return HandShape(int(key), raw["name"], raw.get("letter", ""), raw["description"], rotations)


@lru_cache(maxsize=1)
def hand_shapes() -> Mapping[int, HandShape]:
    """Every shape of studio/data/hand_shapes.json, by number, in ascending order."""
    text = resources.files("studio.data").joinpath("hand_shapes.json").read_text("utf-8")
    raw: Mapping[str, Any] = json.loads(text)["shapes"]
    shapes = (_shape(key, value) for key, value in raw.items())
    return {s.id: s for s in sorted(shapes, key=lambda s: s.id)}


def hand_shape(shape_id: int) -> HandShape:
    """The shape numbered `shape_id`; an unknown number is a UsageError naming the known ones."""
    try:
        return hand_shapes()[shape_id]
    except KeyError:
        known = ", ".join(f"{s.id} {s.name}" for s in hand_shapes().values())
        raise UnknownHandShapeError(f"no hand shape {shape_id} (known: {known})") from None


def _check_hand(hand: str) -> str:
    if hand not in HANDS:
        raise UsageError(f"a hand is 'left' or 'right', not {hand!r}")
    return hand


def shape_pose(shape_id: int, hand: str = "right") -> HandPose:
    """Local rotation (4,) of every finger joint of `hand` in a shape (rest where it says none)."""
    side = _check_hand(hand)[0]
    shape = hand_shape(shape_id)
    pose: HandPose = {}
    for joint in hand_joints("right"):
        rotation = shape.rotations.get(joint, quat.identity())
        pose[f"{side}{joint[1:]}"] = rotation.copy() if side == "r" else mirror(rotation)
    return pose


def blend_poses(a: Mapping[str, Float], b: Mapping[str, Float], t: ArrayLike) -> HandPose:
    """Per joint slerp from pose `a` (t = 0) to pose `b` (t = 1); `t` (...) may be an array.

    Both poses must name the same joints.
    """
    if set(a) != set(b):
        raise ValueError("blending hand poses of different joints")
    return {joint: quat.slerp(a[joint], b[joint], t) for joint in a}


def blend(a: int, b: int, t: ArrayLike, hand: str = "right") -> HandPose:
    """Shape `a` blended towards shape `b` by `t` in [0, 1] (0 is `a`, 1 is `b`), per joint."""
    return blend_poses(shape_pose(a, hand), shape_pose(b, hand), t)


def key_pose(key: HandShapeKey, hand: str = "right") -> HandPose:
    """The pose a gesture's hand-shape key asks for: `shape`, mixed with `blend_shape` by `blend`.

    `blend` is how much the second shape contributes (EML's parameter of how much each shape
    contributes), clamped to [0, 1]; without a second shape the key is its shape alone.
    """
    if key.blend_shape is None:
        return shape_pose(key.shape, hand)
    return blend(key.shape, key.blend_shape, float(np.clip(key.blend, 0.0, 1.0)), hand)

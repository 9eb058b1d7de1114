"""Anatomical joint limits: each joint's allowed local rotation as a box of Euler angles.

The ranges live in studio/data/joint_limits.json (degrees, intrinsic order given there, XYZ for
every joint: R = Rx(x) * Ry(y) * Rz(z) in the parent's frame). `check_limits` decomposes sampled
rotations with `to_euler` and lists every frame where a joint leaves its box.
"""

from __future__ import annotations

import json
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from functools import lru_cache
from importlib import resources
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from studio.engine import quaternion as quat

Float = NDArray[np.float64]

_AXES = {"X": 0, "Y": 1, "Z": 2}
DEFAULT_TOLERANCE_DEG = 0.5
"""Slack for interpolation and rounding when checking sampled frames against a box."""


def to_euler(q: ArrayLike, order: str, *, degrees: bool = True) -> Float:
    """Euler angles (..., 3) of rotations q (..., 4), the inverse of `quaternion.from_euler`.

    `order` is intrinsic as BVH writes it ("XYZ" means R = Rx * Ry * Rz); angles[..., i] is
    about axis order[i]. The middle angle lies in [-90, 90] degrees, the others in
    [-180, 180]; at the middle angle's ±90 (gimbal lock) the split between the other two is
    one of many equivalent ones.
    """
    axes = order.upper()
    if len(axes) != 3 or sorted(axes) != ["X", "Y", "Z"]:
        raise ValueError(f"Euler order must name X, Y and Z once each, not {order!r}")
    m = quat.to_matrix(q)
    i, j, k = (_AXES[a] for a in axes)
    # +1 for the cyclic orders (XYZ, YZX, ZXY), -1 for the others.
    s = 1.0 if (j - i) % 3 == 1 else -1.0
    middle = np.arcsin(np.clip(s * m[..., i, k], -1.0, 1.0))
    first = np.arctan2(-s * m[..., j, k], m[..., k, k])
    last = np.arctan2(-s * m[..., i, j], m[..., i, i])
    angles = np.stack([first, middle, last], axis=-1)
    return np.rad2deg(angles) if degrees else angles


@dataclass(frozen=True)
class JointLimit:
    """The allowed box of one joint: `low_deg`/`high_deg` (3,) per axis of `order`."""

    joint: str
    order: str
    low_deg: tuple[float, float, float]
    high_deg: tuple[float, float, float]
    note: str = ""


class LimitViolation(NamedTuple):
    """One joint out of its box at one frame: the angle about `axis` and the allowed range."""

    joint: str
    frame: int
    axis: str
    angle_deg: float
    low_deg: float
    high_deg: float

    def __str__(self) -> str:
        return (
            f"{self.joint} frame {self.frame}: {self.axis} = {self.angle_deg:.1f}° "
            f"outside {self.low_deg:g}..{self.high_deg:g}°"
        )


def limits_from_json(data: Mapping[str, Any]) -> dict[str, JointLimit]:
    """Joint name -> JointLimit from the parsed joint_limits.json object."""
    default_order = str(data.get("order", "XYZ"))
    out: dict[str, JointLimit] = {}
    for name, spec in dict(data["joints"]).items():
        order = str(spec.get("order", default_order)).upper()
        ranges = [spec[axis.lower()] for axis in order]
        out[str(name)] = JointLimit(
            joint=str(name),
            order=order,
            low_deg=(float(ranges[0][0]), float(ranges[1][0]), float(ranges[2][0])),
            high_deg=(float(ranges[0][1]), float(ranges[1][1]), float(ranges[2][1])),
            note=str(spec.get("note", "")),
        )
    return out


@lru_cache(maxsize=1)
def standard_limits() -> Mapping[str, JointLimit]:
    """The studio's limits, read once from studio/data/joint_limits.json."""
    text = resources.files("studio.data").joinpath("joint_limits.json").read_text("utf-8")
    return limits_from_json(json.loads(text))


def check_limits(
    joint_names: Sequence[str],
    rotations: ArrayLike,
    limits: Mapping[str, JointLimit] | None = None,
    tolerance_deg: float = DEFAULT_TOLERANCE_DEG,
) -> list[LimitViolation]:
    """Every (joint, frame, axis) where local rotations (F, J, 4) or (J, 4) leave their box.

    `joint_names` names the J columns; joints without an entry in `limits` are not checked.
    """
    table = standard_limits() if limits is None else limits
    q = np.asarray(rotations, dtype=np.float64)
    if q.ndim == 2:
        q = q[None]
    if q.ndim != 3 or q.shape[1:] != (len(joint_names), 4):
        raise ValueError(f"expected rotations (F, {len(joint_names)}, 4), got {q.shape}")
    found: list[LimitViolation] = []
    for column, name in enumerate(joint_names):
        limit = table.get(name)
        if limit is None:
            continue
        angles = to_euler(q[:, column], limit.order)
        low = np.asarray(limit.low_deg) - tolerance_deg
        high = np.asarray(limit.high_deg) + tolerance_deg
        frames, axes = np.nonzero((angles < low) | (angles > high))
        for f, a in zip(frames.tolist(), axes.tolist(), strict=True):
            found.append(
                LimitViolation(
                    name,
                    f,
                    limit.order[a],
                    float(angles[f, a]),
                    limit.low_deg[a],
                    limit.high_deg[a],
                )
            )
    return found

"""H-Anim Sites on the body and the space sites around it (CONFUCIUS §4.3), posed or at rest.

The paper's sites as the reference figure spells them, and the space sites' distances and how
they follow the figure, are in docs/props.md ("Sites and space sites").
"""

from __future__ import annotations

from functools import lru_cache
from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from studio.core.errors import UsageError
from studio.engine import quaternion as quat
from studio.engine.humanoid import PoseResult, Skeleton, reference_data, reference_joints

Float = NDArray[np.float64]

NEAR_DISTANCE_M = 0.6
FAR_DISTANCE_M = 3.0

SPACE_SITES: dict[str, tuple[float, float, float]] = {
    "x_front": (0.0, 0.0, NEAR_DISTANCE_M),
    "x_back": (0.0, 0.0, -NEAR_DISTANCE_M),
    "x_left": (NEAR_DISTANCE_M, 0.0, 0.0),
    "x_right": (-NEAR_DISTANCE_M, 0.0, 0.0),
    "x_bottom": (0.0, 0.0, 0.0),
    "x_far_front": (0.0, 0.0, FAR_DISTANCE_M),
    "x_far_back": (0.0, 0.0, -FAR_DISTANCE_M),
    "x_far_left": (FAR_DISTANCE_M, 0.0, 0.0),
    "x_far_right": (-FAR_DISTANCE_M, 0.0, 0.0),
    "x_far_top": (0.0, FAR_DISTANCE_M, 0.0),
}
"""Space sites: offsets in metres from the ground point under the root, in the figure's axes."""

PAPER_SITES: dict[str, str] = {
    **{f"{s}_metacarpal_pha2": f"{s}_metacarpal_pha2_pt" for s in "lr"},
    **{f"{s}_metacarpal_pha5": f"{s}_metacarpal_pha5_pt" for s in "lr"},
    **{f"{s}_index_distal_tip": f"{s}_index_distal_tip" for s in "lr"},
    "skull_tip": "skull_tip",
    **{f"{s}_forefoot_tip": f"{s}_forefoot_tip" for s in "lr"},
}
"""The hand, head and foot sites CONFUCIUS uses, by the paper's name -> the figure's name."""


class UnknownSiteError(UsageError):
    """A site name that is neither an H-Anim site of the reference figure nor a space site."""


class BodySite(NamedTuple):
    """A Site of the reference figure: the joint it hangs from and where it is at rest (m)."""

    name: str
    parent: str
    position_m: tuple[float, float, float]


@lru_cache(maxsize=1)
def body_sites() -> dict[str, BodySite]:
    """Every feature-point Site of the reference figure, by its name there."""
    sites = {}
    for s in reference_data()["sites"]:
        x, y, z = (float(v) for v in s["position"])
        sites[s["name"]] = BodySite(s["name"], s["parent"], (x, y, z))
    return sites


def canonical_site_name(name: str) -> str:
    """The figure's (or the space site's) name for a name as users and the paper write it.

    Accepts "hanim_" / "hanim " prefixes, spaces for underscores and a missing "_pt" suffix:
    "hanim skull tip" -> "skull_tip", "l_metacarpal_pha2" -> "l_metacarpal_pha2_pt".
    """
    key = name.strip().replace(" ", "_")
    key = key.removeprefix("hanim_")
    if key in SPACE_SITES or key in body_sites():
        return key
    if key in PAPER_SITES:
        return PAPER_SITES[key]
    if f"{key}_pt" in body_sites():
        return f"{key}_pt"
    raise UnknownSiteError(f"no H-Anim site or space site is called {name!r}")


@lru_cache(maxsize=1)
def _reference_parents() -> dict[str, str | None]:
    return {j.name: j.parent for j in reference_joints()}


def site_parent(skeleton: Skeleton, name: str) -> str:
    """The joint of `skeleton` a body site rides on: its own, or the nearest ancestor it has."""
    parent_of = _reference_parents()
    joint: str | None = body_sites()[canonical_site_name(name)].parent
    while joint is not None and not skeleton.has(joint):
        joint = parent_of.get(joint)
    return joint if joint is not None else skeleton.names[0]


def rest_site_position(skeleton: Skeleton, name: str) -> Float:
    """Where a site (body or space) lies on the skeleton at rest, (3,) metres."""
    return site_position(skeleton, skeleton.rest_pose(), name)


def site_position(skeleton: Skeleton, pose: PoseResult, name: str) -> Float:
    """World position (..., 3) in metres of a site over the frames of a posed skeleton.

    `pose` is what `skeleton.global_transforms` returned; body sites move rigidly with their
    parent joint, space sites as the module docstring says.
    """
    key = canonical_site_name(name)
    if key in SPACE_SITES:
        return _space_site_position(skeleton, pose, key)
    site = body_sites()[key]
    joint = skeleton.index(site_parent(skeleton, key))
    offset = skeleton.rest_point(site.position_m) - skeleton.centers[joint]
    rotation = pose.global_rotations[..., joint, :]
    return pose.joint_positions[..., joint, :] + quat.rotate(rotation, offset)


def _heading(rotation: Float) -> Float:
    """Turn about +Y (..., 4) of world rotations: their yaw, with pitch and roll dropped."""
    front = quat.rotate(rotation, np.array([0.0, 0.0, 1.0]))
    left = quat.rotate(rotation, np.array([1.0, 0.0, 0.0]))
    level = np.hypot(front[..., 0], front[..., 2]) > 1e-6
    # Facing straight up or down has no front heading: take it from the figure's left instead.
    yaw = np.where(
        level, np.arctan2(front[..., 0], front[..., 2]), np.arctan2(-left[..., 2], left[..., 0])
    )
    return quat.from_axis_angle(np.array([0.0, 1.0, 0.0]), yaw)


def _space_site_position(skeleton: Skeleton, pose: PoseResult, key: str) -> Float:
    root = pose.joint_positions[..., 0, :]
    ground = root.copy()
    ground[..., 1] = skeleton.origin_m[1]
    offset = skeleton.scale * np.array(SPACE_SITES[key])
    return ground + quat.rotate(_heading(pose.global_rotations[..., 0, :]), offset)

"""Grasping props (CONFUCIUS §4.4): where the hand goes for a purpose, and props held in a hand.

A prop picked up is a `HeldProp`: it rides on a body site (a hand site, or the skull tip for a
hat) with a fixed offset, so every frame its world transform is the site's transform composed
with that offset, and its grasp site stays on the hand site. A site's frame is its parent
joint's world rotation placed at the site; at rest it is aligned with the world.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from studio.core.errors import UsageError
from studio.engine import quaternion as quat
from studio.engine.hand_postures import HandPosture, posture
from studio.engine.humanoid import PoseResult, Skeleton
from studio.engine.props import PropEntry, RigidTransform
from studio.engine.sites import SPACE_SITES, canonical_site_name, site_parent, site_position
from studio.model.project import Prop

Float = NDArray[np.float64]


class GraspTarget(NamedTuple):
    """Where a hand must be to handle a prop for a purpose, and how.

    `position` (..., 3) m is the prop's grasp site in the world; `hand_site` is the paper's
    site name without its side ("metacarpal_pha2"), the posture's attach site; `approach` is
    the prop's space site the actor stands at first.
    """

    position: Float
    posture: HandPosture
    prop_site: str
    hand_site: str
    approach: str


def grasp_target(
    entry: PropEntry, prop_transform: RigidTransform, purpose: str, posture_name: str | None = None
) -> GraspTarget:
    """The grasp site–purpose pair of `entry` for `purpose`, placed by `prop_transform` (...)."""
    pair = entry.grasp(purpose, posture_name)
    shape = posture(pair.posture)
    if shape.attach_site is None:
        raise UsageError(f"the {pair.posture} posture cannot hold a {entry.kind}")
    position = prop_transform.apply(entry.site(pair.site))
    return GraspTarget(position, shape, pair.site, shape.attach_site, pair.approach)


def site_transform(skeleton: Skeleton, pose: PoseResult, site: str) -> RigidTransform:
    """World transform (...) of a body site's frame over the frames of a posed skeleton."""
    key = canonical_site_name(site)
    if key in SPACE_SITES:
        raise UsageError(f"{site!r} is a space site around a character: nothing can be held there")
    joint = skeleton.index(site_parent(skeleton, key))
    return RigidTransform(pose.global_rotations[..., joint, :], site_position(skeleton, pose, key))


def _hand_of(site: str) -> str | None:
    if "distal_tip" in site or "metacarpal" in site:
        return {"l": "left", "r": "right"}.get(site[0])
    return None


@dataclass(frozen=True, eq=False)
class HeldProp:
    """A prop carried on a body site from a pick-up on: what evaluation applies every frame.

    `site` is the figure's site name ("r_metacarpal_pha2_pt"); `hand` is "left" or "right",
    None for a site not on a hand; `offset` is the prop's frame in the site's frame.
    """

    prop_id: str
    character: str
    hand: str | None
    site: str
    offset: RigidTransform

    def transforms(self, skeleton: Skeleton, pose: PoseResult) -> RigidTransform:
        """The prop's world transform (...) over the frames of the character's pose."""
        return site_transform(skeleton, pose, self.site).compose(self.offset)

    def positions(self, skeleton: Skeleton, pose: PoseResult) -> Float:
        """The prop's origin (..., 3) m over the frames, for `Prop.position`."""
        return self.transforms(skeleton, pose).translation


def attach(
    prop: Prop | str,
    hand_site: str,
    *,
    character: str,
    grasp_site_m: ArrayLike = (0.0, 0.0, 0.0),
    rotation: ArrayLike | None = None,
) -> HeldProp:
    """Hold `prop` at a body site so that its grasp site (prop frame, m) lies on the site.

    `rotation` (4,) is the prop's orientation in the site's frame (identity: as at rest).
    """
    site = canonical_site_name(hand_site)
    if site in SPACE_SITES:
        raise UsageError(
            f"{hand_site!r} is a space site around a character: nothing can be held there"
        )
    turn = quat.identity() if rotation is None else quat.normalize(rotation)
    offset = RigidTransform(turn, -quat.rotate(turn, grasp_site_m))
    prop_id = prop if isinstance(prop, str) else prop.id
    return HeldProp(prop_id, character, _hand_of(site), site, offset)


def pick_up(
    prop: Prop,
    entry: PropEntry,
    prop_transform: RigidTransform,
    skeleton: Skeleton,
    pose: PoseResult,
    *,
    character: str,
    hand: str,
    purpose: str = "pick_up",
) -> HeldProp:
    """Take `prop` into `hand` at the frame `pose` (one frame), keeping its turn relative to it.

    The posture of `entry`'s pair for `purpose` chooses the hand site; from this frame on the
    prop's grasp site stays on that site and the prop turns with the hand.
    """
    target = grasp_target(entry, prop_transform, purpose)
    site = target.posture.site_for(hand)
    assert site is not None  # grasp_target refuses postures that hold nothing
    here = site_transform(skeleton, pose, site)
    relative = quat.multiply(quat.conjugate(here.rotation), prop_transform.rotation)
    return attach(
        prop,
        site,
        character=character,
        grasp_site_m=entry.site(target.prop_site),
        rotation=relative,
    )

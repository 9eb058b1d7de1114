"""H-Anim humanoid skeletons (LOA1, LOA2) and their forward kinematics, vectorised with numpy.

Joint names are H-Anim 1.1's (what VRML97 H-Anim files and `studio pose --json` use); each
joint also knows its HAnim 2.0 name for X3D export. Centres are the H-Anim reference figure's,
in metres: Y up, the figure faces +Z, +X is its left, feet on y = 0. The data come from
studio/data/hanim_skeleton.json, written by tools/extract_hanim_skeleton.py.

A joint's rotation turns everything below it about the joint's `center`, and its children
inherit it, as an H-Anim Joint node does; the HumanoidRoot's `translation` moves the whole body.
"""

from __future__ import annotations

import json
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from functools import lru_cache
from importlib import resources
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from studio.core.errors import UsageError
from studio.engine import quaternion as quat

Float = NDArray[np.float64]
Index = NDArray[np.int32]

LOAS = (1, 2)


class UnknownJointError(UsageError):
    """A joint name this skeleton does not have."""


@lru_cache(maxsize=1)
def reference_data() -> Mapping[str, Any]:
    """The parsed studio/data/hanim_skeleton.json (joints of LOA2, sites, figure height)."""
    text = resources.files("studio.data").joinpath("hanim_skeleton.json").read_text("utf-8")
    data: Mapping[str, Any] = json.loads(text)
    return data


class JointSpec(NamedTuple):
    """One joint as the data file describes it; `center_m` is in the reference figure."""

    name: str
    name_2_0: str
    parent: str | None
    center_m: tuple[float, float, float]
    loa: int
    region: str


@lru_cache(maxsize=1)
def reference_joints() -> tuple[JointSpec, ...]:
    """Every LOA2 joint of the H-Anim reference figure, parents before children."""
    return tuple(
        JointSpec(
            name=j["name"],
            name_2_0=j["name_2_0"],
            parent=j["parent"],
            center_m=(float(j["center"][0]), float(j["center"][1]), float(j["center"][2])),
            loa=int(j["loa"]),
            region=j["region"],
        )
        for j in reference_data()["joints"]
    )


class PoseResult(NamedTuple):
    """Forward kinematics of F... frames: world rotations (..., J, 4), joint centres (..., J, 3) m."""

    global_rotations: Float
    joint_positions: Float


def _frozen(values: ArrayLike, dtype: type[np.generic]) -> Any:
    array = np.array(values, dtype=dtype)
    array.setflags(write=False)
    return array


@dataclass(frozen=True, eq=False)
class Skeleton:
    """An immutable joint hierarchy: names in topological order with rest centres in metres.

    `parents[j]` is the index of joint j's parent (-1 for the root) and always less than j.
    `origin_m` is the ground point under the root that `scale` was applied about, and
    `scale` the factor of the reference figure's proportions (1.0 for the standard figure).
    """

    names: tuple[str, ...]
    parents: Index
    centers: Float
    loa: int
    regions: tuple[str, ...]
    names_2_0: tuple[str, ...]
    scale: float = 1.0
    origin_m: Float = field(default_factory=lambda: _frozen(np.zeros(3), np.float64))
    _index: dict[str, int] = field(init=False, repr=False)
    _levels: tuple[Index, ...] = field(init=False, repr=False)

    def __post_init__(self) -> None:
        count = len(self.names)
        set_ = object.__setattr__
        set_(self, "parents", _frozen(self.parents, np.int32))
        set_(self, "centers", _frozen(self.centers, np.float64))
        set_(self, "origin_m", _frozen(self.origin_m, np.float64))
        if self.parents.shape != (count,) or self.centers.shape != (count, 3):
            raise ValueError("a skeleton needs one parent and one (x, y, z) centre per joint")
        if len(self.regions) != count or len(self.names_2_0) != count:
            raise ValueError("a skeleton needs one region and one HAnim 2.0 name per joint")
        if count == 0 or self.parents[0] != -1 or np.any(self.parents[1:] < 0):
            raise ValueError("a skeleton has one root, and it comes first")
        if np.any(self.parents >= np.arange(count)):
            raise ValueError("every joint's parent must come before it")
        index = {name: j for j, name in enumerate(self.names)}
        index.update((alias, j) for j, alias in enumerate(self.names_2_0))
        set_(self, "_index", index)
        depth = np.zeros(count, dtype=np.int32)
        for j in range(1, count):
            depth[j] = depth[self.parents[j]] + 1
        levels = tuple(
            _frozen(np.flatnonzero(depth == d), np.int32) for d in range(depth.max() + 1)
        )
        set_(self, "_levels", levels)

    @classmethod
    def standard(cls, loa: int, scale: float = 1.0) -> Skeleton:
        """The H-Anim reference figure at LOA1 (18 joints) or LOA2 (71), shared per (loa, scale).

        `scale` multiplies every centre about the ground point under the root, so a figure
        standing on y = 0 still does (1.1 gives a figure 10 % taller in every direction).
        """
        if loa not in LOAS:
            raise UsageError(f"H-Anim level of articulation {loa} is not available (use 1 or 2)")
        if not scale > 0.0:
            raise UsageError(f"a body scale must be positive, not {scale}")
        return _standard(loa, float(scale))

    def __len__(self) -> int:
        return len(self.names)

    @property
    def depth(self) -> int:
        """Number of levels in the tree (1 for a lone root)."""
        return len(self._levels)

    def has(self, name: str) -> bool:
        """Whether the skeleton has the joint (H-Anim 1.1 or HAnim 2.0 name)."""
        return name in self._index

    def index(self, name: str) -> int:
        """Position of a joint given by its H-Anim 1.1 or HAnim 2.0 name."""
        try:
            return self._index[name]
        except KeyError:
            raise UnknownJointError(f"the LOA{self.loa} skeleton has no joint {name!r}") from None

    def parent(self, name: str) -> str | None:
        """The parent joint's name, None for the root."""
        p = int(self.parents[self.index(name)])
        return self.names[p] if p >= 0 else None

    def children(self, name: str) -> tuple[str, ...]:
        """Names of the joints directly below `name`, in skeleton order."""
        j = self.index(name)
        return tuple(self.names[c] for c in np.flatnonzero(self.parents == j))

    def center(self, name: str) -> Float:
        """Rest centre (3,) of a joint, metres."""
        center: Float = self.centers[self.index(name)]
        return center

    def in_region(self, region: str) -> tuple[str, ...]:
        """Names of the joints of one body region ("left_hand", "spine", ...)."""
        return tuple(n for n, r in zip(self.names, self.regions, strict=True) if r == region)

    def rest_point(self, reference_m: ArrayLike) -> Float:
        """Where a point (..., 3) of the unscaled reference figure lies on this skeleton."""
        return self.origin_m + self.scale * (np.asarray(reference_m, np.float64) - self.origin_m)

    def rest_rotations(self, frames: tuple[int, ...] = ()) -> Float:
        """Identity local rotations (*frames, J, 4): the rest pose."""
        return quat.identity((*frames, len(self.names)))

    def global_transforms(
        self, local_rotations: ArrayLike, root_translation: ArrayLike | None = None
    ) -> PoseResult:
        """Forward kinematics over any leading frame axes, one numpy step per tree level.

        `local_rotations` (..., J, 4) are each joint's rotation about its own centre, in its
        parent's frame; `root_translation` (..., 3) metres is the HumanoidRoot's `translation`
        field (zero at rest). Returns world rotations (..., J, 4) and the world positions of
        the joint centres (..., J, 3) in metres.
        """
        local = np.asarray(local_rotations, dtype=np.float64)
        if local.shape[-2:] != (len(self.names), 4):
            raise ValueError(f"expected rotations (..., {len(self.names)}, 4), got {local.shape}")
        frames = local.shape[:-2]
        shift = np.zeros(3) if root_translation is None else np.asarray(root_translation, float)
        # Joint-major copies (J, ..., 4): each level's gathers then read contiguous blocks.
        local_j = np.ascontiguousarray(np.moveaxis(local, -2, 0))
        rotations = np.empty_like(local_j)
        positions = np.empty((len(self.names), *frames, 3), dtype=np.float64)
        rotations[0] = local_j[0]
        positions[0] = self.centers[0] + np.broadcast_to(shift, (*frames, 3))
        offsets = self.centers - self.centers[np.maximum(self.parents, 0)]
        extra = (None,) * len(frames)
        for level in self._levels[1:]:
            parent = self.parents[level]
            parent_rotation = rotations[parent]
            rotations[level] = quat.multiply(parent_rotation, local_j[level])
            step = offsets[level][(slice(None), *extra, slice(None))]
            positions[level] = positions[parent] + quat.rotate(parent_rotation, step)
        return PoseResult(np.moveaxis(rotations, 0, -2), np.moveaxis(positions, 0, -2))

    def rest_pose(self) -> PoseResult:
        """Forward kinematics of the rest pose: identity rotations, centres where they rest."""
        return self.global_transforms(self.rest_rotations())


def from_joint_specs(joints: Sequence[JointSpec], loa: int, scale: float = 1.0) -> Skeleton:
    """A skeleton of the given joints (parents before children), scaled about the root's foot."""
    names = tuple(j.name for j in joints)
    position = {name: i for i, name in enumerate(names)}
    parents = [position[j.parent] if j.parent is not None else -1 for j in joints]
    centers = np.array([j.center_m for j in joints], dtype=np.float64)
    origin = np.array([centers[0, 0], 0.0, centers[0, 2]])
    return Skeleton(
        names=names,
        parents=np.array(parents, dtype=np.int32),
        centers=origin + scale * (centers - origin),
        loa=loa,
        regions=tuple(j.region for j in joints),
        names_2_0=tuple(j.name_2_0 for j in joints),
        scale=scale,
        origin_m=origin,
    )


@lru_cache(maxsize=32)
def _standard(loa: int, scale: float) -> Skeleton:
    kept = [j for j in reference_joints() if j.loa <= loa]
    names = {j.name for j in kept}
    parent_of = {j.name: j.parent for j in reference_joints()}

    def nearest_kept(name: str | None) -> str | None:
        while name is not None and name not in names:
            name = parent_of[name]
        return name

    specs = [j._replace(parent=nearest_kept(j.parent)) for j in kept]
    return from_joint_specs(specs, loa, scale)


@dataclass(frozen=True, eq=False)
class LoaMapping:
    """How an animation's joints land on a skeleton; joints it lacks are skipped.

    This is the paper's dummy-joint rule (CONFUCIUS §4): an LOA2 animation plays on an LOA1
    body, the finger and extra spine joints simply having no effect.
    """

    source_names: tuple[str, ...]
    target_index: Index
    skipped: tuple[str, ...]
    joint_count: int

    def retarget(self, local_rotations: ArrayLike) -> Float:
        """Rotations (..., N, 4) in the animation's joint order -> (..., J, 4) of the skeleton.

        Skipped joints are dropped; skeleton joints the animation does not drive stay at rest.
        """
        source = np.asarray(local_rotations, dtype=np.float64)
        if source.shape[-2] != len(self.source_names):
            raise ValueError(f"expected {len(self.source_names)} joints, got {source.shape[-2]}")
        target = quat.identity((*source.shape[:-2], self.joint_count))
        used = self.target_index >= 0
        target[..., self.target_index[used], :] = source[..., used, :]
        return target


def map_to_loa(names: Iterable[str], skeleton: Skeleton) -> LoaMapping:
    """Match an animation's joint names (1.1 or 2.0) to a skeleton's, noting those it lacks."""
    source = tuple(names)
    index = np.array([skeleton.index(n) if skeleton.has(n) else -1 for n in source], np.int32)
    index.setflags(write=False)
    skipped = tuple(n for n, i in zip(source, index, strict=True) if i < 0)
    return LoaMapping(source, index, skipped, len(skeleton))

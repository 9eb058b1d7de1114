"""Retarget motion capture (BVH's joints, OFFSETs and per-frame rotations) onto the H-Anim
skeleton, so that every mapped bone points the same way in the world as the performer's did;
anything shaped like `MotionSource` can be retargeted. The method, unmapped joints, units and
axes: docs/motions.md ("Retargeting motion capture").
"""

from __future__ import annotations

import itertools
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Protocol

import numpy as np
from numpy.typing import NDArray

from studio.core.errors import UsageError
from studio.engine import quaternion as quat
from studio.engine.humanoid import Skeleton

Float = NDArray[np.float64]
Index = NDArray[np.int32]

# CMU's mocap database (the ASF-derived BVH files): "Left" is the performer's left.
CMU_TO_HANIM: Mapping[str, str] = {
    "Hips": "HumanoidRoot",
    "LowerBack": "vl5",
    "Spine": "vt10",
    "Spine1": "vt1",
    "Neck": "vc4",
    "Neck1": "vc2",
    "Head": "skullbase",
    **{
        f"{side}{bvh}": f"{s}_{hanim}"
        for side, s in (("Left", "l"), ("Right", "r"))
        for bvh, hanim in (
            ("Shoulder", "sternoclavicular"),
            ("Arm", "shoulder"),
            ("ForeArm", "elbow"),
            ("Hand", "wrist"),
            ("UpLeg", "hip"),
            ("Leg", "knee"),
            ("Foot", "ankle"),
            ("ToeBase", "midtarsal"),  # the ball of the foot: HAnim 2.0's metatarsophalangeal
        )
    },
}

# Mixamo's rig, after its `mixamorig:` prefix is stripped; shoulders hang from Spine2.
MIXAMO_TO_HANIM: Mapping[str, str] = {
    **{k: v for k, v in CMU_TO_HANIM.items() if k not in ("LowerBack", "Spine", "Spine1", "Neck1")},
    "Spine": "vl5",
    "Spine1": "vt10",
    "Spine2": "vt1",
}

NAMINGS: Mapping[str, Mapping[str, str]] = {"CMU": CMU_TO_HANIM, "Mixamo": MIXAMO_TO_HANIM}

# Joints along each H-Anim chain, root end first: a joint's bone aims at the next mapped one.
_SPINE = ("vl5", "vl3", "vl1", "vt10", "vt6", "vt1", "vc4", "vc2", "skullbase")
_CHAINS: tuple[tuple[str, ...], ...] = (
    _SPINE,
    *(
        tuple(f"{s}_{j}" for j in chain)
        for s in "lr"
        for chain in (
            ("sternoclavicular", "acromioclavicular", "shoulder", "elbow", "wrist"),
            ("hip", "knee", "ankle", "subtalar", "midtarsal", "metatarsal"),
        )
    ),
)
_UP = np.array([0.0, 1.0, 0.0])
_SHORT = 1e-9


class MotionSource(Protocol):
    """A motion-capture clip: a joint tree with rest OFFSETs and rotations for every frame."""

    @property
    def name(self) -> str: ...
    @property
    def frame_time_s(self) -> float: ...
    @property
    def joint_names(self) -> tuple[str, ...]: ...
    @property
    def parents(self) -> Index: ...
    @property
    def offsets(self) -> Float: ...
    def local_rotations(self) -> Float: ...
    def root_positions(self) -> Float: ...


@dataclass(frozen=True, eq=False)
class RetargetedMotion:
    """H-Anim motion: local rotations (F, J, 4) of `joints` (H-Anim 1.1 names, a skeleton's
    order) and the HumanoidRoot's `translation` (F, 3) in metres, zero at rest."""

    name: str
    frame_time_s: float
    joints: list[str]
    rotations: Float
    root_translation: Float
    warnings: tuple[str, ...] = ()

    @property
    def frame_count(self) -> int:
        return int(self.rotations.shape[0])


def short_name(name: str) -> str:
    """A BVH joint name without a `prefix:` (Mixamo's `mixamorig:Hips` -> `Hips`)."""
    return name.rsplit(":", 1)[-1].strip()


def guess_naming(names: Sequence[str]) -> str:
    """The naming ("CMU" or "Mixamo") whose table knows most of these joint names."""
    short = {short_name(n) for n in names}
    return max(NAMINGS, key=lambda k: (len(short & NAMINGS[k].keys()), k == "CMU"))


def joint_mapping(
    names: Sequence[str], skeleton: Skeleton, table: Mapping[str, str]
) -> tuple[dict[int, int], list[str]]:
    """H-Anim joint index -> BVH joint index, and a warning per BVH joint left out.

    The BVH ROOT always drives HumanoidRoot, whatever it is called.
    """
    mapping: dict[int, int] = {0: 0}
    warnings: list[str] = []
    for b, name in enumerate(names[1:], start=1):
        target = table.get(short_name(name))
        if target is None:
            warnings.append(f"BVH joint {name!r} has no H-Anim counterpart")
        elif not skeleton.has(target):
            warnings.append(f"BVH joint {name!r} maps to {target}, which LOA{skeleton.loa} lacks")
        elif (h := skeleton.index(target)) in mapping:
            warnings.append(f"BVH joint {name!r} maps to {target}, already driven")
        else:
            mapping[h] = b
    return mapping, warnings


def _arc(a: Float, b: Float) -> Float:
    """The shortest rotation taking direction a (3,) onto direction b (3,)."""
    a = a / np.linalg.norm(a)
    b = b / np.linalg.norm(b)
    axis = np.cross(a, b)
    if np.linalg.norm(axis) < 1e-9 and np.dot(a, b) < 0.0:
        axis = np.cross(a, [1.0, 0.0, 0.0] if abs(a[0]) < 0.9 else [0.0, 0.0, 1.0])
    return quat.from_axis_angle(axis, np.arctan2(np.linalg.norm(np.cross(a, b)), np.dot(a, b)))


def _frame_alignment(side_h: Float, side_b: Float) -> Float:
    """Rotation taking the H-Anim left-right axis onto the BVH one, keeping Y as up."""
    flat_h = side_h - np.dot(side_h, _UP) * _UP
    flat_b = side_b - np.dot(side_b, _UP) * _UP
    if min(np.linalg.norm(flat_h), np.linalg.norm(flat_b)) < _SHORT:
        return quat.identity()
    return _arc(flat_h, flat_b)


def _bvh_rest_positions(parents: Index, offsets: Float) -> Float:
    positions = np.zeros_like(offsets)
    for j in range(1, len(parents)):
        positions[j] = positions[parents[j]] + offsets[j]
    return positions


def _bvh_forward(local: Float, parents: Index, offsets: Float) -> tuple[Float, Float]:
    """World rotations (F, J, 4) and positions relative to the root (F, J, 3) of BVH frames."""
    world = np.empty_like(local)
    positions = np.zeros((*local.shape[:2], 3))
    world[:, 0] = local[:, 0]
    for j in range(1, len(parents)):
        p = parents[j]
        world[:, j] = quat.multiply(world[:, p], local[:, j])
        positions[:, j] = positions[:, p] + quat.rotate(world[:, p], offsets[j])
    return world, positions


def _is_below(parents: Index, joint: int, ancestor: int) -> bool:
    while joint > ancestor:
        joint = int(parents[joint])
    return joint == ancestor


def _alignments(
    skeleton: Skeleton, mapping: Mapping[int, int], parents: Index, rest_b: Float
) -> dict[int, Float]:
    """A_h for every mapped H-Anim joint h (see the module docstring)."""
    left, right = (skeleton.index(n) if skeleton.has(n) else -1 for n in ("l_hip", "r_hip"))
    aligned: dict[int, Float] = {0: quat.identity()}
    if left in mapping and right in mapping:
        side_b = rest_b[mapping[left]] - rest_b[mapping[right]]
        aligned[0] = _frame_alignment(skeleton.centers[left] - skeleton.centers[right], side_b)
    successors = {c[i]: c[i + 1 :] for c in _CHAINS for i in range(len(c))}
    for h in sorted(mapping):
        if h == 0:
            continue
        b = mapping[h]
        alignment = None
        for name in successors.get(skeleton.names[h], ()):
            if not skeleton.has(name) or (aim := skeleton.index(name)) not in mapping:
                continue
            d_b = rest_b[mapping[aim]] - rest_b[b]
            d_h = skeleton.centers[aim] - skeleton.centers[h]
            if _is_below(parents, mapping[aim], b) and np.linalg.norm(d_b) > _SHORT:
                alignment = _arc(d_h, d_b)
                break
        if alignment is None:  # no bone to aim along: keep the nearest mapped ancestor's
            up = int(skeleton.parents[h])
            while up not in aligned:
                up = int(skeleton.parents[up])
            alignment = aligned[up]
        aligned[h] = alignment
    return aligned


def _leg_scale(skeleton: Skeleton, mapping: Mapping[int, int], offsets: Float) -> float | None:
    """Metres per BVH unit from the hip-to-ankle chain lengths, if the legs are mapped."""
    ratios = []
    for side in "lr":
        chain = [f"{side}_hip", f"{side}_knee", f"{side}_ankle"]
        if not all(skeleton.has(n) and skeleton.index(n) in mapping for n in chain):
            continue
        idx = [skeleton.index(n) for n in chain]
        length_h = sum(
            np.linalg.norm(skeleton.centers[c] - skeleton.centers[p])
            for p, c in itertools.pairwise(idx)
        )
        length_b = sum(np.linalg.norm(offsets[mapping[c]]) for c in idx[1:])
        if length_b > _SHORT:
            ratios.append(float(length_h / length_b))
    return float(np.mean(ratios)) if ratios else None


def _body_scale(
    skeleton: Skeleton, mapping: Mapping[int, int], parents: Index, offsets: Float
) -> float:
    scale = _leg_scale(skeleton, mapping, offsets)
    if scale is not None:
        return scale
    drop_b = -_bvh_rest_positions(parents, offsets)[:, 1].min()
    if drop_b <= _SHORT:
        raise UsageError("cannot size the BVH figure: no legs mapped and nothing below its root")
    return float(skeleton.centers[0, 1] / drop_b)


def retarget(
    source: MotionSource,
    skeleton: Skeleton | None = None,
    *,
    naming: str | None = None,
    heading_rad: float = 0.0,
) -> RetargetedMotion:
    """Retarget a BVH-like clip onto `skeleton` (the LOA2 H-Anim figure by default).

    `naming` picks a joint table of `NAMINGS` ("CMU", "Mixamo"); None guesses it from the names.
    """
    skeleton = skeleton or Skeleton.standard(2)
    names = source.joint_names
    naming = naming or guess_naming(names)
    if naming not in NAMINGS:
        raise UsageError(f"unknown BVH naming {naming!r} (use one of {', '.join(NAMINGS)})")
    mapping, warnings = joint_mapping(names, skeleton, NAMINGS[naming])
    rotations = source.local_rotations()
    if rotations.shape[0] == 0:
        raise UsageError("cannot retarget a clip of no frames")  # the BVH reader refuses them
    parents = np.asarray(source.parents, dtype=np.int32)
    offsets = np.asarray(source.offsets, dtype=np.float64)
    world_b, positions_b = _bvh_forward(rotations, parents, offsets)
    aligned = _alignments(skeleton, mapping, parents, _bvh_rest_positions(parents, offsets))
    turn = quat.from_axis_angle(_UP, heading_rad)

    frames = world_b.shape[0]
    world_h = np.empty((frames, len(skeleton), 4))
    for h in range(len(skeleton)):
        if h in mapping:
            world_h[:, h] = quat.multiply(turn, quat.multiply(world_b[:, mapping[h]], aligned[h]))
        else:
            world_h[:, h] = world_h[:, skeleton.parents[h]]
    local = np.empty_like(world_h)
    local[:, 0] = world_h[:, 0]
    local[:, 1:] = quat.multiply(quat.inverse(world_h[:, skeleton.parents[1:]]), world_h[:, 1:])

    scale = _body_scale(skeleton, mapping, parents, offsets)
    translation = _root_translation(
        skeleton, mapping, scale * (source.root_positions()[:, None] + positions_b), local, turn
    )
    return RetargetedMotion(
        source.name,
        source.frame_time_s,
        list(skeleton.names),
        quat.normalize(local),
        translation,
        tuple(warnings),
    )


def _root_translation(
    skeleton: Skeleton, mapping: Mapping[int, int], world_b_m: Float, local: Float, turn: Float
) -> Float:
    """HumanoidRoot `translation` (F, 3) putting the H-Anim hip joints where the BVH's are.

    `world_b_m` (F, J, 3) are the BVH joints' world positions, already in metres.
    """
    hips = [skeleton.index(n) for n in ("l_hip", "r_hip") if skeleton.has(n)]
    hips = [h for h in hips if h in mapping] or [0]
    target = quat.rotate(turn, world_b_m[:, [mapping[h] for h in hips]].mean(axis=1))
    at_rest = skeleton.global_transforms(local).joint_positions[:, hips].mean(axis=1)
    translation: Float = target - at_rest
    translation[:, [0, 2]] -= translation[0, [0, 2]]
    return translation

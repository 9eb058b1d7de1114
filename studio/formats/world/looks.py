"""How the exported figures and props look, in either encoding: the parts (bones, balls, a head,
hands, feet; a prop's catalogue primitives) each is drawn with, and the colours."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from studio.engine.humanoid import Skeleton
from studio.engine.props import Primitive
from studio.formats.world.records import Float, PropWorld

SKIN = (0.85, 0.62, 0.48)


PROP_COLOR = (0.55, 0.5, 0.45)


@dataclass(frozen=True)
class Part:
    """A drawable primitive in the joint's frame: shape, size, centre, VRML rotation."""

    shape: str  # "cylinder" (radius, height), "sphere" (radius), "box" (x, y, z), "ellipsoid"
    size: tuple[float, ...]
    center: Float
    rotation: Float


SKY_COLOR = (0.2, 0.3, 0.5)
"""The plain background, so a figure's pixels are easy to find."""


BONE_RADIUS_M = {
    "pelvis": 0.09, "spine": 0.1, "neck": 0.05, "head": 0.05, "left_arm": 0.045,
    "right_arm": 0.045, "left_leg": 0.065, "right_leg": 0.065, "left_hand": 0.01,
    "right_hand": 0.01,
}  # fmt: skip
"""A bone's radius, by the region of the joint it leads to."""


def _along(a: Float, b: Float) -> Float:
    """The VRML rotation turning +Y onto the direction a -> b."""
    d = (b - a) / max(float(np.linalg.norm(b - a)), 1e-9)
    axis = np.cross([0.0, 1.0, 0.0], d)
    angle = float(np.arccos(np.clip(d[1], -1.0, 1.0)))
    if np.linalg.norm(axis) < 1e-9:
        axis = np.array([1.0, 0.0, 0.0])
    return np.array([*(axis / np.linalg.norm(axis)), angle])


def body_parts(skeleton: Skeleton, j: int) -> list[Part]:
    """Capsule-ish bones from joint `j` to each child, a ball at the joint, a head, hands."""
    name, c = skeleton.names[j], skeleton.centers[j]
    s = skeleton.scale
    parts = []
    kids = [k for k in range(len(skeleton)) if skeleton.parents[k] == j]
    radius = BONE_RADIUS_M[skeleton.regions[j]] * s
    parts.append(Part("sphere", (radius,), c, np.array([0.0, 0.0, 1.0, 0.0])))
    for k in kids:
        end = skeleton.centers[k]
        length = float(np.linalg.norm(end - c))
        if length > 0.01 * s and name != "skullbase":
            r = BONE_RADIUS_M[skeleton.regions[k]] * s
            parts.append(Part("cylinder", (r, length), (c + end) / 2, _along(c, end)))
    if name == "skullbase":
        head = c + np.array([0.0, 0.012, -0.03]) * s
        size = (0.074 * s, 0.118 * s, 0.08 * s)
        parts.append(Part("ellipsoid", size, head, np.array([0.0, 0.0, 1.0, 0.0])))
    if name.endswith("_wrist") and not kids:
        elbow = skeleton.centers[skeleton.parents[j]]
        d = (c - elbow) / np.linalg.norm(c - elbow)
        size = (0.08 * s, 0.17 * s, 0.03 * s)
        parts.append(Part("box", size, c + d * 0.085 * s, _along(elbow, c)))
    if name.endswith("_midtarsal") and not kids:
        parts.append(Part("box", (0.09 * s, 0.05 * s, 0.16 * s), c + np.array([0, -0.02, 0.06]) * s,
                          np.array([0.0, 0.0, 1.0, 0.0])))  # fmt: skip
    return parts


def primitive_parts(primitives: tuple[Primitive, ...]) -> list[Part]:
    """Catalogue primitives as parts (sizes are extents; a cylinder stands on Y)."""
    out = []
    for p in primitives:
        center = np.array(p.offset_m)
        still = np.array([0.0, 0.0, 1.0, 0.0])
        if p.shape == "cylinder":
            out.append(Part("cylinder", (p.size_m[0] / 2, p.size_m[1]), center, still))
        elif p.shape == "sphere":
            out.append(Part("sphere", (p.size_m[0] / 2,), center, still))
        else:
            out.append(Part("box", p.size_m, center, still))
    return out


def looks(
    prop_def: str, primitives: tuple[Primitive, ...]
) -> list[tuple[str, tuple[float, float, float] | None]]:
    """Per primitive, the appearance it is drawn with: its name and colour, one per distinct
    catalogue colour (`{prop_def}_look{k}`), the prop's default look (colour None) for the others."""
    colours = list(dict.fromkeys(p.color for p in primitives if p.color is not None))
    return [
        (f"{prop_def}_look", None)
        if p.color is None
        else (f"{prop_def}_look{colours.index(p.color)}", p.color)
        for p in primitives
    ]


def turned(p: PropWorld) -> bool:
    """Whether the prop's first place is turned at all (a heading of a tenth of a degree rounds
    its quaternion's w to 1 but not its axis part)."""
    return bool(np.any(p.rotation.first[:3] != 0.0))

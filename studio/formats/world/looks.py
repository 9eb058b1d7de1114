"""How the scene looks, once for the preview and both writers: the materials (skin, clothes,
hair, face), the floor, the sky and the ambient light, the props' and sets' colours, and how a
figure is dressed (its capsules and boxes, `dress`). The exports also turn these into what a
VRML/X3D viewer shows alike (`shown`, `scene_light`, `viewer_ambient`): the preview shades, then shows the square
root of what it shaded; a viewer shows its sum as it is."""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np

from studio.engine import quaternion as quat
from studio.engine.humanoid import Skeleton
from studio.engine.props import Primitive
from studio.face.model import FaceModel
from studio.formats.world.records import Float, PropWorld, World

Color = tuple[float, float, float]

SKIN: Color = (0.86, 0.66, 0.54)
HAIR: Color = (0.22, 0.14, 0.09)
TROUSERS: Color = (0.18, 0.22, 0.36)
SHOES: Color = (0.12, 0.1, 0.09)
SHIRTS: tuple[Color, ...] = (
    (0.75, 0.25, 0.2), (0.2, 0.55, 0.35), (0.85, 0.7, 0.25), (0.4, 0.35, 0.7),
)  # fmt: skip
"""Each character's shirt, by its place in the project."""
FACE_COLOURS: dict[str, Color] = {
    "lip": (0.72, 0.36, 0.36),
    "eye": (0.95, 0.95, 0.93),
    "iris": (0.12, 0.2, 0.28),
    "mouth_cavity": (0.25, 0.05, 0.06),
}
FACE_REGIONS = (
    ("upper_lip", "lip"), ("lower_lip", "lip"), ("eye_l", "eye"), ("eye_r", "eye"),
    ("iris_l", "iris"), ("iris_r", "iris"), ("mouth_cavity", "mouth_cavity"),
)  # fmt: skip
FLOOR: Color = (0.62, 0.6, 0.56)
FLOOR_SIZE_M = 24.0
FLOOR_CHECK_M = 0.5
FLOOR_CHECK_DARK = 0.88
"""Every other half-metre square of the floor is this much darker."""
SKY_COLOR: Color = (0.78, 0.84, 0.9)
"""The plain background behind everything (not lit, in the preview or a viewer)."""
AMBIENT: Color = (0.22, 0.22, 0.24)
PROP_COLOURS: tuple[Color, ...] = (
    (0.55, 0.38, 0.22), (0.6, 0.6, 0.62), (0.45, 0.3, 0.2), (0.7, 0.5, 0.3),
)  # fmt: skip
SHININESS = 0.2
"""The preview's white highlight (a power of 32) on the figures and props; none on the floor."""

LIGHT_GAIN = 0.64
VIEWER_AMBIENT_GAIN = 1.5
"""The square root the preview shows its shading through is, over the brightnesses a lit
figure has (0.22 to 1.2), close to 0.33 + 0.64 x: a viewer whose colours are the square roots
of the preview's and whose lights are `LIGHT_GAIN` as bright, with 1.5 x the ambient, shows
about what the preview shows."""


def prop_colour(kind: str) -> Color:
    """The colour of a prop's primitives that the catalogue gives none."""
    return PROP_COLOURS[sum(map(ord, kind)) % len(PROP_COLOURS)]


def shown(color: Color | Float) -> Color:
    """A material's colour as a viewer is given it (the preview's display curve baked in)."""
    r, g, b = (math.sqrt(max(0.0, float(c))) for c in color)
    return (r, g, b)


def viewer_ambient() -> Color:
    """The colour of the exports' ambient light (the preview's ambient term, see `LIGHT_GAIN`)."""
    r, g, b = (min(1.0, c * VIEWER_AMBIENT_GAIN) for c in AMBIENT)
    return (r, g, b)


def face_colours(face: FaceModel) -> Float:
    """(V, 3) the face's vertex colours: skin, lips, eyes, irises, the mouth's inside."""
    colours = np.tile(np.array(SKIN), (len(face.rest), 1))
    for region, key in FACE_REGIONS:
        colours[face.regions[region]] = FACE_COLOURS[key]
    return colours


SMALL_RADIUS_M = 0.015
"""Pieces thinner than this (fingers) are drawn with a coarser capsule."""


@dataclass(frozen=True)
class Piece:
    """One piece a figure is dressed in, riding on a joint: a capsule (a unit sphere scaled by
    `scale_len[:3]` whose upper half is lifted by `scale_len[3]` along its +Y) or a box (the unit
    cube scaled by `scale_len[:3]`), turned by `rotation` (its +Y along the piece) and placed at
    `offset_m` from the joint's centre, world axes at rest."""

    joint: int
    shape: str  # "capsule" or "box"
    rotation: Float
    offset_m: Float
    scale_len: tuple[float, float, float, float]
    color: Color
    small: bool = False
    """A finger: the preview draws it with a coarser capsule."""


def _turn_y_to(d: Float) -> Float:
    """The shortest-arc quaternion turning +Y onto direction `d`."""
    d = d / max(float(np.linalg.norm(d)), 1e-12)
    axis = np.cross([0.0, 1.0, 0.0], d)
    s = float(np.linalg.norm(axis))
    if s < 1e-9:
        return quat.identity() if d[1] > 0 else quat.from_axis_angle((1.0, 0.0, 0.0), math.pi)
    return quat.from_axis_angle(axis / s, math.atan2(s, float(d[1])))


class _Dresser:
    def __init__(self, skeleton: Skeleton, shirt: Color) -> None:
        self.sk, self.shirt = skeleton, shirt
        self.pieces: list[Piece] = []
        self.s = skeleton.scale

    def first(self, *names: str) -> str:
        return next(n for n in names if self.sk.has(n))

    def point(self, ref: tuple[float, float, float]) -> Float:
        return self.sk.rest_point(np.array(ref))

    def capsule(self, joint: str, a: Float, b: Float, radii: tuple[float, float, float],
                color: Color) -> None:  # fmt: skip
        j = self.sk.index(joint)
        r = np.array(radii) * self.s
        d = b - a
        length = float(np.linalg.norm(d))
        q = _turn_y_to(d) if length > 1e-9 else quat.identity()
        size = (float(r[0]), float(r[1]), float(r[2]), length)
        small = max(radii) < SMALL_RADIUS_M
        self.pieces.append(Piece(j, "capsule", q, a - self.sk.centers[j], size, color, small))

    def limb(self, a: str, b: str, radius: float, color: Color) -> None:
        r = radius
        self.capsule(a, self.sk.center(a), self.sk.center(b), (r, r, r), color)

    def box(self, joint: str, centre: Float, size: tuple[float, float, float],
            color: Color) -> None:  # fmt: skip
        j = self.sk.index(joint)
        x, y, z = (float(v) for v in np.array(size) * self.s)
        offset = centre - self.sk.centers[j]
        self.pieces.append(Piece(j, "box", quat.identity(), offset, (x, y, z, 0.0), color))


def _dress_torso_and_head(d: _Dresser) -> None:
    sk, p = d.sk, d.point
    d.capsule("sacroiliac", p((0, 0.88, -0.01)), p((0, 0.97, -0.01)), (0.16, 0.08, 0.11), TROUSERS)
    belly = d.first("vl3", "vl5")
    d.capsule(belly, p((0, 1.02, -0.02)), p((0, 1.2, -0.02)), (0.14, 0.08, 0.1), d.shirt)
    chest = d.first("vt6", "vt10", "vl1", "vl5")
    d.capsule(chest, p((0, 1.26, -0.03)), p((0, 1.40, -0.03)), (0.16, 0.1, 0.11), d.shirt)
    neck = d.first("vc4", "vc2", "skullbase")
    d.capsule(neck, sk.center(neck) + p((0, -0.06, 0.02)) - p((0, 0, 0)), sk.center("skullbase"),
              (0.045, 0.045, 0.045), SKIN)  # fmt: skip
    head = sk.center("skullbase")
    d.capsule("skullbase", head + d.s * np.array([0, 0.03, -0.04]), head + d.s * np.array([0, 0.03, -0.04]),
              (0.07, 0.095, 0.08), SKIN)  # fmt: skip
    hair = head + d.s * np.array([0, 0.045, -0.05])
    d.capsule("skullbase", hair, hair, (0.076, 0.096, 0.08), HAIR)


def _dress_side(d: _Dresser, side: str) -> None:
    sk, sign = d.sk, 1.0 if side == "l" else -1.0
    d.limb(f"{side}_hip", f"{side}_knee", 0.068, TROUSERS)
    d.limb(f"{side}_knee", f"{side}_ankle", 0.05, TROUSERS)
    ankle = sk.center(f"{side}_ankle")
    foot = np.array([ankle[0], d.s * 0.035, ankle[2] + d.s * 0.085])
    d.box(f"{side}_ankle", foot, (0.095, 0.07, 0.27), SHOES)
    collar = sk.parent(f"{side}_shoulder") or "vt1"
    base = sk.center(d.first("vt1", "vt6", "vl5")) * np.array([0, 1, 1]) + d.s * np.array(
        [sign * 0.03, -0.01, 0.0]
    )
    d.capsule(collar, base, sk.center(f"{side}_shoulder"), (0.05, 0.05, 0.05), d.shirt)
    d.limb(f"{side}_shoulder", f"{side}_elbow", 0.045, d.shirt)
    d.limb(f"{side}_elbow", f"{side}_wrist", 0.036, d.shirt)
    _dress_hand(d, side)


def _dress_hand(d: _Dresser, side: str) -> None:
    sk, wrist = d.sk, f"{side}_wrist"
    w = sk.center(wrist)
    d.box(wrist, w + d.s * np.array([0.0, -0.042, -0.008]), (0.028, 0.085, 0.095), SKIN)
    if not sk.has(f"{side}_index1"):  # LOA1: a mitten for the fingers
        tip = w + d.s * np.array([0.0, -0.17, -0.008])
        d.capsule(wrist, w + d.s * np.array([0.0, -0.09, -0.008]), tip, (0.013, 0.013, 0.04), SKIN)
        return
    for finger, r in (("thumb", 0.0105), ("index", 0.0085), ("middle", 0.009), ("ring", 0.0085), ("pinky", 0.0075)):  # fmt: skip
        chain = [f"{side}_{finger}{k}" for k in range(1, 4)]
        for a, b in itertools.pairwise(chain):
            d.limb(a, b, r, SKIN)
        end = sk.center(chain[-1])
        tip = end + 0.8 * (end - sk.center(chain[-2]))
        d.capsule(chain[-1], end, tip, (r, r, r), SKIN)


def dress(skeleton: Skeleton, shirt: Color) -> list[Piece]:
    """The pieces that dress `skeleton` (LOA1 or LOA2) as a person in `shirt`."""
    d = _Dresser(skeleton, shirt)
    _dress_torso_and_head(d)
    for side in ("l", "r"):
        _dress_side(d, side)
    return d.pieces


@dataclass(frozen=True)
class Part:
    """A drawable primitive in a prop's frame: shape, size, centre, VRML rotation."""

    shape: str  # "cylinder" (radius, height), "sphere" (radius), "box" (x, y, z)
    size: tuple[float, ...]
    center: Float
    rotation: Float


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
    catalogue colour (`{prop_def}_look{k}`), the prop's default look (colour None: the kind's
    `prop_colour`) for the others."""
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


HIGHLIGHT_SHININESS = 0.25
"""VRML's shininess for the preview's highlight power of 32 (shininess × 128)."""


def material(color: Color | Float, highlight: bool = True) -> dict[str, tuple[float, ...]]:
    """A Material's fields for a surface of `color` as a viewer is given them: its colour
    through the display curve, the preview's highlight, and the whole ambient light (the
    exports' ambient light carries the preview's ambient term)."""
    gloss = SHININESS * LIGHT_GAIN if highlight else 0.0
    return {
        "diffuseColor": shown(color),
        "specularColor": (gloss, gloss, gloss),
        "shininess": (HIGHLIGHT_SHININESS,),
        "ambientIntensity": (1.0,),
    }


def figure_looks(shirt: Color) -> dict[Color, str]:
    """The appearances a figure is dressed in, by colour: their names in the exports."""
    return {SKIN: "skin", HAIR: "hair", TROUSERS: "trousers", SHOES: "shoes", shirt: "shirt"}


def piece_pose(piece: Piece, skeleton: Skeleton) -> tuple[Float, Float]:
    """(centre (3,), VRML rotation (4,)) of a piece at rest, in world axes."""
    centre: Float = skeleton.centers[piece.joint] + piece.offset_m
    return centre, quat.to_axis_angle(piece.rotation)


def shown_all(colors: Float) -> Float:
    """`shown` for (N, 3) colours at once (a face's points)."""
    out: Float = np.sqrt(np.clip(np.asarray(colors, np.float64), 0.0, None))
    return out


def floor_centre(root_m: Float | None) -> Float:
    """Where the floor lies around a figure's root (whole metres, so its lighting stays put),
    the origin without one: the preview centres it on the last character."""
    if root_m is None:
        return np.zeros(3)
    return np.array([round(float(root_m[0])), 0.0, round(float(root_m[2]))])


def floor_corner(world: World) -> Float:
    """The exported floor's corner (an ElevationGrid's origin): the floor centred as the
    preview centres it, on the last character where it starts."""
    root = None
    if world.humanoids:
        h = world.humanoids[-1]
        root = h.skeleton.centers[0] + h.root_translation.first
    corner: Float = floor_centre(root) - np.array([FLOOR_SIZE_M / 2, 0.0, FLOOR_SIZE_M / 2])
    return corner


FLOOR_TEXELS = 4
"""Texels along a check's side: a viewer's smoothing then blurs only the checks' edges."""


def floor_image() -> str:
    """Two checks by two as a PixelTexture image (as a viewer is given them): the darker
    square at a whole metre's corner, as the preview draws it."""
    light = shown(FLOOR)
    dark = tuple(c * FLOOR_CHECK_DARK for c in light)

    def pixel(color: tuple[float, ...]) -> str:
        r, g, b = (max(0, min(255, round(c * 255))) for c in color)
        return f"0x{r:02X}{g:02X}{b:02X}"

    n = 2 * FLOOR_TEXELS
    texels = [
        pixel(dark if (x // FLOOR_TEXELS + y // FLOOR_TEXELS) % 2 == 0 else light)
        for y in range(n)
        for x in range(n)
    ]
    return f"{n} {n} 3 " + " ".join(texels)


def scene_light(intensity: Float) -> Float:
    """A light's intensities (N, 1) as a viewer is given them (`LIGHT_GAIN`)."""
    out: Float = np.asarray(intensity, np.float64) * LIGHT_GAIN
    return out

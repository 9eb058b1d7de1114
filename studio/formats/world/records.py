"""The sampled world's records, encoding-free: curves of keys against project time (and the rule
that drops keys adding nothing), and the humanoids, faces, props, sounds and lights they animate.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from studio.director.camera import DEFAULT_ASPECT, DEFAULT_FOV_RAD
from studio.engine.humanoid import Skeleton
from studio.engine.props import Primitive
from studio.model.kinds import LightRole
from studio.model.project import Character, Prop

Float = NDArray[np.float64]
DECIMALS = 4
"""Printed precision of every number: 0.1 mm, 1e-4 rad."""
CUT_S = 1e-3
"""A camera cut steps within this time: the keys just before and at the cut."""


@dataclass(frozen=True)
class Curve:
    """Keys of one animated field: times (K,) seconds, values (K, n)."""

    times: Float
    values: Float

    @property
    def animated(self) -> bool:
        return len(self.times) > 1

    @property
    def first(self) -> Float:
        first: Float = self.values[0]
        return first


def reduced(times: Float, values: Float, decimals: int = DECIMALS) -> Curve:
    """Drop keys equal to both neighbours at `decimals` (the first and last stay)."""
    q = np.round(values.reshape(len(times), -1), decimals) + 0.0
    return _reduced_rounded(times, q)


def reduced_each(times: Float, values: Float, decimals: int = DECIMALS) -> list[Curve]:
    """`reduced` for each of the J fields of `values` (F, J, n), rounding them all at once."""
    q = np.round(values, decimals) + 0.0
    if len(times) <= 2:
        return [_reduced_rounded(times, q[:, j]) for j in range(q.shape[1])]
    changes = np.any(q[1:] != q[:-1], axis=2)  # (F - 1, J)
    return [_reduced_rounded(times, q[:, j], changes[:, j]) for j in range(q.shape[1])]


def _reduced_rounded(times: Float, q: Float, change: NDArray[np.bool_] | None = None) -> Curve:
    if len(times) <= 2:
        same = np.all(q == q[0]) if len(times) else True
        return Curve(times[:1], q[:1]) if same else Curve(times, q)
    if change is None:
        change = np.any(q[1:] != q[:-1], axis=1)
    keep = np.zeros(len(times), bool)
    keep[1:] |= change
    keep[:-1] |= change
    keep[0] = True
    if not change.any():
        return Curve(times[:1], q[:1])
    keep[-1] = True
    return Curve(times[keep], q[keep])


def def_name(text: str) -> str:
    """A VRML identifier from an id: letters, digits and underscores, not starting with a digit."""
    out = "".join(ch if ch.isalnum() or ch == "_" else "_" for ch in text)
    return out if out and not out[0].isdigit() else f"_{out}"


@dataclass(frozen=True)
class FacePart:
    """One IndexedFaceSet of the face: its rest points and triangles, and the points' keys."""

    name: str
    triangles: NDArray[np.int64]
    points: Curve
    """Keys of the whole point field, flattened: values (K, 3 * points)."""
    colors: Float = field(default_factory=lambda: np.zeros((0, 3)))
    """(points, 3) each point's colour (studio.formats.world.looks: skin, lips, eyes)."""


@dataclass(frozen=True)
class FaceMorph:
    """The shared face model on one character: parts moved by visemes ("mouth") and the rest."""

    parts: tuple[FacePart, ...]
    origin_m: Float
    """The skullbase centre the model's vertices are relative to."""
    scale: float


@dataclass(frozen=True)
class HumanoidWorld:
    character: Character
    prefix: str
    """Prefix of the DEF names ("" when the project has one character)."""
    skeleton: Skeleton
    rotations: dict[int, Curve]
    """Per joint index: quaternion keys (x, y, z, w); a one-key curve is a still joint."""
    root_translation: Curve
    face: FaceMorph
    root_samples: Float
    """The root's translation at every frame."""
    index: int = 0
    """The character's place in the project (its shirt colour)."""


@dataclass(frozen=True)
class PropWorld:
    prop: Prop
    primitives: tuple[Primitive, ...]
    translation: Curve
    rotation: Curve
    """Quaternion keys (x, y, z, w)."""


@dataclass(frozen=True)
class SoundWorld:
    ident: str
    url: str
    start_s: float
    kind: str  # "speech" or "music"
    location: tuple[float, float, float]


@dataclass(frozen=True)
class LightWorld:
    role: LightRole
    location: Curve
    color: Curve
    intensity: Curve


@dataclass
class World:
    title: str
    duration_s: float
    fps: float
    humanoids: list[HumanoidWorld]
    props: list[PropWorld]
    sounds: list[SoundWorld]
    camera_position: Curve
    camera_orientation: Curve
    field_of_view_rad: float
    lights: list[LightWorld]
    warnings: list[str] = field(default_factory=list)
    camera_field_of_view: Curve = field(
        default_factory=lambda: Curve(np.zeros(1), np.array([[DEFAULT_FOV_RAD]]))
    )
    """Keys of the Viewpoint's fieldOfView (radians): each shot's lens, the default's between."""
    aspect: float = DEFAULT_ASPECT
    """The picture's width over its height that the default camera frames everyone for."""

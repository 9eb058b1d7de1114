"""The prop catalogue (CONFUCIUS §4.4, studio/data/props.json) and placing props at a virtual
human's space sites (§4.3). docs/props.md describes every field of a catalogue entry and the
prop's own frame (Y up, front +Z, origin on the floor under its centre).
"""

from __future__ import annotations

import json
import math
from collections.abc import Iterable, Iterator, Mapping
from dataclasses import dataclass, replace
from functools import lru_cache
from importlib import resources
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from studio.core.errors import UsageError
from studio.engine import quaternion as quat
from studio.engine.humanoid import Skeleton
from studio.engine.sites import SPACE_SITES, canonical_site_name, site_position
from studio.model.kinds import PropClass
from studio.model.project import Prop

Float = NDArray[np.float64]
Vec3 = tuple[float, float, float]

PROP_SPACE_SITES = (
    *("x_front", "x_back", "x_left", "x_right", "x_on", "x_under", "x_in"),
    *("x_door", "x_outside"),
)
SHAPES = ("box", "cylinder", "sphere")
PARTS = ("", "floor", "wall", "fixture")
"""What a primitive is of a set: "" (a plain prop's part), its floor, a wall, a fixture."""
SETTINGS = ("interior", "exterior")
SET_SITES = ("x_front", "x_in", "x_door", "x_outside")
"""The space sites every set has (besides those of every prop)."""
_Y = np.array([0.0, 1.0, 0.0])


class UnknownPropError(UsageError):
    """A kind of prop the catalogue neither has nor knows a hypernym of."""


class UnknownPurposeError(UsageError):
    """A purpose (or posture) no grasp site–purpose pair of a prop offers."""


class RigidTransform(NamedTuple):
    """Rotation (..., 4) then translation (..., 3) m: maps a frame's points into its parent's."""

    rotation: Float
    translation: Float

    @classmethod
    def identity(cls) -> RigidTransform:
        return cls(quat.identity(), np.zeros(3))

    @classmethod
    def of(cls, rotation: ArrayLike, translation: ArrayLike) -> RigidTransform:
        return cls(np.asarray(rotation, np.float64), np.asarray(translation, np.float64))

    def apply(self, point_m: ArrayLike) -> Float:
        """Points (..., 3) of this frame in the parent frame, broadcast over leading axes."""
        return quat.rotate(self.rotation, point_m) + self.translation

    def compose(self, inner: RigidTransform) -> RigidTransform:
        """self ∘ inner: `inner`'s frame expressed through this one."""
        return RigidTransform(
            quat.multiply(self.rotation, inner.rotation), self.apply(inner.translation)
        )

    def inverse(self) -> RigidTransform:
        back = quat.conjugate(self.rotation)
        return RigidTransform(back, -quat.rotate(back, self.translation))


@dataclass(frozen=True)
class Primitive:
    """One drawable part of a prop: extent `size_m` (x, y, z) centred at `offset_m`, in its
    own `color` (r, g, b, 0..1) or the prop's default if None; `part` says what it is of a
    set (`PARTS`)."""

    shape: str
    size_m: Vec3
    offset_m: Vec3
    color: Vec3 | None = None
    part: str = ""

    def contains(self, point_m: ArrayLike, margin_m: float = 0.0) -> bool:
        """Whether a point (3,) of the prop's frame lies within this primitive's bounding box
        grown by `margin_m` (a cylinder's or sphere's box: walls and floors are boxes)."""
        d = np.abs(np.asarray(point_m, np.float64) - np.asarray(self.offset_m))
        return bool(np.all(d <= 0.5 * np.asarray(self.size_m) + margin_m))


@dataclass(frozen=True)
class GraspPair:
    """A grasp site–purpose pair: where the hand goes, with which posture, standing where."""

    site: str
    purpose: str
    posture: str
    approach: str = "x_front"


@dataclass(frozen=True)
class PropEntry:
    """One kind of prop of the catalogue; positions in metres in the prop's own frame."""

    kind: str
    prop_class: PropClass
    description: str
    geometry: tuple[Primitive, ...]
    space_sites: Mapping[str, Vec3]
    grasp_sites: Mapping[str, Vec3]
    grasps: tuple[GraspPair, ...]
    user_side: str = "x_front"
    setting: str = ""
    """A set's "interior" or "exterior" (`SETTINGS`); "" for a prop that is not a set."""

    @property
    def is_set(self) -> bool:
        """Whether the prop is a set the scene plays in (a stage prop: kitchen, garden, house)."""
        return self.prop_class is PropClass.STAGE

    @property
    def is_interior(self) -> bool:
        """Whether the set is a room, open at its front (+Z) for a camera in front to see in."""
        return self.setting == "interior"

    def walls(self) -> tuple[Primitive, ...]:
        """The boxes that bound a set (walls, hedge, fence, building fronts): solid, to keep
        cameras and walkers out of; () for a prop that is not a set."""
        return tuple(p for p in self.geometry if p.part == "wall")

    def floors(self) -> tuple[Primitive, ...]:
        """The set's floor boxes (walked on; their tops 1-2 cm above the ground)."""
        return tuple(p for p in self.geometry if p.part == "floor")

    def on_floor(self, point_m: ArrayLike, margin_m: float = 0.0) -> bool:
        """Whether a point (x, y, z) of the set's frame stands over its floor (height ignored),
        within `margin_m` of its edge: the set a character at that point is in."""
        x, _, z = (float(v) for v in np.asarray(point_m, np.float64))
        return any(f.contains((x, f.offset_m[1], z), margin_m) for f in self.floors())

    def door_sites(self) -> DoorSites:
        """Where a walker passes the set's doorway, in its frame: `outside` (x_outside) to
        `inside` (x_door), entering; the other way, leaving."""
        return DoorSites(self.site("x_outside"), self.site("x_door"))

    def site(self, name: str) -> Float:
        """Position (3,) of a space site or grasp site of this prop."""
        position = self.space_sites.get(name, self.grasp_sites.get(name))
        if position is None:
            raise UsageError(f"a {self.kind} has no site {name!r}")
        return np.array(position, dtype=np.float64)

    def purposes(self) -> tuple[str, ...]:
        return tuple(dict.fromkeys(g.purpose for g in self.grasps))

    def grasp(self, purpose: str, posture: str | None = None) -> GraspPair:
        """The first pair for `purpose` (and `posture`, if given)."""
        for pair in self.grasps:
            if pair.purpose == purpose and posture in (None, pair.posture):
                return pair
        offered = ", ".join(self.purposes()) or "none"
        wanted = purpose if posture is None else f"{purpose} with {posture}"
        raise UnknownPurposeError(
            f"a {self.kind} cannot be handled to {wanted} (offers: {offered})"
        )

    def bounds_m(self) -> tuple[Float, Float]:
        """Lowest and highest corner (3,) of the geometry's bounding box."""
        centre = np.array([p.offset_m for p in self.geometry])
        half = 0.5 * np.array([p.size_m for p in self.geometry])
        return (centre - half).min(axis=0), (centre + half).max(axis=0)

    @property
    def height_m(self) -> float:
        return float(self.bounds_m()[1][1])

    @property
    def base_radius_m(self) -> float:
        """How far the geometry reaches out from the origin horizontally, along X or Z (m)."""
        low, high = self.bounds_m()
        return float(max(-low[0], -low[2], high[0], high[2], 0.0))

    def top_surface(self) -> TopSurface | None:
        """The flat top at x_on that other props can be set on; None without one (a ball)."""
        on = self.space_sites.get("x_on")
        if on is None:
            return None
        tops = [
            p
            for p in self.geometry
            if p.shape in ("box", "cylinder")
            and abs(p.offset_m[1] + p.size_m[1] / 2 - on[1]) < 5e-3
            and abs(on[0] - p.offset_m[0]) <= p.size_m[0] / 2
            and abs(on[2] - p.offset_m[2]) <= p.size_m[2] / 2
        ]
        if not tops:
            return None
        top = max(tops, key=lambda p: p.size_m[0] * p.size_m[2])
        return TopSurface(
            on[1],
            top.shape,
            (top.offset_m[0], top.offset_m[2]),
            (top.size_m[0] / 2, top.size_m[2] / 2),
        )


class DoorSites(NamedTuple):
    """A set's way in, in its frame (m): x_outside, beyond the doorway, and x_door, inside it."""

    outside: Float
    inside: Float


class TopSurface(NamedTuple):
    """The flat top of a prop, in its own frame: `height_m` above its origin, centred at
    `centre_m` (x, z) with half extents `half_m` (x, z) m; a cylinder's top is the disc the
    half extents span."""

    height_m: float
    shape: str
    centre_m: tuple[float, float]
    half_m: tuple[float, float]

    def _offset(self, point_m: ArrayLike) -> Float:
        p = np.asarray(point_m, np.float64)
        return np.array([p[0] - self.centre_m[0], p[-1] - self.centre_m[1]])

    def covers(self, point_m: ArrayLike, margin_m: float = 0.0) -> bool:
        """Whether a point ((x, z), or (x, y, z): its height ignored) lies over the top, or
        within `margin_m` of its edge."""
        d = self._offset(point_m)
        half = np.asarray(self.half_m)
        if self.shape == "cylinder":
            return bool(np.hypot(*(d / half)) <= 1.0 + margin_m / float(half.min()))
        return bool(np.all(np.abs(d) <= half + margin_m))

    def clamp(self, point_m: ArrayLike, inset_m: float = 0.0) -> tuple[float, float]:
        """The point (x, z) nearest `point_m` that stays `inset_m` inside the top's edge (its
        centre where the top is smaller than that)."""
        d = self._offset(point_m)
        room = np.maximum(np.asarray(self.half_m) - inset_m, 0.0)
        if self.shape == "cylinder":
            scale = np.hypot(*(d / np.maximum(room, 1e-9)))
            d = d / scale if scale > 1.0 else d
            d = np.where(room > 0.0, d, 0.0)
        else:
            d = np.clip(d, -room, room)
        return (float(self.centre_m[0] + d[0]), float(self.centre_m[1] + d[1]))


class Resolution(NamedTuple):
    """What `PropCatalogue.resolve` found: the entry, and a note if it stands in via a hypernym."""

    entry: PropEntry
    kind: str
    note: str | None = None


@dataclass(frozen=True)
class PropCatalogue:
    """The catalogue's entries by kind and its hypernym table."""

    entries: Mapping[str, PropEntry]
    hypernyms: Mapping[str, str]

    def kinds(self) -> tuple[str, ...]:
        return tuple(self.entries)

    def __contains__(self, kind: object) -> bool:
        return kind in self.entries

    def __getitem__(self, kind: str) -> PropEntry:
        return self.resolve(kind).entry

    def resolve(self, kind: str) -> Resolution:
        """The entry of `kind`, or of its nearest hypernym the catalogue has (with a note)."""
        key = kind.strip().lower().replace(" ", "_")
        chain = [key]
        while chain[-1] not in self.entries:
            above = self.hypernyms.get(chain[-1])
            if above is None or above in chain:
                raise UnknownPropError(
                    f"the prop catalogue has no {kind!r} and no kind it is a kind of"
                )
            chain.append(above)
        if len(chain) == 1:
            return Resolution(self.entries[key], kind)
        path = " is a ".join(chain)
        note = f"no {key!r} in the prop catalogue; using {chain[-1]!r} ({path})"
        return Resolution(self.entries[chain[-1]], kind, note)


def _vec3(values: Any) -> Vec3:
    x, y, z = (float(v) for v in values)
    return (x, y, z)


def _entry(kind: str, raw: Mapping[str, Any]) -> PropEntry:
    geometry = tuple(
        Primitive(
            p["shape"],
            _vec3(p["size"]),
            _vec3(p["offset"]),
            _vec3(p["color"]) if "color" in p else None,
            p.get("part", ""),
        )
        for p in raw["geometry"]
    )
    grasps = tuple(
        GraspPair(g["site"], g["purpose"], g["posture"], g.get("approach", "x_front"))
        for g in raw.get("grasps", ())
    )
    entry = PropEntry(
        kind=kind,
        prop_class=PropClass(raw["class"]),
        description=raw.get("description", ""),
        geometry=geometry,
        space_sites={k: _vec3(v) for k, v in raw["space_sites"].items()},
        grasp_sites={k: _vec3(v) for k, v in raw.get("grasp_sites", {}).items()},
        grasps=grasps,
        user_side=raw.get("user_side", "x_front"),
        setting=raw.get("set", ""),
    )
    _check(entry)
    return entry


def _check(entry: PropEntry) -> None:
    """Catch a slip in props.json when it is read rather than when a prop is handled."""
    problems = [f"shape {p.shape!r}" for p in entry.geometry if p.shape not in SHAPES]
    problems += [f"space site {s!r}" for s in entry.space_sites if s not in PROP_SPACE_SITES]
    problems += [f"grasp site {g.site!r}" for g in entry.grasps if g.site not in entry.grasp_sites]
    sides = [g.approach for g in entry.grasps] + [entry.user_side]
    problems += [f"approach {s!r}" for s in sides if s not in entry.space_sites]
    if entry.prop_class is PropClass.STAGE and entry.grasps:
        problems.append("grasp pairs on a stage prop")
    problems += _set_problems(entry)
    if problems:
        raise ValueError(f"props.json: {entry.kind}: unknown " + ", ".join(problems))


def _set_problems(entry: PropEntry) -> list[str]:
    problems = [f"part {p.part!r}" for p in entry.geometry if p.part not in PARTS]
    problems += [
        f"colour {p.color!r}"
        for p in entry.geometry
        if p.color is not None and not all(0.0 <= c <= 1.0 for c in p.color)
    ]
    if entry.is_set != (entry.setting in SETTINGS):
        problems.append(f"set {entry.setting!r} (a stage prop is an interior or an exterior)")
    if entry.is_set:
        problems += [f"(missing) space site {s!r}" for s in SET_SITES if s not in entry.space_sites]
    return problems


@lru_cache(maxsize=1)
def catalogue() -> PropCatalogue:
    """The catalogue of studio/data/props.json, read once."""
    text = resources.files("studio.data").joinpath("props.json").read_text("utf-8")
    data = json.loads(text)
    entries = {kind: _entry(kind, raw) for kind, raw in data["props"].items()}
    return PropCatalogue(entries, dict(data.get("hypernyms", {})))


def catalogued(props: Iterable[Prop]) -> Iterator[tuple[Prop, PropEntry]]:
    """Each prop with its catalogue entry (props of kinds the catalogue lacks are left out)."""
    known = catalogue()
    for prop in props:
        try:
            yield prop, known.resolve(prop.kind).entry
        except UnknownPropError:
            continue


class ApproachSite(NamedTuple):
    """Where an actor stands to handle a prop, in the prop's frame: a site, and facing the prop.

    `heading_rad` is the actor's turn about +Y from facing the prop's +Z.
    """

    site: str
    position_m: Float
    heading_rad: float

    def in_world(self, prop_transform: RigidTransform) -> RigidTransform:
        """The actor's ground point and heading in the world, for a prop placed there."""
        heading = quat.from_axis_angle(_Y, self.heading_rad)
        return prop_transform.compose(RigidTransform(heading, self.position_m))


def approach_site(entry: PropEntry, purpose: str | None = None) -> ApproachSite:
    """Where to stand for `purpose` (the desk's x_back to "open"); the user side if None."""
    site = entry.user_side if purpose is None else entry.grasp(purpose).approach
    position = entry.site(site)
    toward = -position
    heading = math.atan2(toward[0], toward[2]) if np.hypot(toward[0], toward[2]) > 1e-9 else 0.0
    return ApproachSite(site, position, heading)


class Placement(NamedTuple):
    """Where `place_at_site` put a prop: the site used and the prop's world transform (...)."""

    site: str
    transform: RigidTransform

    def moved(self, prop: Prop) -> Prop:
        """A copy of `prop` at this (single-frame) placement's position and heading."""
        x, y, z = (float(v) for v in np.reshape(self.transform.translation, (-1, 3))[0])
        heading = heading_deg_of(np.reshape(self.transform.rotation, (-1, 4))[0])
        return replace(prop, position=(x, y, z), heading_deg=heading)


def heading_deg_of(rotation: ArrayLike) -> float:
    """The turn about +Y of a rotation (4,), in degrees from +Z, -180 to 180: where it takes
    the front (+Z)."""
    front = quat.rotate(np.asarray(rotation, np.float64), np.array([0.0, 0.0, 1.0]))
    if math.hypot(front[0], front[2]) < 1e-9:
        return 0.0
    return math.degrees(math.atan2(front[0], front[2]))


def rest_transform(prop: Prop) -> RigidTransform:
    """Where a prop stands when nothing has moved it: turned `heading_deg` about +Y about its
    origin, the origin at `position`. Its frame's points (geometry, sites) map into the world."""
    turn = quat.from_axis_angle(_Y, math.radians(prop.heading_deg))
    return RigidTransform(turn, np.asarray(prop.position, np.float64))


def prop_site_position(prop: Prop, name: str, where: RigidTransform | None = None) -> Float:
    """World position (3,) m of a space site or grasp site of `prop` (x_front, x_on, handle),
    with the prop at `where` (its rest placement unless given), heading and all."""
    placed = rest_transform(prop) if where is None else where
    return placed.apply(catalogue()[prop.kind].site(name))


def stage_site(site: str) -> str:
    """The far counterpart of a near space site (x_front -> x_far_front), where stage props go."""
    if site.startswith("x_far_") or f"x_far_{site[2:]}" not in SPACE_SITES:
        return site
    return f"x_far_{site[2:]}"


def place_at_site(
    skeleton: Skeleton,
    root_translation: ArrayLike,
    root_rotation: ArrayLike,
    site_name: str,
    prop: Prop | PropEntry,
    purpose: str | None = None,
) -> Placement:
    """Put a prop at a character's space site, its user side (or `purpose`'s approach) towards it.

    `root_translation` (..., 3) m and `root_rotation` (..., 4) are the HumanoidRoot's, as
    `Skeleton.global_transforms` takes them; the prop stands on the floor at the site, turned
    about +Y. A stage prop asked for a near site goes to the far one (x_front -> x_far_front).
    A prop at x_bottom or x_far_top, with no way towards the character, takes its heading.
    """
    entry, prop_class = _entry_of(prop)
    site = canonical_site_name(site_name)
    if site not in SPACE_SITES:
        raise UsageError(f"{site_name!r} is not a space site around a character")
    if prop_class is PropClass.STAGE:
        site = stage_site(site)
    root_rotation = np.asarray(root_rotation, np.float64)
    local = skeleton.rest_rotations(root_rotation.shape[:-1])
    local[..., 0, :] = root_rotation
    pose = skeleton.global_transforms(local, root_translation)
    position = site_position(skeleton, pose, site)
    ground = site_position(skeleton, pose, "x_bottom")
    toward = ground - position
    side = approach_site(entry, purpose) if entry is not None else None
    side_yaw = 0.0 if side is None else math.atan2(side.position_m[0], side.position_m[2])
    facing = quat.rotate(pose.global_rotations[..., 0, :], np.array([0.0, 0.0, 1.0]))
    level = np.hypot(toward[..., 0], toward[..., 2]) > 1e-9
    yaw = np.where(
        level,
        np.arctan2(toward[..., 0], toward[..., 2]) - side_yaw,
        np.arctan2(facing[..., 0], facing[..., 2]),
    )
    return Placement(site, RigidTransform(quat.from_axis_angle(_Y, yaw), position))


def _entry_of(prop: Prop | PropEntry) -> tuple[PropEntry | None, PropClass]:
    if isinstance(prop, PropEntry):
        return prop, prop.prop_class
    try:
        entry = catalogue().resolve(prop.kind).entry
    except UnknownPropError:
        return None, prop.prop_class
    return entry, entry.prop_class

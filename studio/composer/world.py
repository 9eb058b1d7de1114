"""The scene state the composer carries from clause to clause and sentence to sentence: for every
character where it stands and which way it faces, its posture, the seat it is on, what it holds,
the set it is in and whom it last turned to; for every prop its place and heading. The staging
stage (studio.composer.staging) reads it to plan approaches, turns and posture changes, and
updates it with every clip it adds, in the order the events happen.

Coordinates are the project's: metres on the floor (x, z), headings in degrees about +Y from +Z
(a character faces +Z at heading 0).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from studio.engine.props import PropEntry, UnknownPropError, catalogue
from studio.model.project import Character, Prop

Float = NDArray[np.float64]

STANDING, SEATED, LYING, KNEELING = "standing", "seated", "lying", "kneeling"
POSTURE_OF = {"sit_down": SEATED, "lie_down": LYING, "sleep": LYING, "kneel_down": KNEELING}
"""The posture a bounded posture motion leaves a figure in (the engine holds its last pose)."""
RISES = frozenset({"stand_up", "wake"})


def heading_of(direction: Float) -> float:
    """The heading (degrees, in (-180, 180]) of a floor direction (x, z)."""
    return round(math.degrees(math.atan2(float(direction[0]), float(direction[1]))), 3) + 0.0


def norm_deg(angle_deg: float) -> float:
    """An angle in (-180, 180], rounded to a thousandth of a degree (no -0.0)."""
    return round(math.remainder(angle_deg, 360.0), 3) + 0.0


def forward_of(heading_deg: float) -> Float:
    rad = math.radians(heading_deg)
    return np.array([math.sin(rad), math.cos(rad)])


def turn_between(from_deg: float, to_deg: float) -> float:
    """The signed smallest turn (degrees, in [-180, 180)) from one heading to another."""
    return (to_deg - from_deg + 180.0) % 360.0 - 180.0


def rotate(offset: Float, heading_deg: float) -> Float:
    """A floor offset (x, z) in a frame turned `heading_deg`, in world axes."""
    rad = math.radians(heading_deg)
    c, s = math.cos(rad), math.sin(rad)
    return np.array([c * offset[0] + s * offset[1], -s * offset[0] + c * offset[1]])


def entry_or_none(kind: str) -> PropEntry | None:
    try:
        return catalogue().resolve(kind).entry
    except UnknownPropError:
        return None


@dataclass
class Figure:
    """One character at the planning cursor."""

    id: str
    ground: Float
    """(x, z) where the feet stand, metres."""
    heading_deg: float
    placed: bool = False
    """Whether its starting place is decided (a character of the project, or one that acted)."""
    posture: str = STANDING
    seat: str | None = None
    seat_at: Float | None = None
    """(x, z) of the seat's middle, where the hip is, while seated."""
    set_id: str | None = None
    partner: str | None = None
    """Whom it last addressed, looked at or acted on: the listener of its next line."""

    @property
    def forward(self) -> Float:
        return forward_of(self.heading_deg)

    @property
    def body(self) -> Float:
        """(x, z) of the body: over the seat while seated, else where the feet stand."""
        return self.ground if self.seat_at is None or self.posture != "seated" else self.seat_at

    def bearing(self, point: Float) -> float:
        """The heading that faces `point` (x, z) from where the figure stands."""
        return heading_of(np.asarray(point, np.float64) - self.ground)

    def off_deg(self, point: Float) -> float:
        """How far (degrees) the figure's facing is from `point`, seen from its body."""
        seen = heading_of(np.asarray(point, np.float64) - self.body)
        return abs(turn_between(self.heading_deg, seen))

    def distance(self, point: Float) -> float:
        return float(np.linalg.norm(np.asarray(point, np.float64) - self.ground))


@dataclass
class World:
    """Everyone and everything, as the composer has staged them so far."""

    characters: dict[str, Character]
    figures: dict[str, Figure] = field(default_factory=dict)
    new_characters: list[str] = field(default_factory=list)
    props: dict[str, Prop] = field(default_factory=dict)
    new_props: list[str] = field(default_factory=list)
    held: dict[str, str] = field(default_factory=dict)
    """Character -> the prop in its hand."""
    sets: list[str] = field(default_factory=list)
    """The sets (place props) of the scene, in the order the story met them."""

    @classmethod
    def of(cls, characters: list[Character], props: list[Prop]) -> World:
        world = cls({c.id: c for c in characters}, props={p.id: p for p in props})
        for c in characters:
            ground = np.array([c.position[0], c.position[2]], np.float64)
            world.figures[c.id] = Figure(c.id, ground, c.heading_deg, placed=True)
        world.sets = [p.id for p in props if is_set(p.kind)]
        for f in world.figures.values():
            f.set_id = world.set_containing(f.ground)
        return world

    # -- sets ------------------------------------------------------------------------------
    @property
    def current_set(self) -> str | None:
        """The set the story is in now: the one of the last figure to act, else the newest."""
        return self.sets[-1] if self.sets else None

    def set_site(self, set_id: str, site: str) -> Float | None:
        """A set's space site in world floor coordinates, or None if it has no such site."""
        prop = self.props[set_id]
        entry = entry_or_none(prop.kind)
        if entry is None or site not in entry.space_sites:
            return None
        local = entry.site(site)
        origin = np.array([prop.position[0], prop.position[2]], np.float64)
        return origin + rotate(np.array([local[0], local[2]]), prop.heading_deg)

    def set_containing(self, point: Float) -> str | None:
        """The set whose floor holds `point`, if any (the newest first)."""
        for set_id in reversed(self.sets):
            prop = self.props[set_id]
            entry = entry_or_none(prop.kind)
            if entry is None:
                continue
            origin = np.array([prop.position[0], prop.position[2]], np.float64)
            local = rotate(np.asarray(point, np.float64) - origin, -prop.heading_deg)
            if entry.on_floor((local[0], 0.0, local[1]), margin_m=0.05):
                return set_id
        return None

    def others_in(self, set_id: str | None, but: str) -> list[Figure]:
        return [f for f in self.figures.values() if f.set_id == set_id and f.id != but and f.placed]

    # -- props -----------------------------------------------------------------------------
    def prop_ground(self, prop_id: str) -> Float:
        p = self.props[prop_id]
        return np.array([p.position[0], p.position[2]], np.float64)

    def holder(self, prop_id: str) -> str | None:
        return next((c for c, p in self.held.items() if p == prop_id), None)


def is_set(kind: str) -> bool:
    """Whether props of `kind` are places the scene is in (a kitchen, a garden), not things."""
    entry = entry_or_none(kind)
    return entry is not None and entry.is_set and "x_door" in entry.space_sites


def base_radius(kind: str) -> float:
    """The radius (m) of a prop's base, for keeping a surface clear of it."""
    entry = entry_or_none(kind)
    return 0.15 if entry is None else entry.base_radius_m


def facing_heading(kind: str, toward: np.ndarray) -> float:
    """The heading (degrees) that turns a prop of `kind`'s user side (x_front; a desk's x_back)
    to point along `toward` (on the floor)."""
    toward = toward + 0.0  # no -0.0: atan2 would give -180° for 180°
    if float(np.hypot(toward[0], toward[2])) < 1e-9:
        return 0.0
    entry = entry_or_none(kind)
    side = (0.0, 0.0, 1.0) if entry is None else entry.site(entry.user_side)
    yaw_rad = math.atan2(toward[0], toward[2]) - math.atan2(side[0], side[2])
    return round(math.remainder(math.degrees(yaw_rad), 360.0), 3) + 0.0  # + 0.0: no -0.0

"""Line of sight for the director's cameras: whether a prop or another character stands between
a camera and the figure it films while the shot plays, and the nearest clear place to film from.

Occluders are boxes: each primitive of a big or stage prop at its place, turned with its
heading (small props are handled, so they move with a hand, and are too small to hide a
figure), and one box per other character around its rest joint centres, placed with its
position, heading and scale. The filmed figure is seen at its head and chest (the skullbase
and vt6 joint centres at rest). A shot's camera follows its target's walk, so the sight lines
are checked at times sampled over the shot (every `SAMPLE_STEP_S`), with every figure where its
walk has taken it. When one is blocked the camera turns around the target (`TURN_STEPS_DEG`,
left before right, keeping its distance and height), else rises over it (`RAISE_STEPS_DEG`,
keeping its distance), and takes the first clear place. With none clear all the time, it
takes the one hidden the least, if that is at most half as long as from the framing; else it
stays. `CameraMove.note` says which.

Sets: a set's walls are boxes of their own (its floor hides nothing), read from the catalogue
geometry. A figure standing in an interior set is filmed from in front of its back wall and
between its side walls (studio/director/sets.py): other places count as hidden by the set's
walls, and the places tried then include the set's open front (and ±30°, ±60° about it),
before rising over the walls; last, the framing and the front come closer (`CLOSER_SHARES`), so
a camera never stands behind or inside a wall.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property, lru_cache

import numpy as np
from numpy.typing import NDArray

from studio.director.sets import (
    CLOSER_SHARES,
    FRONT_TURNS_DEG,
    FilmedSet,
    filmed_sets,
    front_turn_deg,
)
from studio.director.tracking import FigureTracks, tracks_for
from studio.engine import quaternion as quat
from studio.engine.humanoid import Skeleton
from studio.engine.library import builtin_library
from studio.engine.props import catalogued, rest_transform
from studio.engine.sites import body_sites
from studio.model.content import AnimationContent
from studio.model.kinds import PropClass
from studio.model.project import Character, Project
from studio.model.schedule import Schedule, resolve

Float = NDArray[np.float64]

TURN_STEPS_DEG = (15.0, 30.0, 45.0, 60.0, 75.0, 90.0)
RAISE_STEPS_DEG = (15.0, 30.0, 45.0, 60.0)
MAX_ELEVATION_DEG = 80.0
"""A raised camera stops short of looking straight down."""
SAMPLE_STEP_S = 0.25
MAX_SAMPLES = 241
SIGHT_JOINTS = ("skullbase", "vt6")
"""Head and chest; an LOA1 figure, without vt6, is seen at its shoulders' midpoint instead."""
FIGURE_MARGIN_M = 0.1
"""A figure's box reaches this far beyond its rest joint centres (flesh around the bones)."""
CANDIDATES: tuple[tuple[float, float], ...] = (
    (0.0, 0.0),
    *((s * a, 0.0) for a in TURN_STEPS_DEG for s in (1.0, -1.0)),
    *((0.0, r) for r in RAISE_STEPS_DEG),
)
"""(turn left deg, raise deg) in the order tried: the placement itself first, the nearest next."""
Candidate = tuple[float, float, float]
"""(turn left deg, raise deg, share of the distance kept)."""


@dataclass(frozen=True)
class CameraMove:
    """How a camera was moved off its framing so that nothing hides its subject."""

    turn_deg: float = 0.0
    """Around the subject, positive to the camera's left."""
    raise_deg: float = 0.0
    """Up over the subject, about the point looked at."""
    blocker: str | None = None
    """What stood in the way of the framed view (None: nothing did)."""
    clear: bool = True
    """Whether the view is clear where the camera ended up, all the time."""
    hidden_share: float = 0.0
    """Of a move that is not clear, the share of the sampled times the view is still hidden."""
    distance_share: float = 1.0
    """Of the framing's distance from the point looked at, what the camera keeps."""

    @property
    def moved(self) -> bool:
        return bool(self.turn_deg or self.raise_deg or self.distance_share != 1.0)

    @property
    def note(self) -> str:
        """Why the camera moved, for a shot's rule ("" when it did not have to)."""
        if self.blocker is None:
            return ""
        if not self.moved:
            return f"kept: {self.blocker} blocks the view from every side tried"
        if self.turn_deg:
            side = "left" if self.turn_deg > 0 else "right"
            note = f"moved {abs(self.turn_deg):g}° {side}"
        elif self.raise_deg:
            note = f"raised {self.raise_deg:g}°"
        else:
            note = "kept its side"
        if self.distance_share != 1.0:
            note += f", {100 * self.distance_share:.0f}% as far"
        note += f": {self.blocker} blocked the view"
        if not self.clear:
            note += f" (it still does {100 * self.hidden_share:.0f}% of the time)"
        return note


@dataclass(frozen=True)
class Boxes:
    """Occluding boxes: a name (B,), half extents (B, 3) m, axes (B, 3, 3) (column j: the
    box's axis j in the world) and centres (K, B, 3) m at each of K sampled times."""

    names: tuple[str, ...]
    half_m: Float
    axes: Float
    centres_m: Float


@dataclass(frozen=True)
class Sight:
    """What a camera filming one figure must see past, at K times over a shot."""

    times_s: Float
    """(K,) the sampled times."""
    travel_m: Float
    """(K, 3) how far the filmed figure has walked from its placement (y 0): the camera too."""
    boxes: Boxes
    sets: tuple[FilmedSet, ...] = ()
    """The interior sets of the scene: a figure in one is filmed from its open side."""

    @property
    def empty(self) -> bool:
        return not self.boxes.names

    @cached_property
    def key(self) -> tuple[object, ...]:
        """Everything that decides a placement, hashable (for the caches of placed shots)."""
        b = self.boxes
        arrays = (self.travel_m, b.half_m, b.axes, b.centres_m)
        return (b.names, *(np.round(a, 9).tobytes() for a in arrays))


def sight_points(character: Character) -> Float:
    """(2, 3) world points a camera must see of a figure: head and chest at rest, placed."""
    return placed_points(character, _figure_sight(character.loa, float(character.scale)))


@lru_cache(maxsize=64)
def _figure_sight(loa: int, scale: float) -> Float:
    skeleton = Skeleton.standard(loa, scale)
    if skeleton.has(SIGHT_JOINTS[1]):
        local = np.array([skeleton.center(j) for j in SIGHT_JOINTS])
    else:
        chest = 0.5 * (skeleton.center("l_shoulder") + skeleton.center("r_shoulder"))
        local = np.array([skeleton.center(SIGHT_JOINTS[0]), chest])
    local.flags.writeable = False
    return local


def _heading(character: Character) -> Float:
    """(3, 3) the character's turn about +Y (columns: its axes in the world)."""
    a = math.radians(character.heading_deg)
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def placed_points(character: Character, local: Float) -> Float:
    """Points (..., 3) in a figure's own axes, in the world (its position and heading)."""
    placed: Float = np.asarray(character.position, np.float64) + local @ _heading(character).T
    return placed


def _figure_box(character: Character) -> tuple[Float, Float, Float]:
    """(centre (3,), half extents (3,), axes (3, 3)) of a figure standing at its placement."""
    skeleton = Skeleton.standard(character.loa, character.scale)
    top = skeleton.rest_point(body_sites()["skull_tip"].position_m)
    m = FIGURE_MARGIN_M * skeleton.scale
    lo = skeleton.centers.min(axis=0) - m
    hi = np.maximum(skeleton.centers.max(axis=0), top) + m
    lo[1] = 0.0
    axes = _heading(character)
    return placed_points(character, 0.5 * (lo + hi)), 0.5 * (hi - lo), axes


def _prop_boxes(project: Project) -> list[tuple[str, Float, Float, Float]]:
    """(name, centre, half extents, axes (3, 3)) of each primitive of the big and stage props,
    at rest: placed at the prop's position and turned with its heading."""
    out = []
    for prop, entry in catalogued(project.props):
        if entry.prop_class is PropClass.SMALL:
            continue
        name = f"the {prop.name or prop.kind}"
        place = rest_transform(prop)
        axes = quat.to_matrix(place.rotation)
        # A set's floor is under everyone's feet: it hides nothing, and a camera on it is
        # not inside it. Its walls and fixtures are boxes of their own.
        for p in (q for q in entry.geometry if q.part != "floor"):
            size = np.array(p.size_m)
            if p.shape == "sphere":
                size = np.full(3, size[0])
            out.append((name, place.apply(p.offset_m), 0.5 * size, axes))
    return out


def _walks(project: Project, character: Character) -> bool:
    """Whether any of the character's clips moves its root (its travel must be sampled)."""
    library = builtin_library()
    for track in project.tracks_of(character.id):
        for clip in track.clips:
            if isinstance(clip.content, AnimationContent):
                motion = library.get(clip.content.animation)
                if motion is not None and motion.translation is not None:
                    return True
    return False


class Surroundings:
    """A project's occluders and its figures' walks, gathered once for many shots.

    Travel is the evaluator's (the built-in motion library's walks), on `schedule`, resolved
    from the project when not given and needed."""

    def __init__(self, project: Project, schedule: Schedule | None = None) -> None:
        self.project = project
        self._schedule = schedule
        self._props = _prop_boxes(project)
        self._figures = {c.id: _figure_box(c) for c in project.characters}
        self._moving = frozenset(c.id for c in project.characters if _walks(project, c))
        self._sights: dict[tuple[str, bytes], Sight] = {}
        self.sets = filmed_sets(project)

    @property
    def empty(self) -> bool:
        """Nothing could ever stand in a camera's way."""
        return not self._props and len(self.project.characters) < 2

    @property
    def moving(self) -> bool:
        """Whether any figure walks (so that views change while the project plays)."""
        return bool(self._moving)

    @property
    def schedule(self) -> Schedule:
        if self._schedule is None:
            self._schedule = resolve(self.project)
        return self._schedule

    @property
    def tracks(self) -> FigureTracks:
        """Where every figure is over time (the evaluator's poses), shared per project state."""
        return tracks_for(self.project, self.schedule)

    def sample_times(self, span_s: tuple[float, float] | None) -> Float:
        """Times to check a view at over `span_s`: one (any) when nobody walks."""
        if span_s is None or not self._moving:
            return np.zeros(1)
        a, b = span_s
        if b - a <= 1e-9:
            return np.array([a])
        steps = math.ceil(round((b - a) / SAMPLE_STEP_S, 3))
        return np.linspace(a, b, min(steps, MAX_SAMPLES - 1) + 1)

    def travel(self, character_id: str, times_s: Float) -> Float:
        """(K, 3) world offset of the character's root from its placement on the floor at
        each time, as the evaluator moves it (y 0), read between samples of it."""
        if character_id not in self._moving:
            return np.zeros((len(times_s), 3))
        return self.tracks.travel(self.project.character(character_id), times_s)

    def around(self, target_id: str, span_s: tuple[float, float] | None) -> Sight:
        """What stands around the figure `target_id` over the times of `span_s`."""
        times = self.sample_times(span_s)
        key = (target_id, times.tobytes())
        if key not in self._sights:
            self._sights[key] = self._around(target_id, times)
        return self._sights[key]

    def _around(self, target_id: str, times: Float) -> Sight:
        names = [n for n, _, _, _ in self._props]
        half = [h for _, _, h, _ in self._props]
        axes = [a for _, _, _, a in self._props]
        centres = [np.broadcast_to(c, (len(times), 3)) for _, c, _, _ in self._props]
        for c in self.project.characters:
            if c.id == target_id:
                continue
            centre, h, a = self._figures[c.id]
            names.append(c.name or c.id)
            half.append(h)
            axes.append(a)
            centres.append(centre + self.travel(c.id, times))
        boxes = Boxes(
            tuple(names),
            np.array(half, np.float64).reshape(-1, 3),
            np.array(axes, np.float64).reshape(-1, 3, 3),
            np.stack(centres, axis=1) if centres else np.zeros((len(times), 0, 3)),
        )
        return Sight(times, self.travel(target_id, times), boxes, self.sets)


@dataclass(frozen=True)
class Blocking:
    """What hides a target from one candidate camera over the K sampled times."""

    hidden: NDArray[np.bool_]
    """(K,) whether some sight line is blocked at each time."""
    blocker: str | None = None
    """The first thing in the way: at the earliest time, the nearest the camera."""
    first: int = -1
    """The earliest time (index) it is in the way; -1 when nothing is."""

    def merged(self, other: Blocking) -> Blocking:
        """Both targets' blocking (a camera must see each)."""
        hidden = self.hidden | other.hidden
        if other.blocker is not None and (self.blocker is None or other.first < self.first):
            return Blocking(hidden, other.blocker, other.first)
        return Blocking(hidden, self.blocker, self.first)


def blocking(eyes_m: Float, targets_m: Float, boxes: Boxes) -> list[Blocking]:
    """For each of C candidate cameras, when and by what a target is hidden from it.

    `eyes_m` (C, K, 3): each camera at K times; `targets_m` (K, P, 3): the points it must see.
    A sight line is blocked by a box it crosses the surface of (one from a camera inside a room
    to a figure inside it is not)."""
    count, times = eyes_m.shape[:2]
    near = _near(eyes_m, targets_m, boxes)
    if not near.any():
        return [Blocking(np.zeros(times, np.bool_)) for _ in range(count)]
    names = tuple(n for n, keep in zip(boxes.names, near, strict=True) if keep)
    boxes = Boxes(names, boxes.half_m[near], boxes.axes[near], boxes.centres_m[:, near])
    centres = boxes.centres_m
    eye = np.einsum("ckbi,bij->ckbj", eyes_m[:, :, None, :] - centres[None], boxes.axes)
    point = np.einsum("kpbi,bij->kpbj", targets_m[:, :, None, :] - centres[:, None], boxes.axes)
    a = eye[:, :, None]  # (C, K, 1, B, 3)
    d = point[None] - a  # (C, K, P, B, 3)
    h = boxes.half_m
    flat = np.abs(d) < 1e-12
    with np.errstate(divide="ignore", invalid="ignore"):
        t1, t2 = (-h - a) / d, (h - a) / d
    inside = np.abs(a) <= h
    lo = np.where(flat, np.where(inside, -np.inf, np.inf), np.minimum(t1, t2)).max(axis=-1)
    hi = np.where(flat, np.where(inside, np.inf, -np.inf), np.maximum(t1, t2)).min(axis=-1)
    both_inside = inside.all(axis=-1) & (np.abs(point[None]) <= h).all(axis=-1)
    hit = (lo <= hi) & (hi >= 0.0) & (lo <= 1.0) & ~both_inside  # (C, K, P, B)
    hidden = hit.any(axis=(2, 3))
    out = []
    for c in range(count):
        if not hidden[c].any():
            out.append(Blocking(hidden[c]))
            continue
        k = int(np.argmax(hidden[c]))
        nearest = np.where(hit[c, k], lo[c, k], np.inf)
        b = int(np.unravel_index(np.argmin(nearest), nearest.shape)[1])
        out.append(Blocking(hidden[c], boxes.names[b], k))
    return out


def _near(eyes_m: Float, targets_m: Float, boxes: Boxes) -> NDArray[np.bool_]:
    """(B,) the boxes that reach into the bounds of all the sight lines (the others cannot
    block any: most of a scene, most of the time)."""
    ends = np.concatenate([eyes_m.reshape(-1, 3), targets_m.reshape(-1, 3)])
    lo, hi = ends.min(axis=0), ends.max(axis=0)
    reach = np.abs(boxes.axes) @ boxes.half_m[:, :, None]  # (B, 3, 1): half the world bounds
    b_lo = (boxes.centres_m - reach[None, :, :, 0]).min(axis=0)
    b_hi = (boxes.centres_m + reach[None, :, :, 0]).max(axis=0)
    near: NDArray[np.bool_] = np.all((b_lo <= hi) & (b_hi >= lo), axis=1)
    return near


def blockers(eyes_m: Float, targets_m: Float, boxes: Boxes) -> list[str | None]:
    """For each of C candidate cameras (C, K, 3), what first hides a target (K, P, 3), or None."""
    return [b.blocker for b in blocking(eyes_m, targets_m, boxes)]


def choose(
    found: list[Blocking], candidates: Sequence[tuple[float, ...]] = CANDIDATES
) -> tuple[int, CameraMove]:
    """The candidate to film from, given each of `candidates`' blocking ((turn, raise) or
    (turn, raise, distance share)): the first clear one; none clear, the one hidden the fewest
    times if that is at most half the framing's (the share still hidden goes into the move);
    else the framing (0), which says it stays."""
    first = found[0]
    if first.blocker is None:
        return 0, CameraMove()
    counts = [int(b.hidden.sum()) for b in found]
    best = int(np.argmin(counts))
    turn, lift, *rest = candidates[best]
    kept = rest[0] if rest else 1.0
    if counts[best] == 0:
        return best, CameraMove(turn, lift, first.blocker, distance_share=kept)
    if 2 * counts[best] <= counts[0]:
        share = counts[best] / len(first.hidden)
        move = CameraMove(turn, lift, first.blocker, False, share, kept)
        return best, move
    return 0, CameraMove(blocker=first.blocker, clear=False)


def orbited(eye_m: Float, look_m: Float, turn_deg: float, raise_deg: float) -> Float:
    """The camera at `eye_m` turned about the vertical through `look_m` (positive: to its left)
    and raised about `look_m` by degrees, at the same distance from it."""
    offset = np.asarray(eye_m, np.float64) - look_m
    if turn_deg:
        offset = quat.rotate(quat.from_axis_angle((0.0, 1.0, 0.0), -math.radians(turn_deg)), offset)
    if raise_deg:
        flat = math.hypot(offset[0], offset[2])
        distance = float(np.linalg.norm(offset))
        up = math.atan2(offset[1], flat)
        lifted = min(up + math.radians(raise_deg), math.radians(MAX_ELEVATION_DEG))
        across = offset[[0, 2]] / flat if flat > 1e-9 else np.array([0.0, 1.0])
        c = distance * math.cos(lifted)
        offset = np.array([across[0] * c, distance * math.sin(lifted), across[1] * c])
    moved: Float = look_m + offset
    return moved


def _set_candidates(
    eye_m: Float, look_m: Float, targets_m: Float, sets: tuple[FilmedSet, ...]
) -> tuple[list[Candidate], list[Candidate], list[tuple[FilmedSet, NDArray[np.bool_]]]]:
    """The extra places to try for a target standing in an interior set: on its open front
    side, and (last) closer; and for each such set the sampled times (K,) the target stands in
    it. Closer places are tried for any target (a wall right behind the camera)."""
    held = [(s, s.holds(targets_m[:, 0])) for s in sets]
    held = [(s, inside) for s, inside in held if inside.any()]
    fronts: list[Candidate] = []
    for filmed, _ in held[:1]:
        front = front_turn_deg(filmed, eye_m, look_m)
        fronts += [(front + d, 0.0, 1.0) for d in FRONT_TURNS_DEG]
    closer = [(t, 0.0, share) for share in CLOSER_SHARES for t, _, _ in [(0.0, 0.0, 1.0), *fronts]]
    return fronts, closer, held


def _outside_sets(
    eyes_m: Float, held: list[tuple[FilmedSet, NDArray[np.bool_]]], found: list[Blocking]
) -> list[Blocking]:
    """Each candidate's blocking, with the times it stands behind or beside the walls of a set
    its target stands in counted as hidden (by those walls)."""
    out = []
    for c, b in enumerate(found):
        hidden, blocker, first = b.hidden.copy(), b.blocker, b.first
        for filmed, inside in held:
            behind = inside & ~filmed.filmable_from(eyes_m[c])
            if behind.any():
                k = int(np.argmax(behind))
                if blocker is None or k < first:
                    blocker, first = f"{filmed.name}'s walls", k
                hidden |= behind
        out.append(Blocking(hidden, blocker, first))
    return out


def clear_view(
    eye_m: Float, look_m: Float, points_m: Float, sight: Sight
) -> tuple[Float, CameraMove]:
    """The nearest clear place (by `choose`, among `CANDIDATES` and, for a target in an
    interior set, its open front and closer places) for a camera at `eye_m` looking at
    `look_m` to see `points_m` (P, 3) of its target from, following its travel."""
    targets = points_m[None] + sight.travel_m[:, None]
    fronts, closer, held = _set_candidates(eye_m, look_m, targets, sight.sets)
    # In a set its open front comes before rising over the walls for a view from above.
    turns = [(t, r, 1.0) for t, r in CANDIDATES if not r]
    candidates = turns + fronts + [(t, r, 1.0) for t, r in CANDIDATES if r] + closer
    path = eye_m + sight.travel_m
    first = _outside_sets(path[None], held, blocking(path[None], targets, sight.boxes))
    if first[0].blocker is None:
        return eye_m, CameraMove()
    eyes = np.array(
        [look_m + share * (orbited(eye_m, look_m, t, r) - look_m) for t, r, share in candidates]
    )
    walked = eyes[1:, None] + sight.travel_m[None]
    found = first + _outside_sets(walked, held, blocking(walked, targets, sight.boxes))
    best, move = choose(found, candidates)
    return eyes[best], move

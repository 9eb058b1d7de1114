"""Staging: the moves a character makes before and around an action, planned on the scene state
(studio.composer.world) in the order events happen — CONFUCIUS' "before opening a drawer the
actor is expected to be in a suitable position" (seed 000, 4.3–4.4).

The primitives here add clips to a character's `Chain` and update the world: `rise` (stand up
from a seat or the floor), `turn_to` (a turn clip, never a snap), `walk_to` (turn, whole walk
passes and a last part-pass, so the feet stop on the spot) and `face` (turn to a point, or, when
seated, report that the figure cannot). studio.composer.approach builds the approaches of
sitting, handling props and meeting people on them.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable

import numpy as np

from studio.composer.plan import Chain, Item
from studio.composer.world import (
    KNEELING,
    LYING,
    SEATED,
    STANDING,
    Figure,
    World,
    entry_or_none,
    forward_of,
    heading_of,
    norm_deg,
    rotate,
    turn_between,
)
from studio.engine.library import MotionLibrary
from studio.engine.motion import Motion
from studio.engine.registration import channel_for, registration_row
from studio.model.content import AnimationContent
from studio.model.kinds import PropClass, TrackKind
from studio.model.project import track_id

TURN = "turn"
STAND_UP = "stand_up"
MIN_TURN_DEG = 12.0
"""Smaller differences of heading are left as they are (no clip for a shuffle of the feet)."""
WALK_TURN_DEG = 2.0
"""Before a walk, a figure turns unless it already faces its goal this closely (over a few
metres a larger error would miss the spot)."""
SEATED_GAZE_DEG = 45.0
"""How far to the side a seated figure can still look at someone without turning."""
MIN_STEP_M = 0.12
"""A walk shorter than this is not made: the figure is where it has to be."""
LEGS = ("l_hip", "r_hip", "l_knee", "r_knee")

Report = Callable[[str], None]


@functools.cache
def _travel_table(motion: Motion) -> tuple[np.ndarray, np.ndarray]:
    """(time into one pass, distance travelled along +Z since its start) for a travelling
    motion, sampled finely, so a part-pass can be cut to the distance it has to cover."""
    times = np.linspace(0.0, motion.duration_s, 241)
    if motion.translation is None:
        return times, np.zeros_like(times)
    table = motion.table
    z = table.sample_translation(times)[:, 2] - table.sample_translation(np.zeros(1))[0, 2]
    return times, np.maximum.accumulate(z)


def drives_legs(motion: Motion, overrides: dict[str, int] | None) -> bool:
    """Whether a motion needs the legs (a seated figure must stand up for it)."""
    row = registration_row(motion, overrides)
    return any(row.get(j) == 2 for j in LEGS)


class Stager:
    """Adds approach, turn and posture clips to chains, keeping the world up to date."""

    def __init__(
        self,
        world: World,
        library: MotionLibrary,
        registration: dict[str, dict[str, int]],
        notes: list[str],
        problems: list[str],
    ) -> None:
        self.world, self.library, self.registration = world, library, registration
        self.notes, self.problems = notes, problems

    # -- items ---------------------------------------------------------------------------
    def item(
        self,
        agent: str,
        animation: str,
        words: str,
        *,
        loops: int = 1,
        pass_s: float | None = None,
        turn_deg: float = 0.0,
        prop: str | None = None,
    ) -> Item:
        motion = self.library[animation]
        row = registration_row(motion, self.registration.get(animation))
        track = track_id(TrackKind.BODY, agent, channel_for(row))
        content = (
            AnimationContent(animation, prop=prop, turn_deg=round(turn_deg, 3))
            if turn_deg
            else AnimationContent(animation, prop=prop)
        )
        length = motion.duration_s if pass_s is None else pass_s
        return Item(agent, track, content, length, loops, words=words)

    def figure(self, agent: str) -> Figure:
        return self.world.figures[agent]

    # -- posture ---------------------------------------------------------------------------
    def rise(self, chain: Chain, agent: str, words: str) -> None:
        """Stand the figure up if it sits, kneels or lies (before it walks or turns)."""
        fig = self.figure(agent)
        if fig.posture == STANDING:
            return
        was = fig.posture
        chain.add(self.item(agent, STAND_UP, words))
        fig.posture, fig.seat, fig.seat_at = STANDING, None, None
        self.notes.append(f"{agent} stands up first ({was} until then)")

    def needs_standing(self, animation: str) -> bool:
        if animation in (STAND_UP, "wake") or animation not in self.library:
            return False
        return drives_legs(self.library[animation], self.registration.get(animation))

    # -- turning ---------------------------------------------------------------------------
    def turn_to(
        self,
        chain: Chain,
        agent: str,
        heading_deg: float,
        words: str,
        min_deg: float = MIN_TURN_DEG,
    ) -> None:
        fig = self.figure(agent)
        delta = turn_between(fig.heading_deg, heading_deg)
        if abs(delta) < min_deg:
            return
        if TURN not in self.library:
            self.problems.append(f"'{words}': no turn motion in the library; {agent} does not turn")
            return
        self.rise(chain, agent, words)
        chain.add(self.item(agent, TURN, words, turn_deg=delta))
        fig.heading_deg = norm_deg(fig.heading_deg + delta)

    def face(
        self,
        chain: Chain,
        agent: str,
        point: np.ndarray,
        whom: str,
        words: str,
        min_deg: float = MIN_TURN_DEG,
        required: bool = True,
    ) -> None:
        """Turn to `point` ("waved at her"); a seated figure only looks, within its reach."""
        fig = self.figure(agent)
        if fig.distance(point) < 1e-6:
            return
        if fig.posture != STANDING:
            off = fig.off_deg(point)
            if off > SEATED_GAZE_DEG:
                (self.problems if required else self.notes).append(
                    f"'{words}': {agent} is {fig.posture} and {whom} is {off:.0f}° to the side;"
                    f" {agent} does not turn to {whom}"
                )
            return
        self.turn_to(chain, agent, fig.bearing(point), words, min_deg=min_deg)

    # -- walking ---------------------------------------------------------------------------
    def walk_to(
        self,
        chain: Chain,
        agent: str,
        point: np.ndarray,
        words: str,
        *,
        motion: str = "walk",
        stop_m: float = 0.0,
        min_step_m: float = MIN_STEP_M,
    ) -> float:
        """Turn towards `point` and walk there (stopping `stop_m` short): whole passes, then a
        part-pass cut to the distance left. Returns the metres walked."""
        fig = self.figure(agent)
        target = np.asarray(point, np.float64)
        gap = fig.distance(target) - stop_m
        if gap < min_step_m:
            return 0.0
        self.rise(chain, agent, words)
        walked = 0.0
        waypoint = self.detour(fig.ground, target)
        if waypoint is not None:
            # Round the table (or chair) in the way, by a point beside it.
            self.turn_to(chain, agent, fig.bearing(waypoint), words, min_deg=WALK_TURN_DEG)
            walked = self.walk_ahead(chain, agent, fig.distance(waypoint), words, motion=motion)
            gap = fig.distance(target) - stop_m
            if gap < min_step_m:
                return walked
        self.turn_to(chain, agent, fig.bearing(target), words, min_deg=WALK_TURN_DEG)
        return walked + self.walk_ahead(
            chain, agent, gap, words, motion=motion, min_step_m=min_step_m
        )

    def detour(self, start: np.ndarray, end: np.ndarray) -> np.ndarray | None:
        """A point to walk by so that the way from `start` to `end` passes no big prop's
        footprint (grown by half a body), or None if the straight way is clear (or no single
        point beside the prop clears it)."""
        for prop in self.world.props.values():
            if prop.prop_class is not PropClass.BIG:
                continue
            entry = entry_or_none(prop.kind)
            if entry is None:
                continue
            low, high = entry.bounds_m()
            origin = self.world.prop_ground(prop.id)
            local = [rotate(q - origin, -prop.heading_deg) for q in (start, end)]
            if not _crosses(local[0], local[1], low, high, BODY_M / 2):
                continue
            # Beside the prop, on the side of the way its middle is not on.
            along = end - start
            side = np.array([along[1], -along[0]]) / max(float(np.linalg.norm(along)), 1e-9)
            if float((origin - start) @ side) > 0:
                side = -side
            spot: np.ndarray = origin + side * (_radius_m(prop.kind) + BODY_M + 0.15)
            if self.clear(spot, None) and self.clear(end, spot):
                return spot
        return None

    def walk_ahead(
        self,
        chain: Chain,
        agent: str,
        distance_m: float,
        words: str,
        *,
        motion: str = "walk",
        min_step_m: float = MIN_STEP_M,
    ) -> float:
        """Walk `distance_m` the way the figure faces: whole passes, then a part-pass."""
        fig = self.figure(agent)
        m = self.library[motion]
        stride = float(np.linalg.norm(m.advance_m))
        if stride <= 0:
            return 0.0
        passes = math.floor(distance_m / stride + 1e-6)
        rest = distance_m - passes * stride
        walked = 0.0
        if passes:
            chain.add(self.item(agent, motion, words, loops=passes))
            walked = passes * stride
        times, travel = _travel_table(m)
        if rest >= min_step_m:
            k = int(np.searchsorted(travel, rest))
            if 0 < k < len(times):
                cut_s = float(times[k])
                chain.add(self.item(agent, motion, words, pass_s=round(cut_s, 4)))
                walked += float(travel[k])
        # The engine carries a walk's travel along the heading the figure has when it starts.
        fig.ground = fig.ground + forward_of(fig.heading_deg) * walked
        fig.set_id = self.world.set_containing(fig.ground)
        return walked

    def stride(self, motion: str = "walk") -> float:
        return float(np.linalg.norm(self.library[motion].advance_m))

    # -- places ----------------------------------------------------------------------------
    def spot_near(
        self, agent: str, other: Figure, distance_m: float, spread_deg: float
    ) -> np.ndarray:
        """Where `agent` stands to meet `other`: `distance_m` from it, `spread_deg` to one side
        of the way it faces (the side nearer `agent`), so both can see each other and the
        camera in front of them sees both — or, if a table or a chair is there or in the way,
        further round, where it is clear."""
        fig = self.figure(agent)
        candidates = []
        for k, turn in enumerate((0.0, 35.0, 70.0, 110.0, 145.0)):
            for side in (spread_deg + turn, -spread_deg - turn):
                spot = other.ground + forward_of(other.heading_deg + side) * distance_m
                near = float(np.linalg.norm(spot - fig.ground)) if fig.placed else abs(side)
                candidates.append((k, near, spot))
        candidates.sort(key=lambda c: (c[0], c[1]))
        start = fig.ground if fig.placed else None
        for _, _, spot in candidates:
            if self.clear(spot, start, but=other.seat):
                return spot
        return candidates[0][2]

    def clear(self, spot: np.ndarray, start: np.ndarray | None, but: str | None = None) -> bool:
        """Whether one can stand at `spot` (and walk there straight from `start`) without
        standing in or walking through a big prop (a table, a chair) or another person."""
        obstacles = [
            (self.world.prop_ground(p.id), _radius_m(p.kind) + BODY_M)
            for p in self.world.props.values()
            if p.prop_class is PropClass.BIG and p.id != but
        ]
        for ground, radius in obstacles:
            if float(np.linalg.norm(spot - ground)) < radius:
                return False
            if start is not None and _segment_gap(start, spot, ground) < radius - 0.1:
                return False
        return True

    def free_spot(self, set_id: str | None, agent: str) -> tuple[np.ndarray, float]:
        """A place to stand, clear of everyone and everything: in the set (around its middle,
        facing its open front) or, outside any set, along +X as a line-up."""
        taken = [f.ground for f in self.world.figures.values() if f.placed and f.id != agent]
        taken += [self.world.prop_ground(p) for p in self.world.props if p not in self.world.sets]
        if set_id is not None:
            prop = self.world.props[set_id]
            middle = self.world.set_site(set_id, "x_in")
            assert middle is not None
            for dx, dz in _SPOTS:
                spot = middle + rotate(np.array([dx, dz]), prop.heading_deg)
                if all(float(np.linalg.norm(spot - t)) > 1.0 for t in taken):
                    return spot, prop.heading_deg
            return middle, prop.heading_deg
        xs = [t[0] for t in taken]
        x = max(xs) + 1.2 if xs else 0.0
        return np.array([round(x, 6), 0.0]), 0.0


BODY_M = 0.3
"""Room a standing figure needs around it."""


def _radius_m(kind: str) -> float:
    """The radius of a circle round a prop's footprint."""
    entry = entry_or_none(kind)
    if entry is None:
        return 0.3
    low, high = entry.bounds_m()
    return float(np.hypot(max(abs(low[0]), abs(high[0])), max(abs(low[2]), abs(high[2]))))


def _crosses(a: np.ndarray, b: np.ndarray, low: np.ndarray, high: np.ndarray, grow: float) -> bool:
    """Whether the way a-b (in a prop's frame, x and z) passes over its footprint grown by
    `grow`, leaving out its last 15 cm (the spot one walks to may touch the footprint's edge)."""
    length = float(np.linalg.norm(b - a))
    if length < 1e-6:
        return False
    u = np.linspace(0.0, max(0.0, 1.0 - 0.15 / length), 60)[:, None]
    points = a + u * (b - a)
    inside = (
        (points[:, 0] > low[0] - grow)
        & (points[:, 0] < high[0] + grow)
        & (points[:, 1] > low[2] - grow)
        & (points[:, 1] < high[2] + grow)
    )
    return bool(inside.any())


def _segment_gap(a: np.ndarray, b: np.ndarray, point: np.ndarray) -> float:
    """The distance from `point` to the segment a-b (floor coordinates)."""
    ab = b - a
    length = float(ab @ ab)
    u = 0.0 if length < 1e-12 else min(1.0, max(0.0, float((point - a) @ ab) / length))
    return float(np.linalg.norm(a + u * ab - point))


_SPOTS = ((0.0, 0.6), (-1.4, 0.6), (1.4, 0.6), (-0.7, -0.6), (0.7, -0.6), (-2.6, 1.0), (2.6, 1.0))
"""Places to stand in a set, around its middle (x_in), in the set's own frame (+Z its front)."""


def heading_from(a: np.ndarray, b: np.ndarray) -> float:
    return heading_of(np.asarray(b, np.float64) - np.asarray(a, np.float64))


__all__ = ["KNEELING", "LYING", "SEATED", "STANDING", "Stager", "heading_from"]

"""Approaches: what a character does before an action so that it is in a suitable position
(seed 000, 4.3–4.4) — entering a set through its door, sitting on a seat (walk to its front,
turn, sit), meeting someone at a conversational, hugging or handing-over distance face to face,
going to a prop until it is within reach, facing whom it waves at or talks to — and the
listener who turns to the speaker. Each plans clips with studio.composer.staging's primitives.
"""

from __future__ import annotations

import numpy as np

from studio.composer.plan import Chain
from studio.composer.semantics import Event, PropRef
from studio.composer.staging import Stager
from studio.composer.world import (
    SEATED,
    STANDING,
    Figure,
    Float,
    World,
    entry_or_none,
    forward_of,
    norm_deg,
    rotate,
)
from studio.core.ids import next_id
from studio.engine.props import catalogue
from studio.engine.sites import FAR_DISTANCE_M, NEAR_DISTANCE_M
from studio.model.kinds import PropClass
from studio.model.project import Prop

CONVERSATION_M = 1.4
"""How far apart two people stand to talk (ground points)."""
CONVERSATION_SPREAD_DEG = 38.0
"""Someone joining a person stands this far round from where that person faces: both can see
each other and a camera in front sees both."""
MEET_M = {"hug": 0.42, "kiss": 0.45, "push": 0.6, "pull": 0.6, "kick": 0.75, "knock": 0.6}
"""Ground distance to a person for actions that touch them."""
SEATS = frozenset({"chair"})
BESIDE_DEG, BESIDE_M = 38.0, 1.3
"""A chair "next to" a seated person: this far round from the way she faces, this far from
her seat, turned towards her (both can look at each other within a seated gaze)."""
TABLES = frozenset({"table", "desk"})
SET_GAP_M = 10.0
"""Sets the story adds after the first stand side by side along +X, this far apart."""
GENERIC_PLACES = frozenset({"room", "place", "house", "home", "building", "inside"})
DOORS = frozenset({"door", "doorway", "exit", "entrance", "gate"})
WAIT_SIDE_M, WAIT_STEP_M = 1.7, 0.9
"""Someone waiting to come in stands this far to the side of the doorway, behind the back wall
(and the next one a step further)."""


class Approacher:
    """Plans the approach clips of events on the world, through a Stager."""

    def __init__(self, stager: Stager, world: World) -> None:
        self.stager, self.world = stager, world
        self.sides_taken: dict[str, set[float]] = {}
        """Per table, the sides (degrees round from its front) that have a chair."""
        self.waiting: dict[str, int] = {}
        """Per set, how many have waited outside it to come in."""
        self.aliases: dict[str, str] = {}
        """A place or door the story names again ("the room" for the kitchen one is in), by
        the id the interpreter gave it, to the set it means."""

    @property
    def notes(self) -> list[str]:
        return self.stager.notes

    @property
    def problems(self) -> list[str]:
        return self.stager.problems

    # -- sets ------------------------------------------------------------------------------
    def set_for(self, ref: PropRef, agent: str, path: str | None) -> str | None:
        """The set a place word means: the one the character is in for "left the room", the
        story's current one for "the room" again, else the set `ref` names (added now)."""
        if ref.id in self.aliases:
            return self.aliases[ref.id]
        entry = entry_or_none(ref.kind)
        if entry is None or not entry.is_set:
            return None
        fig = self.world.figures.get(agent)
        here = fig.set_id if fig is not None else None
        if ref.id in self.world.props:
            return ref.id
        generic = ref.name in GENERIC_PLACES or ref.kind in GENERIC_PLACES
        if path == "out_of" and here is not None:
            self.aliases[ref.id] = here
            return here
        if generic and self.world.current_set is not None:
            self.aliases[ref.id] = self.world.current_set
            return self.world.current_set
        return self.add_set(ref)

    def add_set(self, ref: PropRef) -> str:
        xs = [self.world.props[s].position[0] for s in self.world.sets]
        x = max(xs) + SET_GAP_M if xs else 0.0
        self.world.props[ref.id] = Prop(ref.id, ref.kind, ref.prop_class, ref.name, (x, 0.0, 0.0))
        self.world.new_props.append(ref.id)
        self.world.sets.append(ref.id)
        self.notes.append(f"the scene is in {ref.id} ({ref.kind}) from here on")
        return ref.id

    def is_door(self, ref: PropRef | None, agent: str) -> str | None:
        """The set whose doorway "the door" means (the character's, or the story's), if any."""
        if ref is None or ref.kind not in DOORS or ref.id in self.world.props:
            return None
        fig = self.world.figures.get(agent)
        here = (fig.set_id if fig is not None else None) or self.world.current_set
        if here is not None and self.world.set_site(here, "x_door") is not None:
            return here
        return None

    # -- the first place of a figure --------------------------------------------------------
    def place_new(self, agent: str, e: Event, entering: bool = True) -> None:
        """Decide where a character the story has just brought in starts: outside the door of
        the set it walks into (`entering`: the event is its own), else at a free spot of the
        current set (or in a line-up)."""
        fig = self.world.figures[agent]
        if fig.placed:
            return
        target = None
        comes_in = entering and e.path == "into" and e.animation in ("walk", "run")
        if comes_in:
            target = self.set_for(e.goal, agent, e.path) if e.goal else self.room()
        if target is not None:
            fig.ground, fig.heading_deg = self._waiting_spot(agent, target)
            fig.set_id = None
        else:
            fig.ground, fig.heading_deg = self.stager.free_spot(self.world.current_set, agent)
            fig.set_id = self.world.set_containing(fig.ground)
            others = self.world.others_in(fig.set_id, agent)
            if others:
                fig.heading_deg = fig.bearing(np.mean([o.ground for o in others], axis=0))
        fig.placed = True
        character = self.world.characters[agent]
        x, z = (round(float(v), 6) for v in fig.ground)
        character.position = (x, 0.0, z)
        character.heading_deg = norm_deg(fig.heading_deg)

    def room(self) -> str:
        """The set the story is in; when it names none and someone comes in or goes out, a
        room around everyone placed so far ("Lucy came in": there is a room with a door)."""
        if self.world.current_set is not None:
            return self.world.current_set
        points = [f.ground for f in self.world.figures.values() if f.placed]
        points += [self.world.prop_ground(p) for p in self.world.props]
        centre = np.mean(points, axis=0) if points else np.zeros(2)
        ident = next_id("room", set(self.world.props) | set(self.world.characters))
        x, z = (round(float(v), 6) for v in centre)
        self.world.props[ident] = Prop(ident, "room", PropClass.STAGE, "room", (x, 0.0, z))
        self.world.new_props.append(ident)
        self.world.sets.append(ident)
        for f in self.world.figures.values():
            if f.placed:
                f.set_id = self.world.set_containing(f.ground)
        self.notes.append(f"someone comes in or goes out: the scene is in {ident} (a room)")
        return ident

    def _waiting_spot(self, agent: str, set_id: str) -> tuple[Float, float]:
        """Where someone who will come into a set waits: outside its doorway, or, once others
        are on stage, behind its back wall to one side, out of the camera's sight."""
        outside = self.world.set_site(set_id, "x_outside")
        door = self.world.set_site(set_id, "x_door")
        assert outside is not None and door is not None
        k = self.waiting.get(set_id, 0)
        self.waiting[set_id] = k + 1
        if not any(f.placed for f in self.world.figures.values()):
            return outside, Figure(agent, outside, 0.0).bearing(door)
        heading = self.world.props[set_id].heading_deg
        spot = outside + rotate(np.array([-WAIT_SIDE_M - WAIT_STEP_M * k, -0.5]), heading)
        return spot, Figure(agent, spot, 0.0).bearing(outside)

    # -- locomotion ------------------------------------------------------------------------
    def locomote(self, chain: Chain, e: Event, agent: str, motion: str) -> bool:
        """Plan a walk or run with a place to go; False if it has none (walk ahead)."""
        words = e.clause.text
        fig = self.world.figures[agent]
        door_set = self.is_door(e.goal, agent)
        if door_set is not None and e.goal is not None:
            self.aliases[e.goal.id] = door_set
            door = self.world.set_site(door_set, "x_door")
            assert door is not None
            self.stager.walk_to(chain, agent, door, words, motion=motion)
            self.notes.append(f"{agent} goes to the doorway of {door_set}")
            return True
        target = None
        if e.goal is not None:
            target = self.set_for(e.goal, agent, e.path)
        elif e.path == "into":
            target = self.room()
        elif e.path == "out_of":
            target = fig.set_id or self.room()
        if target is None:
            return False
        if e.path == "out_of" or (e.path is None and fig.set_id == target):
            self._leave(chain, agent, target, words, motion)
        else:
            self._enter(chain, agent, target, words, motion)
        return True

    def _enter(self, chain: Chain, agent: str, set_id: str, words: str, motion: str) -> None:
        fig = self.world.figures[agent]
        door = self.world.set_site(set_id, "x_door")
        outside = self.world.set_site(set_id, "x_outside")
        assert door is not None and outside is not None
        if fig.set_id != set_id:
            if fig.distance(outside) > 0.3:
                self.stager.walk_to(chain, agent, outside, words, motion=motion)
            self.stager.walk_to(chain, agent, door, words, motion=motion)
        others = self.world.others_in(set_id, agent)
        if others:
            other = others[-1]
            spot = self.stager.spot_near(agent, other, CONVERSATION_M, CONVERSATION_SPREAD_DEG)
            self.stager.walk_to(chain, agent, spot, words, motion=motion)
            self.stager.face(chain, agent, other.body, other.id, words)
            fig.partner = fig.partner or other.id
        else:
            spot, heading = self.stager.free_spot(set_id, agent)
            self.stager.walk_to(chain, agent, spot, words, motion=motion)
            self.stager.turn_to(chain, agent, heading, words)
        fig.set_id = set_id
        self.notes.append(f"{agent} comes into {set_id} through its door")

    def _leave(self, chain: Chain, agent: str, set_id: str, words: str, motion: str) -> None:
        fig = self.world.figures[agent]
        door = self.world.set_site(set_id, "x_door")
        outside = self.world.set_site(set_id, "x_outside")
        assert door is not None and outside is not None
        if fig.distance(door) > 0.3:
            self.stager.walk_to(chain, agent, door, words, motion=motion)
        self.stager.walk_to(chain, agent, outside, words, motion=motion)
        fig.set_id = None
        self.notes.append(f"{agent} leaves {set_id} through its door")

    def walk_to_prop(self, chain: Chain, e: Event, agent: str, motion: str, ref: PropRef) -> bool:
        """A walk to a prop already in the scene: to its front, then facing it."""
        if ref.id not in self.world.props or ref.id in self.world.sets:
            return False
        prop = self.world.props[ref.id]
        if e.path in ("towards", "from"):
            return False
        where = self._nearest_side(prop, self.world.figures[agent].ground)
        self.stager.walk_to(chain, agent, where, e.clause.text, motion=motion)
        self.stager.face(chain, agent, self.world.prop_ground(ref.id), ref.id, e.clause.text)
        return True

    def _nearest_side(self, prop: Prop, point: np.ndarray) -> np.ndarray:
        """The side of a prop (x_front, x_back, x_left, x_right) nearest `point`, in the world:
        "walked to the door" stops on this side of it."""
        entry = entry_or_none(prop.kind)
        ground = np.array([prop.position[0], prop.position[2]], np.float64)
        if entry is None:
            return ground
        sides = [n for n in ("x_front", "x_back", "x_left", "x_right") if n in entry.space_sites]
        spots = [
            ground + rotate(np.array([entry.site(n)[0], entry.site(n)[2]]), prop.heading_deg)
            for n in sides
        ]
        return min(spots, key=lambda q: float(np.linalg.norm(q - point)), default=ground)

    def _front_of(self, prop: Prop) -> np.ndarray:
        """Where a figure stands to use a big prop: its user side's site, in the world."""
        entry = entry_or_none(prop.kind)
        ground = np.array([prop.position[0], prop.position[2]], np.float64)
        if entry is None:
            return ground
        side = entry.site(entry.user_side)
        return ground + rotate(np.array([side[0], side[2]]), prop.heading_deg)

    # -- sitting ---------------------------------------------------------------------------
    def sit(self, chain: Chain, e: Event, agent: str, back_m: float) -> bool:
        """Walk to the seat, turn one's back to it and sit (`back_m`: how far behind the feet
        the sit-down puts the hip). A seat the story has not placed is put behind the sitter
        (at a table, one of its sides); with none named, a chair is brought. False: the figure
        already sits there."""
        fig = self.world.figures[agent]
        words = e.clause.text
        ref = e.prop
        if ref is not None and ref.kind in TABLES:
            seat = self._chair_at_table(agent, ref, back_m)
        elif ref is not None and ref.kind in SEATS:
            seat = ref.id
        else:
            seat = None
        if fig.posture == SEATED and (seat is None or seat == fig.seat):
            self.notes.append(f"'{words}': {agent} is seated already")
            return False
        if seat is None and e.recipient is not None and e.recipient != agent:
            seat = self._chair_beside(agent, e.recipient, back_m)
        if seat is None or seat not in self.world.props:
            self.stager.rise(chain, agent, words)
            ident = seat or (ref.id if ref is not None else self._new_chair_id())
            kind = ref.kind if ref is not None and ref.kind in SEATS else "chair"
            self._chair_behind(chain, agent, ident, kind, back_m, ref)
            seat = ident
        else:
            chair = self.world.props[seat]
            stand = self.world.prop_ground(seat) + forward_of(chair.heading_deg) * back_m
            self.stager.walk_to(chain, agent, stand, words)
            self.stager.turn_to(chain, agent, chair.heading_deg, words)
        fig.seat = seat
        fig.seat_at = self.world.prop_ground(seat)
        return True

    def _chair_beside(self, agent: str, other: str, back_m: float) -> str | None:
        """ "Sat down next to her": a chair at her side, a little ahead and turned towards her,
        so the two can look at each other while seated. None if she does not sit."""
        them = self.world.figures[other]
        if them.seat is None or them.seat not in self.world.props:
            return None
        seat = self.world.props[them.seat]
        centre = self.world.prop_ground(them.seat)
        fig = self.world.figures[agent]
        best = None
        for side in (BESIDE_DEG, -BESIDE_DEG):
            spot = centre + forward_of(seat.heading_deg + side) * BESIDE_M
            cost = float(np.linalg.norm(spot - fig.ground))
            if best is None or cost < best[0]:
                best = (cost, spot)
        assert best is not None
        spot = best[1]
        ident = self._new_chair_id()
        x, z = (round(float(v), 6) for v in spot)
        heading = Figure(agent, spot, 0.0).bearing(centre)
        self.world.props[ident] = Prop(ident, "chair", PropClass.BIG, "chair", (x, 0.0, z), heading)
        self.world.new_props.append(ident)
        self.notes.append(f"{ident} stands next to {them.seat} for {agent}, turned to {other}")
        del back_m
        return ident

    def _new_chair_id(self) -> str:
        taken = set(self.world.props) | set(self.world.characters)
        return next_id("chair", taken)

    def _chair_behind(
        self, chain: Chain, agent: str, ident: str, kind: str, back_m: float, ref: PropRef | None
    ) -> None:
        """A new seat behind the sitter, who first turns to the others in the set (or to its
        open front) so that it sits facing them."""
        fig = self.world.figures[agent]
        if fig.set_id is not None:
            heading = self.world.props[fig.set_id].heading_deg
            others = self.world.others_in(fig.set_id, agent)
            if others:
                heading = fig.bearing(np.mean([o.ground for o in others], axis=0))
            self.stager.turn_to(chain, agent, heading, ref.name if ref else "sit")
        centre = fig.ground - fig.forward * back_m
        x, z = (round(float(v), 6) for v in centre)
        name = ref.name if ref is not None else kind
        entry = catalogue().resolve(kind).entry
        prop = Prop(ident, kind, entry.prop_class, name, (x, 0.0, z), norm_deg(fig.heading_deg))
        self.world.props[ident] = prop
        self.world.new_props.append(ident)
        self.notes.append(f"{ident} stands behind {agent} to sit on")

    def _chair_at_table(self, agent: str, ref: PropRef, back_m: float) -> str:
        """A chair at one side of the table (added first if new), facing it."""
        if ref.id not in self.world.props:
            fig = self.world.figures[agent]
            centre = fig.ground + fig.forward * 1.4
            x, z = (round(float(v), 6) for v in centre)
            heading = norm_deg(fig.heading_deg + 90.0)
            entry = catalogue().resolve(ref.kind).entry
            table = Prop(ref.id, ref.kind, entry.prop_class, ref.name, (x, 0.0, z), heading)
            self.world.props[ref.id] = table
            self.world.new_props.append(ref.id)
        table = self.world.props[ref.id]
        taken = self.sides_taken.setdefault(ref.id, set())
        free = [side for side in (0.0, 180.0, 90.0, -90.0) if side not in taken]
        if not free:
            free, taken = [0.0, 180.0, 90.0, -90.0], set()
            self.sides_taken[ref.id] = taken
        _, high = catalogue().resolve(ref.kind).entry.bounds_m()
        fig = self.world.figures[agent]

        def seat_centre(side_deg: float) -> np.ndarray:
            half = float(high[2]) if side_deg in (0.0, 180.0) else float(high[0])
            out = forward_of(table.heading_deg + side_deg)
            # The seat stands out from the edge so that the sitter's feet stay clear of it.
            spot: np.ndarray = self.world.prop_ground(ref.id) + out * (half + back_m + 0.08)
            return spot

        # The long sides first (two sitters face each other), the nearer of those first.
        side_deg = min(
            free,
            key=lambda d: (d in (90.0, -90.0), float(np.linalg.norm(seat_centre(d) - fig.ground))),
        )
        taken.add(side_deg)
        centre = seat_centre(side_deg)
        ident = next_id("chair", set(self.world.props) | set(self.world.characters))
        x, z = (round(float(v), 6) for v in centre)
        chair_heading = norm_deg(table.heading_deg + side_deg + 180.0)
        chair = Prop(ident, "chair", PropClass.BIG, "chair", (x, 0.0, z), chair_heading)
        self.world.props[ident] = chair
        self.world.new_props.append(ident)
        self.notes.append(f"{ident} stands at {ref.id} for {agent}")
        return ident

    # -- people ----------------------------------------------------------------------------
    def meet(
        self,
        chain: Chain,
        e: Event,
        agent: str,
        other: str,
        distance_m: float,
        within_m: float = 0.25,
        motion: str = "walk",
    ) -> None:
        """Walk up to `other` until `distance_m` apart (to `within_m`), face to face."""
        fig, them = self.world.figures[agent], self.world.figures[other]
        words = e.clause.text
        if abs(fig.distance(them.ground) - distance_m) > within_m:
            direction = fig.ground - them.ground
            norm = float(np.linalg.norm(direction))
            direction = direction / norm if norm > 1e-6 else them.forward
            if them.posture != STANDING:
                spot = self.stager.spot_near(agent, them, distance_m, 20.0)
            else:
                spot = them.ground + direction * distance_m
            self.stager.walk_to(chain, agent, spot, words, motion=motion, min_step_m=within_m)
        self.stager.face(
            chain, agent, them.ground, other, words, min_deg=2.0 if within_m < 0.1 else 12.0
        )

    def near(self, chain: Chain, e: Event, agent: str, ref: PropRef) -> None:
        """Go to a prop already placed until it is within reach, and face it."""
        if ref.id not in self.world.props or self.world.holder(ref.id) is not None:
            return
        prop = self.world.props[ref.id]
        words = e.clause.text
        reach = NEAR_DISTANCE_M
        if prop.prop_class is PropClass.BIG:
            where = self._front_of(prop)
            self.stager.walk_to(chain, agent, where, words)
        elif prop.prop_class is PropClass.STAGE:
            reach = FAR_DISTANCE_M
            self.stager.walk_to(chain, agent, self.world.prop_ground(ref.id), words, stop_m=reach)
        else:
            self.stager.walk_to(chain, agent, self.world.prop_ground(ref.id), words, stop_m=reach)
        self.stager.face(chain, agent, self.world.prop_ground(ref.id), ref.id, words)

    def addressee(self, e: Event, agent: str) -> str | None:
        """Whom a line is said to: the person named ("said to her"), else the one the speaker
        last turned to, else the one other person in the set."""
        if e.recipient is not None and e.recipient != agent:
            return e.recipient
        fig = self.world.figures[agent]
        if fig.partner is not None and fig.partner in self.world.figures:
            return fig.partner
        others = self.world.others_in(fig.set_id, agent)
        if len(others) == 1:
            return others[0].id
        return None

    def listen(self, listener: str, speaker: str, words: str) -> Chain:
        """The listener turns to the speaker (a seated one only looks)."""
        chain = Chain()
        them = self.world.figures[speaker]
        self.stager.face(chain, listener, them.body, speaker, words, required=False)
        return chain

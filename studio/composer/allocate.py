"""The media allocator of CONFUCIUS' Fig. 1: each event's content goes to animation (a body clip
on the channel its registration row calls for), speech (the quoted line, with the voice its
communication verb gives) or, optionally, narration; props go to the characters' space sites and
locomotion gets the loops its path needs.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from studio.composer.put_on import WALK, Floor, PutOn, stage_put_on
from studio.composer.semantics import Event, Interpreter, PropRef
from studio.core.time import TimeExpr
from studio.engine.humanoid import Skeleton
from studio.engine.library import MotionLibrary
from studio.engine.motion import LoopMode
from studio.engine.prop_motion import SET_DOWN
from studio.engine.props import PropEntry, UnknownPropError, UnknownPurposeError, catalogue
from studio.engine.registration import channel_for, registration_row
from studio.engine.sites import FAR_DISTANCE_M, NEAR_DISTANCE_M
from studio.model.content import AnimationContent, ClipContent, SpeechContent
from studio.model.kinds import PropClass, TrackKind
from studio.model.markup import Markup, MarkupElement, MarkupNode, layout
from studio.model.project import Character, Clip, Project, Prop, track_id
from studio.model.schedule import estimate_word_times

CHARACTER_SPACING_M = 1.2
OVERSHOOT_PASSES = 0.2
"""How far past a goal's front (in passes) a walk to it may end, rather than stop a pass short."""
"""New characters stand this far apart along +X, facing +Z."""
HAND_ANIMATIONS = frozenset(
    {"pick_up", "put_down", "put_on", "give", "throw", "drink", "push", "pull"}
)
RELEASES = frozenset({"put_down", "put_on", "give", "throw"})
_VOICE_ELEMENTS = (("volume", "level"), ("pitch", "base"), ("rate", "speed"))

SpeechLength = Callable[[Markup, Character], float]


def estimated_length(markup: Markup, character: Character) -> float:
    """Seconds a line lasts before synthesis: the schedule's own estimate, so the two agree."""
    times = estimate_word_times(layout(markup).words)
    return times[-1][1] if times else 0.0


@dataclass
class Item:
    """One clip to make: who, on which track, what, one pass's length and its loops."""

    character: str
    track: str
    content: ClipContent
    pass_s: float | None
    loops: int = 1
    loopable: bool = False
    start_s: float = 0.0
    words: str = ""
    clip_id: str = ""

    @property
    def length_s(self) -> float:
        return (self.pass_s or 0.0) * self.loops

    @property
    def end_s(self) -> float:
        return self.start_s + self.length_s

    def clip(self) -> Clip:
        duration = None if isinstance(self.content, SpeechContent) else self.pass_s
        return Clip(
            self.clip_id, TimeExpr.at(round(self.start_s, 6)), self.content, duration, self.loops
        )


@dataclass
class Block:
    """What one clause shows: its clips, all starting together, and its emotion."""

    event: Event
    items: list[Item] = field(default_factory=list)
    start_s: float = 0.0
    links: list[tuple[Item, Item]] = field(default_factory=list)
    """Clips of the block that follow one another (the walk to a table meets the put on it)."""

    @property
    def length_s(self) -> float:
        """Until its last clip ends (a walk to a table, then the put on it, are one block)."""
        return max((i.end_s - self.start_s for i in self.items), default=0.0)

    @property
    def end_s(self) -> float:
        return self.start_s + self.length_s

    def move(self, start_s: float) -> None:
        for i in self.items:
            i.start_s += start_s - self.start_s
        self.start_s = start_s

    def extend(self, length_s: float) -> bool:
        """Loop the loopable clips to last at least `length_s`; False if none can."""
        grown = False
        for i in self.items:
            if i.loopable and i.pass_s and i.length_s < length_s:
                i.loops = math.ceil(length_s / i.pass_s - 1e-9)
                grown = True
        return grown


@dataclass
class Stage:
    """Where everyone and everything is, as the allocator places them."""

    characters: dict[str, Character]
    new_characters: list[str] = field(default_factory=list)
    props: dict[str, Prop] = field(default_factory=dict)
    new_props: list[str] = field(default_factory=list)
    held: dict[str, str] = field(default_factory=dict)
    headings: dict[str, float] = field(default_factory=dict)
    ground: dict[str, np.ndarray] = field(default_factory=dict)
    """Where a character stands after the walks to goals (and to surfaces) allocated so far."""


class Allocator:
    def __init__(
        self,
        project: Project,
        interp: Interpreter,
        library: MotionLibrary,
        speech_length: SpeechLength,
        notes: list[str],
    ) -> None:
        self.project, self.interp, self.library = project, interp, library
        self.speech_length, self.notes = speech_length, notes
        self.stage = Stage({c.id: c for c in project.characters})
        self.stage.props = {p.id: p for p in project.props}

    # -- cast and props --------------------------------------------------------------------
    def character(self, ident: str) -> Character:
        found = self.stage.characters.get(ident)
        if found is None:
            member = next(c for c in self.interp.cast if c.id == ident)
            xs = [c.position[0] for c in self.stage.characters.values()]
            x = max(xs) + CHARACTER_SPACING_M if xs else 0.0
            found = Character(ident, member.name, position=(round(x, 6), 0.0, 0.0))
            self.stage.characters[ident] = found
            self.stage.new_characters.append(ident)
        return found

    def _forward(self, ident: str) -> np.ndarray:
        heading = self.stage.headings.get(ident, self.character(ident).heading_deg)
        rad = math.radians(heading)
        return np.array([math.sin(rad), 0.0, math.cos(rad)])

    def place(self, ref: PropRef, ident: str, distance_m: float) -> Prop:
        """The prop `ref`, put `distance_m` in front of the character if it is new, turned so
        that the side it is used from (its user side: x_front, a desk's x_back) faces the
        character: a chair's seat faces the sitter, a door's front the walker. A prop put where
        the character stands (a house walked out of) faces the way the character does."""
        if ref.id in self.stage.props:
            return self.stage.props[ref.id]
        forward = self._forward(ident)
        ground = np.array(self.character(ident).position) + forward * distance_m
        x, _, z = (round(float(v), 6) for v in ground)
        toward = -forward if distance_m > 0 else forward
        heading = _facing(ref.kind, toward)
        prop = Prop(ref.id, ref.kind, ref.prop_class, ref.name, (x, 0.0, z), heading)
        self.stage.props[ref.id] = prop
        self.stage.new_props.append(ref.id)
        return prop

    # -- blocks ----------------------------------------------------------------------------
    def block(self, e: Event) -> Block:
        b = Block(e)
        for agent in e.agents:
            self.character(agent)
            if e.recipient:
                self.character(e.recipient)
            if e.animation is not None:
                item = self._animation(e, agent)
                self._walked(e, agent, item)
                staged = self._put_on(e, agent, item)
                b.items.extend(staged)
                b.links.extend(itertools.pairwise(staged))
            if e.speech is not None:
                b.items.append(self._speech(e, agent))
        return b

    def _animation(self, e: Event, agent: str) -> Item:
        assert e.animation is not None
        motion = self.library[e.animation]
        row = registration_row(motion, self.project.registration.get(motion.name))
        channel = channel_for(row)
        loops, prop = e.loops, None
        if e.goal is not None and motion.loop is LoopMode.CYCLE:
            loops = self._path_loops(e, agent, e.goal, float(np.linalg.norm(motion.advance_m)))
        elif e.goal is not None:
            self.place(e.goal, agent, FAR_DISTANCE_M)
        if e.prop is not None:
            prop = self._handled(e, agent, e.prop)
        elif e.animation in HAND_ANIMATIONS:
            prop = self.stage.held.get(agent)
        if prop is not None and e.animation in RELEASES:
            self.stage.held.pop(agent, None)
        elif prop is not None and e.animation in ("pick_up", "drink"):
            self.stage.held[agent] = prop
        content = AnimationContent(
            e.animation, prop=prop if e.animation in HAND_ANIMATIONS else None
        )
        track = track_id(TrackKind.BODY, agent, channel)
        loopable = motion.loop is LoopMode.CYCLE and e.goal is None
        return Item(agent, track, content, motion.duration_s, loops, loopable, words=e.clause.text)

    # -- putting a held prop on another -------------------------------------------------------
    def _walked(self, e: Event, agent: str, item: Item) -> None:
        """A walk to a goal moves where the character stands, for a later put on a surface."""
        content = item.content
        assert isinstance(content, AnimationContent)
        motion = self.library[content.animation]
        if e.goal is not None and motion.loop is LoopMode.CYCLE:
            travel = item.loops * float(np.linalg.norm(motion.advance_m))
            self.stage.ground[agent] = self._ground(agent) + self._forward(agent) * travel

    def _put_on(self, e: Event, agent: str, item: Item) -> list[Item]:
        """`item`, and the walk before it, as staged to put its prop on `e.surface`."""
        content = item.content
        assert isinstance(content, AnimationContent)
        surface = e.surface
        if surface is None or content.animation not in SET_DOWN:
            return [item]
        entry = catalogue().resolve(surface.kind).entry
        if content.prop is None or entry.top_surface() is None:
            self.place(surface, agent, abs(float(entry.site("x_front")[2])))
            if entry.top_surface() is None:
                self.interp.problems.append(
                    f"'{e.clause.text}': nothing stays on a {surface.kind}; put on the floor"
                )
            return [item]
        staged = self._stage_put_on(agent, surface, content.prop)
        item.content = AnimationContent(staged.animation, prop=content.prop)
        item.pass_s = self.library[staged.animation].duration_s
        items = [item]
        if staged.walk_passes:
            walk = self._walk_item(e, agent, staged.walk_passes)
            item.start_s = walk.end_s
            items.insert(0, walk)
            self.stage.ground[agent] = (
                self._ground(agent) + self._forward(agent) * walk.loops * self._stride()
            )
        self._report_put_on(e, agent, surface, content.prop, staged)
        return items

    def _stage_put_on(self, agent: str, surface: PropRef, held: str) -> PutOn:
        character = self.character(agent)
        placed = self.stage.props.get(surface.id)
        held_prop = self.stage.props.get(held)
        floor = [
            Floor(np.array(p.position), _radius(p.kind))
            for p in self.stage.props.values()
            if p.id != surface.id and p.position[1] < 1e-6
        ]
        staged = stage_put_on(
            ground_m=self._ground(agent),
            heading_deg=self.stage.headings.get(agent, character.heading_deg),
            surface=catalogue().resolve(surface.kind).entry,
            surface_at=None if placed is None else np.array(placed.position),
            held=None if held_prop is None else _entry_or_none(held_prop.kind),
            floor=floor,
            library=self.library,
            skeleton=Skeleton.standard(character.loa, character.scale),
        )
        if placed is None and staged.surface_at is not None:
            x, _, z = (round(float(v), 6) for v in staged.surface_at)
            toward = np.array(self._ground(agent), np.float64) - np.array([x, 0.0, z])
            heading = _facing(surface.kind, toward)  # its user side towards the character
            prop = Prop(
                surface.id, surface.kind, surface.prop_class, surface.name, (x, 0.0, z), heading
            )
            self.stage.props[surface.id] = prop
            self.stage.new_props.append(surface.id)
        return staged

    def _report_put_on(
        self, e: Event, agent: str, surface: PropRef, held: str, staged: PutOn
    ) -> None:
        walk = f"walks {staged.walk_passes} pass(es), " if staged.walk_passes else ""
        y = staged.release_m[1]
        self.notes.append(
            f"{agent} {walk}puts {held} on {surface.id} ({staged.animation}: the hand lets go"
            f" {y:.2f} m high)"
        )
        if not staged.over_top:
            self.interp.problems.append(
                f"'{e.clause.text}': {agent} cannot reach over {surface.id} from where"
                f" {agent} stands; {held} may land beside it"
            )

    def _ground(self, agent: str) -> np.ndarray:
        found = self.stage.ground.get(agent)
        return np.array(self.character(agent).position) if found is None else found

    def _stride(self) -> float:
        return float(np.linalg.norm(self.library[WALK].advance_m))

    def _walk_item(self, e: Event, agent: str, passes: int) -> Item:
        motion = self.library[WALK]
        row = registration_row(motion, self.project.registration.get(motion.name))
        track = track_id(TrackKind.BODY, agent, channel_for(row))
        content = AnimationContent(WALK)
        return Item(agent, track, content, motion.duration_s, passes, words=e.clause.text)

    def _handled(self, e: Event, agent: str, ref: PropRef) -> str:
        entry = catalogue().resolve(ref.kind).entry
        near = NEAR_DISTANCE_M + (
            entry.site("x_front")[2] if ref.prop_class is PropClass.BIG else 0
        )
        if ref.prop_class is PropClass.STAGE:
            near = FAR_DISTANCE_M + entry.site("x_front")[2]
        self.place(
            ref, agent, float(near) if ref.prop_class is not PropClass.BIG else NEAR_DISTANCE_M
        )
        purpose = e.sense.purpose if e.sense else None
        if purpose is not None:
            try:
                pair = entry.grasp(purpose)
                self.notes.append(
                    f"{agent} handles {ref.id} ({ref.kind}): {pair.posture} at the {pair.site}"
                )
            except UnknownPurposeError as err:
                self.interp.problems.append(f"'{e.clause.text}': {err}")
        return ref.id

    def _path_loops(self, e: Event, agent: str, goal: PropRef, advance_m: float) -> int:
        entry = catalogue().resolve(goal.kind).entry
        front = float(entry.site("x_front")[2])
        inside = float(entry.site("x_in")[2]) if "x_in" in entry.space_sites else 0.0
        is_new = goal.id not in self.stage.props
        if e.path == "out_of":
            self.place(goal, agent, -inside)
            distance = front - inside + NEAR_DISTANCE_M
        elif e.path in ("from", "towards"):
            self.place(
                goal, agent, -NEAR_DISTANCE_M if e.path == "from" else FAR_DISTANCE_M + front
            )
            distance = advance_m * max(2, e.loops)
        elif is_new and advance_m > 0:
            # A prop the sentence brings in stands where the walk's whole passes end, so the
            # walker stops at its front (or inside it), never in it.
            stop = inside if e.path == "into" else front
            loops = max(1, round((FAR_DISTANCE_M + front - stop) / advance_m))
            self.place(goal, agent, loops * advance_m + stop)
            distance = loops * advance_m
            self.notes.append(f"{agent} walks {distance:.1f} m {e.path} {goal.id}: {loops} passes")
            return loops
        else:
            prop = self.place(goal, agent, FAR_DISTANCE_M + front)
            here = np.array(self.character(agent).position)
            there = np.array(prop.position)
            if not is_new:
                self._face(agent, there - here)
            gap = float(np.linalg.norm((there - here)[[0, 2]]))
            distance = gap - (inside if e.path == "into" else front)
        # Whole passes that stop short of the goal rather than walk into it (at most a fifth of
        # a pass beyond its front).
        loops = (
            max(1, math.floor(distance / advance_m + OVERSHOOT_PASSES))
            if advance_m > 0
            else e.loops
        )
        self.notes.append(f"{agent} walks {distance:.1f} m {e.path} {goal.id}: {loops} passes")
        return loops

    def _face(self, agent: str, toward: np.ndarray) -> None:
        if float(np.hypot(toward[0], toward[2])) < 1e-6:
            return
        heading = round(math.degrees(math.atan2(toward[0], toward[2])), 3)
        if abs(heading - self.character(agent).heading_deg) > 0.5:
            self.stage.headings[agent] = heading

    def _speech(self, e: Event, agent: str) -> Item:
        assert e.speech is not None
        markup = voiced_markup(e.speech, e.voice)
        length = self.speech_length(markup, self.character(agent))
        track = track_id(TrackKind.SPEECH, agent, None)
        return Item(agent, track, SpeechContent(markup), length, words=e.clause.text)

    def narration(self, narrator: str, text: str) -> Item:
        markup = Markup.plain(text)
        length = self.speech_length(markup, self.character(narrator))
        track = track_id(TrackKind.SPEECH, narrator, None)
        return Item(narrator, track, SpeechContent(markup), length, words=text)


def _entry_or_none(kind: str) -> PropEntry | None:
    try:
        return catalogue().resolve(kind).entry
    except UnknownPropError:
        return None


def _radius(kind: str) -> float:
    entry = _entry_or_none(kind)
    return 0.15 if entry is None else entry.base_radius_m


def voiced_markup(text: str, voice: dict[str, str]) -> Markup:
    """The line as SABLE markup, wrapped in the volume / pitch / rate its verb gives."""
    nodes: tuple[MarkupNode, ...] = Markup.plain(text).children
    for tag, attr in reversed(_VOICE_ELEMENTS):
        if tag in voice:
            nodes = (MarkupElement(tag, ((attr, voice[tag]),), nodes),)
    return Markup(nodes)


def _facing(kind: str, toward: np.ndarray) -> float:
    """The heading (degrees) that turns a prop of `kind`'s user side (x_front; a desk's x_back)
    to point along `toward` (on the floor)."""
    toward = toward + 0.0  # no -0.0: atan2 would give -180° for 180°
    if float(np.hypot(toward[0], toward[2])) < 1e-9:
        return 0.0
    entry = _entry_or_none(kind)
    side = (0.0, 0.0, 1.0) if entry is None else entry.site(entry.user_side)
    yaw_rad = math.atan2(toward[0], toward[2]) - math.atan2(side[0], side[2])
    return round(math.remainder(math.degrees(yaw_rad), 360.0), 3) + 0.0  # + 0.0: no -0.0

"""The media allocator of CONFUCIUS' Fig. 1: each event's content goes to animation (a body clip
on the channel its registration row calls for), speech (the quoted line, with the voice its
communication verb gives, said to someone) or, optionally, narration. It works on the scene
state (studio.composer.world): before each action the character stands up, walks up and turns
as the action needs (studio.composer.approach, studio.composer.staging); props go to the
characters' space sites and locomotion gets the passes its path needs.
"""

from __future__ import annotations

import dataclasses
import itertools
import math
from collections.abc import Callable

import numpy as np

from studio.composer.approach import CONVERSATION_M, MEET_M, Approacher
from studio.composer.on_a_top import put_within_reach
from studio.composer.plan import Block, Chain, Item
from studio.composer.put_on import WALK
from studio.composer.put_on_staging import put_on_items
from studio.composer.semantics import Event, Interpreter, PropRef
from studio.composer.staging import TURN, Stager
from studio.composer.world import (
    POSTURE_OF,
    RISES,
    STANDING,
    Figure,
    World,
    facing_heading,
    norm_deg,
)
from studio.engine.handover import Handover, plan_handover
from studio.engine.humanoid import Skeleton
from studio.engine.library import MotionLibrary
from studio.engine.motion import LoopMode
from studio.engine.props import (
    UnknownPurposeError,
    catalogue,
)
from studio.engine.registration import channel_for, registration_row
from studio.engine.sites import FAR_DISTANCE_M, NEAR_DISTANCE_M
from studio.model.content import AnimationContent, SpeechContent
from studio.model.kinds import PropClass, TrackKind
from studio.model.markup import Markup, MarkupElement, MarkupNode, layout
from studio.model.project import Character, Project, Prop, track_id
from studio.model.schedule import estimate_word_times

OVERSHOOT_PASSES = 0.2
"""How far past a goal's front (in passes) a walk to it may end, rather than stop a pass short."""
FACE_S = 1.5
"""How long a face verb ("smiled") holds the story before the next action."""
TAKE = "take"
HAND_ANIMATIONS = frozenset(
    {"pick_up", TAKE, "put_down", "put_on", "give", "throw", "drink", "push", "pull"}
)

RELEASES = frozenset({"put_down", "put_on", "give", "throw"})
_VOICE_ELEMENTS = (("volume", "level"), ("pitch", "base"), ("rate", "speed"))

SpeechLength = Callable[[Markup, Character], float]


def estimated_length(markup: Markup, character: Character) -> float:
    """Seconds a line lasts before synthesis: the schedule's own estimate, so the two agree."""
    times = estimate_word_times(layout(markup).words)
    return times[-1][1] if times else 0.0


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
        self.world = World.of(project.characters, project.props)
        self.stager = Stager(self.world, library, project.registration, notes, interp.problems)
        self.approach = Approacher(self.stager, self.world)
        self._handover_plan: Handover | None = None

    @property
    def stage(self) -> World:
        return self.world

    # -- cast and props --------------------------------------------------------------------
    def character(self, ident: str) -> Character:
        found = self.world.characters.get(ident)
        if found is None:
            member = next(c for c in self.interp.cast if c.id == ident)
            found = Character(ident, member.name)
            self.world.characters[ident] = found
            self.world.new_characters.append(ident)
            self.world.figures[ident] = Figure(ident, np.zeros(2), 0.0)
        return found

    def _forward(self, ident: str) -> np.ndarray:
        f = self.world.figures[ident].forward
        return np.array([f[0], 0.0, f[1]])

    def _ground(self, agent: str) -> np.ndarray:
        g = self.world.figures[agent].ground
        return np.array([g[0], 0.0, g[1]])

    def place(self, ref: PropRef, ident: str, distance_m: float) -> Prop:
        """The prop `ref`, put `distance_m` in front of the character if it is new (kept on the
        floor of the set the character is in), turned so that the side it is used from (its
        user side: x_front, a desk's x_back) faces the character: a chair's seat faces the
        sitter, a door's front the walker. A prop put where the character stands (a house
        walked out of) faces the way the character does."""
        if ref.id in self.world.props:
            return self.world.props[ref.id]
        forward = self._forward(ident)
        fig = self.world.figures[ident]
        if fig.set_id is not None and distance_m > 0:
            distance_m = self._inside(fig.set_id, fig.ground, fig.forward, distance_m)
        ground = self._ground(ident) + forward * distance_m
        x, _, z = (round(float(v), 6) for v in ground)
        toward = -forward if distance_m > 0 else forward
        heading = facing_heading(ref.kind, toward)
        prop = Prop(ref.id, ref.kind, ref.prop_class, ref.name, (x, 0.0, z), heading)
        self.world.props[ref.id] = prop
        self.world.new_props.append(ref.id)
        return prop

    def _inside(self, set_id: str, at: np.ndarray, forward: np.ndarray, distance_m: float) -> float:
        """`distance_m`, shortened until a point that far ahead stands well inside the set."""
        while (
            distance_m > NEAR_DISTANCE_M
            and self.world.set_containing(at + forward * (distance_m + 0.8)) != set_id
        ):
            distance_m -= 0.25
        return distance_m

    # -- blocks ----------------------------------------------------------------------------
    def block(self, e: Event, simultaneous: bool = False) -> Block:
        """The clips of one clause; `simultaneous`: it happens during another ("while"), so
        nobody walks up or turns first."""
        b = Block(e)
        for agent in e.agents:
            self.character(agent)
            if e.recipient:
                self.character(e.recipient)
            self.approach.place_new(agent, e)
            if e.recipient:
                self.approach.place_new(e.recipient, e, entering=False)
            chain = Chain()
            if e.animation is not None:
                for other in self._act(chain, e, agent, simultaneous):
                    b.items.extend(other.items)
                    b.links.extend(itertools.pairwise(other.items))
            elif not simultaneous and e.recipient is not None:
                them = self.world.figures[e.recipient]
                self.stager.face(chain, agent, them.body, e.recipient, e.clause.text)
            action_s = chain.end_s
            if e.animation is None and e.sense is not None:
                chain.add(self._face_only(e, agent))
            if e.speech is not None:
                self._say(b, chain, e, agent, simultaneous)
            b.items.extend(chain.items)
            b.links.extend(itertools.pairwise(chain.items))
            b.action_s = max(b.action_s, action_s)
            self._remember(e, agent)
        return b

    def _remember(self, e: Event, agent: str) -> None:
        fig = self.world.figures[agent]
        if e.recipient is not None and e.recipient != agent:
            fig.partner = e.recipient
            self.world.figures[e.recipient].partner = agent
        if e.animation in POSTURE_OF:
            fig.posture = POSTURE_OF[e.animation]
        elif e.animation in RISES:
            fig.posture, fig.seat, fig.seat_at = STANDING, None, None

    def _face_only(self, e: Event, agent: str) -> Item:
        """A face verb ("smiled") holds time on the face for a moment; it makes no clip."""
        track = track_id(TrackKind.EXPRESSION, agent, None)
        content = AnimationContent(e.sense.lemma if e.sense else "face")
        return Item(agent, track, content, FACE_S, words=e.clause.text, virtual=True)

    def _say(self, b: Block, chain: Chain, e: Event, agent: str, simultaneous: bool) -> None:
        """The line, said to the one it is addressed to: the speaker turns to them first (if
        standing), and they turn to the speaker while it starts."""
        whom = self.approach.addressee(e, agent)
        words = e.clause.text
        if whom is not None and not simultaneous and e.animation is None:
            self.stager.face(chain, agent, self.world.figures[whom].body, whom, words)
        line = self._speech(e, agent)
        line.start_s = chain.end_s if e.animation is None else b.action_s
        b.items.append(line)
        if whom is not None:
            fig, them = self.world.figures[agent], self.world.figures[whom]
            fig.partner, them.partner = whom, agent
        if whom is not None and not simultaneous:
            listening = self.approach.listen(whom, agent, words)
            for item in listening.items:
                item.optional = True
            b.items.extend(listening.items)
            b.links.extend(itertools.pairwise(listening.items))

    def _act(self, chain: Chain, e: Event, agent: str, simultaneous: bool) -> list[Chain]:
        """The clause's action, after what it needs: standing up, walking up, turning; returns
        the chains of others it makes act along (the receiver of a give)."""
        assert e.animation is not None
        motion = self.library[e.animation]
        words = e.clause.text
        travels = motion.loop is LoopMode.CYCLE and float(np.linalg.norm(motion.advance_m)) > 0
        if not simultaneous and (travels or self.stager.needs_standing(e.animation)):
            self.stager.rise(chain, agent, words)
        if travels and not simultaneous and (e.goal is not None or e.path is not None):
            if self.approach.locomote(chain, e, agent, e.animation):
                return []
            if e.goal is not None and self.approach.walk_to_prop(
                chain, e, agent, e.animation, e.goal
            ):
                return []
        if travels and not simultaneous and e.recipient is not None and e.goal is None:
            # "walked to her": up to a talking distance, facing her.
            self.approach.meet(
                chain, e, agent, e.recipient, CONVERSATION_M, 0.3, motion=e.animation
            )
            return []
        if e.animation == TURN:
            self._turn(chain, e, agent)
            return []
        handing = e.animation == "give" and e.recipient is not None and "receive" in self.library
        if handing and not simultaneous:
            assert e.recipient is not None
            self.approach.meet(chain, e, agent, e.recipient, self._handover().distance_m, 0.02)
        elif not simultaneous:
            self._approach(chain, e, agent)
        if e.animation == "sit_down" and not simultaneous:
            if not self.approach.sit(chain, e, agent, self._sit_back_m()):
                return []
            item = self.stager.item(agent, "sit_down", words)
            chain.add(item)
            return []
        if e.animation == "pick_up" and not simultaneous and self._on_a_top(e, agent):
            e = dataclasses.replace(e, animation=TAKE)
        item = self._animation(e, agent)
        self._walked(e, agent, item)
        for staged in self._put_on(e, agent, item):
            chain.add(staged)
        if handing and isinstance(item.content, AnimationContent) and item.content.prop:
            assert e.recipient is not None
            return [self._receive(e, agent, e.recipient, item)]
        return []

    def _on_a_top(self, e: Event, agent: str) -> bool:
        """A prop picked up for the first time, put on the table the character stands at,
        within `take`'s reach (studio.composer.on_a_top)."""
        if e.prop is None or TAKE not in self.library:
            return False
        character = self.character(agent)
        skeleton = Skeleton.standard(character.loa, character.scale)
        return put_within_reach(self.world, self.library, skeleton, e.prop, agent, self.notes)

    def _turn(self, chain: Chain, e: Event, agent: str) -> None:
        """ "Turned to her": the turn is the facing itself; "turned around": half a turn."""
        fig = self.world.figures[agent]
        if e.recipient is not None and e.recipient != agent:
            them = self.world.figures[e.recipient]
            self.stager.face(chain, agent, them.body, e.recipient, e.clause.text, min_deg=5.0)
        elif e.goal is not None and e.goal.id in self.world.props:
            where = self.world.prop_ground(e.goal.id)
            self.stager.face(chain, agent, where, e.goal.id, e.clause.text, min_deg=5.0)
        else:
            self.stager.turn_to(chain, agent, fig.heading_deg + 180.0, e.clause.text)

    def drop(self, b: Block, item: Item) -> None:
        """Leave a courtesy clip out of its block (and undo the turn it made in the world)."""
        b.items.remove(item)
        b.links = [link for link in b.links if item not in link]
        content = item.content
        if isinstance(content, AnimationContent) and content.turn_deg:
            fig = self.world.figures[item.character]
            fig.heading_deg = norm_deg(fig.heading_deg - content.turn_deg)

    def _handover(self) -> Handover:
        """How far apart and when a give and a receive play (worked out once per story)."""
        if self._handover_plan is None:
            skeleton = Skeleton.standard(2)
            self._handover_plan = plan_handover(skeleton, skeleton, self.library)
        return self._handover_plan

    def _receive(self, e: Event, giver: str, taker: str, give: Item) -> Chain:
        """The receiver turns to the giver and takes the prop where and when it is let go."""
        chain = Chain()
        them = self.world.figures[giver]
        self.stager.face(chain, taker, them.ground, giver, e.clause.text, min_deg=2.0)
        assert isinstance(give.content, AnimationContent) and give.content.prop is not None
        receive = self.stager.item(taker, "receive", e.clause.text, prop=give.content.prop)
        receive.start_s = give.start_s + self._handover().receive_offset_s
        if receive.start_s < chain.end_s:
            self.interp.problems.append(
                f"'{e.clause.text}': {taker} is still turning when {giver} lets go"
            )
        chain.items.append(receive)
        self.world.held[taker] = give.content.prop
        self.notes.append(f"{taker} takes {give.content.prop} from {giver}")
        return chain

    def _approach(self, chain: Chain, e: Event, agent: str) -> None:
        """Walk up to the person or prop the action is done to, and face it."""
        assert e.animation is not None
        words = e.clause.text
        if e.recipient is not None and e.recipient != agent:
            distance = MEET_M.get(e.animation)
            if distance is not None:
                self.approach.meet(chain, e, agent, e.recipient, distance)
            else:
                them = self.world.figures[e.recipient]
                self.stager.face(chain, agent, them.body, e.recipient, words)
        elif (
            e.prop is not None
            and e.animation != "sit_down"
            and self.world.holder(e.prop.id) != agent
        ):
            self.approach.near(chain, e, agent, e.prop)

    def _sit_back_m(self) -> float:
        """How far behind the feet the sit-down puts the hip (its root travel)."""
        motion = self.library["sit_down"]
        return float(-motion.advance_m[2]) if motion.advance_m[2] < 0 else 0.4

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
            prop = self.world.held.get(agent)
        if prop is not None and e.animation in RELEASES:
            self.world.held.pop(agent, None)
        elif prop is not None and e.animation in ("pick_up", TAKE, "drink"):
            self.world.held[agent] = prop
        content = AnimationContent(
            e.animation, prop=prop if e.animation in HAND_ANIMATIONS else None
        )
        track = track_id(TrackKind.BODY, agent, channel)
        loopable = motion.loop is LoopMode.CYCLE and e.goal is None
        return Item(agent, track, content, motion.duration_s, loops, loopable, words=e.clause.text)

    # -- putting a held prop on another -------------------------------------------------------
    def _walked(self, e: Event, agent: str, item: Item) -> None:
        """A walk moves where the character stands, for what it does next."""
        content = item.content
        assert isinstance(content, AnimationContent)
        motion = self.library[content.animation]
        if motion.loop is LoopMode.CYCLE:
            travel = item.loops * float(np.linalg.norm(motion.advance_m))
            fig = self.world.figures[agent]
            fig.ground = fig.ground + fig.forward * travel
            fig.set_id = self.world.set_containing(fig.ground)

    def _put_on(self, e: Event, agent: str, item: Item) -> list[Item]:
        """`item`, and the walk before it, as staged to put its prop on `e.surface`."""
        return put_on_items(self, e, agent, item)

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
        is_new = goal.id not in self.world.props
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
            there = np.array(prop.position)
            gap = float(np.linalg.norm((there - self._ground(agent))[[0, 2]]))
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


def voiced_markup(text: str, voice: dict[str, str]) -> Markup:
    """The line as SABLE markup, wrapped in the volume / pitch / rate its verb gives."""
    nodes: tuple[MarkupNode, ...] = Markup.plain(text).children
    for tag, attr in reversed(_VOICE_ELEMENTS):
        if tag in voice:
            nodes = (MarkupElement(tag, ((attr, voice[tag]),), nodes),)
    return Markup(nodes)

"""Semantic analysis: clauses become events with an agent, a library animation, its loop count,
the props it handles or goes to, speech and emotion; names and pronouns become characters.

Boundedness and iteration follow Tables 2 and 3 of the CONFUCIUS paper: "for hours" or "until
midnight" loop an unbounded activity and add (or enhance) repetition of a bounded repeatable
one, capped at `MEASURE_MAX_LOOPS` passes or `MEASURE_MAX_S` seconds; on a bounded unrepeatable
event they are reported as odd. "re-" means two passes.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from studio.composer.lexicon import Lexicon, VerbSense
from studio.composer.parse import Clause, Mention, NounPhrase, Sentence
from studio.core.ids import next_id, slug, unique_id
from studio.engine.library import MotionLibrary
from studio.engine.motion import LoopMode
from studio.engine.prop_motion import SET_DOWN
from studio.engine.props import UnknownPropError, catalogue
from studio.model.kinds import Expression, PropClass
from studio.model.project import Project

MEASURE_MAX_LOOPS = 10
MEASURE_MAX_S = 20.0


def guess_gender(name: str) -> str:
    """A first guess at the gender of a name the lexicon does not list: names ending in -a are
    mostly women's (Priya, Olga); otherwise unknown until a pronoun tells."""
    return "f" if len(name) > 2 and name.endswith("a") else "?"


@dataclass
class CastMember:
    id: str
    name: str
    gender: str
    new: bool
    index: int


@dataclass
class PropRef:
    id: str
    kind: str
    prop_class: PropClass
    name: str
    new: bool


@dataclass
class Event:
    clause: Clause
    agents: list[str]
    animation: str | None = None
    sense: VerbSense | None = None
    loops: int = 1
    prop: PropRef | None = None
    goal: PropRef | None = None
    surface: PropRef | None = None
    """What a set-down puts its prop on ("on the table"); None: the floor."""
    path: str | None = None
    recipient: str | None = None
    speech: str | None = None
    voice: dict[str, str] = field(default_factory=dict)
    emotion: tuple[Expression, float] | None = None
    manner: bool = True
    """The emotion colours this event only (happily), rather than a state that lasts (felt ill)."""


@dataclass
class SentenceEvents:
    sentence: Sentence
    events: list[Event | None]


class Interpreter:
    """Turns analysed sentences into events, keeping the cast and props it meets."""

    def __init__(self, lex: Lexicon, project: Project, library: MotionLibrary) -> None:
        self.lex, self.library = lex, library
        self.taken = set(project.ids())
        self.cast: list[CastMember] = [
            CastMember(c.id, c.name, lex.names.get(c.name.lower(), "?"), False, i)
            for i, c in enumerate(project.characters)
        ]
        self.props = [PropRef(p.id, p.kind, p.prop_class, p.name, False) for p in project.props]
        self.recent: list[str] = []
        self.last_agents: list[str] = []
        self.problems: list[str] = []

    # -- characters ------------------------------------------------------------------------
    def character(self, m: Mention) -> str | None:
        low = m.word.lower()
        if m.pronoun:
            return self._pronoun(low)
        for c in self.cast:
            if low in (c.id, c.name.lower()):
                self._touch(c.id)
                return c.id
        ident = unique_id(slug(m.word, "actor"), self.taken)
        self.taken.add(ident)
        gender = self.lex.names.get(low) or guess_gender(low)
        self.cast.append(CastMember(ident, m.word, gender, True, len(self.cast)))
        self._touch(ident)
        return ident

    def _touch(self, ident: str) -> None:
        self.recent = [ident, *[r for r in self.recent if r != ident]]

    def _pronoun(self, low: str) -> str | None:
        """The character a pronoun means: the most recent one of its gender, else the most
        recent one whose gender is not known yet (who is then taken to have that gender:
        "Omar waved at Priya. She smiled. He ..." — she is Priya, he is Omar)."""
        gender = self.lex.pronouns.get(low, "any")
        if gender == "plural":
            return None
        by_id = {c.id: c for c in self.cast}
        for wanted in (gender, "?"):
            for ident in self.recent:
                if gender == "any" or by_id[ident].gender == wanted:
                    if wanted == "?" and gender in ("m", "f"):
                        by_id[ident].gender = gender
                    self._touch(ident)
                    return ident
        return self.recent[0] if self.recent else None

    def agents(self, c: Clause) -> list[str]:
        if any(m.pronoun and self.lex.pronouns.get(m.word.lower()) == "plural" for m in c.subjects):
            # "they": the group that last acted together, else the two last mentioned.
            if len(self.last_agents) > 1 or len(self.recent) < 2:
                return list(self.last_agents)
            return sorted(
                self.recent[:2], key=lambda r: next(m.index for m in self.cast if m.id == r)
            )
        found = [a for a in (self.character(m) for m in c.subjects) if a is not None]
        return found or list(self.last_agents)

    # -- props ---------------------------------------------------------------------------------
    def prop(self, np: NounPhrase) -> PropRef | None:
        head = np.head
        words = np.words.lower().split()
        if len(words) >= 2 and " ".join(words[-2:]) in self.lex.places:
            head = " ".join(words[-2:])  # "the living room": a place named by two words
        if self.lex.listed("nonprops", head) or head in self.lex.names:
            return None
        for p in self.props:
            if head in (p.kind, p.name):
                return p
        kind = self._kind(head)
        if kind is None:
            self.problems.append(f"no prop for '{np.words}': the catalogue has no {head!r}")
            return None
        entry = catalogue().resolve(kind).entry
        ident = next_id(slug(kind, "prop"), self.taken)
        self.taken.add(ident)
        ref = PropRef(ident, kind, entry.prop_class, head, True)
        self.props.append(ref)
        return ref

    def _kind(self, head: str) -> str | None:
        seen = []
        word: str | None = self.lex.places.get(head, head)
        while word is not None and word not in seen:
            seen.append(word)
            try:
                catalogue().resolve(word)
                return word
            except UnknownPropError:
                word = self.lex.hypernyms.get(word)
        return None

    # -- events --------------------------------------------------------------------------------
    def sentence(self, s: Sentence) -> SentenceEvents:
        """The events of the sentence's clauses, read in the order of the text so that "he" in
        'While John walked, he said ...' is John; a fronted clause whose pronoun points ahead
        ("Before she left, Mary waved") is read after the main clause."""
        order = s.text_order
        if s.fronted and not self._resolvable(s.clauses[order[0]]):
            order = list(range(len(s.clauses)))
        unsupported = self.lex.unsupported_connectives
        if s.lead is not None and s.lead in unsupported:
            self.problems.append(
                f"'{s.text}': '{s.lead}' ({unsupported[s.lead]}) is not understood;"
                " composed as if it simply happened"
            )
        left_out = {link.b: link for link in s.links if link.connective in unsupported}
        events: list[Event | None] = [None] * len(s.clauses)
        for k in order:
            link = left_out.get(k)
            if link is None:
                events[k] = self.event(s.clauses[k])
                continue
            self.problems.append(
                f"'{link.connective} {s.clauses[k].text}': '{link.connective}'"
                f" ({unsupported[link.connective]}) is not understood; that clause is left out"
                f" and '{s.clauses[link.a].text}' is composed on its own"
            )
        return SentenceEvents(s, events)

    def _resolvable(self, c: Clause) -> bool:
        """Whether the clause's subject names someone already met (a pronoun of their gender)."""
        by_id = {m.id: m for m in self.cast}
        for m in c.subjects:
            if not m.pronoun:
                return True
            gender = self.lex.pronouns.get(m.word.lower(), "any")
            if gender == "plural":
                return bool(self.last_agents)
            if any(gender == "any" or by_id[r].gender in (gender, "?") for r in self.recent):
                return True
        return not c.subjects and bool(self.last_agents)

    def event(self, c: Clause) -> Event | None:
        agents = self.agents(c)
        if not agents:
            self.problems.append(f"'{c.text}': nobody to do it (no name or pronoun to resolve)")
            return None
        self.last_agents = agents
        e = Event(c, agents, emotion=c.emotion)
        verb = c.verb or ""
        if c.quote is not None:
            e.speech = c.quote
            e.voice = dict(self.lex.communication.get(verb, {}))
        sense = self.lex.action(verb, c.quote is not None)
        if sense is not None and sense.needs is not None and sense.needs not in dict(c.paths):
            # "set the table" is not "set the cup on the table".
            self._unknown(c)
            return None
        if sense is not None:
            self._action(e, sense)
        elif verb in self.lex.communication:
            if c.quote is None:
                self.problems.append(f"'{c.text}': '{c.verb_word}' without a quoted line to say")
                return None
        elif self.lex.listed("copulas", verb) and c.emotion is not None:
            e.manner = False
        elif c.verb is None and c.quote is None and c.emotion is None:
            self.problems.append(f"'{c.text}': no verb found")
            return None
        elif c.quote is None:
            self._unknown(c)
            return None
        return e

    def _unknown(self, c: Clause) -> None:
        if c.verb is None:
            self.problems.append(f"'{c.text}': no verb found")
            return
        uses = self.lex.phrasal_uses(c.verb)
        if uses:
            known = ", ".join(f"'{u}'" for u in uses[:-1])
            known = f"{known} or '{uses[-1]}'" if known else f"'{uses[-1]}'"
            self.problems.append(
                f"'{c.text}': '{c.verb_word}' is understood only as {known}; not composed"
            )
            return
        close = self.lex.closest_verbs(c.verb or "")
        hint = f" (closest: {', '.join(close)})" if close else " (no close verb in the lexicon)"
        if self.lex.listed("copulas", c.verb or ""):
            self.problems.append(f"'{c.text}': cannot show '{c.text}' (no feeling word)")
        else:
            self.problems.append(f"unknown verb '{c.verb}'{hint} in '{c.text}'")

    def _action(self, e: Event, sense: VerbSense) -> None:
        c = e.clause
        e.sense, e.animation = sense, sense.animation
        if sense.expression is not None and e.emotion is None:
            # "smiled", "laughed": the verb's own feeling, unless an adverb names another.
            e.emotion = (sense.expression, sense.intensity or self.lex.default_intensity)
        if sense.animation is None:
            if c.persons:
                e.recipient = self.character(c.persons[0])
                self.last_agents = e.agents
            return
        places = [np for role, np in c.paths if role in ("at", "on")]
        if sense.animation in SET_DOWN:
            places = self._surface(e, c, places)
        nps = [*c.objects, *places]
        goals = [(role, np) for role, np in c.paths if role not in ("at", "on")]
        if sense.path is not None and c.objects:
            goals.insert(0, (sense.path, c.objects[0]))
            nps = nps[1:]
        if goals:
            e.path, e.goal = goals[0][0], self.prop(goals[0][1])
        elif sense.path in ("into", "out_of") and not c.objects and not c.persons:
            e.path = sense.path  # "came in", "left": into or out of the place the story is in
        if nps:
            e.prop = self.prop(nps[0])
        if c.persons:
            e.recipient = self.character(c.persons[0])
            self.last_agents = e.agents
        e.loops = self._loops(e, sense)

    def _surface(self, e: Event, c: Clause, places: list[NounPhrase]) -> list[NounPhrase]:
        """Take a set-down's "on the table" as the surface it puts its prop on (the floor is
        none); the other places stay."""
        on = next((np for role, np in c.paths if role == "on"), None)
        if on is None:
            return places
        e.surface = self.prop(on)
        return [np for np in places if np is not on]

    def _loops(self, e: Event, sense: VerbSense) -> int:
        c = e.clause
        assert sense.animation is not None
        motion = self.library[sense.animation]
        bounded = motion.bounded if sense.bounded is None else sense.bounded
        repeatable = motion.repeatable if sense.repeatable is None else sense.repeatable
        loops = sense.loops
        if c.re_prefix:
            loops = 2
        if c.repetition is not None:
            loops = c.repetition
        if c.measure is None:
            return max(1, loops)
        if bounded and not repeatable:
            self.problems.append(
                f"'{c.text}' is odd: {sense.lemma} is bounded and cannot be measured"
                f" '{c.measure}'; shown once"
            )
            return max(1, loops)
        cap = max(1, min(MEASURE_MAX_LOOPS, math.floor(MEASURE_MAX_S / motion.duration_s)))
        how = "loops" if not bounded else "repeats" if loops == 1 else "repeats more"
        self.problems.append(
            f"'{c.measure}' {how} {sense.animation}: shown as {cap} passes"
            f" ({cap * motion.duration_s:g} s; the composer caps a measured activity at"
            f" {MEASURE_MAX_LOOPS} passes or {MEASURE_MAX_S:g} s)"
        )
        return cap if motion.loop is not LoopMode.ONCE or not bounded else max(cap, loops)

"""Text to one Macro of edit commands: CONFUCIUS' pipeline (surface transformer and language
analysis in parse, semantics, media allocation in allocate) ending in its animation engine and
synchronisation step here, which places each clause's clips in time by the Allen relation of its
connective (Table 1), keeps simultaneous clips of one character on free body channels, and
writes the commands. `compose` never changes the project it is given.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from studio.composer.allocate import Allocator, SpeechLength, estimated_length
from studio.composer.lexicon import Lexicon, default_lexicon
from studio.composer.parse import Analyser, Sentence
from studio.composer.plan import Block, Item
from studio.composer.semantics import Interpreter
from studio.core.ids import next_id, unique_id
from studio.core.time import TimeExpr, TimeRange
from studio.edit import AddCharacter, AddProp, AddRelation, InsertClip, Macro, SetMeta
from studio.edit.base import Command
from studio.edit.keys import SetKey
from studio.engine.library import MotionLibrary, builtin_library
from studio.engine.motion import LoopMode
from studio.engine.registration import registration_row
from studio.model.allen import AllenRelation, relation_between
from studio.model.content import ID_PREFIX, AnimationContent, SpeechContent
from studio.model.kinds import Interpolation, TrackKind
from studio.model.project import Character, ExpressionKey, Project, Relation, track_id
from studio.model.schedule import resolve

R = AllenRelation
SEQUENTIAL = frozenset({R.MEETS, R.PRECEDES, R.MET_BY, R.PRECEDED_BY})
"""Relations of clauses that happen one after the other; in the others (while, until, when)
they overlap, so nobody walks up or turns first."""
GAP_S = 0.5
"""Between events that only follow one another ("before", "after", "later")."""
LEAD_S = 0.3
"""How far a containing activity reaches past what happens during it ("while")."""
WORDS_META = "composer.words."
NARRATOR_ID = "narrator"


@dataclass(frozen=True)
class ComposedClip:
    clip_id: str
    track: str
    name: str
    words: str


@dataclass
class Composition:
    macro: Macro
    understood: list[str] = field(default_factory=list)
    problems: list[str] = field(default_factory=list)
    clips: list[ComposedClip] = field(default_factory=list)

    @property
    def empty(self) -> bool:
        return not self.macro.children


def _range(i: Item) -> TimeRange:
    return TimeRange(i.start_s, i.length_s)


def place_pair(a: Block, b: Block, rel: AllenRelation) -> None:
    """Put block b (and, for the inverse orders, a) where `a rel b` asks."""
    if rel in (R.MEETS, R.PRECEDES):
        b.move(a.end_s + (GAP_S if rel is R.PRECEDES else 0.0))
    elif rel in (R.MET_BY, R.PRECEDED_BY):
        b.move(a.start_s)
        a.move(b.end_s + (GAP_S if rel is R.PRECEDED_BY else 0.0))
    elif rel in (R.DURING, R.CONTAINS):
        inner, outer = (a, b) if rel is R.DURING else (b, a)
        if outer is b:
            b.move(a.start_s)
        if outer.extend(inner.length_s + 2 * LEAD_S) or outer.length_s > inner.length_s:
            inner.move(outer.start_s + max(0.0, (outer.length_s - inner.length_s) / 2))
    elif rel in (R.FINISHES, R.FINISHED_BY):
        shorter, longer = (a, b) if rel is R.FINISHES else (b, a)
        longer.extend(shorter.length_s + LEAD_S)
        b.move(a.end_s - b.length_s)
    elif rel is R.OVERLAPS:
        b.move(a.start_s + a.length_s / 2)
    elif rel is R.OVERLAPPED_BY:
        b.move(a.start_s - b.length_s / 2)
    else:
        b.move(a.start_s)
        if rel is R.EQUALS:
            a.extend(b.length_s)
            b.extend(a.length_s)


class Composer:
    def __init__(
        self, project: Project, lex: Lexicon, library: MotionLibrary, speech: SpeechLength
    ) -> None:
        self.project, self.lex, self.library = project, lex, library
        self.interp = Interpreter(lex, project, library)
        self.notes: list[str] = []
        self.alloc = Allocator(project, self.interp, library, speech, self.notes)
        self.placed: list[Item] = []
        self.relations: list[tuple[Item, Item]] = []
        self.keys: list[tuple[str, ExpressionKey]] = []
        self.groups: list[tuple[Sentence, list[Block]]] = []

    # -- time ------------------------------------------------------------------------------
    def sentence(self, s: Sentence, cursor_s: float) -> float:
        events = self.interp.sentence(s).events
        blocks: list[Block | None] = [None] * len(events)
        links = {link.b: link for link in s.links}
        for k in self._happening_order(s):
            e = events[k]
            link = links.get(k)
            together = link is not None and self._relation(link.connective) not in SEQUENTIAL
            blocks[k] = self.alloc.block(e, together) if e is not None else None
        done: list[Block] = []
        for k, b in enumerate(blocks):
            if b is None:
                continue
            link = links.get(k)
            a = blocks[link.a] if link is not None else None
            if a is not None and a in done and link is not None:
                rel = self._relation(link.connective)
                place_pair(a, b, rel)
                self._check_until(a, b, rel)
            elif done:
                b.move(max(x.end_s for x in done))
            done.append(b)
        if not done:
            return cursor_s
        self._settle(done, s.lead, cursor_s)
        for k, b in enumerate(blocks):
            link = links.get(k)
            a = blocks[link.a] if link is not None else None
            if b is not None and a is not None and a.items and b.items and link is not None:
                self.relations.append(_related_pair(a, b, self._relation(link.connective)))
        self.groups.append((s, done))
        return max(cursor_s, *(b.end_s for b in done))

    def _relation(self, connective: str) -> AllenRelation:
        return R(self.lex.connectives.get(connective, "meets"))

    def _happening_order(self, s: Sentence) -> list[int]:
        """The clauses in the order their events begin, for the allocator's state (what is held,
        where one stands): the clause an "after" or "once" ties to goes first."""
        order = list(range(len(s.clauses)))
        for link in s.links:
            if self._relation(link.connective) in (R.PRECEDED_BY, R.MET_BY):
                order.remove(link.b)
                order.insert(order.index(link.a), link.b)
        return order

    def _check_until(self, a: Block, b: Block, rel: AllenRelation) -> None:
        """Report an "until" whose activity cannot be made to last until the other event ends
        (a bounded motion does not loop)."""
        if rel is not R.FINISHED_BY or not a.items or not b.items:
            return
        first, other = a.items[0], b.items[0]
        stands = relation_between(_range(first), _range(other))
        if stands is R.FINISHED_BY:
            return
        name = first.content.name
        cycles = name in self.library and self.library[name].loop is LoopMode.CYCLE
        why = "to a goal keeps the passes that take it there" if cycles else "does not loop"
        self.interp.problems.append(
            f"'{first.words}' cannot last until '{other.words}' ends ({name} {why}): they end"
            f" together, the relation stands '{stands}'"
        )

    def _settle(self, blocks: list[Block], lead: str | None, cursor_s: float) -> None:
        """Shift the sentence to the story's cursor (or, after "meanwhile", alongside the last
        sentence), then sequence any clip that would fight an earlier one for a joint."""
        earliest = min(b.start_s for b in blocks)
        rel = R(self.lex.connectives.get(lead, "meets")) if lead else R.MEETS
        previous = self.groups[-1][1] if self.groups else []
        at = cursor_s
        if previous and rel not in (R.MEETS, R.PRECEDES, R.PRECEDED_BY, R.MET_BY):
            at = min(b.start_s for b in previous) + (LEAD_S if rel is R.DURING else 0.0)
        elif rel is R.PRECEDES and previous:
            at = cursor_s + GAP_S
        for b in blocks:
            b.move(b.start_s - earliest + at)
        for b in blocks:
            self._unclash(b)
            self.placed.extend(b.items)
            self.relations += b.links
            if len(b.event.agents) > 1 and len(b.items) > 1:
                first = [next(i for i in b.items if i.character == a) for a in b.event.agents]
                self.relations += [(first[0], other) for other in first[1:]]
            self._emotion(b)
        if previous:
            done = (i for x in previous for i in x.items if not i.virtual)
            last = max(done, key=lambda i: i.end_s, default=None)
            new = (i for x in blocks for i in x.items if not i.virtual)
            head = min(new, key=lambda i: i.start_s, default=None)
            if last is not None and head is not None:
                self.relations.append((last, head))

    def _unclash(self, b: Block) -> None:
        for _ in range(len(self.placed) + 1):
            clash = [(i, p, j) for i in b.items for p in self.placed for j in self._joints(i, p)]
            if not clash:
                return
            item, other, joint = clash[0]
            if item.optional:
                self.alloc.drop(b, item)
                continue
            self.interp.problems.append(
                f"'{item.words}' cannot play with '{other.words}': {item.content.name} and"
                f" {other.content.name} both hold {joint}; sequenced after it"
            )
            b.move(b.start_s + other.end_s - item.start_s)

    def _joints(self, i: Item, p: Item) -> list[str]:
        if i.character != p.character or not _range(i).overlaps(_range(p)):
            return []
        if i.track == p.track:
            return [i.track.split("/")[1]]
        if not (
            isinstance(i.content, AnimationContent) and isinstance(p.content, AnimationContent)
        ):
            return []
        reg = self.project.registration
        ri = registration_row(self.library[i.content.animation], reg.get(i.content.animation))
        rp = registration_row(self.library[p.content.animation], reg.get(p.content.animation))
        return sorted(j for j, v in ri.items() if v == 2 and rp.get(j) == 2)[:1]

    def _emotion(self, b: Block) -> None:
        e = b.event
        if e.emotion is None:
            return
        expression, weight = e.emotion
        for agent in e.agents:
            track = track_id(TrackKind.EXPRESSION, agent, None)
            at = TimeExpr.at(round(b.start_s + b.action_s, 6))
            self.keys.append((track, ExpressionKey(at, expression, weight, Interpolation.SMOOTH)))
            if e.manner and b.length_s > 0:
                end = TimeExpr.at(round(b.end_s, 6))
                self.keys.append((track, ExpressionKey(end, expression, 0.0, Interpolation.SMOOTH)))
            self.notes.append(
                f"{agent} shows {expression.value} ({weight:g}) at {b.start_s + b.action_s:.2f} s"
            )

    def narrate(self) -> None:
        taken = {c for c in self.alloc.stage.characters} | self.interp.taken
        ident = NARRATOR_ID if NARRATOR_ID not in taken else unique_id(NARRATOR_ID, taken)
        self.interp.taken.add(ident)
        xs = [c.position[0] for c in self.alloc.stage.characters.values()]
        narrator = Character(ident, "Narrator", position=(min(xs, default=0.0) - 2.4, 0.0, 0.0))
        narrator.rate_wpm, narrator.pitch = 160, 35
        self.alloc.stage.characters[ident] = narrator
        self.alloc.stage.new_characters.append(ident)
        free = 0.0
        for s, blocks in self.groups:
            text = _without_quotes(s)
            if not text:
                continue
            item = self.alloc.narration(ident, text)
            item.start_s = max(free, min(b.start_s for b in blocks))
            free = item.end_s
            self.placed.append(item)

    # -- commands --------------------------------------------------------------------------
    def commands(self) -> tuple[list[Command], list[ComposedClip]]:
        stage = self.alloc.stage
        cmds: list[Command] = [AddCharacter(stage.characters[c]) for c in stage.new_characters]
        cmds += [AddProp(stage.props[p]) for p in stage.new_props]
        taken = set(self.interp.taken)
        made = []
        for item in self.placed:
            if item.virtual:
                continue
            kind = TrackKind.SPEECH if isinstance(item.content, SpeechContent) else TrackKind.BODY
            item.clip_id = next_id(ID_PREFIX[kind], taken)
            taken.add(item.clip_id)
            cmds.append(InsertClip(item.track, item.clip()))
            made.append(ComposedClip(item.clip_id, item.track, item.content.name, item.words))
        cmds += [SetKey(t, k) for t, k in self.keys]
        for a, b in self.relations:
            if a.clip_id != b.clip_id and not a.virtual and not b.virtual:
                rel = relation_between(_range(a), _range(b))
                cmds.append(AddRelation(Relation(a.clip_id, b.clip_id, rel)))
        cmds += [SetMeta(WORDS_META + c.clip_id, c.words) for c in made if c.words]
        return cmds, made


def _related_pair(a: Block, b: Block, rel: AllenRelation) -> tuple[Item, Item]:
    """The clips that carry a clause relation: for one event after another, the last clip of
    the first (the sit after the walk in) and the first of the second; else the first of each."""
    real_a = [i for i in a.items if not i.virtual] or a.items
    real_b = [i for i in b.items if not i.virtual] or b.items
    if rel in (R.MEETS, R.PRECEDES):
        return max(real_a, key=lambda i: i.end_s), min(real_b, key=lambda i: i.start_s)
    if rel in (R.MET_BY, R.PRECEDED_BY):
        return min(real_a, key=lambda i: i.start_s), max(real_b, key=lambda i: i.end_s)
    return real_a[0], real_b[0]


def _without_quotes(s: Sentence) -> str:
    parts = [c.text for c in s.clauses]
    return " ".join(p.split('"')[0].strip() if '"' in p else p for p in parts).strip()


def project_end_s(project: Project) -> float:
    """Where appended material starts: the end of what the project holds, in document time."""
    if not any(True for _ in project.clips()) and not any(t.keys for t in project.tracks):
        return 0.0
    schedule = resolve(project)
    return schedule.to_document_time(schedule.duration_s)


def compose(
    text: str,
    project: Project,
    at_s: float | None = None,
    narrate: bool = False,
    *,
    speech_length: SpeechLength | None = None,
    lexicon: Lexicon | None = None,
) -> Composition:
    """The edit that shows `text` on `project` from `at_s` (default: after its end)."""
    lex = lexicon or default_lexicon()
    composer = Composer(project, lex, builtin_library(), speech_length or estimated_length)
    cursor = project_end_s(project) if at_s is None else float(at_s)
    for sentence in Analyser(lex).sentences(text):
        cursor = composer.sentence(sentence, cursor)
    if narrate and composer.groups:
        composer.narrate()
    cmds, made = composer.commands()
    macro = Macro(f"Compose: {text.strip()[:40]}", cmds if made or composer.keys else [])
    understood = [f"{c.words}: {c.name} on {c.track} ({c.clip_id})" for c in made] + composer.notes
    return Composition(macro, understood, composer.interp.problems, made)

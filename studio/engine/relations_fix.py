"""Relations made to hold again once clips have their real lengths: `enforce_relations` plans the
one Macro that moves and resizes the clips tied to each line of speech until every relation
holds, and names the ones it cannot keep (studio.engine.temporal's planner does the work; the
policy, and why edits rather than references, are in docs/relations.md).
"""

from __future__ import annotations

import copy
from collections.abc import Mapping, Sequence

from studio.core.time import TIME_TOLERANCE_S, TimeRange
from studio.edit.base import Command, Macro
from studio.edit.clips import SetClipField, SetContentField
from studio.engine.library import MotionLibrary, builtin_library
from studio.engine.motion import LoopMode
from studio.engine.temporal import (
    ENDPOINT_TIES,
    MARGIN_S,
    Tie,
    _commands,
    _place,
    _Plan,
    _propagate,
    describe,
)
from studio.model.allen import AllenRelation, relation_between
from studio.model.content import AnimationContent, SpeechContent
from studio.model.project import Project, Relation
from studio.model.schedule import Schedule, resolve
from studio.model.speech_timing import SpeechTiming, TimedUnit

R = AllenRelation

FIT_LEAD_S = 0.3
"""How far a resized clip reaches past (or stays inside) the end of the clip it must be longer
(or shorter) than: the composer's lead for "while"."""

SHORTER = {R.DURING: 2, R.STARTS: 1, R.FINISHES: 1}
LONGER = {R.CONTAINS: 2, R.STARTED_BY: 1, R.FINISHED_BY: 1}
"""Relations that need a clip shorter (longer) than its partner, and at how many of its ends."""
MAX_SPEED = 100.0
MAX_LOOPS = 100_000
_NO_MOVE_S = 1e-9


class RelationFix(Macro):
    """The edits that make the relations hold, with what they move and resize and what they
    cannot keep (each problem a sentence naming the relation)."""

    def __init__(
        self,
        children: Sequence[Command],
        moved: Sequence[str] = (),
        resized: Sequence[str] = (),
        problems: Sequence[str] = (),
    ) -> None:
        self.moved, self.resized = tuple(moved), tuple(resized)
        self.problems = tuple(problems)
        super().__init__(f"Keep relations{self.summary and f' ({self.summary})'}", children)

    @property
    def summary(self) -> str:
        """ "moved c1, c2; resized c3", or "" when nothing changes."""
        parts = [("moved", self.moved), ("resized", self.resized)]
        return "; ".join(f"{verb} {', '.join(ids)}" for verb, ids in parts if ids)


def wanted_length(rel: AllenRelation, length_s: float, partner_s: float) -> float | None:
    """The length a clip `length_s` long needs to stand in `rel` to a clip `partner_s` long, or
    None when its own length will do."""
    m, n, p = MARGIN_S, length_s, partner_s
    if rel is R.EQUALS:
        return None if abs(n - p) <= TIME_TOLERANCE_S else p
    if rel in SHORTER:
        ends = SHORTER[rel]
        if n < p - ends * m:
            return None
        return p - ends * min(FIT_LEAD_S, p / 4)
    if rel in LONGER:
        ends = LONGER[rel]
        return None if n > p + ends * m else p + ends * FIT_LEAD_S
    return None


def _fit_to_partners(plan: _Plan, y: str, ties: list[Tie]) -> float:
    """`y`'s length, changed (once) where a relation that does not hold needs another one."""
    start = plan.before[y].start_s + plan.followed(y)
    length = plan.length.get(y, plan.before[y].duration_s)
    for r, rel, x in sorted(ties, key=lambda t: t[1] not in ENDPOINT_TIES):
        partner = plan.range(x)
        if rel.holds(TimeRange(start, length), partner):
            continue
        want = wanted_length(rel, length, partner.duration_s)
        if want is None:
            continue
        if y not in plan.loops:
            plan.notes[r] = f"{describe(r)} cannot hold: {y} lasts as long as its content"
        elif y in plan.length:
            plan.notes[r] = f"{describe(r)} conflicts with the other relations of {y}"
        elif want <= TIME_TOLERANCE_S:
            plan.notes[r] = f"{describe(r)} cannot hold: {x} has no length for {y} to fit"
        else:
            plan.length[y] = length = want
            plan.resize.add(y)
    return length


def _mend(plan: _Plan, r: Relation, speech: set[str]) -> None:
    """Places the clips of broken relation `r` and, outward from them, the clips tied to them."""
    if r.a in plan.shift or r.b in plan.shift:
        y = r.b if r.a in plan.shift else r.a
        if _place(plan, y, _fit_to_partners):
            _propagate(plan, [y], _fit_to_partners)
        return
    stays = min((r.a, r.b), key=lambda c: (c not in speech, plan.range(c).start_s))
    plan.shift[stays] = plan.followed(stays)
    _propagate(plan, [stays], _fit_to_partners)


def _plan(project: Project, schedule: Schedule) -> _Plan:
    """Mends the broken relations in the project's order, passing again while a pass mended
    one (a clip it moved may break a relation already passed); each relation is tried once."""
    plan = _Plan.of(project, schedule, project.relations)
    speech = {c.id for _, c in project.clips() if isinstance(c.content, SpeechContent)}
    tried: set[int] = set()
    mended = True
    while mended:
        mended = False
        for i, r in enumerate(plan.relations):
            if i in tried or r.a not in plan.before or r.b not in plan.before:
                continue
            if r.a in plan.shift and r.b in plan.shift:
                continue  # both placed: what still does not hold is reported
            if not r.relation.holds(plan.range(r.a), plan.range(r.b)):
                tried.add(i)
                mended = True
                _mend(plan, r, speech)
    return plan


def _pace(project: Project, plan: _Plan, library: MotionLibrary) -> list[Command]:
    """How a resized clip fills its new length: a cycling or repeating body motion (walk, wave)
    in the whole passes nearest its old pace, a once-only one (bow) in one pass; a body clip's
    speed changes so its motion fills each pass. Sets the plan's loop counts to match."""
    commands: list[Command] = []
    for c in [c for c in plan.before if c in plan.resize]:
        clip = project.clip(c)
        if clip.duration_s is None:
            continue
        content, passes = clip.content, clip.loops
        motion = library.get(content.animation) if isinstance(content, AnimationContent) else None
        if motion is not None and motion.loop is not LoopMode.ONCE:
            passes = max(1, min(MAX_LOOPS, round(plan.length[c] / clip.duration_s)))
        if passes != clip.loops:
            plan.loops[c] = passes
            commands.append(SetClipField(c, "loops", passes))
        if isinstance(content, AnimationContent):
            speed = content.speed * clip.duration_s * passes / plan.length[c]
            if 0.0 < speed <= MAX_SPEED:
                commands.append(SetContentField(c, "speed", speed))
    return commands


def speech_timings(project: Project, schedule: Schedule) -> dict[str, SpeechTiming]:
    """The speech timings `schedule` was resolved with, as far as it shows them (words, marks,
    length), so the same schedule can be resolved again after an edit."""
    found: dict[str, SpeechTiming] = {}
    for _, clip in project.clips():
        span = schedule.clip_ranges.get(clip.id)
        if span is None or not isinstance(clip.content, SpeechContent):
            continue
        at = span.start_s
        words = tuple(
            TimedUnit(w.text, w.start_s - at, w.end_s - at) for w in schedule.words.get(clip.id, [])
        )
        marks = {k: v - at for k, v in schedule.marks.get(clip.id, {}).items()}
        found[clip.id] = SpeechTiming(words, (), marks, span.duration_s / clip.loops)
    return found


def _unkept(
    project: Project,
    commands: Sequence[Command],
    timings: Mapping[str, SpeechTiming],
    notes: Mapping[Relation, str],
) -> list[str]:
    """Applies `commands` to a copy and names every relation that does not hold afterwards."""
    trial, trial_commands = copy.deepcopy((project, list(commands)))
    Macro("trial", trial_commands).do(trial)
    after = resolve(trial, timings)
    problems: list[str] = []
    for r in trial.relations:
        a, b = after.clip_ranges.get(r.a), after.clip_ranges.get(r.b)
        if a is None or b is None:
            problems.append(f"{describe(r)} cannot be checked: a clip has no resolved time")
        elif not r.relation.holds(a, b):
            actual = relation_between(a, b).value
            problems.append(
                notes.get(r, f"{describe(r)} does not hold: the clips stand '{actual}'")
            )
    return problems


def enforce_relations(
    project: Project, schedule: Schedule, library: MotionLibrary | None = None
) -> RelationFix:
    """The edits that make every relation of `project` hold on `schedule` (resolved with the
    speech timings that are now known), as one Macro; empty when they all hold already.
    `library` says which animations cycle or repeat (default: the built-in motions; others
    are resized as if they played once)."""
    plan = _plan(project, schedule)
    commands = _pace(project, plan, library or builtin_library()) + _commands(plan)
    moved = [c for c in plan.before if abs(plan.followed(c)) >= _NO_MOVE_S]
    resized = [c for c in plan.before if c in plan.resize]
    problems = _unkept(project, commands, speech_timings(project, schedule), plan.notes)
    return RelationFix(commands, moved, resized, problems)

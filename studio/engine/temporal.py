"""Allen relations kept as constraints when clips move, Campos et al.'s operations (makeMeets,
makeStarts, makeFinishes, makeEquals) and CONFUCIUS' iteration (`[ ]_R`, "re-"), as edit
commands: each plans against the resolved schedule and returns one `Macro`, never changing the
project. The planner's policy (who stays, who moves and by how much): docs/relations.md.
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field

from studio.core.time import TIME_TOLERANCE_S, TimeRange
from studio.edit import naming
from studio.edit.base import Command, Macro, check_finite, time_owners
from studio.edit.clips import MoveClip, ResizeClip, SetClipField, SetContentField
from studio.edit.structure import AddRelation, RemoveRelation
from studio.model.allen import AllenRelation, relation_between
from studio.model.content import AnimationContent
from studio.model.project import Project, Relation
from studio.model.schedule import Schedule, resolve

R = AllenRelation

MARGIN_S = 1e-3
"""How far past the boundary a restored strict relation is put (a clip pushed to keep
`precedes` starts one millisecond after the other ends, not at its end)."""

REPEAT_PREFIX_TIMES = 2
"""The paper's morphological "re-" (recalculate = [calculate]_R): R = 2 passes."""

ENDPOINT_TIES = frozenset(
    {R.MEETS, R.MET_BY, R.STARTS, R.STARTED_BY, R.FINISHES, R.FINISHED_BY, R.EQUALS}
)
_NO_MOVE_S = 1e-9


@dataclass(frozen=True)
class TemporalEdit:
    """A planned edit: the command to push, and the relations it could not keep."""

    command: Macro
    problems: list[str]


def describe(r: Relation) -> str:
    return f"'{r.a} {r.relation.value} {r.b}'"


def same_relation(r: Relation, s: Relation) -> bool:
    """True when `r` and `s` say the same thing, either way round ("a meets b" = "b met_by a")."""
    return (r.a, r.b, r.relation) == (s.a, s.b, s.relation) or (
        (r.b, r.a, r.relation.inverse) == (s.a, s.b, s.relation)
    )


def start_bounds(rel: AllenRelation, length_s: float, x: TimeRange) -> tuple[float, float]:
    """The lowest and highest start at which a clip `length_s` long stands in `rel` to `x`."""
    m, xs, xe, n = MARGIN_S, x.start_s, x.end_s, length_s
    if rel in (R.MEETS, R.MET_BY, R.STARTS, R.STARTED_BY, R.EQUALS):
        at = {R.MEETS: xs - n, R.MET_BY: xe}.get(rel, xs)
        return at, at
    if rel in (R.FINISHES, R.FINISHED_BY):
        return xe - n, xe - n
    bounds = {
        R.PRECEDES: (-math.inf, xs - n - m),
        R.PRECEDED_BY: (xe + m, math.inf),
        R.OVERLAPS: (xs - n + m, min(xs - m, xe - n - m)),
        R.OVERLAPPED_BY: (max(xs + m, xe - n + m), xe - m),
        R.DURING: (xs + m, xe - n - m),
        R.CONTAINS: (xe - n + m, xs - m),
    }
    return bounds[rel]


Tie = tuple[Relation, AllenRelation, str]
"""A relation of a clip: the relation, what the clip is to the partner, the partner."""


@dataclass
class _Plan:
    before: dict[str, TimeRange]
    owner: dict[str, str]
    """Clip -> the clip whose time id (or speech marker) its start refers to."""
    loops: dict[str, int]
    """Clips that have a duration of their own (so can be resized) -> their loop count."""
    relations: list[Relation]
    shift: dict[str, float] = field(default_factory=dict)
    length: dict[str, float] = field(default_factory=dict)
    resize: set[str] = field(default_factory=set)
    notes: dict[Relation, str] = field(default_factory=dict)
    offsets: dict[str, float] = field(default_factory=dict)
    """Clips a start trim cut into -> how much of their first pass it cut (Clip.offset_s)."""

    @staticmethod
    def of(project: Project, schedule: Schedule, relations: Iterable[Relation]) -> _Plan:
        before = dict(schedule.clip_ranges)
        clips = [c for _, c in project.clips()]
        referring = [c for c in clips if c.start.ref]
        owners = time_owners(project) if referring else {}  # most big projects have none
        owner: dict[str, str] = {}
        for clip in referring:
            o = owners.get(clip.start.ref) if clip.start.ref else None
            if clip.id in before and o is not None and o.id in before and o.id != clip.id:
                owner[clip.id] = o.id
        loops = {c.id: c.loops for c in clips if c.duration_s is not None}
        plan = _Plan(before, owner, loops, list(relations))
        plan.offsets = {c.id: c.offset_s for c in clips if c.offset_s}
        return plan

    def followed(self, clip_id: str) -> float:
        """How far a clip moves: its own shift once placed, else that of the time it refers to."""
        seen: set[str] = set()
        c: str | None = clip_id
        while c is not None and c not in self.shift and c not in seen:
            seen.add(c)
            c = self.owner.get(c)
        return self.shift.get(c, 0.0) if c is not None else 0.0

    def range(self, clip_id: str) -> TimeRange:
        old = self.before[clip_id]
        length = self.length.get(clip_id, old.duration_s)
        return TimeRange(old.start_s + self.followed(clip_id), length)

    def ties(self, clip_id: str) -> list[Tie]:
        found: list[Tie] = []
        for r in self.relations:
            if r.a == clip_id and r.b in self.before:
                found.append((r, r.relation, r.b))
            elif r.b == clip_id and r.a in self.before:
                found.append((r, r.relation.inverse, r.a))
        return found

    def neighbours(self, clip_id: str) -> list[str]:
        followers = [c for c, o in self.owner.items() if o == clip_id]
        return [x for _, _, x in self.ties(clip_id)] + followers


def _fit_length(plan: _Plan, y: str, ties: list[Tie]) -> float:
    """`y`'s length, set to its partner's where it must equal it and can be resized."""
    length = plan.length.get(y, plan.before[y].duration_s)
    for r, rel, x in ties:
        want = plan.range(x).duration_s
        if rel is not R.EQUALS or abs(want - length) <= TIME_TOLERANCE_S:
            continue
        if y in plan.loops and y not in plan.length:
            plan.length[y], length = want, want
            plan.resize.add(y)
        else:
            plan.notes[r] = f"{describe(r)} cannot hold: {y}'s length cannot be changed"
    return length


def _closest_start(plan: _Plan, y: str, length: float, start: float, ties: list[Tie]) -> float:
    """The start nearest `start` that keeps as many of `y`'s relations as can be kept."""
    lo, hi = -math.inf, math.inf
    for r, rel, x in sorted(ties, key=lambda t: t[1] not in ENDPOINT_TIES):
        xr = plan.range(x)
        a, b = start_bounds(rel, length, xr)
        if a > b + TIME_TOLERANCE_S:
            plan.notes[r] = (
                f"{describe(r)} cannot hold: {y} lasts {length:g} s and {x} {xr.duration_s:g} s"
            )
        elif max(lo, a) <= min(hi, b) + TIME_TOLERANCE_S:
            lo, hi = max(lo, a), min(hi, b)
        else:
            plan.notes[r] = f"{describe(r)} conflicts with the other relations of {y}"
    return min(max(start, lo), hi)


LengthFit = Callable[[_Plan, str, list[Tie]], float]
"""How long a clip is to be, given its relations to the clips already placed (it may note a
new length in the plan): `_fit_length` when clips move, another policy when speech changes."""


def _place(plan: _Plan, y: str, fit: LengthFit = _fit_length) -> bool:
    """Places `y` against the clips already placed; False when it neither moves nor must."""
    ties = [t for t in plan.ties(y) if t[2] in plan.shift]
    old, preferred = plan.before[y], plan.followed(y)
    length = fit(plan, y, ties)
    start = old.start_s + preferred
    here = TimeRange(start, length)
    if not all(rel.holds(here, plan.range(x)) for _, rel, x in ties):
        start = _closest_start(plan, y, length, start, ties)
    shift = start - old.start_s
    if abs(shift) < _NO_MOVE_S and abs(preferred) < _NO_MOVE_S and y not in plan.length:
        return False
    plan.shift[y] = shift
    return True


def _propagate(plan: _Plan, seeds: Iterable[str], fit: LengthFit = _fit_length) -> None:
    queue = deque(seeds)
    while queue:
        placed = queue.popleft()
        for y in plan.neighbours(placed):
            if y not in plan.shift and _place(plan, y, fit):
                queue.append(y)


def _commands(plan: _Plan) -> list[Command]:
    """Resizes, then moves; a clip that refers to a moved time moves only by the difference."""
    commands: list[Command] = [
        # A clip lasts its passes less the cut: each pass is (length + cut) / passes.
        ResizeClip(c, (plan.length[c] + plan.offsets.get(c, 0.0)) / plan.loops[c])
        for c in plan.before
        if c in plan.resize
    ]
    moving = plan.shift.keys() | plan.owner.keys()  # any other clip stays where it is
    for c in plan.before:
        if c not in moving:
            continue
        o = plan.owner.get(c)
        own = plan.followed(c) - (plan.followed(o) if o is not None else 0.0)
        if abs(own) >= _NO_MOVE_S:
            commands.append(MoveClip(c, own))
    return commands


def _verify(
    project: Project, before: Schedule, commands: Sequence[Command], notes: dict[Relation, str]
) -> list[str]:
    """Applies `commands` and names every relation that does not hold afterwards; then takes
    them back (undo restores exactly, and the schedule after a few moves is solved again only
    where they reached: a copy of a big project would cost more than the whole check)."""
    trial = Macro("trial", list(commands))
    trial.do(project)
    try:
        after, relations = resolve(project), list(project.relations)
    finally:
        trial.undo(project)
    problems: list[str] = []
    for r in relations:
        a, b = after.clip_ranges.get(r.a), after.clip_ranges.get(r.b)
        if a is None or b is None:
            problems.append(f"{describe(r)} cannot be checked: a clip has no resolved time")
            continue
        actual = relation_between(a, b)
        if actual is r.relation:
            continue
        message = notes.get(r, f"{describe(r)} does not hold: the clips stand '{actual.value}'")
        was_a, was_b = before.clip_ranges.get(r.a), before.clip_ranges.get(r.b)
        if was_a is None or was_b is None or not r.relation.holds(was_a, was_b):
            message += " (it did not hold before either)"
        problems.append(message)
    return problems


def solve_move(project: Project, clip_id: str, delta_s: float) -> TemporalEdit:
    """Moves a clip by `delta_s` and the clips its relations tie to it, keeping the relations."""
    delta = check_finite(delta_s, "delta_s")
    project.clip(clip_id)  # KeyError for a clip that is not there
    schedule = resolve(project)
    plan = _Plan.of(project, schedule, project.relations)
    if clip_id not in plan.before:
        problem = f"clip {clip_id} has no resolved time; its relations were not kept"
        return TemporalEdit(Macro(f"Move clip {clip_id}", [MoveClip(clip_id, delta)]), [problem])
    plan.shift[clip_id] = delta
    _propagate(plan, [clip_id])
    commands = _commands(plan)
    dragged = sorted(c for c, d in plan.shift.items() if c != clip_id and abs(d) >= _NO_MOVE_S)
    followers = f"{len(dragged)} related clip" + ("s" if len(dragged) > 1 else "")
    label = f"Move {_moved_words(project, clip_id, delta)}" + (
        f" with {followers}" if dragged else ""
    )
    return TemporalEdit(Macro(label, commands), _verify(project, schedule, commands, plan.notes))


def _moved_words(project: Project, clip_id: str, delta_s: float) -> str:
    """What a drag moved, for History: "walk (John's legs) +0.50 s"."""
    track, index = project.find_clip(clip_id)
    clip = track.clips[index]
    return f"{naming.clip_words(clip)} ({naming.place(track.id)}) {naming.seconds(delta_s)}"


# -- Campos et al.'s operations ----------------------------------------------------------------

Placement = Callable[[TimeRange, TimeRange], float]
"""Where b starts, given the ranges of a and b."""


def _ranges(schedule: Schedule, a: str, b: str) -> tuple[TimeRange, TimeRange]:
    if a == b:
        raise ValueError("the operation relates two different clips")
    for c in (a, b):
        if c not in schedule.clip_ranges:
            raise ValueError(f"clip {c} has no resolved time; fix its start first")
    return schedule.clip_ranges[a], schedule.clip_ranges[b]


def _operation(
    project: Project,
    a: str,
    b: str,
    label: str,
    start_of: Placement,
    length_s: float | None = None,
    pace: Sequence[Command] = (),
) -> Macro:
    """Puts b where `start_of` says (with a new length, for makeEquals), a fixed, the clips tied
    to b following; replaces relations between a and b that contradict the new one."""
    schedule = resolve(project)
    ra, rb = _ranges(schedule, a, b)
    new_b = TimeRange(start_of(ra, rb), rb.duration_s if length_s is None else length_s)
    relation = Relation(a, b, relation_between(ra, new_b))
    pair = {a, b}
    contradicting = [
        i
        for i, r in enumerate(project.relations)
        if {r.a, r.b} == pair and not same_relation(r, relation)
    ]
    kept = [r for i, r in enumerate(project.relations) if i not in contradicting]
    plan = _Plan.of(project, schedule, kept)
    plan.shift[a], plan.shift[b] = 0.0, new_b.start_s - rb.start_s
    if length_s is not None:
        plan.length[b] = length_s
    _propagate(plan, [a, b])
    commands: list[Command] = [RemoveRelation(i) for i in reversed(contradicting)]
    commands += [*pace, *_commands(plan)]
    if not any(same_relation(r, relation) for r in kept):
        commands.append(AddRelation(relation))
    return Macro(label, commands)


def make_meets(project: Project, a: str, b: str) -> Macro:
    """makeMeets: b starts when a ends, at its own pace; adds "a meets b"."""
    return _operation(project, a, b, f"Make {a} meet {b}", lambda ra, rb: ra.end_s)


def make_starts(project: Project, a: str, b: str) -> Macro:
    """makeStarts: b starts with a, at its own pace; adds the relation that then holds (a starts
    b, a started_by b, or a equals b, as their lengths say)."""
    return _operation(project, a, b, f"Make {b} start with {a}", lambda ra, rb: ra.start_s)


def make_finishes(project: Project, a: str, b: str) -> Macro:
    """makeFinishes: b ends with a, at its own pace; adds the relation that then holds."""
    return _operation(
        project, a, b, f"Make {b} finish with {a}", lambda ra, rb: ra.end_s - rb.duration_s
    )


def make_equals(project: Project, a: str, b: str) -> Macro:
    """makeEquals: b starts and ends with a, its pace changed. A body clip plays its natural
    motion in the new length (speed x old length / new length, as in "jump ≡ kick"); any other
    clip just gets the duration. Adds "a equals b"."""
    schedule = resolve(project)
    ra, rb = _ranges(schedule, a, b)
    clip = project.clip(b)
    if clip.duration_s is None:
        raise ValueError(f"clip {b} lasts as long as its content; its pace cannot be changed")
    if ra.duration_s <= TIME_TOLERANCE_S:
        raise ValueError(f"clip {a} has no length for {b} to fit")
    pace: list[Command] = [ResizeClip(b, (ra.duration_s + clip.offset_s) / clip.loops)]
    if isinstance(clip.content, AnimationContent):
        speed = clip.content.speed * rb.duration_s / ra.duration_s
        pace.append(SetContentField(b, "speed", speed))
    return _operation(
        project, a, b, f"Make {b} equal {a}", lambda ra, rb: ra.start_s, ra.duration_s, pace
    )


# -- iteration -----------------------------------------------------------------------------


def repeat(project: Project, clip_id: str, times: int) -> Macro:
    """`[clip]_R` with R = `times`: the clip plays `times` passes (its loop count, not a
    multiple of it); its start stays and the clips tied to its end follow."""
    if isinstance(times, bool) or not isinstance(times, int) or times < 1:
        raise ValueError(f"a clip repeats a whole number of times, at least once, not {times!r}")
    clip = project.clip(clip_id)
    commands: list[Command] = [SetClipField(clip_id, "loops", times)]
    schedule = resolve(project)
    span = schedule.clip_ranges.get(clip_id)
    if span is not None and times != clip.loops:
        plan = _Plan.of(project, schedule, project.relations)
        plan.shift[clip_id] = 0.0
        one_pass_s = (span.duration_s + clip.offset_s) / clip.loops
        plan.length[clip_id] = one_pass_s * times - clip.offset_s
        _propagate(plan, [clip_id])
        commands += _commands(plan)
    return Macro(f"Repeat clip {clip_id} {times} times", commands)


def prefix_re(project: Project, clip_id: str) -> Macro:
    """The prefix "re-" ("recalculate", "a second time"): the clip plays twice."""
    return repeat(project, clip_id, REPEAT_PREFIX_TIMES)

"""Relations hold when clips move, Campos et al.'s operations produce their relations at the pace
the paper says, iteration sets loop counts; every result is one command that undoes to the
very bytes it started from."""

from __future__ import annotations

from collections.abc import Callable, Sequence

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from studio.core.time import TimeExpr, TimeRange
from studio.edit import AddCharacter, AddRelation, Command, InsertClip, Macro
from studio.engine.temporal import (
    MARGIN_S,
    TemporalEdit,
    make_equals,
    make_finishes,
    make_meets,
    make_starts,
    prefix_re,
    repeat,
    solve_move,
)
from studio.formats.eml.writer import to_bytes
from studio.model.allen import AllenRelation, relation_between
from studio.model.content import AnimationContent, SpeechContent
from studio.model.kinds import BodyChannel
from studio.model.markup import Markup
from studio.model.project import Character, Clip, Project, Relation
from studio.model.schedule import resolve

R = AllenRelation
CHANNELS = [ch.value for ch in BodyChannel]

# Two clips (start s, length s) standing in each of Allen's 13 relations, "a rel b".
CASES: dict[AllenRelation, tuple[tuple[float, float], tuple[float, float]]] = {
    R.PRECEDES: ((0, 1), (2, 1)),
    R.PRECEDED_BY: ((2, 1), (0, 1)),
    R.MEETS: ((0, 1), (1, 1)),
    R.MET_BY: ((1, 1), (0, 1)),
    R.OVERLAPS: ((0, 2), (1, 2)),
    R.OVERLAPPED_BY: ((1, 2), (0, 2)),
    R.DURING: ((1, 1), (0, 3)),
    R.CONTAINS: ((0, 3), (1, 1)),
    R.STARTS: ((0, 1), (0, 2)),
    R.STARTED_BY: ((0, 2), (0, 1)),
    R.FINISHES: ((1, 1), (0, 2)),
    R.FINISHED_BY: ((0, 2), (1, 1)),
    R.EQUALS: ((0, 2), (0, 2)),
}
DELTAS = [0.5, -0.5, 0.1, -0.3, 2.5, -7.25, 1000.0, -1000.0]


def body(clip_id: str, start_s: float, length_s: float, animation: str = "walk") -> Clip:
    return Clip(clip_id, TimeExpr.at(start_s), AnimationContent(animation), length_s)


def build(clips: Sequence[Clip], relations: Sequence[Relation] = ()) -> Project:
    """A project with one character (John), each body clip on its own body channel."""
    p = Project()
    setup: list[Command] = [AddCharacter(Character("john", "John"))]
    channels = iter(CHANNELS)
    for c in clips:
        track = "speech" if isinstance(c.content, SpeechContent) else next(channels)
        setup.append(InsertClip(f"john/{track}", c))
    setup += [AddRelation(r) for r in relations]
    for command in setup:
        command.do(p)
    return p


def ranges(p: Project) -> dict[str, TimeRange]:
    return resolve(p).clip_ranges


def apply(p: Project, edit: Command) -> bytes:
    """Does `edit`, checks that undo gives back the bytes, redoes it; returns the old bytes."""
    before = to_bytes(p)
    edit.do(p)
    after = to_bytes(p)
    edit.undo(p)
    assert to_bytes(p) == before
    edit.do(p)
    assert to_bytes(p) == after
    return before


def holds(p: Project, r: Relation) -> bool:
    got = ranges(p)
    return relation_between(got[r.a], got[r.b]) is r.relation


def pair(rel: AllenRelation) -> Project:
    (sa, la), (sb, lb) = CASES[rel]
    return build([body("a", 5 + sa, la), body("b", 5 + sb, lb)], [Relation("a", "b", rel)])


def test_cases_stand_in_their_relations() -> None:
    for rel, ((sa, la), (sb, lb)) in CASES.items():
        assert relation_between(TimeRange(sa, la), TimeRange(sb, lb)) is rel


@pytest.mark.parametrize("rel", list(R))
@pytest.mark.parametrize("moved", ["a", "b"])
def test_each_relation_holds_when_either_clip_moves(rel: AllenRelation, moved: str) -> None:
    for delta in DELTAS:
        p = pair(rel)
        start = ranges(p)[moved].start_s
        edit = solve_move(p, moved, delta)
        assert edit.problems == []
        original = apply(p, edit.command)
        got = ranges(p)
        assert relation_between(got["a"], got["b"]) is rel, (rel, moved, delta)
        # The moved clip is where it was put (in document time: the origin may have moved).
        origin = resolve(p).origin_s
        assert got[moved].start_s + origin == pytest.approx(start + delta, abs=1e-6)
        edit.command.undo(p)
        assert to_bytes(p) == original


def test_endpoint_ties_drag_the_partner_by_the_same_delta() -> None:
    for rel in (R.MEETS, R.STARTS, R.FINISHED_BY, R.EQUALS):
        p = pair(rel)
        b_start = p.clip("b").start.offset_s
        apply(p, solve_move(p, "a", 1.25).command)
        assert p.clip("b").start.offset_s == b_start + 1.25
        assert p.clip("b").duration_s == CASES[rel][1][1]


def test_ordering_moves_the_partner_only_when_broken_and_by_the_least() -> None:
    p = pair(R.PRECEDES)  # a 5-6, b 7-8
    edit = solve_move(p, "a", 0.5)
    assert [(type(c).__name__, getattr(c, "clip_id", None)) for c in edit.command.children] == [
        ("MoveClip", "a")
    ]
    p = pair(R.PRECEDES)
    apply(p, solve_move(p, "a", 3.0).command)  # a 8-9 overtakes b
    assert p.clip("b").start.offset_s == pytest.approx(9.0 + MARGIN_S)


def test_nesting_shifts_the_container_by_the_least() -> None:
    p = pair(R.DURING)  # a 6-7 during b 5-8
    apply(p, solve_move(p, "a", 1.5).command)  # a 7.5-8.5
    assert p.clip("b").start.offset_s == pytest.approx(5.5 + MARGIN_S)
    assert p.clip("b").duration_s == 3


def test_a_chain_of_meets_moves_as_one() -> None:
    p = build(
        [body("a", 0, 1), body("b", 1, 2), body("c", 3, 0.5)],
        [Relation("a", "b", R.MEETS), Relation("b", "c", R.MEETS)],
    )
    edit = solve_move(p, "a", 2.0)
    assert edit.problems == []
    assert edit.command.label == "Move walk (John) +2.00 s with 2 related clips"
    apply(p, edit.command)
    assert [p.clip(c).start.offset_s for c in "abc"] == [2.0, 3.0, 5.0]


def test_a_cycle_of_relations_terminates_and_holds() -> None:
    relations = [
        Relation("a", "b", R.MEETS),
        Relation("b", "c", R.MEETS),
        Relation("a", "c", R.PRECEDES),
        Relation("c", "a", R.PRECEDED_BY),
    ]
    p = build([body("a", 0, 1), body("b", 1, 1), body("c", 2, 1)], relations)
    for clip_id in "abc":
        edit = solve_move(p, clip_id, -3.0)
        assert edit.problems == []
        apply(p, edit.command)
        assert all(holds(p, r) for r in relations)


def test_content_longer_than_its_container_is_reported_not_moved() -> None:
    # a (3 s) "during" b (1 s) cannot hold, whatever moves.
    p = build([body("a", 0, 3), body("b", 1, 1)], [Relation("a", "b", R.DURING)])
    edit = solve_move(p, "b", 0.5)
    assert [(type(c).__name__, getattr(c, "clip_id", None)) for c in edit.command.children] == [
        ("MoveClip", "b")
    ]
    assert len(edit.problems) == 1
    assert "'a during b' cannot hold: a lasts 3 s and b 1 s" in edit.problems[0]


def test_contradicting_relations_are_reported() -> None:
    relations = [Relation("a", "b", R.MEETS), Relation("c", "b", R.STARTS)]
    relations.append(Relation("c", "a", R.MET_BY))
    p = build([body("a", 0, 1), body("b", 1, 2), body("c", 1, 1)], relations)
    p.relations.append(Relation("c", "a", R.PRECEDES))  # contradicts "c met_by a"
    edit = solve_move(p, "a", 1.0)
    apply(p, edit.command)
    broken = [r for r in p.relations if not holds(p, r)]
    assert broken == [Relation("c", "a", R.PRECEDES)]
    assert len(edit.problems) == 1
    assert "'c precedes a'" in edit.problems[0]
    assert "did not hold before either" in edit.problems[0]


def speech_and_body() -> Project:
    speech = Clip("s", TimeExpr.at(0), SpeechContent(Markup.plain("Hello world")))
    return build([body("a", 0, 2.0), speech], [Relation("s", "a", R.EQUALS)])


def test_equals_sets_the_partner_duration_where_it_can() -> None:
    p = speech_and_body()
    words_s = ranges(p)["s"].duration_s
    edit = solve_move(p, "s", 1.0)
    assert edit.problems == []
    apply(p, edit.command)
    assert p.clip("a").duration_s == pytest.approx(words_s)
    assert holds(p, Relation("s", "a", R.EQUALS))


def test_equals_reports_a_partner_that_cannot_be_resized() -> None:
    p = speech_and_body()
    edit = solve_move(p, "a", 1.0)
    assert edit.problems == [
        "'s equals a' cannot hold: s's length cannot be changed (it did not hold before either)"
    ]


def test_a_clip_that_refers_to_a_moved_time_follows_it() -> None:
    # c starts at "t1+6s" (t1 = a's start) and is during b; moving a carries c along, and b
    # makes room for c rather than c leaving its reference.
    a = Clip("a", TimeExpr.at(0), AnimationContent("wave"), 1.0, time_id="t1")
    c = Clip("c", TimeExpr("t1", 6.0), AnimationContent("nod"), 1.0)
    p = build([a, body("b", 5, 3), c], [Relation("c", "b", R.DURING)])
    edit = solve_move(p, "a", 1.0)
    assert edit.problems == []
    apply(p, edit.command)
    assert p.clip("c").start == TimeExpr("t1", 6.0)
    assert holds(p, Relation("c", "b", R.DURING))
    assert p.clip("b").start.offset_s == pytest.approx(5.0 + MARGIN_S)


def test_a_relation_pins_a_referring_clip_by_changing_its_offset() -> None:
    a = Clip("a", TimeExpr.at(0), AnimationContent("wave"), 1.0, time_id="t1")
    c = Clip("c", TimeExpr("t1", 0.5), AnimationContent("nod"), 1.0)
    p = build([a, body("b", 0.5, 1), c], [Relation("b", "c", R.EQUALS)])
    edit = solve_move(p, "b", 2.0)
    assert edit.problems == []
    apply(p, edit.command)
    assert p.clip("a").start == TimeExpr.at(0)
    assert p.clip("c").start == TimeExpr("t1", 2.5)


# -- Campos et al.'s operations ----------------------------------------------------------------


def jump_and_kick() -> Project:
    return build([body("jump", 0, 1.0, "jump"), body("kick", 3, 1.5, "kick")])


@pytest.mark.parametrize(
    ("operation", "expected_b", "relation"),
    [
        (make_meets, 1.0, R.MEETS),
        (make_starts, 0.0, R.STARTS),
        (make_finishes, -0.5, R.FINISHES),
    ],
)
def test_operations_keep_the_pace(
    operation: Callable[[Project, str, str], Macro], expected_b: float, relation: AllenRelation
) -> None:
    p = jump_and_kick()
    command = operation(p, "jump", "kick")
    apply(p, command)
    got = ranges(p)
    origin = resolve(p).origin_s
    assert got["kick"].start_s + origin == pytest.approx(expected_b)
    assert got["kick"].duration_s == 1.5
    assert p.clip("kick").content == AnimationContent("kick", speed=1.0)
    assert p.clip("jump").start == TimeExpr.at(0)
    assert p.relations == [Relation("jump", "kick", relation)]
    assert relation_between(got["jump"], got["kick"]) is relation


def test_make_equals_changes_the_pace_of_the_second() -> None:
    # jump (1.0 s) ≡ kick (1.5 s): the jump is stretched to the kick's 1.5 s, so slower.
    p = jump_and_kick()
    apply(p, make_equals(p, "kick", "jump"))
    jump = p.clip("jump")
    assert jump.duration_s == 1.5
    assert isinstance(jump.content, AnimationContent)
    assert jump.content.speed == 1.0 * 1.0 / 1.5
    assert jump.start == TimeExpr.at(3)
    assert p.relations == [Relation("kick", "jump", R.EQUALS)]
    # The other way round the kick is squeezed into the jump's second, so faster.
    p = build([body("jump", 0, 1.0, "jump"), body("kick", 3, 1.5, "kick")])
    p.clip("kick").content = AnimationContent("kick", speed=2.0)
    apply(p, make_equals(p, "jump", "kick"))
    kick = p.clip("kick")
    assert (kick.duration_s, kick.start) == (1.0, TimeExpr.at(0))
    assert isinstance(kick.content, AnimationContent)
    assert kick.content.speed == 2.0 * 1.5 / 1.0
    got = ranges(p)
    assert relation_between(got["jump"], got["kick"]) is R.EQUALS


def test_make_equals_on_a_looping_clip_keeps_its_loops() -> None:
    p = build([body("a", 0, 3.0), Clip("b", TimeExpr.at(5), AnimationContent("step"), 1.0, 2)])
    apply(p, make_equals(p, "a", "b"))
    b = p.clip("b")
    assert (b.duration_s, b.loops) == (1.5, 2)
    assert isinstance(b.content, AnimationContent)
    assert b.content.speed == 1.0 * 2.0 / 3.0


def test_operations_do_not_add_a_relation_twice_and_replace_contradictions() -> None:
    p = build([body("a", 0, 1), body("b", 1, 1)], [Relation("b", "a", R.MET_BY)])
    apply(p, make_meets(p, "a", "b"))
    assert p.relations == [Relation("b", "a", R.MET_BY)]
    p = build([body("a", 0, 1), body("b", 3, 1)], [Relation("a", "b", R.PRECEDES)])
    apply(p, make_meets(p, "a", "b"))
    assert p.relations == [Relation("a", "b", R.MEETS)]


def test_operations_drag_the_clips_tied_to_the_second() -> None:
    p = build([body("a", 0, 1), body("b", 4, 1), body("c", 5, 1)], [Relation("b", "c", R.MEETS)])
    apply(p, make_meets(p, "a", "b"))
    assert [p.clip(c).start.offset_s for c in "abc"] == [0, 1, 2]
    assert all(holds(p, r) for r in p.relations)


def test_operations_refuse_one_clip_twice() -> None:
    p = jump_and_kick()
    with pytest.raises(ValueError, match="two different clips"):
        make_meets(p, "jump", "jump")


# -- iteration ---------------------------------------------------------------------------------


def test_repeat_sets_the_loop_count_and_keeps_what_follows() -> None:
    p = build([body("step", 0, 0.5), body("wave", 0.5, 1)], [Relation("step", "wave", R.MEETS)])
    apply(p, repeat(p, "step", 4))
    assert p.clip("step").loops == 4
    assert p.clip("wave").start == TimeExpr.at(2.0)
    assert holds(p, Relation("step", "wave", R.MEETS))


def test_prefix_re_plays_the_clip_twice() -> None:
    p = build([body("calculate", 0, 1.0)])
    apply(p, prefix_re(p, "calculate"))
    assert p.clip("calculate").loops == 2
    assert ranges(p)["calculate"].duration_s == 2.0


def test_repeat_refuses_nonsense() -> None:
    p = build([body("a", 0, 1.0)])
    with pytest.raises(ValueError, match="whole number"):
        repeat(p, "a", 0)


# -- property: random chains of relations, random moves ---------------------------------------

grid = st.integers(0, 20).map(lambda k: k * 0.25)
lengths = st.integers(1, 12).map(lambda k: k * 0.25)


@st.composite
def chains(draw: st.DrawFn) -> tuple[Project, list[Relation], int, bool]:
    """Up to six clips, each consecutive pair related as it stands; maybe extra relations
    (which can close cycles). True when the relations form a plain chain."""
    n = draw(st.integers(2, 6))
    spans = [(draw(grid), draw(lengths)) for _ in range(n)]
    ids = [f"c{i}" for i in range(n)]
    links = [(i, i + 1) for i in range(n - 1)]
    extra = draw(st.lists(st.tuples(st.integers(0, n - 1), st.integers(0, n - 1)), max_size=3))
    links += [(i, j) for i, j in extra if i != j]
    relations = [
        Relation(ids[i], ids[j], relation_between(TimeRange(*spans[i]), TimeRange(*spans[j])))
        for i, j in links
    ]
    clips = [body(c, s, n_s) for c, (s, n_s) in zip(ids, spans, strict=True)]
    return build(clips, relations), relations, n, len(links) == n - 1


@settings(max_examples=150, deadline=None)
@given(chains(), st.integers(0, 5), st.floats(-20, 20).map(lambda x: round(x, 3)))
def test_random_moves_keep_or_report_every_relation(
    chain: tuple[Project, list[Relation], int, bool], which: int, delta: float
) -> None:
    p, relations, n, plain = chain
    moved = f"c{which % n}"
    edit = solve_move(p, moved, delta)
    assert isinstance(edit, TemporalEdit)
    apply(p, edit.command)
    for r in relations:
        assert holds(p, r) or any(f"'{r.a} {r.relation.value} {r.b}'" in x for x in edit.problems)
    if plain:
        assert edit.problems == []
        assert all(holds(p, r) for r in relations)

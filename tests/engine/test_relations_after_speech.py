"""When a line of speech turns out longer or shorter than it was laid out for, `enforce_relations`
makes every relation hold again in one undoable edit: the clips tied to the line move or are
resized, a line is never resized, unrelated clips stay, and what cannot hold is named."""

from __future__ import annotations

from collections.abc import Sequence

import pytest

from studio.core.time import TimeExpr, TimeRange
from studio.edit import AddCharacter, AddRelation, Command, InsertClip
from studio.engine.relations_fix import FIT_LEAD_S, enforce_relations
from studio.formats.eml.writer import to_bytes
from studio.model.allen import AllenRelation, relation_between
from studio.model.content import AnimationContent, SpeechContent
from studio.model.markup import Markup
from studio.model.project import Character, Clip, Project, Relation
from studio.model.schedule import Schedule, resolve
from studio.model.speech_timing import SpeechTiming, TimedUnit

R = AllenRelation


def line(clip_id: str, start_s: float, text: str = "Hello there Mary") -> Clip:
    return Clip(clip_id, TimeExpr.at(start_s), SpeechContent(Markup.plain(text)))


def body(clip_id: str, start_s: float, length_s: float, animation: str, loops: int = 1) -> Clip:
    return Clip(clip_id, TimeExpr.at(start_s), AnimationContent(animation), length_s, loops)


def spoken(length_s: float, text: str = "Hello there Mary") -> SpeechTiming:
    """A synthesised line `length_s` long, its words spread evenly."""
    words = text.split()
    step = length_s / len(words)
    units = tuple(TimedUnit(w, i * step, (i + 1) * step) for i, w in enumerate(words))
    return SpeechTiming(units, (), {}, length_s)


def build(placed: Sequence[tuple[str, Clip]], relations: Sequence[Relation]) -> Project:
    """John and Mary, each clip on the track named with it."""
    p = Project()
    setup: list[Command] = [
        AddCharacter(Character("john", "John")),
        AddCharacter(Character("mary", "Mary")),
    ]
    setup += [InsertClip(track, clip) for track, clip in placed]
    setup += [AddRelation(r) for r in relations]
    for command in setup:
        command.do(p)
    return p


def broken(p: Project, schedule: Schedule) -> list[str]:
    got = schedule.clip_ranges
    return [
        f"{r.a} {r.relation.value} {r.b}"
        for r in p.relations
        if relation_between(got[r.a], got[r.b]) is not r.relation
    ]


# Laid out for a 2 s line s1 at 1 s (1-3 s), as `compose --no-speech` would from an estimate.
LAID_OUT = [
    ("john/speech", line("s1", 1.0)),
    ("john/head", body("c1", 1.0, 2.0, "nod")),  # c1 equals s1
    ("john/right_arm", body("c2", 3.0, 1.5, "wave")),  # s1 meets c2
    ("john/lower_body", body("c3", 4.5, 2.4, "bow")),  # c2 meets c3
    ("mary/right_arm", body("c4", 1.0, 2.5, "wave")),  # c4 started_by s1
    ("mary/head", body("c5", 1.5, 1.5, "nod")),  # c5 finishes s1
    ("mary/lower_body", body("c6", 0.0, 1.1, "walk", loops=3)),  # c6 contains s1
    ("mary/left_arm", body("c7", 0.2, 0.5, "wave")),  # tied to nothing
]
RELATIONS = [
    Relation("c1", "s1", R.EQUALS),
    Relation("s1", "c2", R.MEETS),
    Relation("c2", "c3", R.MEETS),
    Relation("c4", "s1", R.STARTED_BY),
    Relation("c5", "s1", R.FINISHES),
    Relation("c6", "s1", R.CONTAINS),
]


def test_the_layout_holds_on_the_length_it_was_made_for() -> None:
    p = build(LAID_OUT, RELATIONS)
    assert broken(p, resolve(p, {"s1": spoken(2.0)})) == []


def test_a_longer_line_keeps_every_relation_and_one_undo_restores_the_bytes() -> None:
    p = build(LAID_OUT, RELATIONS)
    real = {"s1": spoken(3.2)}  # synthesis took 1.2 s longer than the layout allowed
    schedule = resolve(p, real)
    assert broken(p, schedule) == [
        "c1 equals s1",
        "s1 meets c2",
        "c4 started_by s1",
        "c5 finishes s1",
        "c6 contains s1",
    ]
    before = to_bytes(p)
    fix = enforce_relations(p, schedule)
    assert fix.problems == ()
    fix.do(p)
    after = resolve(p, real)
    assert broken(p, after) == []
    got = after.clip_ranges
    assert got["s1"] == TimeRange(1.0, 3.2)  # the line stays where it was cued
    assert got["c2"].start_s == pytest.approx(4.2)  # starts when the line ends ...
    assert got["c3"].start_s == pytest.approx(5.7)  # ... and the next clip follows it
    assert got["c1"].duration_s == pytest.approx(3.2)
    assert got["c7"] == TimeRange(0.2, 0.5)  # tied to nothing: not touched
    assert "c7" not in fix.moved + fix.resized
    fix.undo(p)
    assert to_bytes(p) == before


def test_keeping_relations_that_hold_changes_nothing() -> None:
    p = build(LAID_OUT, RELATIONS)
    real = {"s1": spoken(3.2)}
    enforce_relations(p, resolve(p, real)).do(p)
    again = enforce_relations(p, resolve(p, real))
    assert again.children == () and again.summary == "" and again.label == "Keep relations"


def test_a_shorter_line_shrinks_what_happens_during_it() -> None:
    p = build(
        [("john/speech", line("s1", 0.0)), ("john/right_arm", body("c1", 0.3, 1.4, "wave"))],
        [Relation("c1", "s1", R.DURING)],
    )
    real = {"s1": spoken(1.0)}
    fix = enforce_relations(p, resolve(p, real))
    fix.do(p)
    got = resolve(p, real).clip_ranges
    assert relation_between(got["c1"], got["s1"]) is R.DURING
    assert got["c1"].duration_s == pytest.approx(1.0 - 2 * min(FIT_LEAD_S, 1.0 / 4))
    assert got["c1"].start_s == 0.3  # it fits where it was
    assert fix.label == "Keep relations (resized c1)"


def test_a_walk_stretched_over_a_line_takes_more_steps_not_slower_ones() -> None:
    p = build(
        [("john/speech", line("s1", 0.5)), ("john/lower_body", body("c1", 0.0, 1.1, "walk", 2))],
        [Relation("s1", "c1", R.DURING)],
    )
    real = {"s1": spoken(5.0)}
    enforce_relations(p, resolve(p, real)).do(p)
    walk = p.clip("c1")
    assert isinstance(walk.content, AnimationContent)
    assert walk.loops == 5
    assert walk.content.speed == pytest.approx(1.0, abs=0.1)  # about its own pace
    got = resolve(p, real).clip_ranges
    assert relation_between(got["s1"], got["c1"]) is R.DURING


def test_a_bow_stretched_over_a_line_stays_one_bow_played_slower() -> None:
    p = build(
        [("john/speech", line("s1", 0.0)), ("mary/whole_body", body("c1", 0.0, 2.4, "bow"))],
        [Relation("c1", "s1", R.STARTED_BY)],
    )
    real = {"s1": spoken(4.0)}
    enforce_relations(p, resolve(p, real)).do(p)
    bow = p.clip("c1")
    assert isinstance(bow.content, AnimationContent)
    assert bow.loops == 1 and bow.duration_s == pytest.approx(4.0 + FIT_LEAD_S)
    assert bow.content.speed == pytest.approx(2.4 / (4.0 + FIT_LEAD_S))


def test_the_next_line_of_a_dialogue_moves_but_keeps_its_length() -> None:
    p = build(
        [("john/speech", line("s1", 0.0)), ("mary/speech", line("s2", 2.0, "Hi John"))],
        [Relation("s1", "s2", R.MEETS)],
    )
    real = {"s1": spoken(2.7), "s2": spoken(0.8, "Hi John")}
    fix = enforce_relations(p, resolve(p, real))
    assert fix.moved == ("s2",) and fix.resized == ()
    fix.do(p)
    assert resolve(p, real).clip_ranges["s2"] == TimeRange(2.7, 0.8)


def test_what_cannot_hold_is_named_and_the_rest_still_holds() -> None:
    p = build(
        [
            ("john/speech", line("s1", 0.0)),
            ("mary/speech", line("s2", 0.0, "Hi John")),
            ("john/right_arm", body("c1", 2.0, 1.5, "wave")),
        ],
        [Relation("s1", "s2", R.EQUALS), Relation("s1", "c1", R.MEETS)],
    )
    real = {"s1": spoken(2.5), "s2": spoken(0.8, "Hi John")}
    fix = enforce_relations(p, resolve(p, real))
    assert fix.problems == ("'s1 equals s2' cannot hold: s2 lasts as long as its content",)
    fix.do(p)
    got = resolve(p, real).clip_ranges
    assert relation_between(got["s1"], got["c1"]) is R.MEETS


def test_a_clip_timed_from_the_line_moves_with_its_time() -> None:
    """A clip whose start refers to a time id keeps the reference; only its offset changes."""
    p = build(
        [
            (
                "john/speech",
                Clip("s1", TimeExpr.at(0.0), SpeechContent(Markup.plain("Hi")), None, 1, "v1"),
            ),
            ("john/right_arm", Clip("c1", TimeExpr("v1", 2.0), AnimationContent("wave"), 1.0)),
        ],
        [Relation("s1", "c1", R.MEETS)],
    )
    real = {"s1": spoken(1.5, "Hi")}
    enforce_relations(p, resolve(p, real)).do(p)
    assert p.clip("c1").start == TimeExpr("v1", 1.5)


# A clip c and a line s standing in each of Allen's 13 relations, "c rel s", for a 2 s line.
LAYOUTS: dict[AllenRelation, tuple[float, float, float]] = {
    R.PRECEDES: (0.0, 1.0, 2.0),  # c's start and length, s's start
    R.PRECEDED_BY: (4.0, 1.0, 1.0),
    R.MEETS: (0.0, 1.0, 1.0),
    R.MET_BY: (3.0, 1.0, 1.0),
    R.OVERLAPS: (0.0, 2.0, 1.0),
    R.OVERLAPPED_BY: (2.0, 2.0, 1.0),
    R.DURING: (1.5, 1.0, 1.0),
    R.CONTAINS: (0.0, 3.0, 0.5),
    R.STARTS: (1.0, 1.0, 1.0),
    R.STARTED_BY: (1.0, 3.0, 1.0),
    R.FINISHES: (2.0, 1.0, 1.0),
    R.FINISHED_BY: (0.0, 3.0, 1.0),
    R.EQUALS: (1.0, 2.0, 1.0),
}


@pytest.mark.parametrize("rel", list(R))
@pytest.mark.parametrize("real_s", [0.7, 3.5])
def test_every_relation_to_a_line_holds_whatever_its_real_length(
    rel: AllenRelation, real_s: float
) -> None:
    c_start, c_length, s_start = LAYOUTS[rel]
    p = build(
        [("john/speech", line("s", s_start)), ("mary/head", body("c", c_start, c_length, "nod"))],
        [Relation("c", "s", rel)],
    )
    assert broken(p, resolve(p, {"s": spoken(2.0)})) == []
    real = {"s": spoken(real_s)}
    before = to_bytes(p)
    fix = enforce_relations(p, resolve(p, real))
    assert fix.problems == ()
    fix.do(p)
    after = resolve(p, real)
    assert broken(p, after) == []
    # The line stays where it was cued (in document time: c may now start before 0).
    at = after.clip_ranges["s"].shifted(after.origin_s)
    assert (at.start_s, at.duration_s) == pytest.approx((s_start, real_s), abs=1e-9)
    fix.undo(p)
    assert to_bytes(p) == before

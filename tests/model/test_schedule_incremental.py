"""The schedule solved again only where an edit reached equals the schedule solved in full: after
random moves, trims, loop changes, re-referenced starts, key moves, undos and redos of a project
with time ids, speech markers, keys that refer to them and relations."""

from __future__ import annotations

import random

import pytest

from studio.core.time import TimeExpr
from studio.edit import Command, MoveClip, MoveKey, ResizeClip, SetClipField
from studio.model.allen import AllenRelation
from studio.model.content import AnimationContent, SpeechContent
from studio.model.markup import Markup, MarkupElement
from studio.model.project import Character, Clip, Project, Relation, VisemeKey, character_tracks
from studio.model.schedule import resolve, resolve_full
from studio.model.schedule_cache import full_solves, solves


def _project() -> Project:
    """Two characters: chains of clips referring to each other's time ids, a line of speech
    with a marker that a gesture and a viseme key refer to, and relations between clips."""
    p = Project(title="Incremental")
    for who in ("a", "b"):
        p.insert_character(len(p.characters), Character(who, who.upper()), character_tracks(who))
    body = [t for t in p.tracks if t.kind.value == "body"]
    for n in range(60):
        track = body[n % len(body)]
        start = TimeExpr.at(n * 0.7) if n % 3 == 0 else TimeExpr(f"t{n - 1}", 0.25)
        clip = Clip(f"c{n}", start, AnimationContent("walk"), 1.0, time_id=f"t{n}")
        track.clips.append(clip)
    words = Markup(("Hello there ", MarkupElement("tm", (("name", "w1"),)), "my old friend."))
    p.track("a/speech").clips.append(Clip("s0", TimeExpr("t4", 0.1), SpeechContent(words)))
    p.track("a/gesture").clips.append(
        Clip("g0", TimeExpr("w1", 0.0), AnimationContent("wave"), 0.5)
    )
    p.track("a/viseme").keys.extend(
        [VisemeKey(TimeExpr("w1", 0.05), "A"), VisemeKey(TimeExpr("t7", 0.0), "O")]
    )
    p.relations.extend(
        [
            Relation("c0", "c3", AllenRelation.PRECEDES),
            Relation("c1", "c2", AllenRelation.MEETS),
            Relation("g0", "c9", AllenRelation.DURING),
            Relation("s0", "c12", AllenRelation.OVERLAPS),
        ]
    )
    return p


def _random_edit(p: Project, rng: random.Random) -> Command:
    clips = [c for _, c in p.clips()]
    clip = rng.choice(clips)
    pick = rng.random()
    if pick < 0.4:
        return MoveClip(clip.id, rng.uniform(-0.5, 1.5))
    if pick < 0.6 and clip.duration_s is not None:
        return ResizeClip(clip.id, rng.uniform(0.2, 2.0), keep_end=rng.random() < 0.5)
    if pick < 0.7 and clip.duration_s is not None:
        return SetClipField(clip.id, "loops", rng.randint(1, 3))
    if pick < 0.8:
        return MoveKey("a/viseme", rng.randrange(2), rng.uniform(-0.2, 0.6))
    if pick < 0.9 and clip.id.startswith("c"):
        n = int(clip.id[1:])
        if n > 0:  # refer to an earlier clip's time id: never a cycle
            return SetClipField(clip.id, "start", TimeExpr(f"t{rng.randrange(n)}", 0.3))
    return MoveClip(clip.id, rng.uniform(0.0, 0.4))


def test_random_edits_undos_and_redos_solve_as_the_full_schedule() -> None:
    p, rng = _project(), random.Random(19)
    assert resolve(p) == resolve_full(p)
    done: list[Command] = []
    undone: list[Command] = []
    before = dict(solves)
    for _ in range(150):
        roll = rng.random()
        if roll < 0.2 and done:
            command = done.pop()
            command.undo(p)
            undone.append(command)
        elif roll < 0.3 and undone:
            command = undone.pop()
            command.do(p)
            done.append(command)
        else:
            command = _random_edit(p, rng)
            try:
                command.do(p)
            except (ValueError, KeyError):
                continue
            done.append(command)
            undone.clear()
        assert resolve(p) == resolve_full(p), command.label
    assert solves["incremental"] - before["incremental"] > 50  # most edits took the short path


def test_a_move_reaches_the_clips_that_refer_to_it_and_the_relations_it_breaks() -> None:
    p = _project()
    first = resolve(p)
    MoveClip("c3", 5.0).do(p)  # c4, c5 (and the speech from t4, its marker, g0) follow
    s = resolve(p)
    assert s == resolve_full(p)
    for cid in ("c3", "c4", "c5", "s0", "g0"):
        assert s.clip_ranges[cid].start_s == pytest.approx(first.clip_ranges[cid].start_s + 5.0)
    assert s.clip_ranges["c6"] == first.clip_ranges["c6"]
    assert s.key_times[("a/viseme", 0)] == pytest.approx(first.key_times[("a/viseme", 0)] + 5.0)
    assert not any("'c0 precedes c3'" in w.message for w in first.warnings)
    MoveClip("c3", -10.0).do(p)  # now c3 starts before c0 ends: the relation no longer holds
    s = resolve(p)
    assert s == resolve_full(p)
    assert any("'c0 precedes c3' does not hold" in w.message for w in s.warnings)


def test_an_edit_before_the_start_moves_the_origin_as_the_full_solve_does() -> None:
    p = _project()
    resolve(p)
    MoveClip("c0", -3.0).do(p)
    s = resolve(p)
    assert s == resolve_full(p)
    assert s.origin_s == pytest.approx(-3.0)


def test_the_baseline_solves_everything() -> None:
    p = _project()
    resolve(p)
    MoveClip("c30", 1.0).do(p)
    before = dict(solves)
    with full_solves():
        s = resolve(p)
    assert solves == before  # the cache was not asked
    assert s == resolve_full(p)


def test_a_caller_changing_its_schedule_does_not_change_the_next_one() -> None:
    p = _project()
    s = resolve(p)
    s.clip_ranges.clear()
    s.warnings.append(s.warnings[0] if s.warnings else s.problems[0] if s.problems else None)  # type: ignore[arg-type]
    assert resolve(p) == resolve_full(p)

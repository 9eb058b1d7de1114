"""Edits refresh only the lanes they touched, and the timeline then shows what a full rebuild
shows: the same clip rectangles on every lane, the same clips drawn in conflict with the same
tooltips, the same relation warnings, after drags, trims, undos and redos."""

from __future__ import annotations

import random

import pytest
from PySide6.QtCore import QPointF
from pytestqt.qtbot import QtBot

from studio.core.time import TimeExpr
from studio.engine.registration import find_conflicts
from studio.model.allen import AllenRelation
from studio.model.content import AnimationContent
from studio.model.project import (
    Character,
    Clip,
    Project,
    Relation,
    VisemeKey,
    character_tracks,
)
from studio.model.schedule import resolve_full
from studio.timeline.incremental import LiveConflictTexts
from studio.timeline.lanes import (
    ConflictTexts,
    lane_content,
    layout_lanes,
    relation_links,
    row_content,
)
from studio.timeline.view import TimelineView
from studio.ui.session import Session


def _project() -> Project:
    """Two characters whose walks overlap across body channels (registration conflicts),
    clips that start at others' time ids, relations, and a viseme key tied to a time id."""
    p = Project(title="Incremental view")
    for who in ("a", "b"):
        p.insert_character(len(p.characters), Character(who, who.upper()), character_tracks(who))
    body = [t for t in p.tracks if t.kind.value == "body"][:6]
    for n in range(150):
        track = body[n % len(body)]
        start = TimeExpr.at(n * 0.45) if n % 4 else TimeExpr(f"t{n - 1}", 0.2) if n else None
        clip = Clip(f"c{n}", start or TimeExpr.at(0.0), AnimationContent("walk"), 0.8)
        clip.time_id = f"t{n}"
        track.clips.append(clip)
    for n, track in enumerate(body[:2]):  # a pair far from the rest, in conflict only together
        track.clips.append(
            Clip(f"x{n}", TimeExpr.at(500.0 + n * 0.2), AnimationContent("walk"), 1.0)
        )
    gesture = Clip("g0", TimeExpr("t3", 0.1), AnimationContent("wave"), 0.5)
    p.track("a/gesture").clips.append(gesture)  # follows c3, on a lane of its own
    p.track("a/viseme").keys.append(VisemeKey(TimeExpr("t4", 0.1), "A"))
    for n in range(0, 140, 7):
        p.relations.append(Relation(f"c{n}", f"c{n + 6}", AllenRelation.PRECEDES))
    return p


def _expected(session: Session, view: TimelineView) -> None:
    """The view shows what a full solve and a full rebuild of every lane would show."""
    project = session.project
    schedule = resolve_full(project)
    assert session.schedule == schedule
    found = find_conflicts(project, session.library, schedule)
    texts = ConflictTexts(project, found)
    assert dict(view.conflicts) == dict(texts)
    assert isinstance(view.conflicts, LiveConflictTexts)
    assert view.conflicts.index.conflicts() == found  # the same pairs, in the same order
    assert view.lanes == layout_lanes(project, view.collapsed, schedule)
    links = relation_links(project, schedule, view.lanes)
    assert view.links.links == [(QPointF(*a), QPointF(*b), name) for a, b, name in links]
    for item, lane in zip(view.items, view.lanes, strict=True):
        if lane.track_id is None:
            continue
        want = row_content(lane_content(project, schedule, project.track(lane.track_id)), lane)
        assert item.content == want, lane
        red = item._masks()[1]  # the clips the lane draws in conflict
        assert red.tolist() == [s.clip_id in texts for s in item.content.spans], lane


def _lane_of(view: TimelineView, clip_id: str) -> int:
    track, _ = view.session.project.find_clip(clip_id)
    return view.lane_of(track.id)


@pytest.fixture
def timeline(qtbot: QtBot) -> TimelineView:
    session = Session(_project())
    view = TimelineView(session)
    qtbot.addWidget(view)
    session.changed.connect(lambda _c: view.rebuild())  # as the main window does
    return view


def test_a_drag_refreshes_only_the_lanes_it_touched(timeline: TimelineView) -> None:
    session = timeline.session
    before = [item.content for item in timeline.items]
    timeline.start_drag("c37", "move")
    timeline.update_drag(0.13)
    assert timeline.finish_drag()
    refreshed = {i for i, item in enumerate(timeline.items) if item.content is not before[i]}
    assert _lane_of(timeline, "c37") in refreshed
    assert len(refreshed) < len(timeline.items) // 2  # not every lane
    _expected(session, timeline)


def test_a_drag_redraws_the_clips_and_keys_that_follow_on_other_lanes(
    timeline: TimelineView,
) -> None:
    session = timeline.session
    gesture, key = session.schedule.clip_ranges["g0"], session.schedule.key_times[("a/viseme", 0)]
    timeline.start_drag("c3", "move")
    timeline.update_drag(0.35)
    assert timeline.finish_drag()
    shown = timeline.items[timeline.lane_of("a/gesture")].content.spans
    assert [s.start_s for s in shown] == [pytest.approx(gesture.start_s + 0.35)]
    assert session.schedule.key_times[("a/viseme", 0)] != key  # t4 (c4) follows t3
    _expected(session, timeline)


def test_random_drags_trims_undos_and_redos_show_what_a_full_rebuild_shows(
    timeline: TimelineView,
) -> None:
    session, rng = timeline.session, random.Random(19)
    ids = [c.id for _, c in session.project.clips()]
    for _ in range(40):
        roll = rng.random()
        if roll < 0.2 and session.stack.canUndo():
            session.stack.undo()
        elif roll < 0.3 and session.stack.canRedo():
            session.stack.redo()
        else:
            part = "move" if roll < 0.7 else rng.choice(["start", "end"])
            timeline.start_drag(rng.choice(ids), part)
            timeline.update_drag(
                rng.uniform(-0.6, 0.9) if part == "move" else rng.uniform(-0.3, 0.3)
            )
            timeline.finish_drag()
        _expected(session, timeline)
    assert session.stack.count() > 10


def test_a_move_that_ends_a_conflict_redraws_the_partner_lane(timeline: TimelineView) -> None:
    session = timeline.session
    assert "x1" in timeline.conflicts
    timeline.start_drag("x0", "move")
    timeline.update_drag(50.0)  # away from x1, its only partner, on another lane
    assert timeline.finish_drag()
    assert "x1" not in timeline.conflicts
    _expected(session, timeline)  # x1's lane no longer draws it in conflict
    session.stack.undo()
    assert "x1" in timeline.conflicts
    _expected(session, timeline)

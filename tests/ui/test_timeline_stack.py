"""Clips that overlap in one lane — the director's key, fill and back lights — are stacked in
rows (a collapsed character's header: rows of its one lane; a track: a lane's row for each),
each readable and each picked where it is drawn."""

from __future__ import annotations

import os

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")

from pathlib import Path

import pytest
from pytestqt.qtbot import QtBot

from studio.director.director import direct
from studio.formats import eml
from studio.model.content import LightContent
from studio.timeline.lanes import ClipSpan, LaneContent
from studio.timeline.view import TimelineView
from studio.ui.session import Session

pytestmark = pytest.mark.gui

HELLO = Path(__file__).resolve().parents[2] / "projects_example" / "hello_world.eml"


def test_overlapping_spans_take_rows_and_others_share_one() -> None:
    content = LaneContent()
    content.set_spans(
        [ClipSpan("a", "a", 0, 4), ClipSpan("b", "b", 1, 2), ClipSpan("c", "c", 3, 5)]
    )
    assert content.levels == 2 and content.level_arr.tolist() == [0, 1, 1]
    assert content.at(1.5, level=1).clip_id == "b"  # type: ignore[union-attr]
    assert content.at(1.5, level=0).clip_id == "a"  # type: ignore[union-attr]
    plain = LaneContent()
    plain.set_spans(
        [ClipSpan("a", "a", 0, 1), ClipSpan("b", "b", 1, 2)]
    )  # touching is not overlapping
    assert plain.levels == 1 and plain.level_arr.tolist() == [0, 0]


def directed_view(qtbot: QtBot) -> tuple[Session, TimelineView]:
    """hello_world.eml directed (its key, fill and back lights overlap), on a shown view."""
    result = eml.read(HELLO)
    session = Session(result.project, None, result.library)
    assert session.push(direct(session.project, session.schedule))
    view = TimelineView(session)
    qtbot.addWidget(view)
    view.resize(900, 600)
    view.show()
    return session, view


def test_the_three_lights_are_three_rows_you_can_pick(qtbot: QtBot) -> None:
    session, view = directed_view(qtbot)
    # A row of the lane's height for each (test_timeline_lanes_inside checks they read).
    rows = [i for i, lane in enumerate(view.lanes) if lane.track_id == "light"]
    roles = {
        c.id: c.content.role
        for c in session.project.track("light").clips
        if isinstance(c.content, LightContent)
    }
    assert len(set(roles.values())) == 3 and len(rows) == 3
    assert all(view.items[r].content.levels == 1 for r in rows)
    t = session.schedule.duration_s / 2
    picked = []
    for row in rows:
        y = row + 0.5
        span, part = view.items[row].span_at(t, 1e-3, y)
        assert span is not None and part == "move"
        picked.append(roles[span.clip_id])
    assert len(set(picked)) == 3  # one row for each light


def test_a_dragged_light_is_ghosted_on_its_own_row(qtbot: QtBot) -> None:
    session, view = directed_view(qtbot)
    rows = [i for i, lane in enumerate(view.lanes) if lane.track_id == "light"]
    for row in rows:
        clip_id = view.items[row].content.spans[0].clip_id
        view.start_drag(clip_id)
        view.update_drag(0.5)
        assert [int(r.top()) for r in view.ghost.rects] == [row]  # where the block is drawn
        view.finish_drag()
        session.stack.undo()

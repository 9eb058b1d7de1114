"""Clips that overlap in one lane — the director's key, fill and back lights — are stacked in
rows of the lane, each readable and each picked where it is drawn."""

from __future__ import annotations

import os

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")

from pathlib import Path

import pytest
from pytestqt.qtbot import QtBot

from studio.director.director import direct
from studio.formats import eml
from studio.model.content import LightContent
from studio.timeline.items import LANE_FILL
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


def test_the_three_lights_are_three_rows_you_can_pick(qtbot: QtBot) -> None:
    result = eml.read(HELLO)
    session = Session(result.project, None, result.library)
    assert session.push(direct(session.project, session.schedule))
    view = TimelineView(session)
    qtbot.addWidget(view)
    view.resize(900, 600)
    view.show()
    lane = view.lane_of("light")
    item = view.items[lane]
    roles = {
        c.id: c.content.role
        for c in session.project.track("light").clips
        if isinstance(c.content, LightContent)
    }
    assert len(set(roles.values())) == 3 and item.content.levels == 3
    t = session.schedule.duration_s / 2
    picked = []
    for level in range(3):
        y = lane + (1 - LANE_FILL) / 2 + (level + 0.5) * LANE_FILL / 3
        span, part = item.span_at(t, 1e-3, y)
        assert span is not None and part == "move"
        picked.append(roles[span.clip_id])
    assert len(set(picked)) == 3  # one row for each light

"""The window leaves out each character's empty body and gesture lanes (View ▸ Show Empty
Lanes shows them), so that a dialogue's lanes all fit: what a drop fills appears, what an undo
empties goes again."""

from __future__ import annotations

from pathlib import Path

import pytest
from pytestqt.qtbot import QtBot

from tests.ui.windows import AnsweredWindow, open_window

pytestmark = pytest.mark.gui


@pytest.fixture
def window(qtbot: QtBot, tmp_path: Path) -> AnsweredWindow:
    return open_window(qtbot, tmp_path, "dialogue.eml", (1366, 768))


def labels(window: AnsweredWindow) -> list[str]:
    return [lane.label.strip() for lane in window.timeline.lanes if lane.label.strip()]


def test_a_dialogue_shows_only_the_lanes_that_hold_something(window: AnsweredWindow) -> None:
    assert labels(window) == [
        "▾ Mary · 7 empty",
        "speech",
        "viseme",
        "expression",
        "▾ John · 7 empty",
        "speech",
        "viseme",
        "expression",
        "camera",
        "light",
        "music",
    ]
    window.timeline.fit_rows()
    assert window.timeline.rows_shown() >= len(window.timeline.lanes)  # every header on screen
    window.empty_lanes_action.setChecked(True)
    assert len(window.timeline.lanes) == 25 and "right arm" in labels(window)


def test_a_drop_on_a_header_brings_its_lane_and_undo_takes_it_away(window: AnsweredWindow) -> None:
    view = window.timeline
    header = next(i for i, lane in enumerate(view.lanes) if lane.label.startswith("▾ Mary"))
    clip_id = view.drop_animation("wave", header, 2.0)
    assert clip_id is not None
    assert "right arm" in labels(window) and labels(window)[0] == "▾ Mary · 6 empty"
    arm = view.lane_of("mary/right_arm")
    assert clip_id in {s.clip_id for s in view.items[arm].content.spans}
    window.session.stack.undo()
    assert "right arm" not in labels(window) and labels(window)[0] == "▾ Mary · 7 empty"

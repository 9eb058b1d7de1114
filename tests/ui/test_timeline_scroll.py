"""Many lanes in a short timeline: each keeps a readable height and the rest scroll with the
scroll bar beside them or Shift+wheel, within the first and the last lane; when they all fit,
all show. The top lanes' character header stays pinned over their names while scrolled."""

from __future__ import annotations

import os

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")

from pathlib import Path

import pytest
from PySide6.QtCore import QPoint, QPointF, Qt
from PySide6.QtGui import QWheelEvent
from PySide6.QtWidgets import QLabel, QScrollBar
from pytestqt.qtbot import QtBot

from studio.formats import eml
from studio.timeline.view import TimelineView
from studio.ui.session import Session

pytestmark = pytest.mark.gui

DIALOGUE = Path(__file__).resolve().parents[2] / "projects_example" / "dialogue.eml"


def shift_wheel(view: TimelineView, notches: int) -> None:
    centre = QPointF(view.width() / 2, view.height() / 2)
    event = QWheelEvent(
        centre,
        view.mapToGlobal(centre.toPoint()).toPointF(),
        QPoint(0, 0),
        QPoint(0, 120 * notches),
        Qt.MouseButton.NoButton,
        Qt.KeyboardModifier.ShiftModifier,
        Qt.ScrollPhase.NoScrollPhase,
        False,
    )
    view.wheelEvent(event)


def test_lanes_keep_their_height_and_scroll(qtbot: QtBot) -> None:
    result = eml.read(DIALOGUE)
    view = TimelineView(Session(result.project, None, result.library))
    qtbot.addWidget(view)
    view.resize(900, 320)
    view.show()
    qtbot.waitExposed(view)
    lanes = len(view.lanes)
    x_range = view.view_box.viewRange()[0]
    (top, bottom) = view.view_box.viewRange()[1]
    assert top == 0 and bottom - top < lanes  # not all lanes: they would be unreadable
    lane_px = view.view_box.height() / (bottom - top)
    assert lane_px >= view.fontMetrics().height() + 4 - 0.5
    shift_wheel(view, -1)  # wheel towards the user: further down the lanes
    (top2, bottom2) = view.view_box.viewRange()[1]
    assert top2 == pytest.approx(3.0) and bottom2 - top2 == pytest.approx(bottom - top)
    shift_wheel(view, -100)
    assert view.view_box.viewRange()[1][1] == pytest.approx(lanes)  # the last lane, no further
    shift_wheel(view, 100)
    assert view.view_box.viewRange()[1][0] == pytest.approx(0.0)
    assert view.view_box.viewRange()[0] == pytest.approx(x_range)  # time is left alone
    view.resize(900, 2000)  # room for all
    qtbot.waitUntil(lambda: view.view_box.viewRange()[1] == pytest.approx([0, lanes]))


def open_dialogue(qtbot: QtBot) -> TimelineView:
    result = eml.read(DIALOGUE)
    view = TimelineView(Session(result.project, None, result.library))
    qtbot.addWidget(view)
    view.resize(900, 200)  # about ten of the 25 lanes show
    view.show()
    qtbot.waitExposed(view)
    return view


def lane_bar(view: TimelineView) -> QScrollBar:
    shown = [
        bar
        for bar in view.findChildren(QScrollBar)
        if bar.isVisible() and bar.orientation() is Qt.Orientation.Vertical
    ]
    assert len(shown) == 1, "one vertical scroll bar beside the lanes"
    return shown[0]


def test_a_scroll_bar_beside_the_lanes_scrolls_them(qtbot: QtBot) -> None:
    view = open_dialogue(qtbot)
    lanes = len(view.lanes)
    bar = lane_bar(view)
    assert bar.isEnabled() and bar.maximum() > bar.minimum()
    bar_box = bar.geometry()
    assert bar_box.left() >= view.viewport().geometry().right()  # beside the lanes, not on them
    shown = view.view_box.viewRange()[1][1] - view.view_box.viewRange()[1][0]
    bar.triggerAction(QScrollBar.SliderAction.SliderPageStepAdd)  # a click below the handle
    assert view.view_box.viewRange()[1][0] == pytest.approx(shown, abs=0.01)
    bar.triggerAction(QScrollBar.SliderAction.SliderToMaximum)  # the handle dragged down
    assert view.view_box.viewRange()[1][1] == pytest.approx(lanes)
    shift_wheel(view, 100)  # the wheel moves the bar with the lanes
    assert view.view_box.viewRange()[1][0] == pytest.approx(0.0)
    assert bar.value() == bar.minimum()
    view.resize(900, 2000)  # room for all: nothing to scroll
    qtbot.waitUntil(lambda: view.view_box.viewRange()[1] == pytest.approx([0, lanes]))
    assert not bar.isEnabled()


def pinned(view: TimelineView) -> list[QLabel]:
    return [w for w in view.findChildren(QLabel) if w.isVisible() and w.text().startswith("▾")]


def test_the_character_header_stays_in_view_over_its_lanes(qtbot: QtBot) -> None:
    view = open_dialogue(qtbot)
    john = next(i for i, lane in enumerate(view.lanes) if lane.label == "▾ John")
    assert pinned(view) == []  # at the top, Mary's header row shows itself
    view.scroll_rows(john + 2)  # two of John's lanes scrolled past: his header row is gone
    top, bottom = view.view_box.viewRange()[1]
    assert top > john and view.lanes[int(top)].character_id == "john"
    [label] = pinned(view)
    assert label.text() == "▾ John"
    lanes_box = view.mapFromScene(view.view_box.sceneBoundingRect()).boundingRect()
    names_box = view.mapFromScene(view.lane_axis.sceneBoundingRect()).boundingRect()
    where = label.geometry()
    assert abs(where.top() - lanes_box.top()) <= 1  # on the top lane's row
    assert where.height() == pytest.approx(lanes_box.height() / (bottom - top), abs=1)
    assert names_box.left() - 1 <= where.left() and where.right() <= names_box.right() + 1
    view.scroll_rows(-(john + 2) + 3)  # back among Mary's lanes
    assert [w.text() for w in pinned(view)] == ["▾ Mary"]
    view.scroll_rows(100)  # down to the last lane: John's are still at the top
    assert [w.text() for w in pinned(view)] == ["▾ John"]
    camera = next(i for i, lane in enumerate(view.lanes) if lane.label == "camera")
    from studio.timeline.lane_scroll import sticky_label

    assert sticky_label(view.lanes, camera + 0.5) is None  # the scene's lanes are nobody's

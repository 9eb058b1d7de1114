"""Many lanes in a short timeline: each keeps a readable height and the rest scroll with
Shift+wheel, within the first and the last lane; when they all fit, all show."""

from __future__ import annotations

import os

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")

from pathlib import Path

import pytest
from PySide6.QtCore import QPoint, QPointF, Qt
from PySide6.QtGui import QWheelEvent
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

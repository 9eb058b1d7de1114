"""What the issue asks of every control: a tooltip on each, a way to reach it by keyboard, and
View menu switches that do what they say."""

from __future__ import annotations

import os

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")

from pathlib import Path

import pytest
from PySide6.QtCore import Qt
from PySide6.QtWidgets import (
    QAbstractButton,
    QAbstractItemView,
    QAbstractSlider,
    QAbstractSpinBox,
    QComboBox,
    QHeaderView,
    QLineEdit,
    QMenu,
    QScrollBar,
    QToolButton,
    QWidget,
)
from pytestqt.qtbot import QtBot

from studio.model.project import Project
from studio.ui.main_window import MainWindow

pytestmark = pytest.mark.gui

WALK_AND_WAVE = Path(__file__).resolve().parents[2] / "projects_example" / "walk_and_wave.eml"
CONTROLS = (
    QAbstractButton,
    QLineEdit,
    QComboBox,
    QAbstractSlider,
    QAbstractSpinBox,
    QAbstractItemView,
)


def _qt_internal(w: QWidget) -> bool:
    """Parts Qt makes inside its own widgets (dock title buttons, a spin box's line edit, drop-
    down lists): their owner carries the tooltip."""
    if w.window().windowType() == Qt.WindowType.Popup:
        return True  # a combo box's or a completer's drop-down list
    while w is not None:
        if w.objectName().startswith("qt_"):
            return True
        w = w.parentWidget()  # type: ignore[assignment]
    return False


@pytest.fixture
def window(qtbot: QtBot) -> MainWindow:
    w = MainWindow(Project())
    qtbot.addWidget(w)
    w.show()
    assert w.open_path(WALK_AND_WAVE)
    return w


def _tip(w: QWidget) -> str:
    if isinstance(w, QToolButton) and w.defaultAction() is not None:
        return w.defaultAction().toolTip()  # type: ignore[union-attr]
    return w.toolTip()


def test_every_control_has_a_tooltip(window: MainWindow) -> None:
    missing = []
    for w in window.findChildren(QWidget):
        if not isinstance(w, CONTROLS) or isinstance(w, QScrollBar | QHeaderView):
            continue  # a scroll bar or a view's header: the view has the tooltip
        if _qt_internal(w):
            continue
        parent = w.parentWidget()
        if isinstance(w, QLineEdit) and isinstance(parent, QComboBox | QAbstractSpinBox):
            continue  # the combo box or spin box it belongs to has the tooltip
        if isinstance(w, QToolButton) and isinstance(parent, QLineEdit):
            continue  # a line edit's clear button
        if isinstance(w, QToolButton) and parent is not None and parent.inherits("QTabBar"):
            continue  # a tab bar's scroll arrow
        if not _tip(w).strip():
            missing.append(
                f"{type(w).__name__} {w.objectName()!r} {getattr(w, 'text', lambda: '')()!r}"
            )
    assert missing == [], missing


def test_every_menu_entry_says_what_it_does(window: MainWindow) -> None:
    vague = []
    for menu in window.menuBar().findChildren(QMenu):
        for action in menu.actions():
            if action.isSeparator() or action.menu() is not None:
                continue
            text = action.text().replace("&", "").rstrip("…").strip()
            tip = action.toolTip().replace("&", "").strip()
            if not tip or tip.rstrip("…").strip() == text:
                vague.append(text)
    assert vague == []


def test_controls_take_keyboard_focus(window: MainWindow) -> None:
    unreachable = [
        f"{type(w).__name__} {w.objectName()!r}"
        for w in window.findChildren(QWidget)
        if isinstance(w, CONTROLS)
        and not isinstance(w, QScrollBar | QToolButton | QHeaderView)
        and not _qt_internal(w)
        and w.focusPolicy() == Qt.FocusPolicy.NoFocus
    ]
    assert unreachable == []


def test_view_switches_collapse_lanes_and_hide_waveforms(window: MainWindow) -> None:
    lanes = len(window.timeline.lanes)
    window.collapse_action.setChecked(True)
    assert len(window.timeline.lanes) < lanes
    window.collapse_action.setChecked(False)
    assert len(window.timeline.lanes) == lanes
    assert window.timeline.show_waveforms
    window.waveform_action.setChecked(False)
    assert not window.timeline.show_waveforms


def test_the_window_fits_a_laptop_screen(window: MainWindow) -> None:
    """No panel holds the window taller than a 1366×768 screen's work area (they scroll)."""
    hint = window.minimumSizeHint()
    assert hint.height() <= 768 and hint.width() <= 1366, hint

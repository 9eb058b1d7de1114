"""The timeline's keys in the real window: the arrows nudge the selection a frame (Alt: a
second) as one undo step each, Ctrl+A selects every clip, + / = / - zoom about the playhead."""

from __future__ import annotations

import os

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")

from pathlib import Path

import pytest
from PySide6.QtCore import Qt
from pytestqt.qtbot import QtBot

from studio.ui.main_window import MainWindow
from tests.ui.windows import open_window

pytestmark = pytest.mark.gui

WALK_AND_WAVE = Path(__file__).resolve().parents[2] / "projects_example" / "walk_and_wave.eml"
ALT = Qt.KeyboardModifier.AltModifier
CTRL = Qt.KeyboardModifier.ControlModifier


@pytest.fixture
def window(qtbot: QtBot, tmp_path: Path) -> MainWindow:
    w = open_window(qtbot, tmp_path, WALK_AND_WAVE.name)
    w.timeline.setFocus()
    return w


def start_s(window: MainWindow, clip_id: str) -> float:
    return window.session.schedule.clip_ranges[clip_id].start_s


def test_arrows_nudge_the_selection_one_frame_each_press_one_undo_step(
    window: MainWindow, qtbot: QtBot
) -> None:
    window.timeline.select(["c2"])  # the wave, during the walk
    before = start_s(window, "c2")
    steps = window.undo_stack.count()
    qtbot.keyClick(window.timeline, Qt.Key.Key_Right)
    qtbot.keyClick(window.timeline, Qt.Key.Key_Right)
    assert start_s(window, "c2") == pytest.approx(before + 2 / 30)
    assert window.undo_stack.count() == steps + 2
    assert window.undo_stack.undoText() == "Nudge wave (John's right arm) +0.03 s"
    qtbot.keyClick(window.timeline, Qt.Key.Key_Left)
    assert start_s(window, "c2") == pytest.approx(before + 1 / 30)
    for _ in range(3):
        window.undo_stack.undo()
    assert start_s(window, "c2") == pytest.approx(before)


def test_alt_arrow_nudges_a_second_and_related_clips_follow(
    window: MainWindow, qtbot: QtBot
) -> None:
    window.timeline.select(["c1"])  # the walk, with the wave during it
    walk, wave = start_s(window, "c1"), start_s(window, "c2")
    qtbot.keyClick(window.timeline, Qt.Key.Key_Right, ALT)
    assert start_s(window, "c1") == pytest.approx(walk + 1.0)
    assert start_s(window, "c2") >= walk + 1.0  # still during the walk
    qtbot.keyClick(window.timeline, Qt.Key.Key_Left, ALT)
    qtbot.keyClick(window.timeline, Qt.Key.Key_Left, ALT)  # nothing goes before 0
    assert start_s(window, "c1") == pytest.approx(0.0)
    assert start_s(window, "c2") == pytest.approx(wave, abs=1.0)


def test_ctrl_a_selects_every_clip(window: MainWindow, qtbot: QtBot) -> None:
    qtbot.keyClick(window.timeline, Qt.Key.Key_A, CTRL)
    assert window.session.selection == {"c1", "c2", "cam1"}
    assert window.timeline.selection == {"c1", "c2", "cam1"}


def test_plus_and_minus_zoom_about_the_playhead(window: MainWindow, qtbot: QtBot) -> None:
    window.session.set_playhead(2.0)
    (t0, t1), _ = window.timeline.view_box.viewRange()
    qtbot.keyClick(window.timeline, Qt.Key.Key_Plus)
    (a0, a1), _ = window.timeline.view_box.viewRange()
    assert a1 - a0 == pytest.approx((t1 - t0) / 1.5)
    # the playhead stays where it was on screen
    assert (2.0 - a0) / (a1 - a0) == pytest.approx((2.0 - t0) / (t1 - t0))
    qtbot.keyClick(window.timeline, Qt.Key.Key_Equal)
    qtbot.keyClick(window.timeline, Qt.Key.Key_Minus)
    qtbot.keyClick(window.timeline, Qt.Key.Key_Minus)
    (b0, b1), _ = window.timeline.view_box.viewRange()
    assert b1 - b0 == pytest.approx(t1 - t0)


def test_zoom_keys_work_with_the_focus_elsewhere_in_the_window(
    window: MainWindow, qtbot: QtBot
) -> None:
    window.tree.setFocus()
    (t0, t1), _ = window.timeline.view_box.viewRange()
    qtbot.keyClick(window.tree, Qt.Key.Key_Minus)
    (a0, a1), _ = window.timeline.view_box.viewRange()
    assert a1 - a0 == pytest.approx((t1 - t0) * 1.5)

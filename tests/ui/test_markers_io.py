"""Markers (M, named, drawn, saved, Shift+arrows jump) and the in/out range (I, O, Alt+X) in
the real window; the Export dialog's answer to paths it cannot write to."""

from __future__ import annotations

import itertools
import os

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")

from pathlib import Path

import pytest
from PySide6.QtCore import QSettings, Qt
from PySide6.QtWidgets import QDialogButtonBox
from pytestqt.qtbot import QtBot

from studio.formats import eml
from studio.model.project import Project
from studio.ui.export_dialog import ExportDialog
from studio.ui.main_window import MainWindow
from tests.ui.windows import open_window

pytestmark = pytest.mark.gui

WALK_AND_WAVE = Path(__file__).resolve().parents[2] / "projects_example" / "walk_and_wave.eml"
SHIFT = Qt.KeyboardModifier.ShiftModifier
ALT = Qt.KeyboardModifier.AltModifier


@pytest.fixture
def window(qtbot: QtBot, tmp_path: Path) -> MainWindow:
    return open_window(qtbot, tmp_path, WALK_AND_WAVE.name)


def press(
    window: MainWindow, qtbot: QtBot, key: Qt.Key, mods: Qt.KeyboardModifier | None = None
) -> None:
    qtbot.keyClick(window.tree, key, mods or Qt.KeyboardModifier.NoModifier)


def test_m_adds_named_markers_drawn_on_the_timeline_and_undoable(
    window: MainWindow, qtbot: QtBot
) -> None:
    window.session.set_playhead(1.5)
    press(window, qtbot, Qt.Key.Key_M)
    window.session.set_playhead(3.0)
    press(window, qtbot, Qt.Key.Key_M)
    assert [(m.name, m.time_s) for m in window.project.markers] == [("M1", 1.5), ("M2", 3.0)]
    assert window.undo_stack.undoText() == "Add marker M2 at 3.00 s"
    lines = window.timeline.marker_overlay.lines
    assert sorted(line.value() for line in lines.values()) == [1.5, 3.0]
    assert sorted(line.label.textItem.toPlainText() for line in lines.values()) == ["M1", "M2"]
    window.undo_stack.undo()
    assert [m.name for m in window.project.markers] == ["M1"]
    assert len(window.timeline.marker_overlay.lines) == 1


def test_shift_arrows_jump_to_the_previous_and_next_marker(
    window: MainWindow, qtbot: QtBot
) -> None:
    for t in (1.0, 2.5):
        window.timeline.add_marker(t)
    window.session.set_playhead(0.2)
    press(window, qtbot, Qt.Key.Key_Right, SHIFT)
    assert window.session.playhead_s == 1.0
    press(window, qtbot, Qt.Key.Key_Right, SHIFT)
    assert window.session.playhead_s == 2.5
    press(window, qtbot, Qt.Key.Key_Right, SHIFT)  # none after: stays
    assert window.session.playhead_s == 2.5
    press(window, qtbot, Qt.Key.Key_Left, SHIFT)
    assert window.session.playhead_s == 1.0


def test_markers_are_renamed_moved_and_saved_with_the_project(
    window: MainWindow, qtbot: QtBot, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    view = window.timeline
    marker_id = view.add_marker(2.0)
    assert marker_id is not None
    # a double-click on the marker asks for its name
    monkeypatch.setattr(view, "ask_marker_name", lambda current: "John waves")
    view.marker_overlay.renameRequested.emit(marker_id)
    assert window.project.marker(marker_id).name == "John waves"
    assert window.undo_stack.undoText() == "Rename marker M1 to John waves"
    # dragging its line moves it, one undo step
    line = view.marker_overlay.lines[marker_id]
    line.setValue(2.75)
    line.sigPositionChangeFinished.emit(line)
    assert window.project.marker(marker_id).time_s == 2.75
    view._marker_menu(marker_id, view.mapToGlobal(view.rect().center()))
    assert [a.text() for a in view.context_menu.actions()] == ["Rename…", "Remove"]
    view.context_menu.close()
    saved = tmp_path / "marked.eml"
    assert window.save_to(saved)
    assert '<marker id="mk1" time="2.75s" name="John waves"/>' in saved.read_text("utf-8")
    again = eml.read(saved)
    assert not [p for p in again.warnings if p.severity.name == "ERROR"]
    assert [(m.name, m.time_s) for m in again.project.markers] == [("John waves", 2.75)]


def test_i_and_o_set_a_range_that_playback_loops_within(window: MainWindow, qtbot: QtBot) -> None:
    transport, overlay = window.transport, window.timeline.marker_overlay
    window.session.set_playhead(1.0)
    press(window, qtbot, Qt.Key.Key_I)
    window.session.set_playhead(1.4)
    press(window, qtbot, Qt.Key.Key_O)
    assert transport.io_range == (1.0, 1.4)
    assert overlay.region.isVisible() and overlay.region.getRegion() == (1.0, 1.4)
    window.session.set_playhead(4.0)  # outside the range: Space starts at the in point
    press(window, qtbot, Qt.Key.Key_Space)
    try:
        assert transport.playing
        assert 1.0 <= window.session.playhead_s < 1.4
        seen: list[float] = []
        window.session.playhead_changed.connect(seen.append)
        qtbot.waitUntil(lambda: any(b < a for a, b in itertools.pairwise(seen)), timeout=3000)
        assert transport.playing  # it looped instead of stopping
        assert all(1.0 <= t <= 1.4 for t in seen)
    finally:
        transport.stop()
    press(window, qtbot, Qt.Key.Key_X, ALT)
    assert transport.io_range is None and not overlay.region.isVisible()


def test_the_range_loops_backwards_and_alt_keys_clear_each_point(window: MainWindow) -> None:
    transport = window.transport
    transport.set_in(1.0)
    transport.set_out(2.0)
    transport.speed = 1.0
    assert transport.advance(2.05) == pytest.approx(1.05)
    transport.speed = -2.0
    assert transport.advance(0.9) == pytest.approx(1.9)
    transport.speed = 0.0
    transport.clear_out()
    assert transport.io_range == (1.0, window.session.schedule.duration_s)
    transport.clear_in()
    assert transport.io_range is None


def test_a_new_project_forgets_the_range(window: MainWindow, qtbot: QtBot) -> None:
    window.transport.set_in(1.0)
    window.new_project()
    assert window.transport.io_range is None


@pytest.mark.parametrize(
    ("typed", "says"),
    [
        ("/", "is a folder"),
        ("", "Type where the files go"),
        ("{tmp}", "is a folder"),
        ("{tmp}/no such folder/scene", "does not exist"),
    ],
)
def test_the_export_dialog_says_why_a_path_cannot_be_written(
    qtbot: QtBot, tmp_path: Path, typed: str, says: str
) -> None:
    dialog = ExportDialog(Project(), tmp_path / "scene.eml", QSettings())
    qtbot.addWidget(dialog)
    dialog.base.setText(typed.format(tmp=tmp_path))
    ok = dialog.buttons.button(QDialogButtonBox.StandardButton.Ok)
    assert says in dialog.what.text()
    assert not ok.isEnabled()
    assert dialog.request().targets() == []  # no traceback, nothing to write
    dialog.accept()  # Enter in the field: refused, the dialog stays
    assert dialog.result() != ExportDialog.DialogCode.Accepted
    assert sorted(p.name for p in tmp_path.iterdir()) == []


def test_the_export_dialog_takes_a_good_path(qtbot: QtBot, tmp_path: Path) -> None:
    dialog = ExportDialog(Project(), tmp_path / "scene.eml", QSettings())
    qtbot.addWidget(dialog)
    ok = dialog.buttons.button(QDialogButtonBox.StandardButton.Ok)
    assert ok.isEnabled()
    assert str(tmp_path / "scene.wrl") in dialog.what.text()

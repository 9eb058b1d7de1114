"""The first studio window: opening EML projects into the tree, errors in dialogs, saving."""

from __future__ import annotations

import os

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")

import re
from pathlib import Path

import pytest
from PySide6.QtCore import QTimer
from PySide6.QtGui import QUndoCommand
from PySide6.QtWidgets import QApplication, QLabel, QMessageBox, QTreeWidgetItem
from pytestqt.qtbot import QtBot

from studio.core.time import TimeExpr
from studio.formats import eml
from studio.formats.eml.writer import to_bytes
from studio.model.content import AnimationContent, GestureContent
from studio.model.kinds import Expression, Handedness
from studio.model.project import Character, Clip, ExpressionKey, Project, character_tracks
from studio.ui.app import example_path, start_window
from studio.ui.main_window import MainWindow
from studio.ui.project_tree import END, NAME, START

pytestmark = pytest.mark.gui

HELLO_WORLD = Path(__file__).resolve().parents[2] / "projects_example" / "hello_world.eml"
PROBLEM_LINE = re.compile(r"^.+\.eml:\d+:\d+: \S")


class RecordingWindow(MainWindow):
    """The main window with its dialogs answered by the test instead of a person."""

    def __init__(self, project: Project, path: Path | None = None) -> None:
        super().__init__(project, path)
        self.errors: list[tuple[str, str]] = []
        self.save_answer: Path | None = None
        self.unsaved_answer = QMessageBox.StandardButton.Cancel

    def show_error(self, title: str, text: str) -> None:
        self.errors.append((title, text))

    def ask_save_path(self) -> Path | None:
        return self.save_answer

    def _ask_unsaved(self) -> QMessageBox.StandardButton:
        return self.unsaved_answer


@pytest.fixture
def window(qtbot: QtBot) -> RecordingWindow:
    w = RecordingWindow(Project())
    qtbot.addWidget(w)
    w.show()
    assert w.open_path(HELLO_WORLD)
    return w


def two_friends() -> Project:
    p = Project(title="Two friends")
    for i, (cid, name) in enumerate([("john", "John"), ("mary", "Mary")]):
        p.insert_character(i, Character(cid, name), character_tracks(cid))
    walk = Clip("c1", TimeExpr.at(0.5), AnimationContent("walk"), duration_s=2.0, loops=2)
    p.track("john/lower_body").clips.append(walk)
    p.track("mary/expression").keys.append(ExpressionKey(TimeExpr.at(1.0), Expression.SADNESS, 0.5))
    wave = Clip("g1", TimeExpr.at(1.5), GestureContent(Handedness.LEFT), duration_s=0.3)
    p.track("mary/gesture").clips.append(wave)
    return p


def children(item: QTreeWidgetItem) -> list[QTreeWidgetItem]:
    found = (item.child(i) for i in range(item.childCount()))
    return [c for c in found if c is not None]


def top_item(w: MainWindow, text: str) -> QTreeWidgetItem:
    for i in range(w.tree.topLevelItemCount()):
        item = w.tree.topLevelItem(i)
        if item is not None and item.text(NAME) == text:
            return item
    raise AssertionError(f"no top-level item {text!r} in {w.tree.top_level_texts()}")


def child_item(parent: QTreeWidgetItem, text: str) -> QTreeWidgetItem:
    for c in children(parent):
        if c.text(NAME) == text:
            return c
    names = [c.text(NAME) for c in children(parent)]
    raise AssertionError(f"{parent.text(NAME)} has no {text!r}: {names}")


def answer_next_message_box(seen: list[tuple[str, str]]) -> None:
    """Once a QMessageBox is up (it blocks in its own event loop), record it and close it."""

    def attempt(tries_left: int) -> None:
        box = QApplication.activeModalWidget()
        if isinstance(box, QMessageBox):
            seen.append((box.windowTitle(), box.text()))
            box.accept()
        elif tries_left:
            QTimer.singleShot(20, lambda: attempt(tries_left - 1))

    QTimer.singleShot(0, lambda: attempt(250))


def test_opens_hello_world_with_its_cast_and_tracks(window: RecordingWindow) -> None:
    assert "hello_world" in window.windowTitle()
    assert window.windowTitle().endswith("— Studio")
    assert not window.isWindowModified()
    assert window.tree.objectName() == "projectTree"
    assert window.tree.top_level_texts() == ["Actor (actor)", "Scene"]
    actor = top_item(window, "Actor (actor)")
    assert [c.text(NAME) for c in children(actor)] == ["speech", "expression", "gesture"]
    scene = top_item(window, "Scene")
    assert [c.text(NAME) for c in children(scene)] == ["camera", "light", "music"]


def test_clip_and_key_times_come_from_the_schedule(window: RecordingWindow) -> None:
    schedule = window.session.schedule  # the speech as synthesised, as `studio info` has it
    speech = child_item(top_item(window, "Actor (actor)"), "speech")
    (clip,) = children(speech)
    assert "Hello world!" in clip.text(NAME)
    span = schedule.clip_ranges["s1"]
    assert float(clip.text(START)) == pytest.approx(span.start_s, abs=5e-4)
    assert float(clip.text(END)) == pytest.approx(span.end_s, abs=5e-4)
    assert clip.text(NAME) == f"Hello world!  {span.start_s:.3f}–{span.end_s:.3f} s"
    expression = child_item(top_item(window, "Actor (actor)"), "expression")
    (key,) = children(expression)
    t = schedule.key_times[("actor/expression", 0)]
    assert key.text(NAME) == f"joy 1.0 at {t:.3f} s"


def test_status_bar_counts_and_warns(qtbot: QtBot, monkeypatch: pytest.MonkeyPatch) -> None:
    # With no TTS engine the speech times are estimates from the dictionary: the window says so.
    monkeypatch.setenv("STUDIO_TTS", "none")
    window = RecordingWindow(Project())
    qtbot.addWidget(window)
    window.show()
    assert window.open_path(HELLO_WORLD)
    summary = window.findChild(QLabel, "summaryLabel")
    warnings = window.findChild(QLabel, "warningsLabel")
    assert summary is not None and warnings is not None
    duration = window.session.schedule.duration_s
    assert summary.text() == f"1 character, 3 clips, {duration:.2f} s"
    assert warnings.isVisible()
    assert "estimated" in warnings.toolTip()


def test_malformed_file_is_reported_and_the_project_is_kept(
    window: RecordingWindow, tmp_path: Path
) -> None:
    bad = tmp_path / "bad.eml"
    bad.write_text("<eml><character id='a'></eml>", encoding="utf-8")
    before = window.windowTitle()
    assert not window.open_path(bad)
    ((title, text),) = window.errors
    assert title == "Cannot open bad.eml"
    lines = text.splitlines()
    assert lines and all(PROBLEM_LINE.match(line) for line in lines), text
    assert str(bad) in lines[0]
    assert window.path == HELLO_WORLD
    assert window.windowTitle() == before
    assert "Actor (actor)" in window.tree.top_level_texts()


def test_missing_file_is_reported(window: RecordingWindow, tmp_path: Path) -> None:
    assert not window.open_path(tmp_path / "nowhere.eml")
    ((title, text),) = window.errors
    assert title == "Cannot open nowhere.eml"
    assert PROBLEM_LINE.match(text) and "no such file" in text
    assert window.path == HELLO_WORLD


def test_the_real_error_dialog_appears(qtbot: QtBot, tmp_path: Path) -> None:
    w = MainWindow(Project())
    qtbot.addWidget(w)
    w.show()
    bad = tmp_path / "bad.eml"
    bad.write_text("<eml><character id='a'></eml>", encoding="utf-8")
    seen: list[tuple[str, str]] = []
    answer_next_message_box(seen)
    assert not w.open_path(bad)
    ((title, text),) = seen
    assert title == "Cannot open bad.eml"
    assert PROBLEM_LINE.match(text.splitlines()[0])


def test_opening_a_second_project_shows_both_characters(
    window: RecordingWindow, tmp_path: Path
) -> None:
    path = tmp_path / "friends.eml"
    eml.write(two_friends(), path)
    assert window.open_path(path)
    assert window.windowTitle().startswith("Two friends")
    assert window.tree.top_level_texts() == ["John (john)", "Mary (mary)", "Scene"]
    john = top_item(window, "John (john)")
    (lower_body,) = children(john)
    assert lower_body.text(NAME) == "lower_body"
    (walk,) = children(lower_body)
    assert walk.text(NAME) == "walk  0.500–4.500 s"  # two loops of 2 s
    mary = top_item(window, "Mary (mary)")
    assert [c.text(NAME) for c in children(mary)] == ["expression", "gesture"]
    assert children(child_item(mary, "expression"))[0].text(NAME) == "sadness 0.5 at 1.000 s"


def test_save_as_then_reopen_gives_the_same_document(
    window: RecordingWindow, tmp_path: Path
) -> None:
    original = to_bytes(window.project)
    window.save_answer = tmp_path / "copy.eml"
    window.save_as_action.trigger()
    assert window.errors == []
    assert window.path == tmp_path / "copy.eml"
    assert window.open_path(tmp_path / "copy.eml")
    assert to_bytes(window.project) == original


def test_failed_save_says_why_and_leaves_the_file_alone(
    window: RecordingWindow, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    target = tmp_path / "kept.eml"
    target.write_bytes(b"what was there before")

    def disk_full(src: object, dst: object) -> None:
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(os, "replace", disk_full)
    assert not window.save_to(target)
    ((title, text),) = window.errors
    assert title == "Cannot save kept.eml"
    assert "No space left on device" in text
    assert target.read_bytes() == b"what was there before"
    assert window.path == HELLO_WORLD


def test_save_uses_the_current_file(window: RecordingWindow, tmp_path: Path) -> None:
    copy = tmp_path / "hello.eml"
    copy.write_bytes(HELLO_WORLD.read_bytes())
    assert window.open_path(copy)
    window.save_action.trigger()
    assert window.errors == []
    assert copy.read_bytes() == to_bytes(window.project)


def test_modified_mark_follows_the_undo_stack(window: RecordingWindow, tmp_path: Path) -> None:
    window.undo_stack.push(QUndoCommand("a stand-in edit"))
    assert window.isWindowModified()
    window.unsaved_answer = QMessageBox.StandardButton.Cancel
    assert not window.close()  # the user chose to keep working
    window.save_answer = tmp_path / "saved.eml"
    assert window.save_as()
    assert not window.isWindowModified()


def test_every_action_has_a_tooltip_and_its_shortcut(window: RecordingWindow) -> None:
    expected = {
        window.open_action: "Ctrl+O",
        window.save_action: "Ctrl+S",
        window.save_as_action: "Ctrl+Shift+S",
        window.quit_action: "Ctrl+Q",
    }
    for action, shortcut in expected.items():
        assert action.shortcut().toString() == shortcut
    for action in [*expected, window.about_action]:
        assert action.toolTip() and action.toolTip() != action.text().replace("&", "")
    menus = [a.text() for a in window.menuBar().actions()]
    assert menus == ["&File", "&Edit", "&Speech", "&View", "&Help"]


def test_the_studio_starts_on_the_bundled_example(qtbot: QtBot) -> None:
    found = example_path()
    assert found is not None and found.name == "hello_world.eml" and found.is_file()
    w = start_window(None)
    qtbot.addWidget(w)
    assert w.path == found
    assert "Actor (actor)" in w.tree.top_level_texts()


def test_an_unreadable_start_file_gives_a_dialog_and_an_empty_project(
    qtbot: QtBot, tmp_path: Path
) -> None:
    bad = tmp_path / "broken.eml"
    bad.write_text("<eml><voice-text time='nope'/>", encoding="utf-8")
    seen: list[tuple[str, str]] = []
    answer_next_message_box(seen)
    w = start_window(bad)
    qtbot.addWidget(w)
    assert [title for title, _ in seen] == ["Cannot open broken.eml"]
    assert w.path is None
    assert w.tree.top_level_texts() == ["Scene"]
    assert w.windowTitle() == "Untitled[*] — Studio"

"""The composer box and Speech ▸ Lip-sync give what `studio compose` and `studio speak` give:
lines timed as synthesised, relations that hold, viseme keys; in the background; after the
project's end."""

from __future__ import annotations

import argparse
import shutil
from pathlib import Path

import pytest
from PySide6.QtWidgets import QMessageBox
from pytestqt.qtbot import QtBot

from studio.cli.compose_cmd import cmd_compose
from studio.formats import eml
from studio.model.content import SpeechContent
from studio.model.kinds import TrackKind
from studio.model.project import Project
from studio.model.schedule import resolve
from studio.speech.project_speech import speak_project, timings_of
from studio.ui.main_window import MainWindow

pytestmark = pytest.mark.gui

EXAMPLES = Path(__file__).resolve().parents[2] / "projects_example"
LINE = 'Mary said "I am so happy today!" and then she jumped twice.'


@pytest.fixture
def dialogue(tmp_path: Path) -> Path:
    """A copy of dialogue.eml (with its audio): the window writes the new lines' WAVs beside
    the project, as `studio compose` does."""
    shutil.copytree(EXAMPLES / "dialogue.assets", tmp_path / "dialogue.assets")
    shutil.copy(EXAMPLES / "dialogue.eml", tmp_path / "dialogue.eml")
    return tmp_path / "dialogue.eml"


class QuietWindow(MainWindow):
    """Closing after an edit discards it, without a dialog."""

    def _ask_unsaved(self) -> QMessageBox.StandardButton:
        return QMessageBox.StandardButton.Discard


@pytest.fixture
def window(qtbot: QtBot) -> MainWindow:
    w = QuietWindow(Project())
    qtbot.addWidget(w)
    w.show()
    return w


def compose_in(window: MainWindow, qtbot: QtBot, text: str) -> None:
    job = window.composer.submit(text)
    assert job is not None
    assert window.progress.isVisible()  # the long part runs in the background, and says so
    with qtbot.waitSignal(window.composer.composed, timeout=60_000) as done:
        pass
    assert done.args == [True], window.composer.problems.text()


def spans(project: Project) -> dict[str, tuple[float, float]]:
    speech = speak_project(project)
    schedule = resolve(project, timings_of(project, speech))
    return {
        cid: (round(r.start_s, 3), round(r.end_s, 3)) for cid, r in schedule.clip_ranges.items()
    }


def viseme_keys(project: Project) -> list[tuple[float, str, float]]:
    return [
        (round(k.time.offset_s, 4), k.viseme, round(k.weight, 4))  # type: ignore[attr-defined]
        for t in project.tracks
        if t.kind is TrackKind.VISEME
        for k in t.keys
    ]


def cli_compose(tmp_path: Path, text: str, into: Path | None = None) -> Project:
    out = tmp_path / "cli" / "cli.eml"
    out.parent.mkdir(exist_ok=True)
    args = argparse.Namespace(
        text=text,
        out=str(out),
        into=str(into) if into else None,
        at=None,
        narrate=False,
        no_speech=False,
    )
    assert cmd_compose(args) == 0
    return eml.read(out).project


def test_the_composer_box_gives_what_studio_compose_gives(
    window: MainWindow, qtbot: QtBot, tmp_path: Path
) -> None:
    compose_in(window, qtbot, LINE)
    project = window.project
    expected = cli_compose(tmp_path, LINE)
    assert spans(project) == spans(expected)
    line, jump = spans(project)["s1"], spans(project)["c1"]
    assert jump[0] == pytest.approx(line[1], abs=1e-3)  # "and then": meets, on the real length
    assert len(viseme_keys(project)) > 10  # the mouth moves
    assert viseme_keys(project) == viseme_keys(expected)
    assert not [w for w in window.warnings if "meets" in w]
    window.undo_stack.undo()  # one undo step takes it all back
    assert not list(window.project.clips()) and not viseme_keys(window.project)


def test_composing_into_a_project_lands_after_its_end(
    window: MainWindow, qtbot: QtBot, tmp_path: Path, dialogue: Path
) -> None:
    source = dialogue
    assert window.open_path(source)
    assert window.session.playhead_s == 0.0
    end_s = window.session.schedule.duration_s
    before = {c.id for _, c in window.project.clips()}
    compose_in(window, qtbot, 'Mary said "I am so happy today!"')
    new = {c.id for _, c in window.project.clips()} - before
    times = spans(window.project)
    lines = {c for c in new if isinstance(window.project.clip(c).content, SpeechContent)}
    assert lines and all(times[c][0] >= end_s - 1e-3 for c in lines)  # not over Mary's own
    assert spans(window.project) == spans(
        cli_compose(tmp_path, 'Mary said "I am so happy today!"', source)
    )
    lo, hi = window.timeline.view_box.viewRange()[0]
    assert lo <= 0.1 and hi >= window.session.schedule.duration_s  # zoomed to fit the result


def test_at_the_playhead_a_line_over_the_speakers_own_says_so(
    window: MainWindow, qtbot: QtBot, dialogue: Path
) -> None:
    assert window.open_path(dialogue)
    window.composer.placement.setCurrentText("at the playhead")
    compose_in(window, qtbot, 'Mary said "I am so happy today!"')
    assert "said over" in window.composer.problems.text()


def test_speech_lipsync_sets_the_visemes_of_a_line(
    window: MainWindow, qtbot: QtBot, dialogue: Path
) -> None:
    assert window.open_path(dialogue)
    for track in window.project.tracks:  # as a line typed in without lip-sync would be
        if track.kind is TrackKind.VISEME:
            track.keys.clear()
    speech = next(
        c.id for t in window.project.tracks if t.kind is TrackKind.SPEECH for c in t.clips
    )
    menus = [a.text().replace("&", "") for a in window.menuBar().actions()]
    assert "Speech" in menus
    window.session.select([speech])
    with qtbot.waitSignal(window.composer.jobs.lipsynced, timeout=60_000):
        window.lipsync_action.trigger()
    assert viseme_keys(window.project)
    assert window.undo_stack.undoText().startswith("Lip-sync")


def test_new_and_open_put_the_playhead_back(window: MainWindow, dialogue: Path) -> None:
    assert window.open_path(dialogue)
    window.session.set_playhead(6.5)
    window.new_project()
    assert window.session.playhead_s == 0.0
    assert window.timeline.playhead.value() == 0.0
    window.session.set_playhead(3.0)
    assert window.open_path(dialogue)
    assert window.session.playhead_s == 0.0


def test_saving_removes_the_autosave_and_its_backup(window: MainWindow, dialogue: Path) -> None:
    assert window.open_path(dialogue)
    window.timeline.select([next(c.id for _, c in window.project.clips())])
    assert window.timeline.delete_selection()
    first = window.autosave()
    assert first is not None
    assert window.autosave() == first  # the second autosave keeps the first as `…autosave~`
    backup = first.with_name(first.name + "~")
    assert backup.is_file()
    assert window.save()
    assert not first.exists() and not backup.exists()


def test_ctrl_y_redoes(window: MainWindow) -> None:
    keys = {k.toString() for k in window.redo_action.shortcuts()}
    assert "Ctrl+Y" in keys

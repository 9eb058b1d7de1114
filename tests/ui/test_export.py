"""File ▸ Export from the window: the dialog's choices become files written in the background,
a bad target is reported in a dialog with the project kept, Cancel writes nothing."""

from __future__ import annotations

import os

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")

import shutil
from pathlib import Path

import pytest
from PySide6.QtCore import QSettings
from PySide6.QtWidgets import QDialogButtonBox
from pytestqt.qtbot import QtBot

from studio.model.project import Project
from studio.pipeline.exports import ExportRequest
from studio.ui.export_dialog import ExportDialog
from studio.ui.main_window import MainWindow
from tests.ui.pool import pool_held

pytestmark = pytest.mark.gui

EXAMPLES = Path(__file__).resolve().parents[2] / "projects_example"


class ExportingWindow(MainWindow):
    def __init__(self) -> None:
        super().__init__(Project())
        self.errors: list[tuple[str, str]] = []
        self.warned: list[tuple[str, list[str]]] = []
        self.answer: ExportRequest | None = None
        self.asked_for: list[str | None] = []

    def show_error(self, title: str, text: str) -> None:
        self.errors.append((title, text))

    def show_warnings(self, title: str, lines: list[str]) -> None:
        self.warned.append((title, lines))

    def ask_export(self, only: str | None = None) -> ExportRequest | None:
        self.asked_for.append(only)
        return self.answer


@pytest.fixture
def window(qtbot: QtBot, tmp_path: Path) -> ExportingWindow:
    shutil.copy(EXAMPLES / "hello_world.eml", tmp_path / "hello.eml")
    w = ExportingWindow()
    qtbot.addWidget(w)
    assert w.open_path(tmp_path / "hello.eml")
    return w


def test_the_menu_exports_every_chosen_format(window: ExportingWindow, qtbot: QtBot) -> None:
    out = window.path.with_name("out")  # type: ignore[union-attr]
    window.answer = ExportRequest(
        vrml=out.with_suffix(".wrl"),
        x3d=out.with_suffix(".x3d"),
        bml=out.with_suffix(".bml"),
        dat=out.with_suffix(".dat"),
    )
    window.export_action.trigger()
    assert window.job is not None
    qtbot.waitUntil(lambda: not window.job.running, timeout=60_000)  # type: ignore[union-attr]
    assert window.errors == []
    assert out.with_suffix(".wrl").read_bytes().startswith(b"#VRML V2.0 utf8")
    assert b"<HAnimHumanoid" in out.with_suffix(".x3d").read_bytes()
    assert b"<speech" in out.with_suffix(".bml").read_bytes()
    mouths = out.with_suffix(".dat").read_text("ascii").splitlines()
    assert mouths[0] == "MohoSwitch1" and len(mouths) > 4
    assert "Exported out.wrl, out.x3d, out.bml, out.dat" in window.statusBar().currentMessage()
    assert not window.progress.isVisible()


def test_export_as_asks_for_one_format(window: ExportingWindow) -> None:
    menu = window.findChild(type(window.recent_menu), "exportMenu")
    assert menu is not None
    actions = {a.objectName(): a for a in menu.actions()}
    actions["export bml"].trigger()
    assert window.asked_for == ["bml"]  # nothing answered: nothing exported
    assert window.job is None


def test_a_missing_folder_is_reported_and_the_project_stays(
    window: ExportingWindow, qtbot: QtBot, tmp_path: Path
) -> None:
    window.answer = ExportRequest(vrml=tmp_path / "gone" / "out.wrl")
    job = window.export_to(window.answer)
    assert job is not None
    qtbot.waitUntil(lambda: window.errors != [], timeout=60_000)
    title, text = window.errors[0]
    assert title == "Cannot export" and "gone" in text and "does not exist" in text
    assert window.path == tmp_path / "hello.eml" and len(window.project.characters) == 1
    assert not (tmp_path / "gone").exists()


def test_cancel_writes_nothing(window: ExportingWindow, tmp_path: Path) -> None:
    target = tmp_path / "cancelled.wrl"
    with pool_held():  # cancelled before it starts: it must then write nothing
        job = window.export_to(ExportRequest(vrml=target))
        assert job is not None
        window.cancel_job()
    assert not target.exists()
    assert window.errors == []


def test_the_dialog_turns_choices_into_paths(qtbot: QtBot, tmp_path: Path) -> None:
    from studio.formats import eml

    project = eml.read(EXAMPLES / "dialogue.eml").project
    stored = QSettings()
    dialog = ExportDialog(project, tmp_path / "scene.eml", stored, only="dat")
    qtbot.addWidget(dialog)
    assert dialog.chosen() == ["dat"]
    assert dialog.speaker.count() == len(project.characters) >= 2
    dialog.speaker.setCurrentIndex(1)
    request = dialog.request()
    assert request.dat == tmp_path / "scene.dat" and request.vrml is None
    assert request.character == project.characters[1].id
    ok = dialog.buttons.button(QDialogButtonBox.StandardButton.Ok)
    dialog.boxes["dat"].setChecked(False)
    assert not ok.isEnabled()  # nothing to export
    dialog.boxes["bml"].setChecked(True)
    dialog.bml_target.setCurrentText("greta")
    assert ok.isEnabled() and dialog.request().bml_target == "greta"
    dialog.accept()
    again = ExportDialog(project, tmp_path / "scene.eml", stored)
    qtbot.addWidget(again)
    assert again.chosen() == ["bml"] and again.bml_target.currentText() == "greta"

"""The real main window for tests, on a copy of an example project (its saves and autosaves go
to the test's folder, never beside projects_example/), with its questions answered."""

from __future__ import annotations

import shutil
from pathlib import Path

from PySide6.QtWidgets import QMessageBox
from pytestqt.qtbot import QtBot

from studio.model.project import Project
from studio.ui.main_window import MainWindow

EXAMPLES = Path(__file__).resolve().parents[2] / "projects_example"


class AnsweredWindow(MainWindow):
    """The window with its questions answered: unsaved work is discarded on close, and an
    error dialog fails the test."""

    def _ask_unsaved(self) -> QMessageBox.StandardButton:
        return QMessageBox.StandardButton.Discard

    def show_error(self, title: str, text: str) -> None:
        raise AssertionError(f"{title}: {text}")


def example_copy(name: str, folder: Path) -> Path:
    """projects_example/NAME (with its NAME.assets folder, where it has one) copied into
    `folder`; the copy's path."""
    source = EXAMPLES / name
    shutil.copy(source, folder)
    assets = source.with_suffix(".assets")
    if assets.is_dir():
        shutil.copytree(assets, folder / assets.name)
    return folder / name


def open_window(
    qtbot: QtBot, folder: Path, name: str, size: tuple[int, int] | None = None
) -> AnsweredWindow:
    """The window shown (at `size`, if given) and active, on a copy of example `name`."""
    window = AnsweredWindow(Project())
    qtbot.addWidget(window)
    if size is not None:
        window.resize(*size)
    window.show()
    window.activateWindow()
    qtbot.waitActive(window)
    assert window.open_path(example_copy(name, folder))
    return window

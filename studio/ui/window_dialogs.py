"""The main window's dialogs, each behind a small method that tests answer instead of a
person (`show_error`, `ask_open_path`, ...), and applying the preferences."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

from PySide6.QtCore import Qt, QTimer
from PySide6.QtWidgets import QFileDialog, QMainWindow, QMessageBox

from studio import __version__
from studio.model.project import Project
from studio.pipeline.exports import ExportRequest
from studio.pipeline.motion_import import MOTION_SUFFIXES
from studio.ui.app_settings import APP_NAME, settings
from studio.ui.preferences import Preferences, PreferencesDialog
from studio.ui.theme import apply_theme

if TYPE_CHECKING:
    from studio.timeline.view import TimelineView

EML_FILTER = "EML projects (*.eml)"
MOTION_FILTER = f"Motion files ({' '.join('*' + s for s in MOTION_SUFFIXES)})"
"""The Import dialog's filter: every suffix of the importers' table."""


class WindowDialogs(QMainWindow):
    """Mixed into MainWindow, which provides these."""

    timeline: TimelineView
    autosave_timer: QTimer
    preferences: Preferences

    if TYPE_CHECKING:  # only declared: defining them here would hide MainWindow's

        @property
        def path(self) -> Path | None: ...
        @property
        def project(self) -> Project: ...
        def save(self) -> bool: ...

    def _start_folder(self) -> str:
        return str(self.path.parent) if self.path else str(Path.cwd())

    def ask_open_path(self) -> Path | None:
        name, _ = QFileDialog.getOpenFileName(
            self, "Open project", self._start_folder(), EML_FILTER
        )
        return Path(name) if name else None

    def ask_import_path(self) -> Path | None:
        name, _ = QFileDialog.getOpenFileName(
            self, "Import animation", self._start_folder(), MOTION_FILTER
        )
        return Path(name) if name else None

    def ask_export(self, only: str | None = None) -> ExportRequest | None:
        from studio.ui.export_dialog import ExportDialog

        base = self.path if self.path else Path(self._start_folder()) / "untitled.wrl"
        dialog = ExportDialog(self.project, base, settings(), only, self)
        if dialog.exec() != ExportDialog.DialogCode.Accepted:
            return None
        return dialog.request()

    def show_warnings(self, title: str, lines: list[str]) -> None:
        box = QMessageBox(QMessageBox.Icon.Warning, title, "\n".join(lines[:20]), parent=self)
        if len(lines) > 20:
            box.setDetailedText("\n".join(lines))
        box.open()  # not modal: the studio goes on while the user reads

    def ask_save_path(self) -> Path | None:
        start = str(self.path) if self.path else self._start_folder()
        name, _ = QFileDialog.getSaveFileName(self, "Save project as", start, EML_FILTER)
        if not name:
            return None
        path = Path(name)
        return path if path.suffix else path.with_suffix(".eml")

    def _ask_unsaved(self) -> QMessageBox.StandardButton:
        buttons = (
            QMessageBox.StandardButton.Save
            | QMessageBox.StandardButton.Discard
            | QMessageBox.StandardButton.Cancel
        )
        return QMessageBox.question(
            self,
            "Unsaved changes",
            f"Save the changes to {self.project.title}?",
            buttons,
            QMessageBox.StandardButton.Save,
        )

    def ask_recover(self, path: Path, autosave: Path) -> bool:
        answer = QMessageBox.question(
            self,
            "Recover unsaved work?",
            f"{autosave.name} is newer than {path.name}: the studio may have stopped before"
            " saving. Open the recovered work instead? (It is not saved until you save it.)",
        )
        return answer == QMessageBox.StandardButton.Yes

    def show_error(self, title: str, text: str) -> None:
        QMessageBox.critical(self, title, text)

    def _show_about(self) -> None:
        QMessageBox.about(
            self,
            f"About {APP_NAME}",
            f"{APP_NAME} {__version__}\n\nAn authoring studio for virtual-human animation:"
            " EML projects with speech, gesture, expression, camera, lights and music.",
        )

    def keys_help_html(self) -> str:
        from html import escape

        from studio.ui.shortcuts import HELP

        rows = "".join(f"<tr><td><b>{escape(k)}</b></td><td>{escape(v)}</td></tr>" for k, v in HELP)
        return f"<table cellspacing=4>{rows}</table>"

    def _show_keys(self) -> None:
        box = QMessageBox(QMessageBox.Icon.NoIcon, "Keys and mouse", "", parent=self)
        box.setTextFormat(Qt.TextFormat.RichText)
        box.setText(self.keys_help_html())
        box.open()

    def _show_preferences(self) -> None:
        chosen = self._ask_preferences(Preferences.load(settings()))
        if chosen is not None:
            self.apply_preferences(chosen)
            chosen.save(settings())

    def _ask_preferences(self, current: Preferences) -> Preferences | None:
        return PreferencesDialog.ask(current, self)

    def apply_preferences(self, prefs: Preferences) -> None:
        """Show `prefs` at once: the ruler's units, the autosave interval (0: off), the theme."""
        self.preferences = prefs
        self.show_ruler()
        if prefs.autosave_min > 0:
            self.autosave_timer.start(prefs.autosave_ms)
        else:
            self.autosave_timer.stop()
        apply_theme(prefs.theme)

    def show_ruler(self) -> None:
        """The ruler in seconds, or in frames at the open project's frame rate."""
        axis = self.timeline.time_axis
        frames = self.preferences.ruler_frames
        axis.frame_rate = self.project.settings.frame_rate if frames else None
        axis.picture = None  # pyqtgraph keeps the drawn ruler until this is cleared
        axis.update()

    def may_discard_changes(self) -> bool:
        """True when nothing unsaved would be lost, after asking the user if needed."""
        if not self.isWindowModified():
            return True
        answer = self._ask_unsaved()
        if answer == QMessageBox.StandardButton.Save:
            return self.save()
        return answer == QMessageBox.StandardButton.Discard

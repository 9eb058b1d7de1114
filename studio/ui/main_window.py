"""The studio's main window: one project shown as a tree, opened and saved as EML.

The window only wires things together: reading and writing go through studio.formats.eml, times
come from studio.model.schedule, and the project itself is never changed here. Every dialog goes
through a small method (`_show_error`, `_ask_open_path`, ...) so tests can answer it.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from PySide6.QtGui import QAction, QCloseEvent, QKeySequence, QUndoStack
from PySide6.QtWidgets import QFileDialog, QLabel, QMainWindow, QMessageBox, QWidget

from studio import __version__
from studio.core.errors import InputError
from studio.formats import eml
from studio.model.project import Project
from studio.model.schedule import Schedule, resolve
from studio.model.summary import summarize
from studio.ui.project_tree import ProjectTree, plural

APP_NAME = "Studio"
EML_FILTER = "EML projects (*.eml)"
STATUS_MESSAGE_MS = 4000


def window_title(project: Project) -> str:
    """`<title>[*] — Studio`; Qt shows `[*]` as the unsaved-changes mark, or hides it."""
    return f"{project.title}[*] — {APP_NAME}"


def status_text(project: Project, schedule: Schedule) -> str:
    n_clips = sum(len(t.clips) for t in project.tracks)
    return (
        f"{plural(len(project.characters), 'character')}, {plural(n_clips, 'clip')},"
        f" {schedule.duration_s:.2f} s"
    )


class MainWindow(QMainWindow):
    """The studio window on one project (and the file it came from, if any)."""

    def __init__(
        self,
        project: Project,
        path: Path | None = None,
        warnings: Sequence[str] = (),
        parent: QWidget | None = None,
    ) -> None:
        super().__init__(parent)
        self.setObjectName("mainWindow")
        self._project = project
        self._path = path
        self._schedule = resolve(project)
        self._load_warnings = list(warnings)
        # Edits arrive with the session; the stack already drives the "modified" mark.
        self.undo_stack = QUndoStack(self)
        self.undo_stack.cleanChanged.connect(self._on_clean_changed)

        self.tree = ProjectTree(project, self._schedule, self)
        self.setCentralWidget(self.tree)
        self._summary_label = QLabel(self)
        self._summary_label.setObjectName("summaryLabel")
        self._warnings_label = QLabel(self)
        self._warnings_label.setObjectName("warningsLabel")
        # Permanent, so "Opened …" and menu hints in the status bar never hide the counts.
        self.statusBar().addPermanentWidget(self._summary_label)
        self.statusBar().addPermanentWidget(self._warnings_label)
        self._make_actions()
        self._make_menus()
        self.resize(960, 600)
        self._refresh()

    # -- what is open --------------------------------------------------------------------
    @property
    def project(self) -> Project:
        return self._project

    @property
    def path(self) -> Path | None:
        return self._path

    @property
    def warnings(self) -> list[str]:
        """The load's warnings and the schedule's, as `studio info` lists them."""
        info = summarize(self._project, self._schedule, self._load_warnings)
        texts: list[str] = info["warnings"]
        return texts

    # -- actions and menus ---------------------------------------------------------------
    def _action(self, text: str, shortcut: str, tip: str) -> QAction:
        action = QAction(text, self)
        action.setShortcut(QKeySequence(shortcut))
        action.setToolTip(f"{tip} ({shortcut})" if shortcut else tip)
        action.setStatusTip(tip)
        self.addAction(action)
        return action

    def _make_actions(self) -> None:
        self.open_action = self._action("&Open…", "Ctrl+O", "Open an EML project")
        self.save_action = self._action("&Save", "Ctrl+S", "Save the project to its file")
        self.save_as_action = self._action(
            "Save &As…", "Ctrl+Shift+S", "Save the project to a new EML file"
        )
        self.quit_action = self._action("&Quit", "Ctrl+Q", "Close the studio")
        self.about_action = self._action("&About Studio", "", "What this program is")
        self.open_action.triggered.connect(self._on_open)
        self.save_action.triggered.connect(self.save)
        self.save_as_action.triggered.connect(self.save_as)
        self.quit_action.triggered.connect(self.close)
        self.about_action.triggered.connect(self._show_about)

    def _make_menus(self) -> None:
        file_menu = self.menuBar().addMenu("&File")
        file_menu.setToolTipsVisible(True)
        file_menu.addActions([self.open_action, self.save_action, self.save_as_action])
        file_menu.addSeparator()
        file_menu.addAction(self.quit_action)
        help_menu = self.menuBar().addMenu("&Help")
        help_menu.setToolTipsVisible(True)
        help_menu.addAction(self.about_action)

    # -- opening and saving --------------------------------------------------------------
    def open_path(self, path: Path) -> bool:
        """Show the project in `path`; on failure say why and keep what was open."""
        try:
            result = eml.read(path)
        except InputError as e:
            self._show_error(f"Cannot open {path.name}", "\n".join(e.lines()))
            return False
        except OSError as e:
            self._show_error(f"Cannot open {path.name}", f"{path}: {e.strerror or e}")
            return False
        self._project = result.project
        self._path = path
        self._schedule = resolve(result.project)
        self._load_warnings = [p.format() for p in eml.warnings_of(result)]
        self.undo_stack.clear()
        self.tree.show_project(self._project, self._schedule)
        self._refresh()
        self.statusBar().showMessage(f"Opened {path}", STATUS_MESSAGE_MS)
        return True

    def save(self) -> bool:
        """Save to the project's file, or ask for one if it has none yet."""
        if self._path is None:
            return self.save_as()
        return self.save_to(self._path)

    def save_as(self) -> bool:
        target = self._ask_save_path()
        return self.save_to(target) if target is not None else False

    def save_to(self, path: Path) -> bool:
        """Write the project as EML; on failure the file on disk is as it was (atomic save)."""
        try:
            eml.write(self._project, path)
        except OSError as e:
            self._show_error(
                f"Cannot save {path.name}",
                f"{path}: {e.strerror or e}\nThe file on disk has not been changed.",
            )
            return False
        self._path = path
        self.undo_stack.setClean()
        self._refresh()
        self.statusBar().showMessage(f"Saved {path}", STATUS_MESSAGE_MS)
        return True

    def _on_open(self) -> None:
        if not self._may_discard_changes():
            return
        path = self._ask_open_path()
        if path is not None:
            self.open_path(path)

    def _may_discard_changes(self) -> bool:
        """True when nothing unsaved would be lost, after asking the user if needed."""
        if not self.isWindowModified():
            return True
        answer = self._ask_unsaved()
        if answer == QMessageBox.StandardButton.Save:
            return self.save()
        return answer == QMessageBox.StandardButton.Discard

    def closeEvent(self, event: QCloseEvent) -> None:
        if self._may_discard_changes():
            event.accept()
        else:
            event.ignore()

    # -- showing state -------------------------------------------------------------------
    def _on_clean_changed(self, clean: bool) -> None:
        self.setWindowModified(not clean)

    def _refresh(self) -> None:
        self.setWindowTitle(window_title(self._project))
        self.setWindowFilePath(str(self._path) if self._path else "")
        self.setWindowModified(not self.undo_stack.isClean())
        self._summary_label.setText(status_text(self._project, self._schedule))
        warnings = self.warnings
        self._warnings_label.setVisible(bool(warnings))
        self._warnings_label.setText(f"⚠ {plural(len(warnings), 'warning')}")
        self._warnings_label.setToolTip("\n".join(warnings))

    # -- dialogs (overridden in tests) ---------------------------------------------------
    def _start_folder(self) -> str:
        return str(self._path.parent) if self._path else str(Path.cwd())

    def _ask_open_path(self) -> Path | None:
        name, _ = QFileDialog.getOpenFileName(
            self, "Open project", self._start_folder(), EML_FILTER
        )
        return Path(name) if name else None

    def _ask_save_path(self) -> Path | None:
        start = str(self._path) if self._path else self._start_folder()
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
            f"Save the changes to {self._project.title}?",
            buttons,
            QMessageBox.StandardButton.Save,
        )

    def _show_error(self, title: str, text: str) -> None:
        QMessageBox.critical(self, title, text)

    def _show_about(self) -> None:
        QMessageBox.about(
            self,
            f"About {APP_NAME}",
            f"{APP_NAME} {__version__}\n\nAn authoring studio for virtual-human animation:"
            " EML projects with speech, gesture, expression, camera, lights and music.",
        )

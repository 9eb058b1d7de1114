"""Starting the Qt studio: the application object, the first project, the event loop."""

from __future__ import annotations

import sys
from pathlib import Path

from PySide6.QtWidgets import QApplication

from studio.model.project import Project
from studio.ui.app_settings import APP_NAME, ORGANISATION, example_path, settings
from studio.ui.main_window import MainWindow


def start_window(path: Path | None) -> MainWindow:
    """Show the main window on `path`, else the example, else an empty project.

    A file that cannot be read is reported in a dialog, and the window stays on an empty
    project: the user sees what is wrong, never a traceback. The stored theme is shown before
    the window is built, as some of its parts take their colours when they are made.
    """
    from studio.ui.preferences import Preferences
    from studio.ui.theme import apply_theme

    apply_theme(Preferences.load(settings()).theme)
    window = MainWindow(Project())
    window.show()
    target = path if path is not None else example_path()
    if target is not None:
        window.open_path(target)
    return window


def run_studio(path: Path | None) -> int:
    """Open the studio and run it until its window closes; the exit code (0)."""
    app = QApplication.instance()
    if app is None:
        # Only the program name: the studio's own arguments are not Qt's to interpret.
        app = QApplication(sys.argv[:1])
    app.setApplicationName(APP_NAME)
    app.setOrganizationName(ORGANISATION)
    window = start_window(path)
    code = app.exec()
    window.deleteLater()
    return int(code)

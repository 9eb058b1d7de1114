"""Starting the Qt studio (the application object, the first project, the event loop) and the
window's file work: new, open (with recovery of an autosave), save, autosave, recent files,
importing motion files off the GUI thread, export.
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import TYPE_CHECKING, Any

from PySide6.QtCore import QSettings, QStandardPaths
from PySide6.QtWidgets import QApplication, QMainWindow

import studio
from studio.core.errors import InputError
from studio.formats import eml
from studio.model.project import Project
from studio.pipeline.exports import ExportReport, ExportRequest

if TYPE_CHECKING:
    from studio.ui.jobs import BackgroundJob
    from studio.ui.main_window import MainWindow
from studio.ui.session import Session

APP_NAME = "Studio"
ORGANISATION = "vh-studio"
AUTOSAVE_SUFFIX = ".autosave"
RECENT_MAX = 8


def example_path() -> Path | None:
    """The bundled example project (`projects_example/hello_world.eml`), if it is there."""
    candidate = Path(studio.__file__).resolve().parents[1] / "projects_example" / "hello_world.eml"
    return candidate if candidate.is_file() else None


def autosave_path(path: Path | None) -> Path:
    """`NAME.eml.autosave` beside the project; for an unsaved one, in the recovery folder."""
    if path is not None:
        return path.with_name(path.name + AUTOSAVE_SUFFIX)
    folder = Path(QStandardPaths.writableLocation(QStandardPaths.StandardLocation.AppDataLocation))
    return folder / "recovery" / ("untitled.eml" + AUTOSAVE_SUFFIX)


def settings() -> QSettings:
    """The studio's stored preferences, layout and recent files."""
    return QSettings(ORGANISATION, APP_NAME)


class FileActions(QMainWindow):
    """The main window's file operations (MainWindow provides the session and dialogs)."""

    session: Session
    job: BackgroundJob | None
    _load_warnings: list[str]

    # Provided by MainWindow.
    def _show_error(self, title: str, text: str) -> None: ...
    def _ask_open_path(self) -> Path | None: ...
    def _ask_import_path(self) -> Path | None: ...
    def _ask_save_path(self) -> Path | None: ...
    def _ask_recover(self, path: Path, autosave: Path) -> bool:
        return False

    def _ask_export(self, only: str | None = None) -> ExportRequest | None:
        return None

    def _show_warnings(self, title: str, lines: list[str]) -> None: ...

    def _may_discard_changes(self) -> bool:
        return True

    def _refresh(self) -> None: ...
    def say(self, text: str) -> None: ...

    # -- opening -----------------------------------------------------------------------
    def new_project(self) -> None:
        if self._may_discard_changes():
            from studio.engine.library import builtin_library

            self._load_warnings = []
            self.session.replace(Project(), None, builtin_library())

    def open_path(self, path: Path) -> bool:
        """Show the project in `path`; on failure say why and keep what was open."""
        source, recovered = path, False
        backup = autosave_path(path)
        try:
            if (
                backup.is_file()
                and path.is_file()
                and backup.stat().st_mtime > path.stat().st_mtime
            ):
                recovered = self._ask_recover(path, backup)
                source = backup if recovered else path
            result = eml.read(source)
        except InputError as e:
            self._show_error(f"Cannot open {path.name}", "\n".join(e.lines()))
            return False
        except OSError as e:
            self._show_error(f"Cannot open {path.name}", f"{path}: {e.strerror or e}")
            return False
        self._load_warnings = [p.format() for p in eml.warnings_of(result)]
        self.session.replace(result.project, path, result.library)
        if recovered:
            self.session.stack.resetClean()  # modified until saved
            self.setWindowModified(True)
        self._remember_recent(path)
        self.say(f"Recovered {path}" if recovered else f"Opened {path}")
        return True

    def _on_open(self) -> None:
        if not self._may_discard_changes():
            return
        path = self._ask_open_path()
        if path is not None:
            self.open_path(path)

    def _remember_recent(self, path: Path) -> None:
        stored = settings()
        recent = [str(path.resolve())] + [p for p in _recent(stored) if p != str(path.resolve())]
        stored.setValue("recent", recent[:RECENT_MAX])

    def _fill_recent(self) -> None:
        menu = getattr(self, "recent_menu", None)
        if menu is None:
            return
        menu.clear()
        for name in _recent(settings()):
            action = menu.addAction(Path(name).name)
            action.setToolTip(name)
            action.triggered.connect(lambda _c=False, p=name: self._open_recent(Path(p)))
        menu.setEnabled(True)

    def _open_recent(self, path: Path) -> None:
        if self._may_discard_changes():
            self.open_path(path)

    # -- saving ------------------------------------------------------------------------
    def save(self) -> bool:
        """Save to the project's file, or ask for one if it has none yet."""
        if self.session.path is None:
            return self.save_as()
        return self.save_to(self.session.path)

    def save_as(self) -> bool:
        target = self._ask_save_path()
        return self.save_to(target) if target is not None else False

    def save_to(self, path: Path) -> bool:
        """Write the project as EML; on failure the file on disk is as it was (atomic save)."""
        try:
            eml.write(self.session.project, path)
        except OSError as e:
            self._show_error(
                f"Cannot save {path.name}",
                f"{path}: {e.strerror or e}\nThe file on disk has not been changed.",
            )
            return False
        self.discard_autosave()
        self.session.path = path
        self.session.stack.setClean()
        self._remember_recent(path)
        self._refresh()
        self.say(f"Saved {path}")
        return True

    def autosave(self) -> Path | None:
        """Write the unsaved work to the recovery file (never over the project itself)."""
        if self.session.stack.isClean():
            return None
        target = autosave_path(self.session.path)
        try:
            target.parent.mkdir(parents=True, exist_ok=True)
            eml.write(self.session.project, target)
        except OSError as e:
            self.say(f"Autosave failed: {e.strerror or e}")
            return None
        return target

    def discard_autosave(self) -> None:
        """Remove the recovery file and the backup its own atomic save kept (`…autosave~`)."""
        target = autosave_path(self.session.path)
        target.unlink(missing_ok=True)
        target.with_name(target.name + "~").unlink(missing_ok=True)

    # -- importing and exporting -------------------------------------------------------
    def _on_import(self) -> None:
        path = self._ask_import_path()
        if path is not None:
            self.import_file(path)

    def import_file(self, source: Path) -> BackgroundJob | None:
        """Read a motion file in the background; its animations are placed when it is done."""
        from studio.pipeline.motion_import import import_motion_file
        from studio.ui.jobs import BackgroundJob

        if self.session.path is None:
            self._show_error(
                f"Cannot import {source.name}",
                "Save the project first: imported animations are kept beside it.",
            )
            return None
        if self.job is not None and self.job.running:
            self.say("Wait for the work in progress, or cancel it")
            return None
        job = BackgroundJob(f"Importing {source.name}", lambda: import_motion_file(source), self)
        job.done.connect(lambda result: self._place_imported(source, result))
        job.error.connect(lambda e: self._job_failed(f"Cannot import {source.name}", e))
        job.done.connect(lambda _r: self._job_over())
        job.error.connect(lambda _e: self._job_over())
        job.cancelled.connect(self._job_over)
        self.job = job
        self._show_progress(job.title)
        job.start()
        return job

    def _place_imported(self, source: Path, imported: Any) -> bool:
        from studio.pipeline.project_import import assets_dir, plan_import, write_files
        from studio.timeline.lanes import layout_lanes

        if not imported.motions:
            self._show_error(
                f"Cannot import {source.name}",
                f"{source}:1:1: no humanoid animation found in this file",
            )
            return False
        s = self.session
        assert s.path is not None
        known = set(s.library) | {m.name for m in s.project.motions}
        lanes = [lane for lane in layout_lanes(s.project) if lane.character_id]
        who = lanes[0].character_id if lanes else None
        plan = plan_import(
            imported, source, s.project, s.path, known, who, s.playhead_s, s.schedule
        )
        try:
            write_files(plan)
        except OSError as e:
            where = assets_dir(s.path)
            self._show_error(f"Cannot import {source.name}", f"{where}: {e.strerror or e}")
            return False
        s.add_motions(plan.motions)
        ok = s.push(plan.macro)
        self.say(
            f"Imported {len(imported.motions)} animation(s) from {source.name}"
            if ok
            else self.session.last_error
        )
        return ok

    def _on_export(self, only: str | None = None) -> None:
        request = self._ask_export(only)
        if request is not None:
            self.export_to(request)

    def export_to(self, request: ExportRequest) -> BackgroundJob | None:
        """Save the project if it has changes, then write the formats `request` asks for in the
        background; warnings are shown when it is done, and Cancel writes nothing."""
        from studio.pipeline.exports import export_project
        from studio.ui.jobs import BackgroundJob

        if self.job is not None and self.job.running:
            self.say("Wait for the work in progress, or cancel it")
            return None
        if (self.session.path is None or not self.session.stack.isClean()) and not self.save():
            return None
        source = self.session.path
        assert source is not None
        first = request.targets()[0].name if request.targets() else source.name
        job = BackgroundJob(
            f"Exporting {first}",
            lambda: export_project(source, request, cancelled=lambda: job.is_cancelled),
            self,
        )
        job.done.connect(self._job_over)
        job.done.connect(self._exported)
        job.error.connect(self._job_over)
        job.error.connect(lambda e: self._job_failed("Cannot export", e))
        job.cancelled.connect(self._job_over)
        self.job = job
        self._show_progress(job.title)
        job.start()
        return job

    def _exported(self, report: ExportReport) -> None:
        names = ", ".join(p.name for p, _n in report.written)
        self.say(f"Exported {names}")
        if report.warnings:
            self._show_warnings(f"Exported {names}", report.warnings)

    def _show_progress(self, title: str) -> None:
        bar = getattr(self, "progress", None)
        if bar is not None:
            bar.setFormat(title)
            bar.show()
            self.cancel_button.show()  # type: ignore[attr-defined]
        self.say(title)

    def _job_over(self, *_: object) -> None:
        bar = getattr(self, "progress", None)
        if bar is not None:
            bar.hide()
            self.cancel_button.hide()  # type: ignore[attr-defined]

    def _job_failed(self, title: str, error: object) -> None:
        lines = error.lines() if isinstance(error, InputError) else [str(error)]
        self._show_error(title, "\n".join(lines))

    def cancel_job(self) -> None:
        if self.job is not None:
            self.job.cancel()
            self.say(f"{self.job.title}: cancelled")


def _recent(stored: QSettings) -> list[str]:
    value: Any = stored.value("recent", [])
    if isinstance(value, str):
        return [value]
    return [str(v) for v in value or []]


def start_window(path: Path | None) -> MainWindow:
    """Show the main window on `path`, else the example, else an empty project.

    A file that cannot be read is reported in a dialog, and the window stays on an empty
    project: the user sees what is wrong, never a traceback. The stored theme is shown before
    the window is built, as some of its parts take their colours when they are made.
    """
    from studio.ui.main_window import MainWindow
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

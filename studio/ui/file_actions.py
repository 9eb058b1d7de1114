"""The window's file work as an object given the session and a small dialogs protocol: new,
open (with recovery of an autosave), save, autosave, recent files, importing motion files off
the GUI thread, export. The window answers the dialogs; tests answer them instead of a person.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Protocol

from PySide6.QtCore import QObject
from PySide6.QtWidgets import QMenu

from studio.core.errors import InputError
from studio.formats import eml
from studio.model.project import Project
from studio.pipeline.exports import ExportReport, ExportRequest
from studio.ui.app_settings import autosave_path, recent_files, remember_recent, settings
from studio.ui.jobs import BackgroundJob
from studio.ui.session import Session


class FileDialogs(Protocol):
    """What the file work asks of the window: questions, messages and the progress bar."""

    def show_error(self, title: str, text: str) -> None: ...
    def show_warnings(self, title: str, lines: list[str]) -> None: ...
    def ask_open_path(self) -> Path | None: ...
    def ask_import_path(self) -> Path | None: ...
    def ask_save_path(self) -> Path | None: ...
    def ask_recover(self, path: Path, autosave: Path) -> bool: ...
    def ask_export(self, only: str | None = None) -> ExportRequest | None: ...
    def may_discard_changes(self) -> bool: ...
    def refresh(self) -> None: ...
    def say(self, text: str) -> None: ...
    def show_progress(self, title: str) -> None: ...
    def job_over(self, *_: object) -> None: ...


class FileActions(QObject):
    """Opening, saving, importing and exporting the session's project."""

    def __init__(self, session: Session, dialogs: FileDialogs, parent: QObject | None) -> None:
        super().__init__(parent)
        self.session = session
        self.dialogs = dialogs
        self.job: BackgroundJob | None = None
        """The work running in the background (import, export, speech), if any."""
        self.load_warnings: list[str] = []

    def busy(self) -> bool:
        """True (and the user is told) while other work runs in the background."""
        if self.job is not None and self.job.running:
            self.dialogs.say("Wait for the work in progress, or cancel it")
            return True
        return False

    # -- opening -----------------------------------------------------------------------
    def new_project(self) -> None:
        if self.dialogs.may_discard_changes():
            from studio.engine.library import builtin_library

            self.load_warnings = []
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
                recovered = self.dialogs.ask_recover(path, backup)
                source = backup if recovered else path
            result = eml.read(source)
        except InputError as e:
            self.dialogs.show_error(f"Cannot open {path.name}", "\n".join(e.lines()))
            return False
        except OSError as e:
            self.dialogs.show_error(f"Cannot open {path.name}", f"{path}: {e.strerror or e}")
            return False
        self.load_warnings = [p.format() for p in eml.warnings_of(result)]
        self.session.replace(result.project, path, result.library)
        if recovered:
            self.session.stack.resetClean()  # modified until saved
            self.dialogs.refresh()
        remember_recent(settings(), path)
        self.dialogs.say(f"Recovered {path}" if recovered else f"Opened {path}")
        return True

    def ask_and_open(self) -> None:
        if not self.dialogs.may_discard_changes():
            return
        path = self.dialogs.ask_open_path()
        if path is not None:
            self.open_path(path)

    def fill_recent(self, menu: QMenu) -> None:
        """List the recent files in `menu`, each opening its project."""
        menu.clear()
        for name in recent_files(settings()):
            action = menu.addAction(Path(name).name)
            action.setToolTip(name)
            action.triggered.connect(lambda _c=False, p=name: self.open_recent(Path(p)))
        menu.setEnabled(True)

    def open_recent(self, path: Path) -> None:
        if self.dialogs.may_discard_changes():
            self.open_path(path)

    # -- saving ------------------------------------------------------------------------
    def save(self) -> bool:
        """Save to the project's file, or ask for one if it has none yet."""
        if self.session.path is None:
            return self.save_as()
        return self.save_to(self.session.path)

    def save_as(self) -> bool:
        target = self.dialogs.ask_save_path()
        return self.save_to(target) if target is not None else False

    def save_to(self, path: Path) -> bool:
        """Write the project as EML; on failure the file on disk is as it was (atomic save)."""
        try:
            eml.write(self.session.project, path)
        except OSError as e:
            self.dialogs.show_error(
                f"Cannot save {path.name}",
                f"{path}: {e.strerror or e}\nThe file on disk has not been changed.",
            )
            return False
        self.discard_autosave()
        self.session.path = path
        self.session.stack.setClean()
        remember_recent(settings(), path)
        self.dialogs.refresh()
        self.dialogs.say(f"Saved {path}")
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
            self.dialogs.say(f"Autosave failed: {e.strerror or e}")
            return None
        return target

    def discard_autosave(self) -> None:
        """Remove the recovery file and the backup its own atomic save kept (`…autosave~`)."""
        target = autosave_path(self.session.path)
        target.unlink(missing_ok=True)
        target.with_name(target.name + "~").unlink(missing_ok=True)

    # -- importing and exporting -------------------------------------------------------
    def ask_and_import(self) -> None:
        path = self.dialogs.ask_import_path()
        if path is not None:
            self.import_file(path)

    def import_file(self, source: Path) -> BackgroundJob | None:
        """Read a motion file in the background; its animations are placed when it is done."""
        from studio.pipeline.motion_import import import_motion_file

        if self.session.path is None:
            self.dialogs.show_error(
                f"Cannot import {source.name}",
                "Save the project first: imported animations are kept beside it.",
            )
            return None
        if self.busy():
            return None
        job = BackgroundJob(f"Importing {source.name}", lambda: import_motion_file(source), self)
        job.done.connect(lambda result: self._place_imported(source, result))
        job.error.connect(lambda e: self._job_failed(f"Cannot import {source.name}", e))
        self._run(job)
        return job

    def _place_imported(self, source: Path, imported: Any) -> bool:
        from studio.pipeline.project_import import assets_dir, plan_import, write_files
        from studio.timeline.lanes import layout_lanes

        if not imported.motions:
            self.dialogs.show_error(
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
            self.dialogs.show_error(f"Cannot import {source.name}", f"{where}: {e.strerror or e}")
            return False
        s.add_motions(plan.motions)
        ok = s.push(plan.macro)
        self.dialogs.say(
            f"Imported {len(imported.motions)} animation(s) from {source.name}"
            if ok
            else s.last_error
        )
        return ok

    def ask_and_export(self, only: str | None = None) -> None:
        request = self.dialogs.ask_export(only)
        if request is not None:
            self.export_to(request)

    def export_to(self, request: ExportRequest) -> BackgroundJob | None:
        """Save the project if it has changes, then write the formats `request` asks for in the
        background; warnings are shown when it is done, and Cancel writes nothing."""
        from studio.pipeline.exports import export_project

        if self.busy():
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
        job.done.connect(self._exported)
        job.error.connect(lambda e: self._job_failed("Cannot export", e))
        self._run(job)
        return job

    def _run(self, job: BackgroundJob) -> None:
        for signal in (job.done, job.error, job.cancelled):
            signal.connect(self.dialogs.job_over)
        self.job = job
        self.dialogs.show_progress(job.title)
        job.start()

    def _exported(self, report: ExportReport) -> None:
        names = ", ".join(p.name for p, _n in report.written)
        self.dialogs.say(f"Exported {names}")
        if report.warnings:
            self.dialogs.show_warnings(f"Exported {names}", report.warnings)

    def _job_failed(self, title: str, error: object) -> None:
        lines = error.lines() if isinstance(error, InputError) else [str(error)]
        self.dialogs.show_error(title, "\n".join(lines))

    def cancel_job(self) -> None:
        if self.job is not None:
            self.job.cancel()
            self.dialogs.say(f"{self.job.title}: cancelled")

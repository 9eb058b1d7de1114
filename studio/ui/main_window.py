"""The studio's main window: the session's project in docks (timeline, library, registration
table, face sliders, director, composer, preview, history, project tree), menus and toolbar,
opening and saving EML, autosave and recovery, imports off the GUI thread.

The window only wires things together: edits go through the session as commands. Every dialog
goes through a small method (`show_error`, `ask_open_path`, ...) so tests can answer it.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from PySide6.QtCore import QSize, QTimer
from PySide6.QtGui import QAction, QCloseEvent, QKeySequence
from PySide6.QtWidgets import (
    QDockWidget,
    QLabel,
    QMainWindow,
    QProgressBar,
    QPushButton,
    QUndoView,
    QWidget,
)

from studio.edit import Change
from studio.engine.library import MotionLibrary
from studio.model.project import Project
from studio.model.schedule import Schedule
from studio.model.summary import summarize
from studio.pipeline.exports import ExportRequest
from studio.timeline.view import TimelineView
from studio.ui import layout
from studio.ui.app_settings import APP_NAME, forget_layout, settings
from studio.ui.composer_box import ComposerBox
from studio.ui.director_panel import DirectorPanel
from studio.ui.export_dialog import FORMATS
from studio.ui.face_sliders import FaceSliders
from studio.ui.file_actions import FileActions
from studio.ui.jobs import BackgroundJob
from studio.ui.library_dock import LibraryPanel
from studio.ui.playback import Playback
from studio.ui.preferences import Preferences
from studio.ui.preview_dock import PreviewPanel
from studio.ui.project_tree import ProjectTree, plural
from studio.ui.registration_table import RegistrationPanel, conflict_warnings
from studio.ui.session import Session
from studio.ui.shortcuts import install_timeline_keys, install_transport_keys
from studio.ui.window_dialogs import WindowDialogs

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


def _is_speech(project: Project, clip_id: str) -> bool:
    from studio.model.content import SpeechContent

    try:
        return isinstance(project.clip(clip_id).content, SpeechContent)
    except KeyError:
        return False


class MainWindow(WindowDialogs, QMainWindow):
    """The studio window on one session (a project and the file it came from, if any)."""

    def __init__(
        self,
        project: Project,
        path: Path | None = None,
        warnings: Sequence[str] = (),
        parent: QWidget | None = None,
        library: MotionLibrary | None = None,
    ) -> None:
        super().__init__(parent)
        self.setObjectName("mainWindow")
        self.session = Session(project, path, library, self)
        self.files = FileActions(self.session, self, self)
        self.files.load_warnings = list(warnings)
        self.undo_stack = self.session.stack
        self.undo_stack.cleanChanged.connect(self._on_clean_changed)
        self.transport = Playback(self.session, self)
        self._make_docks()
        self._make_status_bar()
        self._make_actions()
        self._make_menus()
        install_transport_keys(self, self.transport)
        install_timeline_keys(self, self.timeline, self.transport)
        self._connect()
        self.autosave_timer = QTimer(self)  # its interval is a preference (_restore_layout)
        self.autosave_timer.timeout.connect(self.autosave)
        self._restore_layout()
        self.refresh()

    # -- what is open --------------------------------------------------------------------
    @property
    def project(self) -> Project:
        return self.session.project

    @property
    def path(self) -> Path | None:
        return self.session.path

    @property
    def job(self) -> BackgroundJob | None:
        """The work running in the background (import, export, speech), if any."""
        return self.files.job

    @job.setter
    def job(self, job: BackgroundJob | None) -> None:
        self.files.job = job

    @property
    def warnings(self) -> list[str]:
        """The load's warnings and the schedule's, as `studio info` lists them, and each
        registration conflict (two clips holding one joint at once)."""
        info = summarize(self.project, self.session.schedule, self.files.load_warnings)
        texts: list[str] = info["warnings"]
        return texts + conflict_warnings(self.project, self.session.conflicts)

    # -- docks ---------------------------------------------------------------------------
    def _make_docks(self) -> None:
        s = self.session
        self.setDockNestingEnabled(True)
        self.timeline = TimelineView(s, self)
        self.tree = ProjectTree(s.project, s.schedule, self)
        self.library = LibraryPanel(s, self)
        self.registration = RegistrationPanel(s, self)
        self.face = FaceSliders(s, self)
        self.director = DirectorPanel(s, self)
        self.composer = ComposerBox(s, self)
        self.preview = PreviewPanel(s, self)
        self.history = QUndoView(s.stack, self)
        self.history.setEmptyLabel("Opened")
        self.history.setToolTip("Every edit; click one to go back to it")
        self.docks: dict[str, QDockWidget] = layout.make_docks(
            self,
            composer=("Composer", self.composer),
            library=("Library", self.library),
            project=("Project", self.tree),
            preview=("Preview", self.preview),
            faceSliders=("Face", layout.scrolled(self.face)),
            director=("Director", layout.scrolled(self.director)),
            timeline=("Timeline", self.timeline),
            registrationTable=("Registration", self.registration),
            history=("History", self.history),
        )
        self.layouts = layout.DockLayout(self, self.docks)  # the default arrangement

    def reset_layout(self, available: QSize | None = None) -> layout.Arrangement:
        """View ▸ Reset Layout: the kept layout is forgotten and the docks arranged anew for
        the screen (or a screen whose free area is `available`)."""
        forget_layout(settings())
        return self.layouts.arrange(available)

    def _make_status_bar(self) -> None:
        self._summary_label = QLabel(self)
        self._summary_label.setObjectName("summaryLabel")
        self._warnings_label = QLabel(self)
        self._warnings_label.setObjectName("warningsLabel")
        self._time_label = QLabel(self)
        self._time_label.setObjectName("playheadLabel")
        self._time_label.setToolTip("The playhead's time")
        self.progress = QProgressBar(self)
        self.progress.setObjectName("progress")
        self.progress.setRange(0, 0)
        self.progress.setToolTip("Work running in the background")
        self.cancel_button = QPushButton("Cancel", self)
        self.cancel_button.setToolTip("Stop the work in the background; nothing is changed")
        self.cancel_button.clicked.connect(self.cancel_job)
        bar = self.statusBar()
        for w in (self.progress, self.cancel_button, self._time_label):
            bar.addPermanentWidget(w)
        # Permanent, so "Opened …" and menu hints in the status bar never hide the counts.
        bar.addPermanentWidget(self._summary_label)
        bar.addPermanentWidget(self._warnings_label)
        self.progress.hide()
        self.cancel_button.hide()

    def _connect(self) -> None:
        s = self.session
        s.changed.connect(self._on_changed)
        s.reset.connect(self._on_reset)
        s.refused.connect(self.say)
        self.transport.notice.connect(self.say)
        self.transport.playing_changed.connect(self.play_action.setChecked)
        s.playhead_changed.connect(self._on_playhead)
        self.timeline.playheadMoved.connect(s.set_playhead)
        self.timeline.message.connect(self.say)
        self.timeline.selectionChanged.connect(s.select)
        self.timeline.filesDropped.connect(lambda paths: [self.files.import_file(p) for p in paths])
        s.speech_timer.started.connect(self._on_speech_job)
        jobs = self.composer.jobs
        jobs.started.connect(self._on_spoken_job)
        jobs.failed.connect(self.say)
        jobs.lipsynced.connect(lambda r: self.say(f"Lip-synced {plural(r.lines, 'line')}"))
        jobs.voiced.connect(lambda r: self.say(f"Aligned {r.wav.name}: “{r.text[:40]}”"))
        self.timeline.voiceDropped.connect(
            lambda who, take, at: None if self.files.busy() else jobs.voice(who, take, at)
        )
        self.composer.composed.connect(self._on_composed)
        self.composer.composed.connect(lambda _c: self.layouts.fit_composer())
        self.timeline.lipsyncRequested.connect(lambda ids: self.lipsync(ids))
        if s.speech_timer.job is not None and s.speech_timer.busy:  # began as docks were built
            self._on_speech_job(s.speech_timer.job)

    def _on_speech_job(self, job: BackgroundJob) -> None:
        """Long lines are being synthesised: show it, and let Cancel stop it."""
        if self.job is not None and self.job.running:
            return  # the other work keeps the bar; the speech is estimated meanwhile
        self.job = job
        job.done.connect(self.job_over)
        job.done.connect(lambda _n: self.say("Speech synthesised; timed as spoken"))
        job.error.connect(self.job_over)
        job.error.connect(lambda e: self.say(f"Speech synthesis failed: {e}"))
        job.cancelled.connect(self.job_over)
        self.show_progress(job.title)

    def _on_spoken_job(self, job: BackgroundJob) -> None:
        """A composition or lip-sync is being planned: show it; Cancel drops it."""
        self.job = job
        for signal in (job.done, job.error, job.cancelled):
            signal.connect(self.job_over)
        self.show_progress(job.title)

    def _on_composed(self, changed: bool) -> None:
        if changed:  # what was added shows at once, wherever it landed
            self.timeline.zoom_to_fit()

    def lipsync(self, clip_ids: Sequence[str] | None = None) -> BackgroundJob | None:
        """Speech ▸ Lip-sync: speak the lines (the selected speech clips, or every one), keep
        the relations and set their viseme keys, as `studio speak` does; one undo step."""
        if self.files.busy():
            return None
        return self.composer.jobs.lipsync(clip_ids)

    def _lipsync_selection(self) -> None:
        speech = {cid for cid in self.session.selection if _is_speech(self.project, cid)}
        self.lipsync(sorted(speech) or None)

    # -- actions and menus ---------------------------------------------------------------
    def _action(self, text: str, shortcut: str | QKeySequence.StandardKey, tip: str) -> QAction:
        action = QAction(text, self)
        action.setShortcut(QKeySequence(shortcut))
        keys = action.shortcut().toString()
        action.setToolTip(f"{tip} ({keys})" if keys else tip)
        action.setStatusTip(tip)
        self.addAction(action)
        return action

    def _make_actions(self) -> None:
        a = self._action
        self.new_action = a("&New", "Ctrl+N", "Start an empty project")
        self.open_action = a("&Open…", "Ctrl+O", "Open an EML project")
        self.save_action = a("&Save", "Ctrl+S", "Save the project to its file")
        self.save_as_action = a("Save &As…", "Ctrl+Shift+S", "Save the project to a new EML file")
        self.import_action = a(
            "&Import Animation…", "Ctrl+I", "Import a BVH, VRML or X3D animation"
        )
        self.export_action = a(
            "&Export…", "Ctrl+E", "Export the world (VRML97, X3D), BML or lip-sync"
        )
        self.quit_action = a("&Quit", "Ctrl+Q", "Close the studio")
        self.undo_action = a("&Undo", "Ctrl+Z", "Take back the last edit")
        self.redo_action = a("&Redo", "Ctrl+Shift+Z", "Make the edit taken back again")
        self.redo_action.setShortcuts([QKeySequence("Ctrl+Shift+Z"), QKeySequence("Ctrl+Y")])
        self.delete_action = a(
            "&Delete Clips", "", "Remove the selected clips (Delete in the timeline)"
        )
        self.fit_action = a("Zoom to &Fit", "Ctrl+0", "Show the whole project in the timeline")
        self.prefs_action = a("&Preferences…", "", "Ruler units, autosave and the theme")
        self.keys_action = a("&Keys and Mouse", "F1", "What each key and mouse gesture does")
        self.about_action = a("&About Studio", "", "What this program is")
        self.lipsync_action = a(
            "&Lip-sync",
            "Ctrl+L",
            "Speak the selected lines (or every line), keep the relations, set the visemes",
        )
        self.play_action = a("&Play", "", "Play or pause from the playhead, with sound (Space)")
        self.play_action.setCheckable(True)
        self.play_action.triggered.connect(lambda _on: self.transport.toggle())
        self.undo_action.triggered.connect(self.undo_stack.undo)
        self.redo_action.triggered.connect(self.undo_stack.redo)
        self.undo_stack.canUndoChanged.connect(self.undo_action.setEnabled)
        self.undo_stack.canRedoChanged.connect(self.redo_action.setEnabled)
        self.undo_action.setEnabled(False)
        self.redo_action.setEnabled(False)
        for action, slot in [
            (self.new_action, self.new_project),
            (self.open_action, self.files.ask_and_open),
            (self.save_action, self.save),
            (self.save_as_action, self.save_as),
            (self.import_action, self.files.ask_and_import),
            (self.export_action, lambda: self.files.ask_and_export()),
            (self.quit_action, self.close),
            (self.delete_action, self.timeline.delete_selection),
            (self.fit_action, self.timeline.zoom_to_fit),
            (self.prefs_action, self._show_preferences),
            (self.keys_action, self._show_keys),
            (self.about_action, self._show_about),
            (self.lipsync_action, self._lipsync_selection),
        ]:
            action.triggered.connect(slot)

    def _make_menus(self) -> None:
        bar = self.menuBar()
        file_menu = bar.addMenu("&File")
        self.recent_menu = file_menu.addMenu("Open &Recent")
        self.recent_menu.setToolTipsVisible(True)
        self.recent_menu.aboutToShow.connect(lambda: self.files.fill_recent(self.recent_menu))
        file_menu.insertAction(self.recent_menu.menuAction(), self.open_action)
        file_menu.insertAction(self.open_action, self.new_action)
        file_menu.addActions([self.save_action, self.save_as_action])
        file_menu.addSeparator()
        file_menu.addActions([self.import_action, self.export_action])
        export_menu = file_menu.addMenu("Export &As")
        export_menu.setObjectName("exportMenu")
        for key, (text, _suffix, tip) in FORMATS.items():
            action = export_menu.addAction(text.split(" (")[0] + "…")
            action.setToolTip(tip)
            action.setObjectName(f"export {key}")
            action.triggered.connect(lambda _c=False, k=key: self.files.ask_and_export(k))
        export_menu.setToolTipsVisible(True)
        file_menu.addSeparator()
        file_menu.addAction(self.quit_action)
        edit_menu = bar.addMenu("&Edit")
        edit_menu.addActions([self.undo_action, self.redo_action, self.delete_action])
        edit_menu.addSeparator()
        edit_menu.addAction(self.prefs_action)
        speech_menu = bar.addMenu("&Speech")
        speech_menu.addAction(self.lipsync_action)
        view_menu = bar.addMenu("&View")
        view_menu.addAction(self.fit_action)
        self.reset_layout_action = view_menu.addAction("&Reset Layout")
        self.reset_layout_action.setToolTip("Arrange the panels for this screen, as at first start")
        self.reset_layout_action.triggered.connect(lambda: self.reset_layout())
        self.collapse_action = view_menu.addAction("&Collapse Character Lanes")
        self.collapse_action.setCheckable(True)
        self.collapse_action.setToolTip("Show each character as one row with all its clips")
        self.collapse_action.toggled.connect(self.timeline.set_collapsed)
        self.empty_lanes_action = view_menu.addAction("Show &Empty Lanes")
        self.empty_lanes_action.setCheckable(True)
        self.empty_lanes_action.setToolTip(
            "Show each character's body and gesture lanes even while nothing is on them"
            " (a drop on the character's header picks the lane anyway)"
        )
        self.empty_lanes_action.toggled.connect(lambda on: self.timeline.set_hide_empty(not on))
        self.timeline.set_hide_empty(True)
        self.waveform_action = view_menu.addAction("Speech &Waveforms")
        self.waveform_action.setCheckable(True)
        self.waveform_action.setChecked(self.timeline.show_waveforms)
        self.waveform_action.setToolTip("Draw each line's synthesised audio behind its words")
        self.waveform_action.toggled.connect(
            lambda on: setattr(self.timeline, "show_waveforms", on)
        )
        view_menu.addSeparator()
        for dock in self.docks.values():
            toggle = dock.toggleViewAction()
            toggle.setToolTip(f"Show or hide the {dock.windowTitle()} panel")
            view_menu.addAction(toggle)
        help_menu = bar.addMenu("&Help")
        help_menu.addActions([self.keys_action, self.about_action])
        for menu in (file_menu, edit_menu, speech_menu, view_menu, help_menu):
            menu.setToolTipsVisible(True)
        toolbar = self.addToolBar("Main")
        toolbar.setObjectName("mainToolBar")
        toolbar.addActions([self.new_action, self.open_action, self.save_action])
        toolbar.addSeparator()
        toolbar.addActions([self.undo_action, self.redo_action])
        toolbar.addSeparator()
        toolbar.addActions([self.import_action, self.export_action, self.fit_action])
        toolbar.addSeparator()
        toolbar.addAction(self.play_action)

    # -- showing state -------------------------------------------------------------------
    def say(self, text: str) -> None:
        if text:
            self.statusBar().showMessage(text, STATUS_MESSAGE_MS)

    def show_progress(self, title: str) -> None:
        """The progress bar and its Cancel button, for work running in the background."""
        self.progress.setFormat(title)
        self.progress.show()
        self.cancel_button.show()
        self.say(title)

    def job_over(self, *_: object) -> None:
        self.progress.hide()
        self.cancel_button.hide()

    def _on_clean_changed(self, clean: bool) -> None:
        self.setWindowModified(not clean)

    def _on_changed(self, change: Change) -> None:
        self.timeline.rebuild()
        self.tree.show_project(self.project, self.session.schedule)
        if change.head:
            self.setWindowTitle(window_title(self.project))
            self.show_ruler()  # the frame rate may have changed
        self._refresh_status()

    def _on_reset(self) -> None:
        # Another project: what the view showed of the last one (its playhead among it) is
        # gone, so the first sentence composed at the playhead lands at its start.
        self.transport.stop()
        self.session.set_playhead(0.0)
        self.timeline.set_playhead(0.0)
        self.show_ruler()
        self.timeline.rebuild()
        self.timeline.zoom_to_fit()
        self.timeline.select([])
        self.tree.show_project(self.project, self.session.schedule)
        self.refresh()

    def _on_playhead(self, t: float) -> None:
        self.timeline.set_playhead(t)
        self._time_label.setText(f"{t:.2f} s")

    def refresh(self) -> None:
        self.setWindowTitle(window_title(self.project))
        self.setWindowFilePath(str(self.path) if self.path else "")
        self.setWindowModified(not self.undo_stack.isClean())
        self._refresh_status()

    def _refresh_status(self) -> None:
        self._summary_label.setText(status_text(self.project, self.session.schedule))
        warnings = self.warnings
        self._warnings_label.setVisible(bool(warnings))
        self._warnings_label.setText(f"⚠ {plural(len(warnings), 'warning')}")
        self._warnings_label.setToolTip("\n".join(warnings))
        self._time_label.setText(f"{self.session.playhead_s:.2f} s")

    # -- layout between runs -------------------------------------------------------------
    def _restore_layout(self) -> None:
        stored = settings()
        self.layouts.restore(stored)
        self.apply_preferences(Preferences.load(stored))

    def save_layout(self) -> None:
        self.layouts.save(settings())

    # -- the file work (FileActions), as the menus and tests know it ----------------------
    def new_project(self) -> None:
        self.files.new_project()

    def open_path(self, path: Path) -> bool:
        return self.files.open_path(path)

    def save(self) -> bool:
        return self.files.save()

    def save_as(self) -> bool:
        return self.files.save_as()

    def save_to(self, path: Path) -> bool:
        return self.files.save_to(path)

    def autosave(self) -> Path | None:
        return self.files.autosave()

    def export_to(self, request: ExportRequest) -> BackgroundJob | None:
        return self.files.export_to(request)

    def cancel_job(self) -> None:
        self.files.cancel_job()

    def closeEvent(self, event: QCloseEvent) -> None:
        if self.may_discard_changes():
            self.cancel_job()
            self.save_layout()
            self.autosave_timer.stop()
            self.files.discard_autosave()
            event.accept()
        else:
            event.ignore()

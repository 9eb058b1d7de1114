"""The session: one open project, its file, its motion library, the undo stack, the selection
and the playhead, and the one place edits enter the project (`push`).

Widgets take the session in `__init__`, listen to `changed(Change)` and never mutate the
project: they build a studio.edit Command and push it. Long work (import, export, speaking long
lines) runs in a `BackgroundJob` (studio/ui/jobs.py) off the GUI thread.
"""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path
from typing import TYPE_CHECKING

from PySide6.QtCore import QObject, Signal
from PySide6.QtGui import QUndoCommand, QUndoStack

from studio.edit import Change, Command
from studio.engine.conflict_cache import ConflictIndex
from studio.engine.library import MotionLibrary, builtin_library
from studio.engine.motion import Motion
from studio.model.content import SpeechContent
from studio.model.project import Project
from studio.model.schedule import Schedule, resolve
from studio.model.speech_timing import SpeechTiming
from studio.ui.speech_timer import SpeechTimer

if TYPE_CHECKING:  # for the annotation; `schedule` imports it where it speaks the project
    from studio.engine.registration import Conflict
    from studio.speech.project_speech import ProjectSpeech

EDIT_ERRORS = (ValueError, KeyError, TypeError)
"""What a command's do() raises when the edit is refused (it then changed nothing)."""


class _UndoEntry(QUndoCommand):
    """A studio.edit Command on the Qt stack. The session has already done it once when it is
    pushed, so the redo Qt calls on push only reports; later redos do it again."""

    def __init__(self, session: Session, command: Command, first: Change) -> None:
        super().__init__(command.label)
        self.session, self.command, self._first = session, command, first
        self._pushed = False

    def redo(self) -> None:
        if not self._pushed:
            self._pushed = True
            self.session.notify(self._first)
            return
        self.session.notify(self.command.do(self.session.project))

    def undo(self) -> None:
        self.session.notify(self.command.undo(self.session.project))


class Session(QObject):
    """Project + path + library + QUndoStack + selection + playhead."""

    changed = Signal(object)  # Change
    reset = Signal()  # a different project is open
    refused = Signal(str)  # an edit could not be made: why
    selection_changed = Signal()
    playhead_changed = Signal(float)  # project seconds
    face_changed = Signal(object)  # {"viseme": {...}, "expression": {...}} of the sliders

    def __init__(
        self,
        project: Project,
        path: Path | None = None,
        library: MotionLibrary | None = None,
        parent: QObject | None = None,
    ) -> None:
        super().__init__(parent)
        self.stack = QUndoStack(self)
        self._project, self._path = project, path
        self._library = library if library is not None else builtin_library()
        self._schedule: Schedule | None = None
        self._last_schedule: Schedule | None = None  # the last one solved, kept over edits
        self._timings: dict[str, SpeechTiming] | None = None
        self._speech_kept = False  # True: the last edit left the speech (and timings) as it was
        self._conflicts: list[Conflict] | None = None
        self._conflict_index = ConflictIndex()
        self._speech: ProjectSpeech | None = None
        self.speech_timer = SpeechTimer(self)
        self.speech_timer.spoken.connect(self._on_spoken)
        self._selection: frozenset[str] = frozenset()
        self._playhead_s = 0.0
        self.last_error = ""

    # -- what is open ------------------------------------------------------------------
    @property
    def project(self) -> Project:
        return self._project

    @property
    def path(self) -> Path | None:
        return self._path

    @path.setter
    def path(self, value: Path | None) -> None:
        self._path = value

    @property
    def library(self) -> MotionLibrary:
        return self._library

    @property
    def schedule(self) -> Schedule:
        """The project's resolved times, recomputed after each change, with the speech timed as
        synthesised (through the speech cache, so unchanged lines cost a lookup), as `studio
        info` times it. Long new lines are estimated until `speech_timer` has spoken them in
        the background; `changed` tells when."""
        if self._schedule is None:
            if not self._speech_kept:
                self._speech, self._timings = self._speak()
            # Solved again only where the edit reached (studio/model/schedule_cache.py).
            self._schedule = self._last_schedule = resolve(self._project, self._timings)
        return self._schedule

    def _speak(self) -> tuple[ProjectSpeech | None, dict[str, SpeechTiming] | None]:
        try:
            from studio.speech.project_speech import timings_of

            speech = self.speech_timer.speak(self._project)
            return speech, timings_of(self._project, speech)
        except Exception:  # no voice, no engine: the schedule estimates the speech instead
            return None, None

    def _speech_unchanged_by(self, change: Change) -> bool:
        """Whether the speech as last spoken still holds after `change`: none of its ids is a
        speech clip (before or now), a character (whose voice it is) or anything the last
        schedule did not know, and neither the structure nor the head changed. Then an edit of
        a big project does not walk every clip for its lines again."""
        last, speech = self._last_schedule, self._speech
        if change.structure or change.head or last is None or speech is None:
            return False
        if not change.ids and not change.tracks:
            return False  # not an edit: the speech itself was spoken or cancelled meanwhile
        spoken = speech.results.keys() | speech.pending.keys() | last.words.keys()
        for ident in change.ids:
            if ident not in last.clip_ranges or ident in spoken:
                return False
            try:
                if isinstance(self._project.clip(ident).content, SpeechContent):
                    return False
            except KeyError:
                return False
        return True

    def _on_spoken(self, clip_ids: frozenset[str]) -> None:
        """Long lines were synthesised in the background: time them as spoken, and move or
        resize what the relations tie to them so every relation holds again (one undo step,
        "Keep relations …"; what cannot be kept is said)."""
        self.notify(Change(ids=clip_ids))
        if not clip_ids:
            return
        from studio.engine.relations_fix import enforce_relations

        try:
            fix = enforce_relations(self._project, self.schedule, self._library)
        except EDIT_ERRORS as e:  # a project the planner cannot read: leave it as it is
            self.refused.emit(f"Cannot keep the relations: {e}")
            return
        if fix.children:
            self.push(fix)
        for problem in fix.problems:
            self.refused.emit(problem)

    @property
    def conflicts(self) -> list[Conflict]:
        """The registration conflicts of `schedule` (clips of one character holding a joint at
        once), as `studio info` lists them; worked out once per change."""
        if self._conflicts is None:
            # Worked out again only for the clips an edit moved (engine/conflict_cache.py).
            self._conflict_index.update(self._project, self._library, self.schedule)
            self._conflicts = self._conflict_index.conflicts()
        return self._conflicts

    @property
    def speech(self) -> ProjectSpeech | None:
        """The project's speech as synthesised for `schedule` (each clip's samples and sample
        rate), or None where it could not be synthesised; recomputed with the schedule."""
        _ = self.schedule
        return self._speech

    def replace(self, project: Project, path: Path | None, library: MotionLibrary) -> None:
        """Show another project: the history is cleared, the selection emptied."""
        self._project, self._path, self._library = project, path, library
        self._schedule, self._speech, self._conflicts = None, None, None
        self._conflict_index = ConflictIndex()
        self._last_schedule, self._speech_kept = None, False
        self._selection = frozenset()
        self.stack.clear()
        self.reset.emit()
        self.selection_changed.emit()

    def add_motions(self, motions: Iterable[Motion]) -> None:
        self._library = self._library.with_motions(motions)
        self._conflicts = None  # clips may play what was just added

    # -- edits -------------------------------------------------------------------------
    def push(self, command: Command) -> bool:
        """Do `command` once and put it on the undo stack; False (and `refused`) if it failed."""
        try:
            first = command.do(self._project)
        except EDIT_ERRORS as e:
            self.last_error = str(e).strip("'\"")
            self.refused.emit(f"{command.label}: {self.last_error}")
            return False
        self.last_error = ""
        self.stack.push(_UndoEntry(self, command, first))
        return True

    def notify(self, change: Change) -> None:
        self._speech_kept = self._speech_unchanged_by(change)
        self._schedule, self._conflicts = None, None
        if not self._speech_kept:
            self._speech = None
        gone = {i for i in self._selection if not self._exists(i)}
        if gone:
            self._selection = self._selection - gone
            self.selection_changed.emit()
        self.changed.emit(change)

    def _exists(self, clip_id: str) -> bool:
        try:
            self._project.clip(clip_id)
        except KeyError:
            return False
        return True

    # -- selection and playhead --------------------------------------------------------
    @property
    def selection(self) -> frozenset[str]:
        return self._selection

    def select(self, clip_ids: Iterable[str]) -> None:
        new = frozenset(clip_ids)
        if new != self._selection:
            self._selection = new
            self.selection_changed.emit()

    @property
    def playhead_s(self) -> float:
        return self._playhead_s

    def set_playhead(self, t_s: float) -> None:
        t = max(0.0, float(t_s))
        if t != self._playhead_s:
            self._playhead_s = t
            self.playhead_changed.emit(t)

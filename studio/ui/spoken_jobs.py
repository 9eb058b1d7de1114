"""Composing, lip-syncing and aligning recorded takes off the GUI thread: each job plans, on a snapshot of the project,
the edit studio.speech.compose_speech makes (the one `studio compose` and `studio speak` make)
and the session pushes it as one undo step when it is done, unless the project changed
meanwhile (then nothing is pushed, and the user is told to try again)."""

from __future__ import annotations

import copy
from collections.abc import Callable, Collection
from pathlib import Path
from typing import Any

from PySide6.QtCore import QObject, Signal

from studio.speech.compose_speech import ComposeFn, compose_spoken, lipsync_edit
from studio.speech.voice import voice_commands
from studio.ui.jobs import BackgroundJob
from studio.ui.session import Session


class SpokenJobs(QObject):
    """One composition or lip-sync at a time for `session`."""

    started = Signal(object)  # the BackgroundJob
    composed = Signal(object)  # SpokenComposition, after it was pushed (or refused)
    lipsynced = Signal(object)  # SpokenEdit, likewise
    voiced = Signal(object)  # VoiceLine (a recorded take aligned), likewise
    failed = Signal(str)  # why nothing was pushed

    def __init__(self, session: Session, parent: QObject | None = None) -> None:
        super().__init__(parent)
        self.session = session
        self.job: BackgroundJob | None = None

    @property
    def busy(self) -> bool:
        return self.job is not None and self.job.running

    def compose(self, text: str, compose: ComposeFn, at_s: float | None) -> BackgroundJob | None:
        """Start composing `text` from `at_s` (None: after the project's end)."""
        s = self.session
        path, library = s.path, s.library
        return self._start(
            f"Composing “{text[:30]}”",
            lambda snapshot: compose_spoken(
                text, snapshot, compose, at_s=at_s, library=library, audio_path=path
            ),
            self._composed,
        )

    def lipsync(self, clip_ids: Collection[str] | None = None) -> BackgroundJob | None:
        """Start speaking and lip-syncing every line (or those of `clip_ids`)."""
        s = self.session
        path, library = s.path, s.library
        what = ", ".join(sorted(clip_ids)) if clip_ids else "every line"
        return self._start(
            f"Lip-syncing {what}",
            lambda snapshot: lipsync_edit(snapshot, library, path, clip_ids),
            self._lipsynced,
        )

    def voice(self, character_id: str, take: Path, at_s: float) -> BackgroundJob | None:
        """Start aligning a recorded take and putting it on the character's speech lane at
        `at_s` (what `studio voice` does); its WAV goes into the saved project's assets. A
        transcript beside the take (TAKE.txt, as Papagayo and Rhubarb keep one) is aligned
        to; without one the words are recognised."""
        s = self.session
        if s.path is None:
            self.failed.emit(f"Save the project first: {take.name} is copied beside it")
            return None
        path = s.path
        script = take.with_suffix(".txt")
        text = script.read_text("utf-8").strip() or None if script.is_file() else None
        return self._start(
            f"Aligning {take.name}",
            lambda snapshot: voice_commands(
                snapshot, path, character_id, take, text=text, at_s=at_s
            ),
            self._voiced,
        )

    def _start(
        self, title: str, plan: Callable[[Any], Any], land: Callable[[Any], None]
    ) -> BackgroundJob | None:
        if self.busy:
            self.failed.emit("Wait for the composition in progress, or cancel it")
            return None
        # The worker only sees its own copy: the user may go on editing the project meanwhile.
        snapshot, at_index = copy.deepcopy(self.session.project), self.session.stack.index()
        job = BackgroundJob(title, lambda: plan(snapshot), self)
        job.done.connect(lambda result: self._landed(job, at_index, result, land))
        job.error.connect(lambda e: self._over(job, f"{title}: {e}"))
        job.cancelled.connect(lambda: self._over(job, f"{title}: cancelled"))
        self.job = job
        job.start()
        self.started.emit(job)
        return job

    def _over(self, job: BackgroundJob, why: str) -> None:
        if job is self.job:
            self.job = None
        self.failed.emit(why)

    def _landed(
        self, job: BackgroundJob, at_index: int, result: Any, land: Callable[[Any], None]
    ) -> None:
        if job is self.job:
            self.job = None
        if self.session.stack.index() != at_index:
            self.failed.emit(
                f"{job.title}: the project changed meanwhile; nothing was added, try again"
            )
            return
        land(result)

    def _composed(self, result: Any) -> None:
        if result.edit.children and not self.session.push(result.edit):
            self.failed.emit(self.session.last_error)
        self.composed.emit(result)

    def _voiced(self, result: Any) -> None:
        if not self.session.push(result.macro):
            self.failed.emit(self.session.last_error)
        for warning in result.warnings:
            self.session.refused.emit(warning)
        self.voiced.emit(result)

    def _lipsynced(self, result: Any) -> None:
        if not result.lines:
            self.failed.emit("Nothing to lip-sync: no line could be spoken")
        elif not self.session.push(result.edit):
            self.failed.emit(self.session.last_error)
        for warning in result.warnings:
            self.session.refused.emit(warning)
        self.lipsynced.emit(result)

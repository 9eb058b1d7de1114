"""Speech for the session's schedule without freezing the window.

A line eSpeak has already spoken comes from the cache. Short new lines (a sentence or two,
a few milliseconds of synthesis) are spoken at once. Long ones (a page of text takes most of
a second) go to a background job; until it is done the schedule estimates them. When it is
done the session recomputes with the synthesised timing. A cancelled or failed line stays
estimated, with a warning, until it changes.
"""

from __future__ import annotations

from PySide6.QtCore import QObject, Signal

from studio.model.project import Project
from studio.speech.project_speech import ProjectSpeech, SpeechLine, speak_lines, speak_project
from studio.ui.jobs import BackgroundJob

SYNC_CHARACTERS = 400
"""New lines up to this many characters in all are spoken at once; more go to the background."""


class SpeechTimer(QObject):
    started = Signal(object)  # the BackgroundJob speaking long lines
    spoken = Signal(object)  # frozenset of the clip ids whose lines are now synthesised

    def __init__(self, parent: QObject | None = None) -> None:
        super().__init__(parent)
        self.job: BackgroundJob | None = None
        self._busy: dict[str, SpeechLine] = {}
        self._settled: set[SpeechLine] = set()

    @property
    def busy(self) -> bool:
        return self.job is not None and self.job.running

    def speak(self, project: Project) -> ProjectSpeech:
        """The project's speech as far as it is known now; starts the work for the rest."""
        speech = speak_project(project, cached_only=True)
        waiting = {
            cid: line
            for cid, line in speech.pending.items()
            if line not in self._settled and line not in self._busy.values()
        }
        size = sum(line.characters for line in waiting.values())
        if waiting and not self.busy and size <= SYNC_CHARACTERS:
            speak_lines(waiting)
            speech = speak_project(project, cached_only=True)
            self._settled |= {speech.pending[c] for c in waiting if c in speech.pending}
        elif waiting and not self.busy:
            self._start(waiting)
        for cid, line in speech.pending.items():
            why = "being synthesised" if line in self._busy.values() else "not synthesised"
            speech.warnings.append(f"{cid}: {why}; its timing is estimated until it is")
        return speech

    def _start(self, lines: dict[str, SpeechLine]) -> None:
        n = len(lines)
        title = f"Synthesising {n} long line{'s' if n != 1 else ''}"
        job = BackgroundJob(
            title, lambda: speak_lines(lines, cancelled=lambda: job.is_cancelled), self
        )
        self._busy = dict(lines)
        job.done.connect(lambda _n: self._over(job, spoke=True))
        job.error.connect(lambda _e: self._over(job, spoke=False))
        job.cancelled.connect(lambda: self._over(job, spoke=False))
        self.job = job
        job.start()
        self.started.emit(job)

    def _over(self, job: BackgroundJob, spoke: bool) -> None:
        if job is not self.job:
            return
        lines, self._busy = self._busy, {}
        # What the job could not speak (cancelled, failed, or not kept) is not tried again until
        # the line changes: the schedule estimates it, and says so.
        self._settled |= set(lines.values())
        self.spoken.emit(frozenset(lines) if spoke else frozenset())

    def cancel(self) -> None:
        if self.job is not None:
            self.job.cancel()

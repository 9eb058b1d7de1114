"""Long work off the GUI thread: a `BackgroundJob` runs a function in Qt's thread pool and
reports its value or its error back on the GUI thread, unless it was cancelled first."""

from __future__ import annotations

import threading
from collections.abc import Callable
from typing import Any

from PySide6.QtCore import QObject, QRunnable, QThreadPool, Signal


class _JobSignals(QObject):
    finished = Signal(object)
    failed = Signal(object)


class _Runnable(QRunnable):
    def __init__(self, job: BackgroundJob) -> None:
        super().__init__()
        self.job = job

    def run(self) -> None:
        try:
            value = self.job.work()
        except Exception as e:  # reported to the GUI thread, which shows it
            self.job.signals.failed.emit(e)
        else:
            self.job.signals.finished.emit(value)


class BackgroundJob(QObject):
    """`work()` in a pool thread; `done(value)` or `error(exception)` back on the GUI thread,
    unless `cancel()` was called first (then the result is dropped and `cancelled` emitted)."""

    done = Signal(object)
    error = Signal(object)
    cancelled = Signal()

    def __init__(self, title: str, work: Callable[[], Any], parent: QObject | None = None) -> None:
        super().__init__(parent)
        self.title, self.work = title, work
        self.signals = _JobSignals(self)
        self._cancel = threading.Event()
        self.running = False
        self.signals.finished.connect(self._on_finished)
        self.signals.failed.connect(self._on_failed)

    def start(self, pool: QThreadPool | None = None) -> None:
        self.running = True
        (pool or QThreadPool.globalInstance()).start(_Runnable(self))

    @property
    def is_cancelled(self) -> bool:
        return self._cancel.is_set()

    def cancel(self) -> None:
        if self.running and not self._cancel.is_set():
            self._cancel.set()
            self.running = False
            self.cancelled.emit()

    def _on_finished(self, value: object) -> None:
        if not self._cancel.is_set():
            self.running = False
            self.done.emit(value)

    def _on_failed(self, error: object) -> None:
        if not self._cancel.is_set():
            self.running = False
            self.error.emit(error)

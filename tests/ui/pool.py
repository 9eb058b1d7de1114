"""Holding Qt's global thread pool, so that a background job is queued but not yet running:
a test can then cancel it before it does anything, deterministically."""

from __future__ import annotations

import threading
from collections.abc import Iterator
from contextlib import contextmanager

from PySide6.QtCore import QRunnable, QThreadPool


class _Blocker(QRunnable):
    def __init__(self) -> None:
        super().__init__()
        self.release = threading.Event()

    def run(self) -> None:
        self.release.wait(60)


@contextmanager
def pool_held() -> Iterator[None]:
    """Jobs started inside wait; on leaving, they run (or see they were cancelled)."""
    pool = QThreadPool.globalInstance()
    threads, blocker = pool.maxThreadCount(), _Blocker()
    pool.waitForDone(60_000)
    pool.setMaxThreadCount(1)
    pool.start(blocker)
    try:
        yield
    finally:
        blocker.release.set()
        pool.waitForDone(60_000)
        pool.setMaxThreadCount(threads)

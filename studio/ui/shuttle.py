"""The shuttle: the playhead moved in real time at a speed (J, K, L and playback)."""

from __future__ import annotations

import time

from PySide6.QtCore import QObject, QTimer

from studio.ui.session import Session

TICK_MS = 16
MAX_SHUTTLE = 8.0


class Shuttle(QObject):
    """Moves the playhead in real time at `speed` (negative: backwards): the J/K/L shuttle that
    playback builds on."""

    def __init__(self, session: Session, parent: QObject | None = None) -> None:
        super().__init__(parent)
        self.session = session
        self.speed = 0.0
        self._timer = QTimer(self)
        self._timer.setInterval(TICK_MS)
        self._timer.timeout.connect(self._tick)
        self._last = 0.0

    @property
    def playing(self) -> bool:
        return self._timer.isActive()

    def play(self, speed: float = 1.0) -> None:
        self.speed = speed
        self._last = time.perf_counter()
        self._timer.start()

    def stop(self) -> None:
        self._timer.stop()
        self.speed = 0.0

    def toggle(self) -> None:
        if self.playing:
            self.stop()
        else:
            if self.session.playhead_s >= self.session.schedule.duration_s:
                self.session.set_playhead(0.0)
            self.play(1.0)

    def shuttle(self, direction: int) -> None:
        """J (-1) and L (+1): start that way, or go twice as fast that way."""
        if self.playing and (self.speed > 0) == (direction > 0):
            self.play(max(-MAX_SHUTTLE, min(MAX_SHUTTLE, self.speed * 2)))
        else:
            self.play(float(direction))

    def step(self, frames: int) -> None:
        self.stop()
        rate = self.session.project.settings.frame_rate or 30.0
        frame = round(self.session.playhead_s * rate) + frames
        self.session.set_playhead(max(0, frame) / rate)

    def home(self) -> None:
        self.session.set_playhead(0.0)

    def end(self) -> None:
        self.session.set_playhead(self.session.schedule.duration_s)

    def _tick(self) -> None:
        now = time.perf_counter()
        t = self.session.playhead_s + (now - self._last) * self.speed
        self._last = now
        end = self.session.schedule.duration_s
        if t <= 0.0 or t >= end:
            self.stop()
        self.session.set_playhead(min(max(t, 0.0), end))

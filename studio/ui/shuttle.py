"""The shuttle: the playhead moved in real time at a speed (J, K, L and playback), and the
in/out range (I, O) that playback loops within. The range is the session's view state, as the
playhead is: it is not saved in the project and setting it is not an edit."""

from __future__ import annotations

import time

from PySide6.QtCore import QObject, QTimer, Signal

from studio.ui.session import Session

TICK_MS = 16
MAX_SHUTTLE = 8.0


class Shuttle(QObject):
    """Moves the playhead in real time at `speed` (negative: backwards): the J/K/L shuttle that
    playback builds on. With an in or out point set it plays (forwards or backwards) only
    within them, and loops there; `range_changed` when they change."""

    range_changed = Signal()

    def __init__(self, session: Session, parent: QObject | None = None) -> None:
        super().__init__(parent)
        self.session = session
        self.speed = 0.0
        self.in_s: float | None = None
        self.out_s: float | None = None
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
            start, end = self.bounds()
            if not start <= self.session.playhead_s < end:
                self.session.set_playhead(start)
            self.play(1.0)

    # -- the in/out range -----------------------------------------------------------------
    @property
    def io_range(self) -> tuple[float, float] | None:
        """The in/out range (seconds) when an in or an out point is set: from the in point (or
        0) to the out point (or the project's end); None when neither is."""
        if self.in_s is None and self.out_s is None:
            return None
        return self.bounds()

    def bounds(self) -> tuple[float, float]:
        """Where playback runs: the in/out range, or the whole project."""
        end = self.session.schedule.duration_s
        start = self.in_s if self.in_s is not None else 0.0
        stop = self.out_s if self.out_s is not None else max(end, start)
        return start, stop

    def set_in(self, t_s: float | None = None) -> None:
        """I: the in point at `t_s` (default: the playhead); an out point before it goes."""
        t = self.session.playhead_s if t_s is None else max(0.0, t_s)
        if self.out_s is not None and self.out_s <= t:
            self.out_s = None
        self.in_s = t
        self.range_changed.emit()

    def set_out(self, t_s: float | None = None) -> None:
        """O: the out point at `t_s` (default: the playhead); an in point after it goes."""
        t = self.session.playhead_s if t_s is None else max(0.0, t_s)
        if self.in_s is not None and self.in_s >= t:
            self.in_s = None
        self.out_s = t
        self.range_changed.emit()

    def clear_in(self) -> None:
        self.in_s = None
        self.range_changed.emit()

    def clear_out(self) -> None:
        self.out_s = None
        self.range_changed.emit()

    def clear_range(self) -> None:
        self.in_s = self.out_s = None
        self.range_changed.emit()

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
        self.session.set_playhead(self.advance(t))

    def advance(self, t_s: float) -> float:
        """Where the playhead goes for the time `t_s` reached: within an in/out range it loops
        (past the out point back to the in point, before the in point to the out point when
        going backwards); without one, playback stops at 0 and at the end."""
        start, end = self.bounds()
        if self.io_range is not None and end > start:
            length = end - start
            if self.speed >= 0:
                if t_s >= end:
                    return start + (t_s - end) % length
                return max(t_s, start)  # from before the range: into it
            if t_s < start:
                return end - (start - t_s) % length
            return min(t_s, end)
        if t_s <= 0.0 or t_s >= end:
            self.stop()
        return min(max(t_s, 0.0), end)

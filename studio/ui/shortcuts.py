"""Playback and its keys: Space plays and pauses, Home/End jump, J/K/L shuttle (back, stop,
forward; pressed again, faster), comma/period step one frame. The transport only moves the
session's playhead; Ctrl+Z, Ctrl+Shift+Z and Ctrl+S are the window's actions.
"""

from __future__ import annotations

import time

from PySide6.QtCore import QObject, Qt, QTimer
from PySide6.QtGui import QKeySequence, QShortcut
from PySide6.QtWidgets import QWidget

from studio.ui.session import Session

TICK_MS = 16
MAX_SHUTTLE = 8.0

HELP = (
    ("Space", "play / pause"),
    ("Home / End", "go to the start / end"),
    ("J / K / L", "play backwards / stop / play forwards (again: faster)"),
    (", / .", "one frame back / on"),
    ("Ctrl+Z / Ctrl+Shift+Z or Ctrl+Y", "undo / redo"),
    ("Ctrl+L", "lip-sync the selected lines (or every line); also on a speech clip's menu"),
    ("Ctrl+S, Ctrl+Shift+S, Ctrl+O, Ctrl+N, Ctrl+Q", "save, save as, open, new, quit"),
    ("Ctrl+I, Ctrl+E", "import an animation, export (the world, BML, lip-sync)"),
    ("Ctrl+0", "zoom the timeline to fit"),
    ("F1", "this list"),
    ("Delete", "remove the selected clips"),
    ("Ctrl+C / Ctrl+V", "copy the selected clips / paste them at the playhead"),
    ("click, Ctrl/Shift+click", "select a clip, add to / take from the selection"),
    (
        "drag a clip",
        "move it (and the selection); clips tied to it by relations follow; edges snap to clip"
        " edges, words and the playhead (Alt: no snapping)",
    ),
    (
        "drag a clip's edge",
        "trim it; Shift+drag (or any drag of a looping clip's end) changes the loop count",
    ),
    ("wheel, drag empty space", "zoom, pan the timeline"),
    ("Shift+wheel", "scroll the lanes (when they do not all fit)"),
    (
        "Shift+drag empty space",
        "rubber band: selects every clip whose block it touches; Ctrl+Shift+drag adds them to"
        " the selection",
    ),
    (
        "drag a key (viseme / expression lanes)",
        "across: move it in time; up / down: its weight (an emotion's intensity), 0 at the"
        " bottom of the lane's block, 1 at the top. Each direction starts changing only after"
        " 3 px, so a drag in time keeps the weight. Shown live; on release one undo step (the"
        " time move and the new weight together); Esc cancels",
    ),
    ("drag the playhead", "scrub"),
    (
        "Enter (composer)",
        "compose the sentence after the project's end (or at the playhead, as chosen beside"
        " it), spoken and lip-synced; Up / Down walk the history",
    ),
)
"""Every key and mouse gesture, as Help ▸ Keys and Mouse and docs/studio.md list them."""


class Transport(QObject):
    """Moves the playhead in real time at `speed` (negative: backwards)."""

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


def install_transport_keys(window: QWidget, transport: Transport) -> list[QShortcut]:
    """The playback keys, active anywhere in the window (line edits keep their own keys)."""
    bindings = {
        "Space": transport.toggle,
        "Home": transport.home,
        "End": transport.end,
        "J": lambda: transport.shuttle(-1),
        "K": transport.stop,
        "L": lambda: transport.shuttle(1),
        ",": lambda: transport.step(-1),
        ".": lambda: transport.step(1),
    }
    shortcuts = []
    for key, slot in bindings.items():
        shortcut = QShortcut(QKeySequence(key), window)
        shortcut.setContext(Qt.ShortcutContext.WindowShortcut)
        shortcut.activated.connect(slot)
        shortcut.setObjectName(f"key {key}")
        shortcuts.append(shortcut)
    return shortcuts

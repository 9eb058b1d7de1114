"""Playback and its keys: Space plays and pauses, Home/End jump, J/K/L shuttle (back, stop,
forward; pressed again, faster), comma/period step one frame. The transport only moves the
session's playhead; Ctrl+Z, Ctrl+Shift+Z and Ctrl+S are the window's actions.
"""

from __future__ import annotations

from PySide6.QtCore import Qt
from PySide6.QtGui import QKeySequence, QShortcut
from PySide6.QtWidgets import QWidget

from studio.ui.shuttle import Shuttle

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


def install_transport_keys(window: QWidget, transport: Shuttle) -> list[QShortcut]:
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

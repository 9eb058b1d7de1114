"""The window's keys and the Help ▸ Keys list. Playback: Space plays and pauses, Home/End
jump, J/K/L shuttle (back, stop, forward; pressed again, faster), comma/period step one frame,
I/O set the in and out points playback loops within. The timeline: M adds a marker, Shift+arrows
jump between markers, Ctrl+A selects every clip, + / = / - zoom (anywhere in the window); the
arrows nudge the selection while the timeline has the focus (TimelineView.timeline_key). The
transport only moves the session's playhead; Ctrl+Z, Ctrl+Shift+Z and Ctrl+S are the window's
actions.
"""

from __future__ import annotations

from collections.abc import Callable

from PySide6.QtCore import Qt
from PySide6.QtGui import QKeySequence, QShortcut
from PySide6.QtWidgets import QWidget

from studio.timeline.view import ZOOM_STEP, TimelineView
from studio.ui.shuttle import Shuttle

HELP = (
    ("Space", "play / pause"),
    ("Home / End", "go to the start / end"),
    ("J / K / L", "play backwards / stop / play forwards (again: faster)"),
    (", / .", "one frame back / on"),
    (
        "I / O",
        "set the in / out point at the playhead: playback (Space, J, L) then plays and loops"
        " within them, shown shaded on the timeline (not saved with the project)",
    ),
    ("Alt+I / Alt+O / Alt+X", "clear the in point / the out point / both"),
    (
        "M",
        "add a marker at the playhead (named M1, M2, …; saved with the project); drag it to"
        " move it, double-click it (or right-click ▸ Rename…) to rename it",
    ),
    ("Shift+Left / Shift+Right", "the playhead to the previous / next marker"),
    (
        "Left / Right (timeline)",
        "nudge the selected clips one frame earlier / later, as a drag would (related clips"
        " follow); one undo step per press",
    ),
    ("Alt+Left / Alt+Right (timeline)", "nudge the selected clips one second"),
    ("Ctrl+A", "select every clip"),
    ("+ / = / -", "zoom the timeline in / in / out around the playhead"),
    ("F2 / Del (director's rules)", "edit the chosen rule's value / give it its default back"),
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
        " edges, words and the playhead (Ctrl: no snapping)",
    ),
    (
        "drag a clip's edge",
        "cut it as a video editor does: the end shortens or lengthens the clip, the start cuts "
        "into it (the content plays from there on) and back out to its first frame; a looping "
        "clip's end (or any end with Shift) keeps whole passes: ticks show where they end and "
        "it snaps to them; Alt+drag changes the pace instead (a body animation plays slower or "
        "faster to fill the new length); Ctrl: no snapping; a refused trim says why in the "
        "status bar. Within 5 px of an edge the press takes the edge, even under the playhead",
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
    bindings: dict[str, Callable[[], object]] = {
        "Space": transport.toggle,
        "Home": transport.home,
        "End": transport.end,
        "J": lambda: transport.shuttle(-1),
        "K": transport.stop,
        "L": lambda: transport.shuttle(1),
        ",": lambda: transport.step(-1),
        ".": lambda: transport.step(1),
    }
    return _bind(window, bindings)


def _bind(window: QWidget, bindings: dict[str, Callable[[], object]]) -> list[QShortcut]:
    shortcuts = []
    for key, slot in bindings.items():
        shortcut = QShortcut(QKeySequence(key), window)
        shortcut.setContext(Qt.ShortcutContext.WindowShortcut)
        shortcut.activated.connect(slot)
        shortcut.setObjectName(f"key {key}")
        shortcuts.append(shortcut)
    return shortcuts


def install_timeline_keys(
    window: QWidget, timeline: TimelineView, transport: Shuttle
) -> list[QShortcut]:
    """Markers, the in/out range, select all and zoom, active anywhere in the window; and the
    range drawn on the timeline (it follows the project's length, and a new project clears
    it). The arrows' nudge is the timeline's own (it needs the focus there)."""
    bindings: dict[str, Callable[[], object]] = {
        "M": timeline.add_marker,
        "Shift+Left": lambda: timeline.jump_to_marker(-1),
        "Shift+Right": lambda: timeline.jump_to_marker(1),
        "I": transport.set_in,
        "O": transport.set_out,
        "Alt+I": transport.clear_in,
        "Alt+O": transport.clear_out,
        "Alt+X": transport.clear_range,
        "Ctrl+A": timeline.select_all,
        "+": lambda: timeline.zoom_by(1 / ZOOM_STEP),
        "=": lambda: timeline.zoom_by(1 / ZOOM_STEP),
        "-": lambda: timeline.zoom_by(ZOOM_STEP),
    }

    def show_range() -> None:
        timeline.marker_overlay.show_range(transport.io_range)

    transport.range_changed.connect(show_range)
    transport.session.changed.connect(lambda _change: show_range())
    transport.session.reset.connect(transport.clear_range)
    return _bind(window, bindings)

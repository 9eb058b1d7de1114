"""The timeline widget: the canvas (canvas.py: lanes, ruler, playhead, zoom and pan) and the
gestures that become edits (drag to move or trim, Delete, copy and paste, drop an animation
from the library).

The view only reads the project. A drag is live on screen (a ghost item) and becomes ONE command
on release: `solve_move` for a move (so related clips follow), ResizeClip for an edge, loops for
Shift+end edge. The view hands every command to its `push` callable (the session's).

Shift+drag on empty space draws a rubber band (`band`, in view coordinates) and selects the
clips whose blocks it touches (Ctrl+Shift: adds them to the selection). On a viseme or
expression lane a key's point can be dragged: across in time, up and down in weight (the curve
plots weight 0 at the bottom of the lane's block, 1 at its top); it is previewed on the lane and
becomes one command on release (`key_drag_command`: MoveKey, SetKey, or both in a Macro).
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path
from typing import Any

from PySide6.QtCore import QMimeData, QPoint, QPointF, QRectF, Qt, Signal
from PySide6.QtGui import (
    QContextMenuEvent,
    QDragEnterEvent,
    QDragMoveEvent,
    QDropEvent,
    QKeyEvent,
)
from PySide6.QtWidgets import QApplication, QMenu, QWidget

from studio.edit import Command, InsertClip, Macro, RemoveClip
from studio.model.content import SpeechContent
from studio.model.kinds import TrackKind
from studio.model.project import Clip
from studio.timeline.canvas import EditTarget, TimelineCanvas
from studio.timeline.items import LaneItem
from studio.timeline.lane_edits import (
    drop_command,
    drop_music_command,
    key_drag_command,
    move_command,
    paste_command,
    trim_command,
)

__all__ = ["ANIMATION_MIME", "MUSIC_MIME", "EditTarget", "TimelineView"]

AUDIO_SUFFIXES = (".wav", ".flac", ".ogg")
"""Recorded lines a speech lane takes (studio voice aligns them)."""
ANIMATION_MIME = "application/x-studio-animation"
MUSIC_MIME = "application/x-studio-music"
MOTION_SUFFIXES = (".bvh", ".wrl", ".x3d", ".gz")
SNAP_PX = 6.0


@dataclasses.dataclass
class _Drag:
    clip_ids: list[str]
    part: str
    delta_s: float = 0.0
    snaps: list[float] = dataclasses.field(default_factory=list)


@dataclasses.dataclass
class _KeyDrag:
    track_id: str
    index: int
    row: int
    t_s: float  # where the key was (project seconds)
    weight: float  # and its weight
    delta_s: float = 0.0
    new_weight: float | None = None  # None: unchanged


class TimelineView(TimelineCanvas):
    """The multi-track timeline of a session's project, with its editing gestures."""

    message = Signal(str)  # for the status bar
    filesDropped = Signal(object)  # list[Path]
    voiceDropped = Signal(str, object, float)  # character id, recorded take (Path), time (s)
    lipsyncRequested = Signal(object)  # list of speech clip ids (a clip's context menu)

    def __init__(self, session: EditTarget, parent: QWidget | None = None) -> None:
        self._drag: _Drag | None = None
        self._key_drag: _KeyDrag | None = None
        self._clipboard: list[tuple[str, Clip]] = []
        super().__init__(session, parent)
        self.setObjectName("timelineView")
        self.setAcceptDrops(True)

    def _connect_lane(self, item: LaneItem) -> None:
        super()._connect_lane(item)
        item.sigDragStarted.connect(self._on_drag_started)
        item.sigDragged.connect(self.update_drag)
        item.sigDragFinished.connect(self.finish_drag)
        item.sigBand.connect(self._on_band)
        item.sigKeyDragStarted.connect(self._on_key_drag_started)
        item.sigKeyDragged.connect(self.update_key_drag)
        item.sigKeyDragFinished.connect(self.finish_key_drag)

    # -- dragging clips: live ghost, one command on release ---------------------------
    def _on_drag_started(self, item: LaneItem, clip_id: str, part: str) -> None:
        self.start_drag(clip_id, part)

    def start_drag(self, clip_id: str, part: str = "move") -> None:
        if clip_id not in self.selection:
            self.select([clip_id])
        ids = sorted(self.selection) if part == "move" else [clip_id]
        snaps = sorted(
            t
            for item in self.items
            for s in item.content.spans
            if s.clip_id not in ids
            for t in (s.start_s, s.end_s, *(w[1] for w in s.words))
        )
        self._drag = _Drag(ids, part, 0.0, [*snaps, self.playhead.value()])
        self._drag.snaps.sort()

    def update_drag(self, delta_s: float) -> None:
        """Show the dragged clips `delta_s` seconds from where they were (snapped)."""
        drag = self._drag
        if drag is None:
            return
        drag.delta_s = self._snapped(drag, delta_s)
        schedule, rows = (
            self.session.schedule,
            {lane.track_id: i for i, lane in enumerate(self.lanes)},
        )
        rects = []
        for cid in drag.clip_ids:
            r = schedule.clip_ranges.get(cid)
            row = rows.get(self.session.project.find_clip(cid)[0].id)
            if r is None or row is None:
                continue
            a, b = r.start_s, r.end_s
            if drag.part == "move":
                a, b = a + drag.delta_s, b + drag.delta_s
            elif drag.part == "start":
                a = min(a + drag.delta_s, b - 1e-3)
            else:
                b = max(b + drag.delta_s, a + 1e-3)
            rects.append(QRectF(a, row + 0.1, b - a, 0.8))
        self.ghost.set_rects(rects)

    def _snapped(self, drag: _Drag, delta_s: float) -> float:
        if not drag.snaps or QApplication.keyboardModifiers() & Qt.KeyboardModifier.AltModifier:
            return delta_s
        import bisect

        tolerance = SNAP_PX * (self.view_box.viewPixelSize()[0] or 0.0)
        r = self.session.schedule.clip_ranges.get(drag.clip_ids[0])
        if r is None or tolerance <= 0:
            return delta_s
        edges = {"move": (r.start_s, r.end_s), "start": (r.start_s,), "end": (r.end_s,)}[drag.part]
        best = delta_s
        for edge in edges:
            moved = edge + delta_s
            i = bisect.bisect_left(drag.snaps, moved)
            for j in (i - 1, i):
                if 0 <= j < len(drag.snaps) and abs(drag.snaps[j] - moved) < tolerance:
                    tolerance, best = abs(drag.snaps[j] - moved), drag.snaps[j] - edge
        return best

    def finish_drag(self, modifiers: Qt.KeyboardModifier | None = None) -> bool:
        """Turn the drag into one command and push it; False if nothing changed or refused."""
        drag, self._drag = self._drag, None
        self.ghost.set_rects([])
        if drag is None or abs(drag.delta_s) < 1e-9:
            return False
        mods = QApplication.keyboardModifiers() if modifiers is None else modifiers
        command = self._drag_command(drag, bool(mods & Qt.KeyboardModifier.ShiftModifier))
        if command is None:
            return False
        return self.session.push(command)

    def _drag_command(self, drag: _Drag, shift: bool) -> Command | None:
        project = self.session.project
        if drag.part == "move":
            command, problems = move_command(project, drag.clip_ids, drag.delta_s)
            for problem in problems:
                self.message.emit(problem)
            return command
        command, why = trim_command(project, drag.clip_ids[0], drag.part, drag.delta_s, shift)
        if why:
            self.message.emit(why)
        return command

    # -- rubber-band selection ----------------------------------------------------------
    def _on_band(self, a: QPointF, b: QPointF, modifiers: Any, finished: bool) -> None:
        if finished:
            self.finish_band(a, b, Qt.KeyboardModifier(modifiers))
        else:
            self.update_band(a, b)

    def update_band(self, a: QPointF, b: QPointF) -> None:
        """Show the rubber band from `a` to `b` (view coordinates: seconds, rows)."""
        self.band.setRect(QRectF(a, b).normalized())
        self.band.setVisible(True)

    def finish_band(
        self, a: QPointF, b: QPointF, modifiers: Qt.KeyboardModifier | None = None
    ) -> frozenset[str]:
        """Select the clips whose blocks the band from `a` to `b` touches (with Ctrl: add them
        to the selection); the new selection."""
        self.band.setVisible(False)
        mods = QApplication.keyboardModifiers() if modifiers is None else modifiers
        ids = self.clips_in(QRectF(a, b).normalized())
        if mods & Qt.KeyboardModifier.ControlModifier:
            ids |= self.selection
        self.select(frozenset(ids))
        self.session.select(self.selection)
        return self.selection

    # -- dragging keys: live on the lane, one command on release ----------------------
    def _on_key_drag_started(self, item: LaneItem, index: int) -> None:
        track_id = self.lanes[item.row].track_id
        if track_id is not None:
            self.start_key_drag(track_id, index)

    def start_key_drag(self, track_id: str, index: int) -> None:
        row = self.lane_of(track_id)
        key = next(k for k in self.items[row].content.keys if k.index == index)
        self._key_drag = _KeyDrag(track_id, index, row, key.t, key.weight)

    def update_key_drag(self, delta_s: float, weight: float | None = None) -> None:
        """Show the dragged key `delta_s` seconds from where it was and (unless None) at
        `weight`."""
        drag = self._key_drag
        if drag is None:
            return
        drag.delta_s = float(delta_s)
        drag.new_weight = None if weight is None else min(1.0, max(0.0, float(weight)))
        item = self.items[drag.row]
        shown = drag.weight if drag.new_weight is None else drag.new_weight
        item.key_preview = (drag.index, drag.t_s + drag.delta_s, shown)
        item.update()

    def _end_key_preview(self, drag: _KeyDrag) -> None:
        if drag.row < len(self.items):
            self.items[drag.row].key_preview = None
            self.items[drag.row].update()

    def finish_key_drag(self) -> bool:
        """Turn the key drag into one command and push it; False if nothing changed or
        refused."""
        drag, self._key_drag = self._key_drag, None
        if drag is None:
            return False
        self._end_key_preview(drag)
        command = key_drag_command(
            self.session.project, drag.track_id, drag.index, drag.delta_s, drag.new_weight
        )
        return command is not None and self.session.push(command)

    # -- keys -------------------------------------------------------------------------
    def keyPressEvent(self, ev: QKeyEvent) -> None:
        key, mods = ev.key(), ev.modifiers()
        if key in (Qt.Key.Key_Delete, Qt.Key.Key_Backspace) and self.selection:
            self.delete_selection()
        elif key == Qt.Key.Key_C and mods & Qt.KeyboardModifier.ControlModifier:
            self.copy_selection()
        elif key == Qt.Key.Key_V and mods & Qt.KeyboardModifier.ControlModifier:
            self.paste(self.playhead.value())
        elif key == Qt.Key.Key_Escape and self._drag is not None:
            self._drag = None
            self.ghost.set_rects([])
        elif key == Qt.Key.Key_Escape and self._key_drag is not None:
            drag, self._key_drag = self._key_drag, None
            self._end_key_preview(drag)
        else:
            super().keyPressEvent(ev)

    def delete_selection(self) -> bool:
        ids = sorted(self.selection)
        if not ids:
            return False
        command: Command = (
            RemoveClip(ids[0])
            if len(ids) == 1
            else Macro(f"Remove {len(ids)} clips", [RemoveClip(i) for i in ids])
        )
        return self.session.push(command)

    def copy_selection(self) -> None:
        project = self.session.project
        self._clipboard = [
            (project.find_clip(i)[0].id, project.clip(i)) for i in sorted(self.selection)
        ]
        self.message.emit(f"Copied {len(self._clipboard)} clip(s)")

    def paste(self, at_s: float) -> bool:
        project, schedule = self.session.project, self.session.schedule
        command = paste_command(project, schedule, self._clipboard, at_s)
        return command is not None and self.session.push(command)

    def contextMenuEvent(self, ev: QContextMenuEvent) -> None:
        """A speech clip's menu: lip-sync that line."""
        clip_id = self.clip_at(ev.pos())
        if clip_id is None or not isinstance(
            self.session.project.clip(clip_id).content, SpeechContent
        ):
            super().contextMenuEvent(ev)
            return
        menu = QMenu(self)
        action = menu.addAction(f"Lip-sync {clip_id}")
        action.setToolTip("Speak this line and set its viseme keys, as studio speak does")
        action.triggered.connect(lambda: self.lipsyncRequested.emit([clip_id]))
        menu.popup(ev.globalPos())
        self.context_menu = menu

    def clip_at(self, pos: QPoint) -> str | None:
        """The clip under widget position `pos`, or None."""
        point = self.view_box.mapSceneToView(self.mapToScene(pos))
        row = math.floor(point.y())
        if not 0 <= row < len(self.items):
            return None
        pixel_s = self.view_box.viewPixelSize()[0] or 1e-3
        span, _part = self.items[row].span_at(point.x(), pixel_s, point.y())
        return span.clip_id if span is not None else None

    # -- dropping animations and files ------------------------------------------------
    def drop_animation(self, name: str, lane: int, time_s: float) -> str | None:
        """Insert library animation `name` for the character of `lane` at `time_s` (project
        seconds) on the body channel its joints call for. The new clip's id, or None (refused,
        with the reason in `message`)."""
        command, why = self.drop_command(name, lane, time_s)
        if command is None:
            self.message.emit(why)
            return None
        if not self.session.push(command):
            return None
        self.message.emit(why)
        return command.clip.id

    def drop_command(self, name: str, lane: int, time_s: float) -> tuple[InsertClip | None, str]:
        target = self.lanes[lane] if 0 <= lane < len(self.lanes) else None
        session = self.session
        return drop_command(
            session.project, session.schedule, session.library, target, name, time_s
        )

    def drop_music(self, name: str, lane: int, time_s: float) -> str | None:
        """Put the music library's piece `name` on the music lane at `time_s`; the new clip's
        id, or None (refused, with the reason in `message`)."""
        from studio.director.music import MusicLibrary

        target = self.lanes[lane] if 0 <= lane < len(self.lanes) else None
        try:
            piece = MusicLibrary.builtin().piece(name)
        except (KeyError, OSError, ValueError) as e:
            self.message.emit(f"There is no music '{name}' in the library ({e})")
            return None
        s = self.session
        command, why = drop_music_command(s.project, s.schedule, target, piece, time_s)
        if command is None:
            self.message.emit(why)
            return None
        if not s.push(command):  # the session says why
            return None
        self.message.emit(why)
        return command.clip.id

    def _drop_place(self, pos: QPointF) -> tuple[int, float]:
        point = self.view_box.mapSceneToView(self.mapToScene(pos.toPoint()))
        return math.floor(point.y()), float(point.x())

    @staticmethod
    def _accepts(mime: QMimeData) -> bool:
        if mime.hasFormat(ANIMATION_MIME) or mime.hasFormat(MUSIC_MIME):
            return True
        suffixes = (*MOTION_SUFFIXES, *AUDIO_SUFFIXES)
        return any(u.toLocalFile().lower().endswith(suffixes) for u in mime.urls())

    def drop_voice(self, take: Path, lane: int, time_s: float) -> bool:
        """A recorded line dropped on a speech lane: asks for it to be aligned there (the
        window runs it in the background); refused, with the reason, on any other lane."""
        target = self.lanes[lane] if 0 <= lane < len(self.lanes) else None
        if target is None or target.kind is not TrackKind.SPEECH or target.character_id is None:
            self.message.emit(f"Drop {take.name} on a character's speech lane")
            return False
        self.voiceDropped.emit(target.character_id, take, max(0.0, time_s))
        return True

    def dragEnterEvent(self, ev: QDragEnterEvent) -> None:
        if self._accepts(ev.mimeData()):
            ev.acceptProposedAction()
        else:
            ev.ignore()

    def dragMoveEvent(self, ev: QDragMoveEvent) -> None:
        if self._accepts(ev.mimeData()):
            ev.acceptProposedAction()
        else:
            ev.ignore()

    def dropEvent(self, ev: QDropEvent) -> None:
        mime = ev.mimeData()
        lane, t = self._drop_place(ev.position())
        if mime.hasFormat(ANIMATION_MIME):
            name = bytes(mime.data(ANIMATION_MIME).data()).decode("utf-8")
            ok = self.drop_animation(name, lane, t) is not None
        elif mime.hasFormat(MUSIC_MIME):
            name = bytes(mime.data(MUSIC_MIME).data()).decode("utf-8")
            ok = self.drop_music(name, lane, t) is not None
        else:
            files = [Path(u.toLocalFile()) for u in mime.urls()]
            takes = [p for p in files if p.name.lower().endswith(AUDIO_SUFFIXES)]
            paths = [p for p in files if p.name.lower().endswith(MOTION_SUFFIXES)]
            ok = all([self.drop_voice(take, lane, t) for take in takes[:1]])
            if paths:
                self.filesDropped.emit(paths)
            ok = ok and bool(takes or paths)
        if ok:
            ev.acceptProposedAction()
        else:
            ev.ignore()

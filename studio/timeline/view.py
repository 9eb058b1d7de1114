"""The timeline widget: the canvas (canvas.py: lanes, ruler, playhead, zoom and pan) and the
gestures that become edits (drag to move or trim, Delete, copy and paste); what is dropped on
the lanes is drops.py's, the timeline's keys and markers timeline_keys.py's.

The view only reads the project. A drag is live on screen (a ghost item) and becomes ONE command
on release: `solve_move` for a move (so related clips follow), a trim for an edge (lane_edits:
the start cuts into the clip, a loop's end keeps whole passes, Alt: the pace; edge_drag.py draws
the pass ticks and lets the playhead give way at edges). The view hands every command to its
`push` callable (the session's).

Shift+drag on empty space draws a rubber band (`band`, in view coordinates) and selects the
clips whose blocks it touches (Ctrl+Shift: adds them to the selection). On a viseme or
expression lane a key's point can be dragged: across in time, up and down in weight (the curve
plots weight 0 at the bottom of the lane's block, 1 at its top); it is previewed on the lane and
becomes one command on release (`key_drag_command`: MoveKey, SetKey, or both in a Macro).
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

from PySide6.QtCore import QPoint, QPointF, QRectF, Qt, Signal
from PySide6.QtGui import (
    QContextMenuEvent,
    QKeyEvent,
)
from PySide6.QtWidgets import QApplication, QMenu, QWidget

from studio.edit import Command, Macro, RemoveClip
from studio.model.content import AnimationContent, GestureContent, SpeechContent
from studio.model.project import Clip
from studio.timeline.canvas import EditTarget
from studio.timeline.drops import ANIMATION_MIME, MUSIC_MIME
from studio.timeline.edge_drag import PassTicks, yield_at_edges
from studio.timeline.items import LaneItem
from studio.timeline.lane_edits import (
    key_drag_command,
    move_command,
    pass_boundaries,
    paste_command,
    trim_command,
)
from studio.timeline.lanes import track_levels
from studio.timeline.timeline_keys import ZOOM_STEP, TimelineKeys

__all__ = ["ANIMATION_MIME", "MUSIC_MIME", "ZOOM_STEP", "EditTarget", "TimelineView"]

SNAP_PX = 6.0


@dataclasses.dataclass
class _Drag:
    clip_ids: list[str]
    part: str
    delta_s: float = 0.0
    snaps: list[float] = dataclasses.field(default_factory=list)
    raw_s: float = 0.0  # where the pointer has gone, before snapping
    mods: Qt.KeyboardModifier | None = None  # as the last move had them
    ticks: list[float] = dataclasses.field(default_factory=list)  # the clip's pass boundaries
    floor_s: float | None = None  # the earliest a cut start can go: the content's first frame


@dataclasses.dataclass
class _KeyDrag:
    track_id: str
    index: int
    row: int
    t_s: float  # where the key was (project seconds)
    weight: float  # and its weight
    delta_s: float = 0.0
    new_weight: float | None = None  # None: unchanged


class TimelineView(TimelineKeys):
    """The multi-track timeline of a session's project, with its editing gestures (its drops:
    drops.py; its keys and markers: timeline_keys.py)."""

    lipsyncRequested = Signal(object)  # list of speech clip ids (a clip's context menu)

    def __init__(self, session: EditTarget, parent: QWidget | None = None) -> None:
        self._drag: _Drag | None = None
        self._key_drag: _KeyDrag | None = None
        self._clipboard: list[tuple[str, Clip]] = []
        super().__init__(session, parent)
        self.setObjectName("timelineView")
        self.setAcceptDrops(True)
        self._guard_playhead()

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

    def _guard_playhead(self) -> None:
        """A press within EDGE_PX of a clip's edge takes the edge even where the playhead
        stands (its line is drawn over the lanes and would take it first)."""
        yield_at_edges(self.playhead, self.edge_at)
        self._ticks = PassTicks(self.palette().highlight().color(), lambda: self._drag is not None)
        self.plot.addItem(self._ticks, ignoreBounds=True)

    def edge_at(self, scene_pos: QPointF) -> tuple[str, str] | None:
        """(clip id, "start" | "end") of the clip edge under `scene_pos`, or None."""
        point = self.view_box.mapSceneToView(scene_pos)
        row = math.floor(point.y())
        if not 0 <= row < len(self.items) or self.items[row].is_header:
            return None
        pixel_s = self.view_box.viewPixelSize()[0] or 1e-3
        span, part = self.items[row].span_at(point.x(), pixel_s, point.y())
        return (span.clip_id, part) if span is not None and part in ("start", "end") else None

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
        if part in ("start", "end"):
            self._drag.ticks = self._pass_boundaries(clip_id, part)
            if part == "start":
                self._drag.snaps += self._drag.ticks  # a start snaps to whole passes too
                self._drag.floor_s = self._first_frame_s(clip_id)
        self._drag.snaps.sort()

    def _pass_boundaries(self, clip_id: str, part: str) -> list[float]:
        """The clip's pass boundaries a drag of edge `part` shows and snaps to, as far as the
        view reaches (ends: some passes beyond it, to grow the loop into)."""
        project, schedule = self.session.project, self.session.schedule
        clip, span = project.clip(clip_id), schedule.clip_ranges.get(clip_id)
        if clip.duration_s is None or span is None:
            return []
        right_s = float(self.view_box.viewRange()[0][1])
        beyond = min(1000, max(2, math.ceil((right_s - span.end_s) / clip.duration_s) + 2))
        return pass_boundaries(project, schedule, clip_id, part, beyond)

    def _first_frame_s(self, clip_id: str) -> float | None:
        """Where the clip would start uncut (None: it has no in-point to cut into)."""
        clip, span = (
            self.session.project.clip(clip_id),
            self.session.schedule.clip_ranges.get(clip_id),
        )
        if span is None or not isinstance(clip.content, AnimationContent | GestureContent):
            return None
        return span.start_s - clip.offset_s

    def update_drag(self, delta_s: float, modifiers: Qt.KeyboardModifier | None = None) -> None:
        """Show the dragged clips `delta_s` seconds from where they were (snapped), with the
        keyboard `modifiers` of the move (default: as the keyboard has them now)."""
        drag = self._drag
        if drag is None:
            return
        drag.mods = QApplication.keyboardModifiers() if modifiers is None else modifiers
        drag.raw_s = float(delta_s)
        drag.delta_s = self._snapped(drag, delta_s)
        schedule = self.session.schedule
        rects = []
        for cid in drag.clip_ids:
            r = schedule.clip_ranges.get(cid)
            row = self._row_of(cid)
            if r is None or row is None:
                continue
            a, b = r.start_s, r.end_s
            if drag.part == "move":
                a, b = a + drag.delta_s, b + drag.delta_s
            elif drag.part == "start":
                a = min(a + drag.delta_s, b - 1e-3)
                if drag.floor_s is not None and not self._pace(drag):
                    a = max(a, drag.floor_s)  # a cut start goes back to the first frame, no more
            else:
                b = max(b + drag.delta_s, a + 1e-3)
            rects.append(QRectF(a, row + 0.1, b - a, 0.8))
        self.ghost.set_rects(rects)
        self._show_ticks(drag, rects[0] if rects else None)

    def _row_of(self, clip_id: str) -> int | None:
        """The row `clip_id`'s block is drawn on: its track's row for its stacked level."""
        track = self.session.project.find_clip(clip_id)[0]
        level = track_levels(self.session.schedule, track).get(clip_id, 0)
        rows = [i for i, lane in enumerate(self.lanes) if lane.track_id == track.id]
        return next((i for i in rows if self.lanes[i].level == level), rows[0] if rows else None)

    @staticmethod
    def _pace(drag: _Drag) -> bool:
        """Alt+drag on an edge changes the pace instead of cutting."""
        mods = drag.mods or Qt.KeyboardModifier.NoModifier
        return drag.part != "move" and bool(mods & Qt.KeyboardModifier.AltModifier)

    def _loop_end(self, drag: _Drag) -> bool:
        """Whether this is a drag of a loop's end (a looping clip's, or any with Shift): it
        keeps whole passes, snapping to their boundaries."""
        if drag.part != "end" or self._pace(drag):
            return False
        mods = drag.mods or Qt.KeyboardModifier.NoModifier
        clip = self.session.project.clip(drag.clip_ids[0])
        return clip.loops > 1 or bool(mods & Qt.KeyboardModifier.ShiftModifier)

    @property
    def pass_ticks(self) -> list[float]:
        """The pass boundaries (project seconds) the ghost of the drag now shows; [] if none."""
        live = self._drag is not None and self._ticks.isVisible()
        return list(self._ticks.times_s) if live else []

    def _show_ticks(self, drag: _Drag | None, ghost: QRectF | None) -> None:
        """Ticks on the ghost where the dragged clip's passes end: edge drags of a clip that
        loops (or of any end with Shift), not a pace drag; hidden otherwise."""
        looping = drag is not None and (
            self._loop_end(drag)
            or (drag.part == "start" and not self._pace(drag) and len(drag.ticks) > 1)
        )
        if drag is None or ghost is None or not looping:
            self._ticks.hide_ticks()
        else:
            self._ticks.show_on(ghost, drag.ticks)

    def _snapped(self, drag: _Drag, delta_s: float) -> float:
        """`delta_s` snapped: a loop's end to the nearest pass boundary (whole passes always);
        other edges and moves to clip edges, words, the playhead and (a start) pass boundaries
        within SNAP_PX pixels, unless Ctrl is held."""
        import bisect

        r = self.session.schedule.clip_ranges.get(drag.clip_ids[0])
        if r is not None and self._loop_end(drag):
            clip = self.session.project.clip(drag.clip_ids[0])
            assert clip.duration_s is not None  # a loop lasts a whole number of passes
            origin_s = r.start_s - clip.offset_s  # where its first pass would begin, uncut
            passes = max(1, round((r.end_s + delta_s - origin_s) / clip.duration_s))
            return origin_s + passes * clip.duration_s - r.end_s
        mods = drag.mods or Qt.KeyboardModifier.NoModifier
        if not drag.snaps or mods & Qt.KeyboardModifier.ControlModifier:
            return delta_s
        tolerance = SNAP_PX * (self.view_box.viewPixelSize()[0] or 0.0)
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
        """Turn the drag into one command and push it (the keyboard `modifiers` of the release;
        default: those of the last move); False if nothing changed or refused, and then the
        reason is in `message`."""
        drag, self._drag = self._drag, None
        self.ghost.set_rects([])
        self._show_ticks(None, None)
        if drag is None:
            return False
        if modifiers is not None or drag.mods is None:
            drag.mods = QApplication.keyboardModifiers() if modifiers is None else modifiers
            drag.delta_s = self._snapped(drag, drag.raw_s) if drag.raw_s else drag.delta_s
        if abs(drag.delta_s) < 1e-9 and abs(drag.raw_s) < 1e-9:
            return False  # a press without a move: no trim was asked for
        command = self._drag_command(drag, drag.mods)
        if command is None:
            return False
        if self.session.push(command):
            return True
        if drag.part != "move":  # what the edit refused, as the status bar says it
            why = getattr(self.session, "last_error", "") or "the trim was refused"
            self.message.emit(f"{drag.clip_ids[0]}: {why}")
        return False

    def _drag_command(self, drag: _Drag, mods: Qt.KeyboardModifier) -> Command | None:
        project = self.session.project
        if drag.part == "move":
            if abs(drag.delta_s) < 1e-9:
                return None
            command, problems = move_command(project, drag.clip_ids, drag.delta_s)
            for problem in problems:
                self.message.emit(problem)
            return command
        shift = bool(mods & Qt.KeyboardModifier.ShiftModifier)
        command, why = trim_command(
            project, drag.clip_ids[0], drag.part, drag.delta_s, shift, self._pace(drag)
        )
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
        elif not self.timeline_key(key, mods):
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

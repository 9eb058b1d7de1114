"""The timeline widget: one lane per track on a pyqtgraph plot, a time ruler, a draggable
playhead, zoom and pan, and the gestures that become edits (drag to move or trim, Delete,
drop an animation from the library).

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
from collections.abc import Iterable
from pathlib import Path
from typing import Any, Protocol

import pyqtgraph as pg
from PySide6.QtCore import QMimeData, QPointF, QRectF, Qt, Signal
from PySide6.QtGui import (
    QBrush,
    QDragEnterEvent,
    QDragMoveEvent,
    QDropEvent,
    QKeyEvent,
    QPalette,
)
from PySide6.QtWidgets import QApplication, QGraphicsRectItem, QWidget

from studio.edit import Command, InsertClip, Macro, RemoveClip
from studio.engine.library import MotionLibrary
from studio.engine.registration import find_conflicts
from studio.model.project import Clip, Project
from studio.model.schedule import Schedule
from studio.timeline.items import (
    LANE_FILL,
    GhostItem,
    LaneItem,
    LinksItem,
    cosmetic_pen,
    palette_colour,
)
from studio.timeline.lanes import (
    Lane,
    LaneContent,
    drop_command,
    header_content,
    key_drag_command,
    lane_content,
    layout_lanes,
    move_command,
    paste_command,
    trim_command,
)

ANIMATION_MIME = "application/x-studio-animation"
MOTION_SUFFIXES = (".bvh", ".wrl", ".x3d", ".gz")
SNAP_PX = 6.0


class EditTarget(Protocol):
    """What the view needs of the session."""

    @property
    def project(self) -> Project: ...
    @property
    def schedule(self) -> Schedule: ...
    @property
    def library(self) -> MotionLibrary: ...
    def push(self, command: Command) -> bool: ...
    def select(self, clip_ids: Iterable[str]) -> None: ...


class TimeAxis(pg.AxisItem):  # type: ignore[misc]
    """The ruler: seconds, or frames when `frame_rate` is set."""

    frame_rate: float | None = None

    def tickStrings(self, values: list[float], scale: float, spacing: float) -> list[str]:
        if self.frame_rate:
            return [f"{round(v * self.frame_rate)}f" for v in values]
        digits = 0 if spacing >= 1 else min(3, math.ceil(-math.log10(spacing)))
        return [f"{v:.{digits}f}s" for v in values]


MIN_VISIBLE_LANES = 16
"""The timeline keeps at least this many lanes readable before it scrolls or zooms."""


class LaneAxis(pg.AxisItem):  # type: ignore[misc]
    """The lane names on the left."""

    def __init__(self, orientation: str) -> None:
        super().__init__(orientation)
        self.labels: list[str] = []

    def tickValues(self, minVal: float, maxVal: float, size: float) -> list[Any]:
        return [(1.0, [i + 0.5 for i in range(len(self.labels))])]

    def tickStrings(self, values: list[float], scale: float, spacing: float) -> list[str]:
        return [self.labels[int(v)] if 0 <= int(v) < len(self.labels) else "" for v in values]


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


class TimelineView(pg.GraphicsView):  # type: ignore[misc]
    """The multi-track timeline of a session's project."""

    message = Signal(str)  # for the status bar
    selectionChanged = Signal(object)  # frozenset of clip ids
    playheadMoved = Signal(float)
    filesDropped = Signal(object)  # list[Path]

    def __init__(self, session: EditTarget, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setObjectName("timelineView")
        self.setToolTip("")
        self.session = session
        self.collapsed: frozenset[str] = frozenset()
        self.selection: frozenset[str] = frozenset()
        self.lanes: list[Lane] = []
        self.items: list[LaneItem] = []
        self.conflicts: dict[str, str] = {}
        self._drag: _Drag | None = None
        self._key_drag: _KeyDrag | None = None
        self._clipboard: list[tuple[str, Clip]] = []
        self.time_axis = TimeAxis("top")
        self.lane_axis = LaneAxis("left")
        self.plot = pg.PlotItem(axisItems={"top": self.time_axis, "left": self.lane_axis})
        self.plot.hideAxis("bottom")
        self.plot.showAxis("top")
        self.plot.setMenuEnabled(False)
        self.plot.hideButtons()
        self.view_box = self.plot.getViewBox()
        self.view_box.invertY(True)
        self.view_box.setMouseEnabled(x=True, y=False)
        self.view_box.disableAutoRange()
        self.setCentralItem(self.plot)
        self.setBackground(palette_colour(QPalette.ColorRole.Base))
        self.ghost = GhostItem()
        self.links = LinksItem()
        self.playhead = pg.InfiniteLine(0.0, 90, movable=True)
        self.playhead.setPen(cosmetic_pen(palette_colour(QPalette.ColorRole.Highlight), 2.0))
        self.playhead.setToolTip("The playhead: drag it to scrub")
        self.playhead.setZValue(20)
        self.playhead.sigDragged.connect(lambda line: self._on_playhead(line.value()))
        self.playhead.sigPositionChangeFinished.connect(
            lambda line: self._on_playhead(line.value())
        )
        self.band = QGraphicsRectItem()  # the rubber band, in view coordinates
        self.band.setPen(cosmetic_pen(palette_colour(QPalette.ColorRole.Highlight), 1.0))
        self.band.setBrush(QBrush(palette_colour(QPalette.ColorRole.Highlight, 60)))
        self.band.setZValue(15)
        self.band.setVisible(False)
        for item in (self.ghost, self.links, self.playhead, self.band):
            self.plot.addItem(item, ignoreBounds=True)
        self.setAcceptDrops(True)
        self.setFocusPolicy(Qt.FocusPolicy.StrongFocus)
        self.rebuild()
        self.zoom_to_fit()

    # -- building what is shown -------------------------------------------------------
    def set_collapsed(self, collapsed: bool) -> None:
        """Show each character as one header row (all its clips on it), or its tracks."""
        ids = frozenset(c.id for c in self.session.project.characters) if collapsed else frozenset()
        if ids != self.collapsed:
            self.collapsed = ids
            self.rebuild()

    def rebuild(self) -> None:
        """Lay the lanes out again and refresh every lane's clips (after any change)."""
        project, schedule = self.session.project, self.session.schedule
        lanes = layout_lanes(project, self.collapsed)
        if lanes != self.lanes:
            for item in self.items:
                self.plot.removeItem(item)
            self.items = []
            for row, lane in enumerate(lanes):
                item = LaneItem(row, LaneContent(), lane.track_id is None)
                item.sigPressed.connect(self._on_pressed)
                item.sigDragStarted.connect(self._on_drag_started)
                item.sigDragged.connect(self.update_drag)
                item.sigDragFinished.connect(self.finish_drag)
                item.sigEmptyClicked.connect(lambda: self.select([]))
                item.sigBand.connect(self._on_band)
                item.sigKeyDragStarted.connect(self._on_key_drag_started)
                item.sigKeyDragged.connect(self.update_key_drag)
                item.sigKeyDragFinished.connect(self.finish_key_drag)
                self.plot.addItem(item, ignoreBounds=True)
                self.items.append(item)
            self.lanes = lanes
            self.lane_axis.labels = [lane.label for lane in lanes]
            self.lane_axis.setWidth(self._label_width())
            self.lane_axis.picture = None
            self.lane_axis.update()
            self.view_box.setLimits(yMin=0, yMax=max(1, len(lanes)))
            self.view_box.setYRange(0, max(1, len(lanes)), padding=0)
            # Lanes stay readable: at least a text line each (up to a screenful of them).
            line = self.fontMetrics().height() + 4
            self.setMinimumHeight(min(len(lanes), MIN_VISIBLE_LANES) * line + 3 * line)
        self._refresh_contents(project, schedule)

    def _label_width(self) -> int:
        metrics = self.fontMetrics()
        widest = max(
            (metrics.horizontalAdvance(label) for label in self.lane_axis.labels), default=40
        )
        return int(widest + metrics.averageCharWidth() * 3)

    def _refresh_contents(self, project: Project, schedule: Schedule) -> None:
        self.conflicts = self._conflict_texts(project, schedule)
        for item, lane in zip(self.items, self.lanes, strict=True):
            if lane.track_id is not None:
                content = lane_content(project, schedule, project.track(lane.track_id))
            elif lane.character_id in self.collapsed:
                content = header_content(project, schedule, lane.character_id or "")
            else:
                content = LaneContent()
            item.conflicts = self.conflicts
            item.selected = self.selection
            item.set_content(content)
        self._refresh_links(project, schedule)

    def _conflict_texts(self, project: Project, schedule: Schedule) -> dict[str, str]:
        texts: dict[str, list[str]] = {}
        for c in find_conflicts(project, self.session.library, schedule):
            joints = ", ".join(c.joints)
            texts.setdefault(c.a, []).append(f"conflicts with {c.b} on {joints}")
            texts.setdefault(c.b, []).append(f"conflicts with {c.a} on {joints}")
        return {
            cid: f"{project.clip(cid).name} ({cid}): " + "; ".join(t) for cid, t in texts.items()
        }

    def _refresh_links(self, project: Project, schedule: Schedule) -> None:
        rows = {lane.track_id: i for i, lane in enumerate(self.lanes) if lane.track_id}
        links = []
        for r in project.relations:
            try:
                ra, rb = schedule.clip_ranges[r.a], schedule.clip_ranges[r.b]
                la, lb = rows[project.find_clip(r.a)[0].id], rows[project.find_clip(r.b)[0].id]
            except KeyError:
                continue
            a = QPointF((ra.start_s + ra.end_s) / 2, la + 0.5)
            b = QPointF((rb.start_s + rb.end_s) / 2, lb + 0.5)
            links.append((a, b, r.relation.value))
        self.links.set_links(links)

    # -- zoom, playhead, selection ----------------------------------------------------
    def zoom_to_fit(self) -> None:
        duration = max(1.0, self.session.schedule.duration_s)
        self.view_box.setXRange(0.0, duration, padding=0.02)

    def set_playhead(self, t_s: float) -> None:
        if abs(self.playhead.value() - t_s) > 1e-9:
            self.playhead.setValue(t_s)

    def _on_playhead(self, t: float) -> None:
        self.playheadMoved.emit(max(0.0, float(t)))

    def select(self, clip_ids: list[str] | frozenset[str]) -> None:
        self.selection = frozenset(clip_ids)
        for item in self.items:
            item.selected = self.selection
            item.update()
        self.selectionChanged.emit(self.selection)

    def _on_pressed(self, item: LaneItem, clip_id: str, modifiers: Any) -> None:
        mods = Qt.KeyboardModifier(modifiers)
        if mods & (Qt.KeyboardModifier.ControlModifier | Qt.KeyboardModifier.ShiftModifier):
            self.select(self.selection ^ {clip_id})
        else:
            self.select([clip_id])

    def clip_tooltip(self, clip_id: str) -> str:
        return self.conflicts.get(clip_id, "")

    def lane_of(self, track: str) -> int:
        return next(i for i, lane in enumerate(self.lanes) if lane.track_id == track)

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

    def clips_in(self, rect: QRectF) -> set[str]:
        """The clips whose blocks intersect `rect` (view coordinates)."""
        t0, t1 = rect.left(), rect.right()
        top, bottom = rect.top(), rect.bottom()
        ids: set[str] = set()
        for item in self.items:
            block_top = item.row + (1 - LANE_FILL) / 2
            if bottom < block_top or top > block_top + LANE_FILL:
                continue
            content = item.content
            for i in content.visible(t0, t1):
                s = content.spans[i]
                if s.start_s <= t1 and s.end_s >= t0:
                    ids.add(s.clip_id)
        return ids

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

    def _drop_place(self, pos: QPointF) -> tuple[int, float]:
        point = self.view_box.mapSceneToView(self.mapToScene(pos.toPoint()))
        return math.floor(point.y()), float(point.x())

    @staticmethod
    def _accepts(mime: QMimeData) -> bool:
        if mime.hasFormat(ANIMATION_MIME):
            return True
        return any(u.toLocalFile().lower().endswith(MOTION_SUFFIXES) for u in mime.urls())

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
        else:
            paths = [
                Path(u.toLocalFile())
                for u in mime.urls()
                if u.toLocalFile().lower().endswith(MOTION_SUFFIXES)
            ]
            self.filesDropped.emit(paths)
            ok = bool(paths)
        if ok:
            ev.acceptProposedAction()
        else:
            ev.ignore()

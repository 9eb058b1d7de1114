"""The timeline's own keys and its markers: arrows nudge the selection, Shift+arrows jump
between markers, M adds one (renamed, moved, removed on the timeline), Ctrl+A selects every
clip, + / = / - zoom about the playhead. studio.ui.shortcuts lists them for Help ▸ Keys.
"""

from __future__ import annotations

from PySide6.QtCore import QPoint, Qt
from PySide6.QtWidgets import QInputDialog, QMenu

from studio.edit import Macro, naming
from studio.edit.markers import (
    AddMarker,
    MoveMarker,
    RemoveMarker,
    RenameMarker,
    marker_after,
    marker_before,
)
from studio.model.project import Project
from studio.timeline.drops import DropTarget
from studio.timeline.lane_edits import move_command
from studio.timeline.markers import MarkerOverlay

ZOOM_STEP = 1.5
"""+ shows this many times less time, - this many times more."""


class TimelineKeys(DropTarget):
    """Keys and markers on the timeline (each edit one undo step)."""

    def timeline_key(self, key: int, mods: Qt.KeyboardModifier) -> bool:
        """The timeline's own keys: arrows nudge the selection (a frame; Alt: a second),
        Shift+arrows jump to the previous / next marker, M adds a marker, Ctrl+A selects every
        clip, + / = / - zoom about the playhead. True when the key was one of them."""
        shift = bool(mods & Qt.KeyboardModifier.ShiftModifier)
        alt = bool(mods & Qt.KeyboardModifier.AltModifier)
        ctrl = bool(mods & Qt.KeyboardModifier.ControlModifier)
        if key in (Qt.Key.Key_Left, Qt.Key.Key_Right) and not ctrl:
            step = -1 if key == Qt.Key.Key_Left else 1
            if shift:
                self.jump_to_marker(step)
            elif alt:
                self.nudge_selection(seconds=float(step))
            else:
                self.nudge_selection(frames=step)
        elif key == Qt.Key.Key_A and ctrl:
            self.select_all()
        elif key == Qt.Key.Key_M and not (ctrl or alt):
            self.add_marker()
        elif key in (Qt.Key.Key_Plus, Qt.Key.Key_Equal) and not ctrl:
            self.zoom_by(1 / ZOOM_STEP)
        elif key in (Qt.Key.Key_Minus, Qt.Key.Key_Underscore) and not ctrl:
            self.zoom_by(ZOOM_STEP)
        else:
            return False
        return True

    def _connect_markers(self, overlay: MarkerOverlay) -> None:
        overlay.renameRequested.connect(lambda mid: self.rename_marker(mid))
        overlay.removeRequested.connect(self.remove_marker)
        overlay.moved.connect(self.move_marker)
        overlay.menuRequested.connect(self._marker_menu)

    def select_all(self) -> frozenset[str]:
        """Ctrl+A: every clip of the project."""
        self.select(frozenset(c.id for _t, c in self.session.project.clips()))
        self.session.select(self.selection)
        return self.selection

    def nudge_selection(self, frames: int = 0, seconds: float = 0.0) -> bool:
        """Move the selected clips `frames` frames plus `seconds` later (earlier if negative),
        as a drag by that much would (related clips follow); one undo step. None goes before 0."""
        ids = sorted(self.selection)
        if not ids:
            self.message.emit("Select clips to nudge them (click, or Ctrl+A)")
            return False
        project, schedule = self.session.project, self.session.schedule
        rate = project.settings.frame_rate or 30.0
        delta_s = frames / rate + seconds
        starts = [r.start_s for i in ids if (r := schedule.clip_ranges.get(i)) is not None]
        if delta_s < 0 and starts:
            delta_s = max(delta_s, -min(starts))
        if abs(delta_s) < 1e-9:
            self.message.emit("The selection already starts at 0 s")
            return False
        command, problems = move_command(project, ids, delta_s)
        for problem in problems:
            self.message.emit(problem)
        if command is None:
            return False
        what = nudged_words(project, ids)
        return self.session.push(Macro(f"Nudge {what} {delta_s:+.2f} s", [command]))

    def add_marker(self, t_s: float | None = None, name: str | None = None) -> str | None:
        """M: a marker at `t_s` (default: the playhead), named M1, M2, ... unless `name`; its
        id, or None if refused."""
        command = AddMarker(self.playhead.value() if t_s is None else t_s, name)
        if not self.session.push(command) or command.marker is None:
            return None
        self.message.emit(f"{command.label} (double-click it to rename)")
        return command.marker.id

    def ask_marker_name(self, current: str) -> str | None:
        """The new name for a marker called `current` (None: cancelled); tests answer it."""
        text, ok = QInputDialog.getText(self, "Rename marker", "Name:", text=current)
        return text if ok else None

    def rename_marker(self, marker_id: str, name: str | None = None) -> bool:
        """Rename a marker to `name`, or to what `ask_marker_name` answers."""
        try:
            current = self.session.project.marker(marker_id).name
        except KeyError:
            return False
        new = self.ask_marker_name(current) if name is None else name
        if new is None or new.strip() == current:
            return False
        return self.session.push(RenameMarker(marker_id, new))

    def remove_marker(self, marker_id: str) -> bool:
        return self.session.push(RemoveMarker(marker_id))

    def move_marker(self, marker_id: str, t_s: float) -> bool:
        try:
            was = self.session.project.marker(marker_id).time_s
        except KeyError:
            return False
        if abs(was - t_s) < 1e-9:
            return False
        return self.session.push(MoveMarker(marker_id, t_s))

    def _marker_menu(self, marker_id: str, at: QPoint) -> None:
        menu = QMenu(self)
        menu.addAction("Rename…", lambda: self.rename_marker(marker_id))
        menu.addAction("Remove", lambda: self.remove_marker(marker_id))
        menu.popup(at)
        self.context_menu = menu

    def jump_to_marker(self, direction: int) -> float | None:
        """Shift+Left / Shift+Right: the playhead to the previous / next marker; its time, or
        None where there is none that way."""
        t = self.playhead.value()
        project = self.session.project
        marker = marker_after(project, t) if direction > 0 else marker_before(project, t)
        if marker is None:
            self.message.emit("No marker " + ("after" if direction > 0 else "before") + " here")
            return None
        self.set_playhead(marker.time_s)
        self.playheadMoved.emit(marker.time_s)
        self.message.emit(f"Marker {marker.name} ({marker.time_s:.2f} s)")
        return marker.time_s


def nudged_words(project: Project, clip_ids: list[str]) -> str:
    """What a nudge moves, for History: "wave (Mary's right arm)", or "3 clips"."""
    if len(clip_ids) != 1:
        return f"{len(clip_ids)} clips"
    track, index = project.find_clip(clip_ids[0])
    return f"{naming.clip_words(track.clips[index])} ({naming.place(track.id)})"

"""What the timeline takes when it is dropped on a lane: library animations and music, recorded
lines (on a speech lane) and motion files (imported wherever they land). While something is
dragged over a lane that would refuse it, the move is ignored (the "can't drop here" cursor) and
the reason is in the status bar before the drop.
"""

from __future__ import annotations

import math
from pathlib import Path

from PySide6.QtCore import QMimeData, QPointF, Signal
from PySide6.QtGui import QDragEnterEvent, QDragMoveEvent, QDropEvent

from studio.edit import InsertClip
from studio.model.kinds import TrackKind
from studio.timeline.canvas import TimelineCanvas
from studio.timeline.lane_edits import drop_command, drop_music_command
from studio.timeline.lanes import Lane

AUDIO_SUFFIXES = (".wav", ".flac", ".ogg")
"""Recorded lines a speech lane takes (studio voice aligns them)."""
ANIMATION_MIME = "application/x-studio-animation"
MUSIC_MIME = "application/x-studio-music"
MOTION_SUFFIXES = (".bvh", ".wrl", ".x3d", ".gz")


class DropTarget(TimelineCanvas):
    """The timeline's lanes as drop targets; `message` says what a drop did or why not."""

    message = Signal(str)  # for the status bar
    filesDropped = Signal(object)  # list[Path]
    voiceDropped = Signal(str, object, float)  # character id, recorded take (Path), time (s)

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

    def drop_refusal(self, mime: QMimeData, lane: int, time_s: float) -> str:
        """Why what `mime` carries, dropped on `lane` at `time_s`, would be refused (as the
        drop itself would say), or "" where it would be taken."""
        target = self.lanes[lane] if 0 <= lane < len(self.lanes) else None
        if mime.hasFormat(ANIMATION_MIME):
            name = bytes(mime.data(ANIMATION_MIME).data()).decode("utf-8")
            command, why = self.drop_command(name, lane, time_s)
            return "" if command is not None else why
        if mime.hasFormat(MUSIC_MIME):
            from studio.director.music import MusicLibrary

            name = bytes(mime.data(MUSIC_MIME).data()).decode("utf-8")
            try:
                piece = MusicLibrary.builtin().piece(name)
            except (KeyError, OSError, ValueError) as e:
                return f"There is no music '{name}' in the library ({e})"
            s = self.session
            music, why = drop_music_command(s.project, s.schedule, target, piece, time_s)
            return "" if music is not None else why
        files = [Path(u.toLocalFile()) for u in mime.urls()]
        if any(f.name.lower().endswith(MOTION_SUFFIXES) for f in files):
            return ""  # motion files are imported, wherever they land
        takes = [f for f in files if f.name.lower().endswith(AUDIO_SUFFIXES)]
        return self._voice_refusal(takes[0], target) if takes else "Nothing here to drop"

    @staticmethod
    def _voice_refusal(take: Path, target: Lane | None) -> str:
        if target is None or target.kind is not TrackKind.SPEECH or target.character_id is None:
            return f"Drop {take.name} on a character's speech lane"
        return ""

    def drop_voice(self, take: Path, lane: int, time_s: float) -> bool:
        """A recorded line dropped on a speech lane: asks for it to be aligned there (the
        window runs it in the background); refused, with the reason, on any other lane."""
        target = self.lanes[lane] if 0 <= lane < len(self.lanes) else None
        why = self._voice_refusal(take, target)
        if why or target is None or target.character_id is None:
            self.message.emit(why)
            return False
        self.voiceDropped.emit(target.character_id, take, max(0.0, time_s))
        return True

    def dragEnterEvent(self, ev: QDragEnterEvent) -> None:
        # Taken for every kind the timeline knows, so that each move says whether the lane
        # under the pointer takes it (dragMoveEvent).
        self._drop_refusals: dict[tuple[int, bytes], str] = {}
        self._drop_said = ""
        if self._accepts(ev.mimeData()):
            ev.acceptProposedAction()
        else:
            ev.ignore()

    def dragMoveEvent(self, ev: QDragMoveEvent) -> None:
        """Over a lane that refuses what is dragged, the "can't drop here" cursor (the move
        ignored) and the reason in the status bar, before the drop; elsewhere, where it goes."""
        mime = ev.mimeData()
        if not self._accepts(mime):
            ev.ignore()
            return
        lane, t = self._drop_place(ev.position())
        refusals = getattr(self, "_drop_refusals", {})
        key = (lane, b"|".join(bytes(mime.data(f).data()) for f in mime.formats()))
        if key not in refusals:  # the lane decides, not the time: once per lane and payload
            refusals[key] = self.drop_refusal(mime, lane, t)
            self._drop_refusals = refusals
        why = refusals[key]
        label = self.lanes[lane].label.strip() if 0 <= lane < len(self.lanes) else ""
        said = why or f"Release to drop on {label or 'this lane'}"
        if said != getattr(self, "_drop_said", ""):
            self._drop_said = said
            self.message.emit(said)
        if why:
            ev.ignore()
        else:
            ev.acceptProposedAction()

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

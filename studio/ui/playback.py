"""Playback with sound: the transport (studio.ui.shortcuts) moving the playhead at the screen's
refresh rate, and the project's speech and music playing through QtMultimedia in step with it.

Each speech clip with an `audio` file (relative to the project file) and each music clip (its
piece's file from the built-in music library) gets a QMediaPlayer with a QAudioOutput. What each
should do at a playhead time is plain arithmetic (`expected`): inside its clip it plays from
the time since the clip started (within the current loop pass); outside it is paused. Players
are started at their clip's start with that offset, paused at its end, moved again whenever the
playhead jumps (a scrub, Home/End, a step) or drifts from the expected position. Sound plays
only at normal speed forwards; shuttling (J/L) and stepping are silent. With an in/out range
(I, O: studio.ui.shuttle) playback loops within it, and the players are moved at each loop. With no audio output
device playback still runs, silently, and `notice` says so once.
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Protocol

from PySide6.QtCore import QObject, QUrl, Signal
from PySide6.QtGui import QGuiApplication

from studio.model.content import MusicContent, SpeechContent
from studio.model.project import Project
from studio.model.schedule import Schedule
from studio.ui.session import Session
from studio.ui.shuttle import Shuttle

if TYPE_CHECKING:
    from studio.director.music import MusicLibrary

DEFAULT_REFRESH_HZ = 60.0
DRIFT_S = 0.2
"""A player further than this from where the playhead says it should be is moved there."""
END_GUARD_S = 0.03
SILENT_NOTICE = "No audio output device: playing without sound"


def tick_interval_ms(refresh_hz: float | None) -> int:
    """The timer's interval for a screen refreshing `refresh_hz` times a second (at least 1 ms)."""
    hz = refresh_hz if refresh_hz and refresh_hz > 1.0 else DEFAULT_REFRESH_HZ
    return max(1, round(1000.0 / hz))


@dataclass(frozen=True)
class AudioClip:
    """A clip that sounds: its file (None: missing), where it sits and one loop pass."""

    clip_id: str
    kind: str  # "speech" or "music"
    file: Path | None
    start_s: float
    end_s: float
    pass_s: float
    fade_s: float = 0.0


@dataclass(frozen=True)
class AudioState:
    """What a clip's player should be doing at a playhead time."""

    playing: bool
    position_s: float
    volume: float = 1.0


def expected(clip: AudioClip, t_s: float, media_s: float = 0.0) -> AudioState:
    """Clip `clip` at playhead `t_s`: playing inside [start, end) from the time since its start
    (modulo one pass for loops), volume ramped over the music's fade; `media_s` the file's
    length where known (a position past it does not play)."""
    if clip.file is None or not clip.start_s <= t_s < clip.end_s:
        return AudioState(False, 0.0, 0.0)
    since = t_s - clip.start_s
    position = since % clip.pass_s if clip.pass_s > 0 else since
    if media_s > 0 and position >= media_s - END_GUARD_S:
        return AudioState(False, position, 0.0)
    volume = 1.0
    if clip.fade_s > 0:
        volume = max(0.0, min(1.0, since / clip.fade_s, (clip.end_s - t_s) / clip.fade_s))
    return AudioState(True, position, volume)


@functools.cache
def _builtin_music() -> MusicLibrary:
    from studio.director.music import MusicLibrary

    return MusicLibrary.builtin()  # writes the pieces' WAVs into the cache the first time


def _music_file(piece: str) -> Path | None:
    try:
        path = Path(_builtin_music().piece(piece).file)
    except (KeyError, ValueError, OSError):
        return None
    return path if path.is_file() else None


def audio_clips(
    project: Project,
    schedule: Schedule,
    project_file: Path | None,
    music_file: Callable[[str], Path | None] = _music_file,
) -> list[AudioClip]:
    """Every speech clip with audio and every music clip, in the project's clip order."""
    out = []
    folder = project_file.parent if project_file is not None else None
    for _track, clip in project.clips():
        span = schedule.clip_ranges.get(clip.id)
        content = clip.content
        if span is None:
            continue
        fade = 0.0
        if isinstance(content, SpeechContent):
            if content.audio is None:
                continue
            path = Path(content.audio)
            if not path.is_absolute():
                path = folder / path if folder is not None else path
            file: Path | None = path if path.is_file() else None
            kind = "speech"
        elif isinstance(content, MusicContent):
            file, kind, fade = music_file(content.piece), "music", content.fade_s
        else:
            continue
        pass_s = span.duration_s / max(clip.loops, 1)
        out.append(AudioClip(clip.id, kind, file, span.start_s, span.end_s, pass_s, fade))
    return out


class AudioPlayer(Protocol):
    """One clip's sound (QtMultimedia here; tests give a fake)."""

    def play(self) -> None: ...
    def pause(self) -> None: ...
    def set_position(self, s: float) -> None: ...
    def position_s(self) -> float: ...
    def duration_s(self) -> float: ...
    def is_playing(self) -> bool: ...
    def set_volume(self, volume: float) -> None: ...
    def release(self) -> None: ...


class QtAudioPlayer:
    """A QMediaPlayer with its own QAudioOutput, on one file."""

    def __init__(self, file: Path, parent: QObject | None = None) -> None:
        from PySide6.QtMultimedia import QAudioOutput, QMediaPlayer

        self.player = QMediaPlayer(parent)
        self.output = QAudioOutput(parent)
        self.player.setAudioOutput(self.output)
        self.player.setSource(QUrl.fromLocalFile(str(file)))

    def play(self) -> None:
        self.player.play()

    def pause(self) -> None:
        self.player.pause()

    def set_position(self, s: float) -> None:
        self.player.setPosition(round(s * 1000))

    def position_s(self) -> float:
        return self.player.position() / 1000.0

    def duration_s(self) -> float:
        return self.player.duration() / 1000.0

    def is_playing(self) -> bool:
        from PySide6.QtMultimedia import QMediaPlayer

        return self.player.playbackState() == QMediaPlayer.PlaybackState.PlayingState

    def set_volume(self, volume: float) -> None:
        self.output.setVolume(volume)

    def release(self) -> None:
        self.player.stop()
        self.player.deleteLater()
        self.output.deleteLater()


PlayerFactory = Callable[[Path, QObject], AudioPlayer]


def has_audio_output() -> bool:
    try:
        from PySide6.QtMultimedia import QMediaDevices
    except ImportError:
        return False
    return bool(QMediaDevices.audioOutputs())


class Playback(Shuttle):
    """The transport with sound. `notice(text)` for the status bar; `playing_changed(bool)`."""

    notice = Signal(str)
    playing_changed = Signal(bool)

    def __init__(
        self,
        session: Session,
        parent: QObject | None = None,
        player_factory: PlayerFactory | None = None,
        music_file: Callable[[str], Path | None] = _music_file,
    ) -> None:
        super().__init__(session, parent)
        screen = QGuiApplication.primaryScreen()
        self.refresh_hz = screen.refreshRate() if screen is not None else DEFAULT_REFRESH_HZ
        self._timer.setInterval(tick_interval_ms(self.refresh_hz))
        self._factory = player_factory
        self._music_file = music_file
        self._silent_said = False
        self._clips: list[AudioClip] | None = None
        self.players: dict[str, AudioPlayer] = {}
        self._ticking = False
        session.playhead_changed.connect(self._on_playhead)
        session.changed.connect(lambda _c: self._forget_clips())
        session.reset.connect(self._forget_clips)

    @property
    def interval_ms(self) -> int:
        return self._timer.interval()

    # -- what sounds -------------------------------------------------------------------
    @property
    def clips(self) -> list[AudioClip]:
        if self._clips is None:
            s = self.session
            self._clips = audio_clips(s.project, s.schedule, s.path, self._music_file)
        return self._clips

    def _forget_clips(self) -> None:
        for player in self.players.values():
            player.release()
        self.players.clear()
        self._clips = None
        if self.playing:
            self.sync(jumped=True)

    def plan(self, t_s: float | None = None) -> dict[str, AudioState]:
        """For playhead time `t_s` (default: the playhead), what each audio clip should do."""
        t = self.session.playhead_s if t_s is None else t_s
        out = {}
        for clip in self.clips:
            player = self.players.get(clip.clip_id)
            out[clip.clip_id] = expected(clip, t, player.duration_s() if player else 0.0)
        return out

    def _player(self, clip: AudioClip) -> AudioPlayer | None:
        player = self.players.get(clip.clip_id)
        if player is None and clip.file is not None:
            factory = self._factory
            if factory is None:
                if not has_audio_output():
                    self._say_silent()
                    return None
                factory = QtAudioPlayer
            player = factory(clip.file, self)
            self.players[clip.clip_id] = player
        return player

    def _say_silent(self) -> None:
        if not self._silent_said:
            self._silent_said = True
            self.notice.emit(SILENT_NOTICE)

    # -- keeping players in step ---------------------------------------------------------
    def sync(self, jumped: bool = False) -> None:
        """Start, pause and move the players to what the playhead says; `jumped`: the playhead
        moved by other than playing (every playing player is moved to its position)."""
        sounding = self.playing and self.speed == 1.0
        for clip in self.clips:
            state = expected(clip, self.session.playhead_s)
            player = self.players.get(clip.clip_id)
            if not (sounding and state.playing):
                if player is not None and player.is_playing():
                    player.pause()
                continue
            player = self._player(clip)
            if player is None:
                continue
            state = expected(clip, self.session.playhead_s, player.duration_s())
            if not state.playing:
                if player.is_playing():
                    player.pause()
                continue
            player.set_volume(state.volume)
            drift = abs(player.position_s() - state.position_s)
            if jumped or not player.is_playing() or drift > DRIFT_S:
                player.set_position(state.position_s)
            if not player.is_playing():
                player.play()

    def play(self, speed: float = 1.0) -> None:
        was = self.playing
        super().play(speed)
        if speed == 1.0:  # open every file now, so each is loaded by its clip's start
            for clip in self.clips:
                self._player(clip)
        self.sync(jumped=True)
        if not was:
            self.playing_changed.emit(True)

    def stop(self) -> None:
        was = self.playing
        super().stop()
        self.sync()
        if was:
            self.playing_changed.emit(False)

    def _tick(self) -> None:
        before = self.session.playhead_s
        self._ticking = True
        try:
            super()._tick()
        finally:
            self._ticking = False
        if (self.session.playhead_s - before) * self.speed < 0:  # looped in the in/out range
            self.sync(jumped=True)

    def _on_playhead(self, _t: float) -> None:
        if self.playing:
            self.sync(jumped=not self._ticking)

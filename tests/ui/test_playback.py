"""Playback: the QTimer moves the playhead while playing and stops on pause; speech and music
players follow the playhead (the sync arithmetic, and fake players for what is done with it).
No audio device is needed: the Qt players are replaced by fakes that record their calls."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest
from pytestqt.qtbot import QtBot

from studio.core.time import TimeExpr
from studio.formats import eml
from studio.model.content import MusicContent, SpeechContent
from studio.model.project import Clip, Project
from studio.ui.playback import (
    SILENT_NOTICE,
    AudioClip,
    Playback,
    audio_clips,
    expected,
    tick_interval_ms,
)
from studio.ui.session import Session
from tests.conftest import EXAMPLES

pytestmark = pytest.mark.gui


class FakePlayer:
    """Records what playback asked of it; its position moves only when it is set."""

    def __init__(self, file: Path, parent: object = None) -> None:
        self.file = file
        self.playing = False
        self.position = 0.0
        self.volume = 1.0
        self.seeks: list[float] = []

    def play(self) -> None:
        self.playing = True

    def pause(self) -> None:
        self.playing = False

    def set_position(self, s: float) -> None:
        self.position = s
        self.seeks.append(s)

    def position_s(self) -> float:
        return self.position

    def duration_s(self) -> float:
        return 0.0

    def is_playing(self) -> bool:
        return self.playing

    def set_volume(self, volume: float) -> None:
        self.volume = volume

    def release(self) -> None:
        self.playing = False


@pytest.fixture
def project_file(tmp_path: Path) -> Path:
    """hello_world with its speech given a WAV and a looping music clip from 1 s."""
    project: Project = eml.read(EXAMPLES / "hello_world.eml").project
    speech = next(c for _, c in project.clips() if isinstance(c.content, SpeechContent))
    speech.content = dataclasses.replace(speech.content, audio="hello.assets/s1.wav")
    project.track("music").clips.append(
        Clip("m1", TimeExpr.at(1.0), MusicContent("calm", fade_s=0.5), duration_s=2.0, loops=2)
    )
    (tmp_path / "hello.assets").mkdir()
    (tmp_path / "hello.assets" / "s1.wav").write_bytes(b"RIFF")
    (tmp_path / "calm.wav").write_bytes(b"RIFF")
    path = tmp_path / "hello.eml"
    eml.write(project, path)
    return path


def _session(path: Path) -> Session:
    return Session(eml.read(path).project, path)


def _playback(session: Session, tmp_path: Path) -> Playback:
    return Playback(
        session,
        player_factory=FakePlayer,
        music_file=lambda name: tmp_path / f"{name}.wav" if name == "calm" else None,
    )


def test_the_timer_follows_the_screen_refresh_rate() -> None:
    assert tick_interval_ms(60.0) == 17
    assert tick_interval_ms(144.0) == 7
    assert tick_interval_ms(0.0) == 17  # unknown: 60 Hz


def test_expected_positions_and_when_a_clip_plays() -> None:
    clip = AudioClip("m", "music", Path("x.wav"), 1.0, 5.0, 2.0, fade_s=0.5)
    assert not expected(clip, 0.9).playing
    assert expected(clip, 1.0) == pytest.approx(expected(clip, 1.0))
    start = expected(clip, 1.0)
    assert start.playing and start.position_s == 0.0 and start.volume == 0.0
    assert expected(clip, 1.25).volume == pytest.approx(0.5)  # fading in
    assert expected(clip, 2.2).position_s == pytest.approx(1.2)
    assert expected(clip, 3.5).position_s == pytest.approx(0.5)  # the second loop pass
    assert expected(clip, 4.75).volume == pytest.approx(0.5)  # fading out
    assert not expected(clip, 5.0).playing
    assert not expected(clip, 2.5, media_s=1.0).playing  # past the file's end
    missing = dataclasses.replace(clip, file=None)
    assert not expected(missing, 2.0).playing


def test_audio_clips_resolve_files_relative_to_the_project(
    project_file: Path, tmp_path: Path
) -> None:
    session = _session(project_file)
    clips = audio_clips(
        session.project, session.schedule, project_file, lambda n: tmp_path / f"{n}.wav"
    )
    by_kind = {c.kind: c for c in clips}
    assert by_kind["speech"].file == tmp_path / "hello.assets" / "s1.wav"
    music = by_kind["music"]
    origin = session.schedule.origin_s  # hello_world's first gesture starts 0.1 s early
    assert by_kind["speech"].start_s == pytest.approx(0.0 - origin)
    assert music.start_s == pytest.approx(1.0 - origin)
    assert (music.end_s - music.start_s, music.pass_s, music.fade_s) == pytest.approx((4, 2, 0.5))


def test_play_advances_the_playhead_and_pause_stops_it(
    qtbot: QtBot, project_file: Path, tmp_path: Path
) -> None:
    session = _session(project_file)
    playback = _playback(session, tmp_path)
    assert 1 <= playback.interval_ms <= 50
    playback.toggle()
    assert playback.playing
    qtbot.waitUntil(lambda: session.playhead_s > 0.1, timeout=3000)
    playback.toggle()
    assert not playback.playing
    stopped = session.playhead_s
    qtbot.wait(100)
    assert session.playhead_s == stopped
    assert not any(p.is_playing() for p in playback.players.values())


def test_players_start_at_their_clips_and_resync_on_scrub(
    qtbot: QtBot, project_file: Path, tmp_path: Path
) -> None:
    session = _session(project_file)
    playback = _playback(session, tmp_path)
    speech_clip = next(c for c in playback.clips if c.kind == "speech")
    m0 = next(c for c in playback.clips if c.kind == "music").start_s
    speech_id = speech_clip.clip_id
    session.set_playhead(speech_clip.start_s + 0.2)
    playback.play()
    speech, music = playback.players[speech_id], playback.players["m1"]
    assert speech.is_playing() and speech.position_s() == pytest.approx(0.2, abs=0.05)
    assert not music.is_playing()  # its clip starts later
    session.set_playhead(m0 + 2.4)  # a scrub while playing: into the music's second pass
    plan = playback.plan()
    assert plan["m1"].playing and plan["m1"].position_s == pytest.approx(0.4)
    assert music.is_playing() and music.position_s() == pytest.approx(0.4, abs=0.05)
    assert not plan[speech_id].playing and not speech.is_playing()
    session.set_playhead(m0 + 0.5)  # back again: the music is moved, not left where it was
    assert music.position_s() == pytest.approx(0.5, abs=0.05)
    playback.stop()
    assert not music.is_playing()
    session.set_playhead(m0 + 1.0)  # scrubbing while paused moves nothing and plays nothing
    assert not music.is_playing() and music.position_s() == pytest.approx(0.5, abs=0.05)


def test_shuttling_is_silent(qtbot: QtBot, project_file: Path, tmp_path: Path) -> None:
    session = _session(project_file)
    playback = _playback(session, tmp_path)
    session.set_playhead(2.0)
    playback.shuttle(-1)
    assert playback.playing
    assert not any(p.is_playing() for p in playback.players.values())
    playback.stop()


def test_with_no_audio_device_playback_runs_silently_and_says_so_once(
    qtbot: QtBot, project_file: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import studio.ui.playback as module

    monkeypatch.setattr(module, "has_audio_output", lambda: False)
    session = _session(project_file)
    playback = Playback(session, music_file=lambda n: tmp_path / "calm.wav")
    notices: list[str] = []
    playback.notice.connect(notices.append)
    playback.play()
    qtbot.waitUntil(lambda: session.playhead_s > 0.05, timeout=3000)
    playback.stop()
    playback.play()
    playback.stop()
    assert notices == [SILENT_NOTICE]
    assert playback.players == {}

"""The sound track of `studio render --video` (issue 19): the project's speech and music mixed
as playback plays them, muxed into the MP4 as AAC by the one-process and the distributed render
alike (ffprobe sees a video and an audio stream, the audio as long as the project to a frame,
the pictures the same), or written as OUT.wav beside the PNG frames where ffmpeg is missing."""

from __future__ import annotations

import json
import shutil
import subprocess
import wave
from pathlib import Path

import numpy as np
import pytest

from studio.cli import main, render_cmd
from studio.core.time import TimeExpr
from studio.director.music import MusicLibrary
from studio.model.content import MusicContent
from studio.model.project import Clip, Project
from studio.model.schedule import resolve
from studio.pipeline.soundtrack import mix_soundtrack, project_soundtrack
from studio.pipeline.spoken import load_spoken
from studio.preview.renderer import PreviewUnavailable, headless_context
from studio.speech.audio_io import read_audio
from studio.speech.project_speech import ProjectSpeech
from tests.conftest import EXAMPLES

FPS = 5.0
SIZE = "64x48"
PROJECT = EXAMPLES / "director.eml"  # four recorded lines over two music pieces, 13.9 s
FFMPEG, FFPROBE = shutil.which("ffmpeg"), shutil.which("ffprobe")
needs_ffmpeg = pytest.mark.skipif(
    FFMPEG is None or FFPROBE is None,
    reason="ffmpeg is not installed (Debian: ffmpeg, in packaging/debian-packages.txt)",
)


@pytest.fixture(scope="module")
def _gl() -> None:
    try:
        headless_context().release()
    except PreviewUnavailable as e:
        pytest.skip(f"no off-screen OpenGL here: {e}")


def _envelope(samples: np.ndarray, rate_hz: int, step_s: float = 0.25) -> np.ndarray:
    n = int(rate_hz * step_s)
    blocks = samples[: samples.size // n * n].reshape(-1, n).astype(np.float64)
    return np.sqrt((blocks**2).mean(axis=1))


def test_music_sounds_from_its_clip_looped_and_faded() -> None:
    p = Project()
    piece = "studio-fast-major"
    p.track("music").clips.append(
        Clip("m", TimeExpr.at(2.0), MusicContent(piece, fade_s=0.5), 3.0, 2)
    )
    schedule = resolve(p)
    track = mix_soundtrack(p, ProjectSpeech(), schedule, Path("x.eml"), 9.0)
    rate = track.rate_hz
    s = track.samples
    assert s.size == 9 * rate and track.sounding == ["m"]
    assert not s[: 2 * rate].any() and not s[8 * rate :].any()  # silent outside the clip
    assert abs(s[2 * rate]) < 0.01 and abs(s[2 * rate : int(2.05 * rate)]).max() < 0.2  # fades in
    file, file_rate = read_audio(MusicLibrary.builtin().piece(piece).file)
    assert file_rate == rate
    middle = slice(int(2.6 * rate), int(4.4 * rate))  # after the fade: the piece as it is
    np.testing.assert_allclose(s[middle], file[middle.start - 2 * rate : middle.stop - 2 * rate])
    again = slice(middle.start + 3 * rate, middle.stop + 3 * rate)  # the second pass
    np.testing.assert_allclose(s[again], s[middle])


def test_without_ffmpeg_a_wav_of_the_sound_lies_beside_the_frames(
    _gl: None,
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
) -> None:
    monkeypatch.setattr(render_cmd.shutil, "which", lambda name: None)
    video = tmp_path / "scene.mp4"
    args = ["render", str(PROJECT), "--video", str(video), "--fps", "5", "--size", SIZE]
    assert main([*args, "--workers", "0"]) == 0
    frames = sorted((tmp_path / "scene_frames").glob("frame_*.png"))
    wav = tmp_path / "scene.wav"
    assert "scene.wav" in capsys.readouterr().err  # the message says where the sound went
    with wave.open(str(wav), "rb") as w:
        length_s = w.getnframes() / w.getframerate()
    assert length_s == pytest.approx(len(frames) / FPS, abs=1e-3)
    samples, rate = read_audio(wav)
    assert _envelope(samples, rate)[:8].min() > 0.01  # "What a wonderful morning!" over music


def _probe(path: Path) -> dict[str, dict[str, str]]:
    run = subprocess.run(
        [str(FFPROBE), "-v", "error", "-show_streams", "-of", "json", str(path)],
        capture_output=True, text=True, check=True,
    )  # fmt: skip
    return {s["codec_type"]: s for s in json.loads(run.stdout)["streams"]}


def _decoded(path: Path, *what: str) -> bytes:
    command = [str(FFMPEG), "-v", "error", "-i", str(path), *what, "-"]
    return subprocess.run(command, capture_output=True, check=True).stdout


@needs_ffmpeg
@pytest.mark.parametrize("workers", ["0", "2"])
def test_the_mp4_carries_the_projects_sound_as_aac(
    _gl: None, tmp_path: Path, workers: str, one_process_mp4: Path
) -> None:
    video = tmp_path / "scene.mp4"
    args = ["render", str(PROJECT), "--video", str(video), "--fps", "5", "--size", SIZE]
    assert main([*args, "--workers", workers]) == 0
    streams = _probe(video)
    assert set(streams) == {"video", "audio"}
    assert streams["audio"]["codec_name"] == "aac"
    _, _, schedule = load_spoken(PROJECT)
    assert float(streams["audio"]["duration"]) == pytest.approx(schedule.duration_s, abs=1 / FPS)
    # The sound is the project's: its loudness over time follows the mixed track's.
    heard = np.frombuffer(_decoded(video, "-f", "s16le", "-ac", "1", "-ar", "22050"), np.int16)
    mixed = project_soundtrack(PROJECT, float(streams["audio"]["duration"]))
    a, b = _envelope(heard / 32768.0, 22050), _envelope(mixed.samples, mixed.rate_hz)
    n = min(a.size, b.size)
    assert n >= 50 and np.corrcoef(a[:n], b[:n])[0, 1] > 0.95
    # The pictures are those of the one-process render, frame for frame.
    raw = ("-f", "rawvideo", "-pix_fmt", "rgb24")
    assert _decoded(video, *raw) == _decoded(one_process_mp4, *raw)


@pytest.fixture(scope="module")
def one_process_mp4(_gl: None, tmp_path_factory: pytest.TempPathFactory) -> Path:
    if FFMPEG is None:
        pytest.skip("ffmpeg is not installed")
    video = tmp_path_factory.mktemp("reference") / "scene.mp4"
    args = ["render", str(PROJECT), "--video", str(video), "--fps", "5", "--size", SIZE]
    assert main([*args, "--workers", "0"]) == 0
    return video

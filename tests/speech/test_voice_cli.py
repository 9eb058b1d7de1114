"""`studio voice` end to end: a recorded take (stereo, 44.1 kHz WAV or FLAC) becomes a line on the
character's speech lane, aligned, lip-synced, saved in EML with its WAV in NAME.assets/; markers
in its text land on the recorded words; a take that cannot be aligned still becomes a line."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import wave
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from studio.speech.audio_io import resample, to_int16
from studio.speech.espeak import EspeakEngine
from studio.speech.synthesis import VoiceSettings
from studio.speech.voice_eval import boundary_error_s, synthesised_take

TEXT = "Hello Tom, the kettle is boiling."


def studio(*args: str) -> subprocess.CompletedProcess[str]:
    env = {k: v for k, v in os.environ.items() if k != "STUDIO_TTS"}
    return subprocess.run(
        [sys.executable, "-m", "studio", *args],
        capture_output=True,
        text=True,
        env=env,
        timeout=120,
    )


def info(path: Path) -> dict[str, Any]:
    run = studio("info", str(path), "--json")
    assert run.returncode == 0, run.stderr
    data: dict[str, Any] = json.loads(run.stdout)
    return data


def _stereo_wav(path: Path, samples: np.ndarray, rate: int) -> None:
    pcm = to_int16(samples)
    with wave.open(str(path), "wb") as w:
        w.setnchannels(2)
        w.setsampwidth(2)
        w.setframerate(rate)
        w.writeframes(np.stack([pcm, pcm // 2], axis=1).tobytes())


@pytest.fixture
def take(engine: EspeakEngine, tmp_path: Path) -> tuple[Path, Any]:
    known = synthesised_take(TEXT, VoiceSettings("en-us", 150, 45))
    path = tmp_path / "take.wav"
    _stereo_wav(path, resample(known.samples, 16000, 44100), 44100)
    return path, known


def test_a_take_becomes_an_aligned_line_with_visemes(tmp_path: Path, take: Any) -> None:
    wav, known = take
    scene = tmp_path / "scene.eml"
    run = studio(
        "voice",
        str(scene),
        "--character",
        "Anna",
        "--audio",
        str(wav),
        "--text",
        TEXT,
        "--at",
        "1.5",
    )
    assert run.returncode == 0, run.stderr
    assert "6 words aligned" in run.stdout
    data = info(scene)
    speech = next(t for t in data["tracks"] if t["id"] == "anna/speech")
    clip = speech["clips"][0]
    assert clip["audio"] == "scene.assets/s1.wav" and clip["start"] == 1.5
    from studio.model.speech_timing import TimedUnit

    found = [TimedUnit(w["text"], w["start"] - 1.5, w["end"] - 1.5) for w in clip["words"]]
    assert boundary_error_s(known.truth.words, found) < 0.05
    visemes = next(t for t in data["tracks"] if t["id"] == "anna/viseme")
    assert len(visemes["keys"]) > 10 and visemes["keys"][0]["time"] >= 1.5
    with wave.open(str(tmp_path / "scene.assets" / "s1.wav"), "rb") as w:
        assert (w.getnchannels(), w.getframerate()) == (1, 22050)
        assert abs(w.getnframes() / 22050 - known.samples.size / 16000) < 0.01
    # `studio speak` leaves the take alone and keeps its timing.
    before = (tmp_path / "scene.assets" / "s1.wav").read_bytes()
    assert studio("speak", str(scene)).returncode == 0
    assert (tmp_path / "scene.assets" / "s1.wav").read_bytes() == before
    again = next(t for t in info(scene)["tracks"] if t["id"] == "anna/speech")["clips"][0]
    assert again["words"] == clip["words"]


def test_a_marker_in_the_text_lands_on_the_recorded_word(tmp_path: Path, take: Any) -> None:
    wav, _ = take
    scene = tmp_path / "scene.eml"
    assert (
        studio(
            "voice", str(scene), "--character", "Anna", "--audio", str(wav), "--text", TEXT
        ).returncode
        == 0
    )
    eml = scene.read_text()
    scene.write_text(eml.replace(">Hello Tom, the kettle", '>Hello Tom, the <tm name="k"/>kettle'))
    clip = next(t for t in info(scene)["tracks"] if t["id"] == "anna/speech")["clips"][0]
    kettle = next(w for w in clip["words"] if w["text"] == "kettle")
    assert clip["marks"]["k"] == pytest.approx(kettle["start"], abs=0.002)


def test_flac_and_a_second_take_go_after_the_first(tmp_path: Path, take: Any) -> None:
    soundfile = pytest.importorskip("soundfile")
    wav, known = take
    flac = tmp_path / "take.flac"
    soundfile.write(str(flac), np.stack([known.samples] * 2, axis=1), 16000)
    scene = tmp_path / "scene.eml"
    for source in (wav, flac):
        run = studio(
            "voice", str(scene), "--character", "Anna", "--audio", str(source), "--text", TEXT
        )
        assert run.returncode == 0, run.stderr
    clips = next(t for t in info(scene)["tracks"] if t["id"] == "anna/speech")["clips"]
    assert clips[1]["start"] == pytest.approx(clips[0]["end"], abs=0.01)


def test_a_take_that_cannot_be_aligned_gets_an_estimate_and_says_so(
    tmp_path: Path, engine: EspeakEngine
) -> None:
    silent = tmp_path / "hum.wav"
    tone = 0.3 * np.sin(2 * np.pi * 220 * np.arange(32000) / 16000)
    _stereo_wav(silent, tone.astype(np.float32), 16000)
    scene = tmp_path / "scene.eml"
    run = studio("voice", str(scene), "--character", "Anna", "--audio", str(silent), "--text", TEXT)
    assert run.returncode == 0, run.stderr
    assert "could not be aligned" in run.stderr and "drag them" in run.stderr
    clip = next(t for t in info(scene)["tracks"] if t["id"] == "anna/speech")["clips"][0]
    assert [w["text"] for w in clip["words"]][-1] == "boiling."


def test_a_file_that_is_not_sound_is_an_input_error(tmp_path: Path) -> None:
    junk = tmp_path / "take.wav"
    junk.write_text("not audio")
    run = studio("voice", str(tmp_path / "s.eml"), "--character", "Anna", "--audio", str(junk))
    assert run.returncode == 2 and "Traceback" not in run.stderr
    assert "take.wav" in run.stderr


def test_lipsync_files_come_in_through_studio_voice(tmp_path: Path) -> None:
    tsv = tmp_path / "hi.tsv"
    tsv.write_text("0.00\tX\n0.10\tD\n0.30\tA\n0.40\tX\n0.50\tX\n")
    scene = tmp_path / "scene.eml"
    run = studio("voice", str(scene), "--character", "Anna", "--lipsync", str(tsv))
    assert run.returncode == 0, run.stderr
    keys = next(t for t in info(scene)["tracks"] if t["id"] == "anna/viseme")["keys"]
    assert {k["viseme"] for k in keys} == {"a"}

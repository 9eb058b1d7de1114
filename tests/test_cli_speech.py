"""Speech from the command line: `studio speak` synthesises, writes WAVs and lip-syncs; `studio
info` then lists real word, marker and viseme times; with no TTS engine nothing crashes."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import wave
from pathlib import Path

import pytest

from tests.conftest import EXAMPLES


def studio(*args: str, env: dict[str, str] | None = None) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "studio", *args],
        capture_output=True,
        text=True,
        timeout=120,
        env={**os.environ, **(env or {})},
    )


@pytest.fixture
def hello(tmp_path: Path) -> Path:
    path = tmp_path / "hello.eml"
    shutil.copy(EXAMPLES / "hello_world.eml", path)
    return path


def _tracks(path: Path, env: dict[str, str] | None = None) -> tuple[dict[str, dict], dict]:  # type: ignore[type-arg]
    run = studio("info", "--json", str(path), env=env)
    assert run.returncode == 0, run.stderr
    info = json.loads(run.stdout)
    return {t["id"]: t for t in info["tracks"]}, info


def test_the_paper_example_speaks_and_t2_lands_on_world(hello: Path) -> None:
    run = studio("speak", str(hello))
    assert run.returncode == 0, run.stderr
    tracks, info = _tracks(hello)
    (voice,) = tracks["actor/speech"]["clips"]
    hello_w, world = voice["words"]
    assert (hello_w["text"], world["text"]) == ("Hello", "world!")
    assert voice["marks"]["t2"] == pytest.approx(world["start"], abs=0.08)  # within a phoneme
    g1, g2 = tracks["actor/gesture"]["clips"]
    assert g2["start"] == pytest.approx(voice["marks"]["t2"])
    assert voice["start"] - g1["start"] == pytest.approx(0.1)  # 0.1 s before "Hello" starts
    wav = hello.parent / voice["audio"]
    with wave.open(str(wav)) as w:
        seconds = w.getnframes() / w.getframerate()
    assert seconds == pytest.approx(voice["end"] - voice["start"], abs=0.02)
    keys = tracks["actor/viseme"]["keys"]
    assert keys and all(voice["start"] <= k["time"] <= voice["end"] for k in keys)
    assert [k["time"] for k in keys] == sorted(k["time"] for k in keys)
    assert {k["viseme"] for k in keys} <= {"a", "i", "o"}
    assert not any("estimated" in w for w in info["warnings"])


def test_speaking_twice_gives_the_same_file(hello: Path) -> None:
    assert studio("speak", str(hello)).returncode == 0
    first = hello.read_bytes()
    assert studio("speak", str(hello)).returncode == 0
    assert hello.read_bytes() == first


def test_without_a_tts_engine_timings_come_from_the_dictionary(hello: Path) -> None:
    env = {"STUDIO_TTS": "none"}
    run = studio("speak", str(hello), env=env)
    assert run.returncode == 0, run.stderr
    assert "no TTS engine" in run.stderr
    tracks, info = _tracks(hello, env)
    (voice,) = tracks["actor/speech"]["clips"]
    assert [w["text"] for w in voice["words"]] == ["Hello", "world!"]
    assert voice["audio"] is None
    assert tracks["actor/viseme"]["keys"]  # lip-sync from dictionary phonemes
    assert any("no TTS engine" in w for w in info["warnings"])


def test_speak_lip_syncs_every_line_of_every_speaker(tmp_path: Path) -> None:
    out = tmp_path / "talk.eml"
    text = 'Mary said "Good morning, John!" happily. John said "I am so sad today." sadly.'
    assert studio("compose", text, "-o", str(out), "--no-speech").returncode == 0
    assert studio("speak", str(out)).returncode == 0
    tracks, _ = _tracks(out)
    for who in ("mary", "john"):
        (line,) = tracks[f"{who}/speech"]["clips"]
        keys = tracks[f"{who}/viseme"]["keys"]
        assert keys and all(line["start"] <= k["time"] <= line["end"] for k in keys)
    first = out.read_bytes()
    assert studio("speak", str(out)).returncode == 0  # speaking again replaces, never loses
    assert out.read_bytes() == first


def test_a_line_spoken_shorter_leaves_none_of_its_old_mouth_shapes(tmp_path: Path) -> None:
    out = tmp_path / "talk.eml"
    long_line = "Good morning, John! How are you today, my dear old friend?"
    assert studio("compose", f'Mary said "{long_line}"', "-o", str(out)).returncode == 0
    assert studio("speak", str(out)).returncode == 0
    tracks, _ = _tracks(out)
    (line,) = tracks["mary/speech"]["clips"]
    old_end = line["end"]
    text = out.read_text("utf-8").replace(long_line, "Hi.")
    out.write_text(text, "utf-8")
    assert studio("speak", str(out)).returncode == 0
    tracks, _ = _tracks(out)
    (line,) = tracks["mary/speech"]["clips"]
    keys = tracks["mary/viseme"]["keys"]
    assert line["end"] < old_end - 1.0  # the line is now much shorter
    assert keys and max(k["time"] for k in keys) <= line["end"] + 1e-6

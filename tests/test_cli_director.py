"""`studio direct` writes the camera, light and music tracks, and `studio info` lists each clip
with the rule behind it (SPEC.md)."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from tests.conftest import EXAMPLES
from tests.test_cli_speech import studio


def test_direct_the_paper_example_for_joy(tmp_path: Path) -> None:
    path = tmp_path / "hello.eml"
    shutil.copy(EXAMPLES / "hello_world.eml", path)
    run = studio("direct", str(path))
    assert run.returncode == 0, run.stderr
    info = json.loads(studio("info", "--json", str(path)).stdout)
    tracks = {t["id"]: t for t in info["tracks"]}
    shots = tracks["camera"]["clips"]
    assert shots and all(s["target"] == "actor" for s in shots)
    assert all(s["rule"] and s["shot"] and s["angle"] == "eye" for s in shots)
    assert "joy" in shots[0]["rule"]  # joy from "Hello" on: a closer shot, the paper says
    lights = tracks["light"]["clips"]
    assert {li["role"] for li in lights} == {"key", "fill", "back"}
    key = next(li for li in lights if li["role"] == "key")
    r, g, b = key["color"]
    assert r > b and g > b  # joy turns the key light towards yellow
    (music,) = tracks["music"]["clips"]
    assert music["valence"] == "positive" and music["tempo_bpm"] > 110
    assert tracks["camera"]["character"] is None


def test_direct_is_undoable_as_a_file_backup(tmp_path: Path) -> None:
    path = tmp_path / "walk.eml"
    shutil.copy(EXAMPLES / "walk_and_wave.eml", path)
    before = path.read_bytes()
    assert studio("direct", str(path)).returncode == 0
    assert (tmp_path / "walk.eml~").read_bytes() == before


@pytest.mark.parametrize("name", ["hello_world.eml", "walk_and_wave.eml"])
def test_direct_twice_gives_the_same_file(tmp_path: Path, name: str) -> None:
    path = tmp_path / name
    shutil.copy(EXAMPLES / name, path)
    assert studio("direct", str(path)).returncode == 0
    first = path.read_bytes()
    assert studio("direct", str(path)).returncode == 0
    assert path.read_bytes() == first

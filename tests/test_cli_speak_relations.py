"""`studio compose --no-speech` lays lines out on estimated lengths; `studio speak` then keeps
every relation on the real ones, so `studio info` reports them all holding, and speaking again
gives the same file. Composing with speech is not changed by it."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest

from studio.core.time import TimeRange
from studio.model.allen import relation_between


def studio(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "studio", *args],
        capture_output=True,
        text=True,
        timeout=120,
        env=dict(os.environ),
    )


def info(path: Path) -> dict[str, Any]:
    run = studio("info", "--json", str(path))
    assert run.returncode == 0, run.stderr
    out: dict[str, Any] = json.loads(run.stdout)
    return out


def not_holding(summary: dict[str, Any]) -> list[str]:
    """The relations of `studio info --json` whose clips, as it lists them, stand otherwise."""
    spans = {
        c["id"]: TimeRange(c["start"], c["end"] - c["start"])
        for t in summary["tracks"]
        for c in t.get("clips", [])
    }
    return [
        f"{r['a']} {r['relation']} {r['b']}"
        for r in summary["relations"]
        if relation_between(spans[r["a"]], spans[r["b"]]).value != r["relation"]
    ]


def composed(tmp_path: Path, text: str, *flags: str) -> Path:
    path = tmp_path / "scene.eml"
    run = studio("compose", text, "-o", str(path), *flags)
    assert run.returncode == 0, run.stderr
    return path


SENTENCES = {
    # Each relation breaks on the real lengths if nothing keeps it (eSpeak says letters quicker
    # than the estimate, numbers slower).
    "during": 'John waved while he said "A. B. C. D. E. F."',
    "started_by": 'John waved while he said "I have 1234567 apples".',
    "meets": 'John said "Hello there, how are you today?" then he waved. Mary bowed.',
    "finished_by": 'John waved until he said "Goodbye everyone".',
    "dialogue": 'John said "Hello Mary" and Mary said "Hello John, how nice to see you". John waved.',
    "contains": 'John said "I have 1234567 apples" while he walked.',
}


@pytest.mark.parametrize("case", list(SENTENCES))
def test_speaking_a_scene_composed_without_speech_keeps_its_relations(
    tmp_path: Path, case: str
) -> None:
    path = composed(tmp_path, SENTENCES[case], "--no-speech")
    run = studio("speak", str(path))
    assert run.returncode == 0, run.stderr
    summary = info(path)
    assert summary["relations"]
    assert not_holding(summary) == []
    assert not [w for w in summary["warnings"] if "relation" in w]
    first = path.read_bytes()
    again = studio("speak", str(path))
    assert again.returncode == 0, again.stderr
    assert "to keep the relations" not in again.stdout
    assert path.read_bytes() == first


def test_speak_says_which_clips_it_moved(tmp_path: Path) -> None:
    path = composed(
        tmp_path, 'John said "Hello there, how are you today?" then he waved.', "--no-speech"
    )
    before = info(path)
    assert any("'s1 meets c1' does not hold" in w for w in before["warnings"])
    run = studio("speak", str(path))
    assert run.returncode == 0, run.stderr
    assert run.stdout.rstrip().endswith("; to keep the relations moved c1")
    tracks = {t["id"]: t for t in info(path)["tracks"]}
    (line,) = tracks["john/speech"]["clips"]
    (wave,) = tracks["john/right_arm"]["clips"]
    assert wave["start"] == line["end"]  # the wave starts as the line ends
    assert tracks["john/viseme"]["keys"]  # and the line is lip-synced where it is


def test_a_walk_over_a_longer_line_takes_more_steps(tmp_path: Path) -> None:
    path = composed(tmp_path, SENTENCES["contains"], "--no-speech")
    assert studio("speak", str(path)).returncode == 0
    tracks = {t["id"]: t for t in info(path)["tracks"]}
    (walk,) = tracks["john/lower_body"]["clips"]
    (line,) = tracks["john/speech"]["clips"]
    assert walk["start"] < line["start"] and line["end"] < walk["end"]
    assert walk["loops"] > 2 and walk["speed"] == pytest.approx(1.0, abs=0.15)


def test_composing_with_speech_already_holds_so_speaking_changes_nothing(tmp_path: Path) -> None:
    path = composed(tmp_path, SENTENCES["meets"])
    first = path.read_bytes()
    run = studio("speak", str(path))
    assert run.returncode == 0, run.stderr
    assert "to keep the relations" not in run.stdout
    assert path.read_bytes() == first


def test_a_relation_no_edit_can_keep_is_a_warning(tmp_path: Path) -> None:
    path = tmp_path / "two.eml"
    path.write_text(
        '<eml><character id="john"/><character id="mary"/><timeline>'
        '<track kind="speech" character="john"><voice-text id="s1" time="0">Good morning to'
        " you all, my friends</voice-text></track>"
        '<track kind="speech" character="mary"><voice-text id="s2" time="0">Hi</voice-text>'
        '</track></timeline><relations><relation a="s1" b="s2" type="equals"/></relations></eml>'
    )
    run = studio("speak", str(path))
    assert run.returncode == 0, run.stderr
    assert "warning: 's1 equals s2' cannot hold: s2 lasts as long as its content" in run.stderr
    assert '<relation a="s1" b="s2" type="equals"/>' in path.read_text()  # kept, not dropped

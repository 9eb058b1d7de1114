"""BML 1.0: speech with sync ids, gestures with strokes tied to them, head nods, posture."""

from __future__ import annotations

from pathlib import Path

import pytest
from lxml import etree

from studio.cli import main
from tests.formats.test_vrml_export import EXAMPLES, composed_project

NS = {"b": "http://www.bml-initiative.org/bml/bml-1.0"}


def test_hello_world_speech_has_its_marker_and_the_beat_strikes_on_it(tmp_path: Path) -> None:
    out = tmp_path / "h.bml"
    assert (
        main(
            [
                "export",
                str(EXAMPLES / "hello_world.eml"),
                "--vrml",
                str(tmp_path / "h.wrl"),
                "--bml",
                str(out),
            ]
        )
        == 0
    )
    root = etree.parse(str(out)).getroot()
    speech = root.find("b:speech", NS)
    assert speech is not None and speech.find("b:text/b:sync", NS).get("id") == "t2"
    strokes = [g.get("stroke") for g in root.findall("b:gesture", NS)]
    assert "s1:t2+0.1" in strokes
    assert root.find("b:faceLexeme", NS).get("lexeme") == "RAISE_MOUTH_CORNERS"


def test_a_target_that_cannot_play_a_behaviour_is_warned_and_it_is_left_out(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    project = composed_project(tmp_path)
    out = tmp_path / "c.bml"
    args = ["export", str(project), "--vrml", str(tmp_path / "c.wrl"), "--bml", str(out)]
    assert main([*args, "--bml-target", "smartbody"]) == 0
    root = etree.parse(str(out)).getroot()
    blocks = root.findall("b:bml", NS)
    assert [b.get("characterId") for b in blocks] == ["john", "mary"]
    assert blocks[1].find("b:head", NS).get("lexeme") == "NOD"
    assert "walk c1 (no BML 1.0 behaviour)" in capsys.readouterr().err

"""`studio export --rhubarb`: one speaker's mouth shapes as Rhubarb Lip Sync writes them (TSV,
or JSON by the name), read back by the studio's Rhubarb reader to the same cues."""

from __future__ import annotations

import shutil
from pathlib import Path

from studio.cli import main
from studio.formats.lipsync.rhubarb import read
from tests.conftest import EXAMPLES

RHUBARB_SHAPES = set("ABCDEFGHX")


def test_the_rhubarb_export_in_tsv_and_json_holds_the_same_mouth_cues(tmp_path: Path) -> None:
    shutil.copy(EXAMPLES / "dialogue.eml", tmp_path / "dialogue.eml")
    shutil.copytree(EXAMPLES / "dialogue.assets", tmp_path / "dialogue.assets")
    project = tmp_path / "dialogue.eml"
    tsv, json = tmp_path / "mary.tsv", tmp_path / "mary.json"
    assert main(["export", str(project), "--rhubarb", str(tsv)]) == 0
    assert main(["export", str(project), "--rhubarb", str(json)]) == 0
    from_tsv, from_json = read(tsv), read(json)
    assert len(from_tsv) > 10
    assert [(round(c.start_s, 2), c.mouth) for c in from_tsv] == [
        (round(c.start_s, 2), c.mouth) for c in from_json
    ]
    starts = [c.start_s for c in from_tsv]
    assert starts == sorted(starts) and starts[0] == 0.0
    assert {c.mouth for c in from_tsv} <= RHUBARB_SHAPES
    assert len({c.mouth for c in from_tsv}) >= 4  # the mouth moves through several shapes

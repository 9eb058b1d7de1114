"""Every EML version the studio has written opens in this one: one file of each version is
kept here (v1.eml as the version-1 writer wrote it, taken from the history of
projects_example/walk_and_wave.eml; v2.eml written by this studio), and each must load, play
what it says and save again in the current version."""

from __future__ import annotations

import re
from pathlib import Path

import pytest
from lxml import etree

from studio.core.errors import InputError
from studio.formats import eml
from studio.formats.eml.versions import FIRST_VERSION, SCHEMA_VERSION, UPGRADES, upgrade
from studio.model.content import AnimationContent
from studio.model.project import Project
from studio.model.schedule import resolve
from studio.speech.recorded import recorded_timing

HERE = Path(__file__).parent
FILES = sorted(HERE.glob("v*.eml"), key=lambda p: int(p.stem[1:]))
EXAMPLES = Path(__file__).parents[3] / "projects_example"


def _version_written(path: Path) -> int:
    found = re.search(rb'<eml version="(\d+)"', path.read_bytes())
    assert found, f"{path.name} does not say its version"
    return int(found.group(1))


def test_there_is_a_file_of_every_version() -> None:
    assert [_version_written(p) for p in FILES] == list(range(FIRST_VERSION, SCHEMA_VERSION + 1))
    assert [p.name for p in FILES] == [f"v{n}.eml" for n in range(1, SCHEMA_VERSION + 1)]


def test_one_upgrade_step_per_older_version() -> None:
    assert [step.from_version for step in UPGRADES] == list(range(FIRST_VERSION, SCHEMA_VERSION))


def _walk_and_wave(project: Project) -> None:
    """What the version-1 file shows: John walks four steps while he waves twice, joyfully."""
    walk = project.clip("c1")
    wave = project.clip("c2")
    assert isinstance(walk.content, AnimationContent) and walk.content.animation == "walk"
    assert (walk.loops, walk.duration_s) == (4, 1.2)
    assert isinstance(wave.content, AnimationContent) and wave.content.animation == "wave"
    assert [(r.a, r.b, r.relation.value) for r in project.relations] == [("c2", "c1", "during")]
    assert project.registration["walk"] == {"r_elbow": 1, "r_shoulder": 1, "r_wrist": 1}
    spans = resolve(project).clip_ranges
    assert (spans["c1"].start_s, spans["c1"].end_s) == pytest.approx((0.0, 4.8))
    assert (spans["c2"].start_s, spans["c2"].end_s) == pytest.approx((1.0, 4.0))
    assert len(project.track("john/expression").keys) == 1
    assert project.track("camera").clips[0].id == "cam1"


@pytest.mark.parametrize("path", FILES, ids=lambda p: p.stem)
def test_each_version_opens_and_saves_as_the_current_one(path: Path) -> None:
    project = eml.read(path).project
    _walk_and_wave(project)
    saved = eml.to_bytes(project)
    assert f'<eml version="{SCHEMA_VERSION}">'.encode() in saved
    assert eml.to_bytes(eml.read_bytes(saved).project) == saved


def test_version_2_keeps_the_turn_the_prop_heading_and_the_recorded_take() -> None:
    project = eml.read(HERE / "v2.eml").project
    turn = project.clip("c3").content
    assert isinstance(turn, AnimationContent) and turn.turn_deg == 180.0
    assert project.props[0].heading_deg == 180.0
    found = recorded_timing(project, project.clip("s1"))
    assert found is not None
    timing, warnings = found
    assert [w.text for w in timing.words] == ["Hello", "there"] and not warnings
    assert timing.duration_s == pytest.approx(0.9)


def test_a_file_without_a_version_is_version_1_and_is_upgraded() -> None:
    root = etree.fromstring((EXAMPLES / "hello_world.eml").read_bytes())
    assert root.get("version") is None
    assert upgrade(root) == 1
    assert root.get("version") == str(SCHEMA_VERSION)
    assert eml.read(EXAMPLES / "hello_world.eml").project.clips()


def test_a_newer_file_is_refused_not_upgraded() -> None:
    newer = SCHEMA_VERSION + 1
    root = etree.fromstring(f'<eml version="{newer}"/>'.encode())
    assert upgrade(root) == newer and root.get("version") == str(newer)
    with pytest.raises(InputError, match="newer studio"):
        eml.read_bytes(f'<eml version="{newer}"/>'.encode())

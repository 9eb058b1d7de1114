"""EML's `clipBegin` on a clip (its in-point, `Clip.offset_s`): written only when a clip is
cut, read back exactly, checked (inside one pass; only on animations and gesture keys)."""

from __future__ import annotations

from pathlib import Path

import pytest

from studio.core.errors import InputError
from studio.core.time import TimeExpr
from studio.formats import eml
from studio.formats.eml.writer import to_bytes
from studio.model.content import AnimationContent, CameraShotContent
from studio.model.project import Character, Clip, Project, character_tracks


def _project(offset_s: float) -> Project:
    p = Project(title="Cut")
    p.insert_character(0, Character("john", "John"), character_tracks("john"))
    walk = Clip("c1", TimeExpr.at(1.4), AnimationContent("walk"), 1.1, 3)
    walk.offset_s = offset_s
    p.track("john/lower_body").clips.append(walk)
    return p


def test_a_cut_clip_round_trips_and_an_uncut_one_is_written_as_before(tmp_path: Path) -> None:
    cut = to_bytes(_project(0.4))
    assert b'clipBegin="0.4s"' in cut
    assert b"clipBegin" not in to_bytes(_project(0.0))
    path = tmp_path / "cut.eml"
    path.write_bytes(cut)
    result = eml.read(path)
    assert result.project.clip("c1").offset_s == pytest.approx(0.4)
    assert to_bytes(result.project) == cut


def _problems(tmp_path: Path, attribute: str, element: str = '<animation name="walk"') -> list[str]:
    """The problem lines of the walk project with `attribute` put on its `element`."""
    path = tmp_path / "bad.eml"
    text = to_bytes(_project(0.0)).decode()
    assert element in text
    path.write_text(text.replace(element, f"{element} {attribute}", 1))
    with pytest.raises(InputError) as caught:
        eml.read(path)
    return caught.value.lines()


@pytest.mark.parametrize("value", ["1.1s", "2s"])
def test_an_in_point_outside_the_first_pass_is_an_error_with_its_place(
    tmp_path: Path, value: str
) -> None:
    (line,) = _problems(tmp_path, f'clipBegin="{value}"')
    assert line.startswith(f"{tmp_path / 'bad.eml'}:") and "less than one pass" in line, line


def test_a_shot_has_no_in_point(tmp_path: Path) -> None:
    (project := _project(0.0)).track("camera").clips.append(
        Clip("cam1", TimeExpr.at(0.0), CameraShotContent("john"), 2.0)
    )
    path = tmp_path / "shot.eml"
    text = to_bytes(project).decode().replace("<shot ", '<shot clipBegin="0.5s" ', 1)
    path.write_text(text)
    with pytest.raises(InputError) as caught:
        eml.read(path)
    assert "clipBegin" in caught.value.lines()[0]

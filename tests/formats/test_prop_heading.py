"""A prop's heading on disk and in the exported worlds: saved as `heading` on <prop> (left out at
0, so existing files save unchanged), refused at its line:col when out of range, and written as
the rotation of the prop's Transform that tovrmlx3d reads without a word."""

from __future__ import annotations

import math
import re
import shutil
from pathlib import Path

import numpy as np
import pytest

from studio.cli import main
from studio.core.time import TimeExpr
from studio.edit import AddCharacter, AddProp, InsertClip, Macro
from studio.engine import quaternion as quat
from studio.formats import eml
from studio.formats.eml.writer import to_bytes
from studio.formats.xml_source import parse_bytes
from studio.model.content import AnimationContent
from studio.model.kinds import PropClass
from studio.model.project import Character, Clip, Project, Prop
from tests.conftest import EXAMPLES

CANONICAL = ("director", "walk_and_wave")
"""The examples the studio wrote itself, which load and save to the very same bytes."""


def turned_table_project(heading_deg: float = 90.0) -> Project:
    p = Project(title="Turned table")
    Macro(
        "stage",
        [
            AddCharacter(Character("john", "John")),
            AddProp(Prop("table1", "table", PropClass.BIG, "table", (0.0, 0.0, 2.0), heading_deg)),
            InsertClip(
                "john/whole_body", Clip("c1", TimeExpr.at(0), AnimationContent("wave"), 1.5)
            ),
        ],
    ).do(p)
    return p


def test_a_heading_is_saved_on_the_prop_and_read_back() -> None:
    first = to_bytes(turned_table_project(-37.5))
    assert re.search(rb'<prop id="table1"[^>]* heading="-37.5"/>', first)
    loaded = eml.read_bytes(first, "turned.eml")
    assert eml.warnings_of(loaded) == []
    assert loaded.project.prop("table1").heading_deg == -37.5
    assert to_bytes(loaded.project) == first
    assert eml.schema_problems(parse_bytes(first, "turned.eml")) == []


def test_a_prop_facing_plus_z_writes_no_heading() -> None:
    assert b"heading" not in to_bytes(turned_table_project(0.0))


@pytest.mark.parametrize("name", sorted(p.stem for p in EXAMPLES.glob("*.eml")))
def test_examples_save_without_a_prop_heading_and_the_canonical_ones_unchanged(name: str) -> None:
    path = EXAMPLES / f"{name}.eml"
    saved = to_bytes(eml.read(path).project)
    assert not re.search(rb"<prop [^>]*heading=", saved)
    if name in CANONICAL:
        assert saved == path.read_bytes()


def test_the_schema_accepts_a_prop_heading_and_nothing_else_new() -> None:
    good = b'<eml><prop id="c" kind="chair" class="big" heading="180"/></eml>'
    assert eml.schema_problems(parse_bytes(good, "good.eml")) == []
    bad = b'<eml><prop id="c" kind="chair" class="big" heading="north"/></eml>'
    assert eml.schema_problems(parse_bytes(bad, "bad.eml"))


@pytest.mark.parametrize(
    ("value", "words"),
    [("400", "'heading' = 400 is out of range"), ("north", "'heading' must be a number")],
)
def test_a_bad_heading_is_refused_at_its_line_and_column_by_studio_validate(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], value: str, words: str
) -> None:
    path = tmp_path / "bad.eml"
    path.write_text(
        "<eml>\n"
        '  <character id="john"/>\n'
        f'  <prop id="chair1" kind="chair" class="big" heading="{value}"/>\n'
        "</eml>\n",
        "utf-8",
    )
    assert main(["validate", str(path)]) == 2
    err = capsys.readouterr().err
    column = len('  <prop id="chair1" kind="chair" class="big" ') + 1
    assert f"{path}:3:{column}: " in err and words in err
    assert "Traceback" not in err


def _export(project: Project, folder: Path) -> tuple[str, str, Path, Path]:
    src, wrl, x3d = folder / "p.eml", folder / "p.wrl", folder / "p.x3d"
    eml.write(project, src)
    assert main(["export", str(src), "--vrml", str(wrl), "--x3d", str(x3d)]) == 0
    return wrl.read_text("utf-8"), x3d.read_text("utf-8"), wrl, x3d


def _vrml_rotation(text: str, def_name: str) -> list[float] | None:
    block = re.search(
        rf"DEF {def_name} Transform \{{\s*translation [^\n]*\n(\s*rotation ([^\n]*))?", text
    )
    assert block is not None, f"no {def_name} Transform"
    return None if block.group(2) is None else [float(v) for v in block.group(2).split()]


def test_the_vrml_and_x3d_props_carry_the_turn(tmp_path: Path) -> None:
    vrml, x3d, wrl, x3d_path = _export(turned_table_project(90.0), tmp_path)
    rotation = _vrml_rotation(vrml, "prop_table1")
    assert rotation is not None
    q = quat.from_vrml_rotation(rotation)
    # The table's front (+Z) now points along +X, its left (+X) along -Z.
    assert np.allclose(quat.rotate(q, [0.0, 0.0, 1.0]), [1.0, 0.0, 0.0], atol=1e-4)
    assert np.allclose(quat.rotate(q, [1.0, 0.0, 0.0]), [0.0, 0.0, -1.0], atol=1e-4)
    found = re.search(r'<Transform DEF="prop_table1"[^>]*rotation="([^"]*)"', x3d)
    assert found is not None
    assert np.allclose([float(v) for v in found.group(1).split()], rotation, atol=1e-6)
    if shutil.which("tovrmlx3d") is None:
        pytest.skip("tovrmlx3d not installed (packaging/debian-packages.txt: view3dscene)")
    from tests.test_viewer import problems

    assert problems(wrl, "--encoding", "classic", "--no-x3d-extensions") == ""
    assert problems(x3d_path, "--encoding", "xml", "--no-x3d-extensions") == ""


def test_an_unturned_prop_has_no_rotation_and_a_slight_turn_is_not_lost(tmp_path: Path) -> None:
    vrml, _, _, _ = _export(turned_table_project(0.0), tmp_path)
    assert _vrml_rotation(vrml, "prop_table1") is None
    # A tenth of a degree rounds the quaternion's w to 1 at the export's 5 decimals.
    vrml, _, _, _ = _export(turned_table_project(0.1), tmp_path)
    rotation = _vrml_rotation(vrml, "prop_table1")
    assert rotation is not None
    assert rotation[3] * np.sign(rotation[1]) == pytest.approx(math.radians(0.1), abs=1e-4)

"""Sets in the exports: the X3D and VRML97 worlds of a project with a kitchen hold its floor,
walls and counter as the catalogue's boxes in their own colours, and view3dscene opens the X3D
and shows the walls behind the figure."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest
from lxml import etree

from studio.cli import main
from studio.edit import AddCharacter, AddProp, Macro
from studio.engine.props import catalogue
from studio.formats import eml
from studio.formats.world.looks import SKY_COLOR, shown
from studio.formats.write.vrml97.text import num
from studio.model.kinds import PropClass
from studio.model.project import Character, Project, Prop
from tests.test_viewer import TOOLS, problems, screenshot
from tests.test_viewer_compare import background

KITCHEN = catalogue()["kitchen"]


def kitchen_project(folder: Path, with_set: bool = True) -> Path:
    """Anna (LOA1, quick for a viewer to load) standing in the middle of a kitchen."""
    project = Project(title="Kitchen")
    commands: list[AddCharacter | AddProp] = [AddCharacter(Character("anna", "Anna", loa=1))]
    if with_set:
        commands.append(AddProp(Prop("kitchen1", "kitchen", PropClass.STAGE, "kitchen")))
    Macro("kitchen", commands).do(project)
    path = folder / ("kitchen.eml" if with_set else "anna.eml")
    eml.write(project, path)
    return path


def exported(folder: Path, with_set: bool = True) -> tuple[Path, Path]:
    path = kitchen_project(folder, with_set)
    wrl, x3d = path.with_suffix(".wrl"), path.with_suffix(".x3d")
    assert main(["export", str(path), "--vrml", str(wrl), "--x3d", str(x3d)]) == 0
    return wrl, x3d


def test_the_x3d_holds_the_kitchen_s_walls_in_their_colours(tmp_path: Path) -> None:
    _, x3d = exported(tmp_path)
    root = etree.parse(str(x3d)).getroot()
    kitchen = next(t for t in root.iter("Transform") if t.get("DEF") == "prop_kitchen1")
    boxes = {
        (shape.getparent().get("translation"), shape.find("Box").get("size"))
        for shape in kitchen.iter("Shape")
        if shape.find("Box") is not None
    }
    assert len(boxes) == len(KITCHEN.geometry)
    assert KITCHEN.walls()
    for wall in KITCHEN.walls():
        assert (num(wall.offset_m), num(wall.size_m)) in boxes
    colours = {m.get("diffuseColor") for m in kitchen.iter("Material")}
    # The catalogue's colours, as a viewer is given them (studio.formats.world.looks.shown).
    assert {num(shown(p.color)) for p in KITCHEN.geometry if p.color is not None} <= colours
    assert len(colours) >= 3


def test_the_vrml_holds_the_kitchen_s_walls(tmp_path: Path) -> None:
    wrl, _ = exported(tmp_path)
    text = wrl.read_text("utf-8")
    assert "DEF prop_kitchen1 Transform" in text
    for wall in KITCHEN.walls():
        assert f"translation {num(wall.offset_m)}" in text
        assert f"geometry Box {{ size {num(wall.size_m)} }}" in text
    assert text.count("appearance DEF prop_kitchen1_look") == len(
        {p.color for p in KITCHEN.geometry}
    )


@pytest.mark.skipif(
    any(shutil.which(t) is None for t in TOOLS),
    reason="view3dscene, tovrmlx3d or xvfb-run not installed (packaging/debian-packages.txt)",
)
def test_view3dscene_opens_the_kitchen_and_shows_its_walls(tmp_path: Path) -> None:
    wrl, x3d = exported(tmp_path)
    assert problems(x3d, "--encoding", "xml", "--no-x3d-extensions") == ""
    assert problems(wrl, "--encoding", "classic", "--no-x3d-extensions") == ""
    (tmp_path / "alone").mkdir()
    _, alone = exported(tmp_path / "alone", with_set=False)
    with_set = screenshot(x3d, 0.0, tmp_path / "kitchen.png")
    without = screenshot(alone, 0.0, tmp_path / "anna.png")
    sky = np.round(np.array(SKY_COLOR) * 255)
    not_sky = np.abs(with_set - sky).sum(axis=-1) > 24
    # The figure alone leaves most of the picture sky or floor; in the kitchen its walls fill it.
    assert (~background(without)).mean() < 0.5
    assert not_sky.mean() > 0.8

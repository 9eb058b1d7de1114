"""Sets in the preview, checked by pixels: an empty kitchen's floor is one even colour from the
front and at a grazing angle (no stripes where it lies on the ground plane), its back wall shows
with the world seen through its doorway, the floor inside a house is even too, and a figure
standing in the kitchen is drawn in front of its walls."""

from __future__ import annotations

import dataclasses
from collections.abc import Iterator

import numpy as np
import pytest
from numpy.typing import NDArray

from studio.edit import AddCharacter, AddProp, Macro
from studio.engine.evaluate import Evaluator
from studio.engine.props import catalogue
from studio.model.kinds import PropClass
from studio.model.project import Character, Project, Prop
from studio.preview.camera import CameraView
from studio.preview.renderer import PreviewUnavailable, Renderer, headless_context
from studio.preview.scene import Scene, SceneBuilder

W, H = 320, 240
Image = NDArray[np.int64]


@pytest.fixture(scope="module")
def renderer() -> Iterator[Renderer]:
    try:
        ctx = headless_context()
    except PreviewUnavailable as e:
        pytest.skip(f"no off-screen OpenGL here: {e}")
    r = Renderer(ctx, W, H)
    yield r
    r.release()


def set_scene(kind: str, camera: CameraView, with_figure: bool = False) -> Scene:
    """A project holding one set at the origin (and a figure at its x_in), at 0 s."""
    project = Project(title=kind)
    commands: list[AddCharacter | AddProp] = [
        AddProp(Prop("set1", kind, PropClass.STAGE, kind, (0.0, 0.0, 0.0), 0.0))
    ]
    if with_figure:
        where = tuple(float(v) for v in catalogue()[kind].site("x_in"))
        commands.append(AddCharacter(Character("anna", "Anna", position=where)))  # type: ignore[arg-type]
    Macro("set", commands).do(project)
    scene = SceneBuilder(Evaluator(project), W / H).at(0.0)
    return dataclasses.replace(scene, camera=camera)


def draw(renderer: Renderer, scene: Scene) -> Image:
    return renderer.render(scene).astype(np.int64)


def pixel(camera: CameraView, point: tuple[float, float, float]) -> tuple[int, int]:
    """(row, column) of a world point in the picture."""
    x, y = camera.project(np.array(point), W, H)
    return round(float(y)), round(float(x))


def assert_even(image: Image, row: int, first: int, last: int) -> None:
    """The pixels of a row from `first` to `last` are one colour shading smoothly: z-fighting
    stripes jump by tens of levels from one pixel to the next."""
    line = image[row, first:last].sum(axis=1)
    assert last - first > 40
    assert np.abs(np.diff(line)).max() <= 6, np.abs(np.diff(line)).max()
    assert line.std() < 8.0, line.std()


FRONT = CameraView((0.0, 1.7, 8.0), (0.0, 0.8, -1.0))
GRAZING = CameraView((0.0, 0.35, 14.0), (0.0, 0.2, 0.0))


@pytest.mark.parametrize("camera", [FRONT, GRAZING], ids=["front", "grazing"])
def test_the_kitchen_floor_is_one_even_colour(renderer: Renderer, camera: CameraView) -> None:
    image = draw(renderer, set_scene("kitchen", camera))
    row, left = pixel(camera, (-2.5, 0.01, 1.5))
    _, right = pixel(camera, (2.5, 0.01, 1.5))
    assert 0 <= row < H and 0 <= left < right < W
    assert_even(image, row, left, right)
    # It is the set's floor, not the checkered ground in front of the set.
    ground_row, column = pixel(camera, (0.0, 0.0, 4.5))
    floor = image[row, (left + right) // 2]
    assert np.abs(floor - image[min(ground_row, H - 1), column]).sum() > 40


def test_the_back_wall_shows_and_its_doorway_looks_through(renderer: Renderer) -> None:
    kitchen = catalogue()["kitchen"]
    scene = set_scene("kitchen", FRONT)
    with_set = draw(renderer, scene)
    without = draw(renderer, dataclasses.replace(scene, props=()))
    door_x, _, _ = kitchen.site("x_door")
    wall = pixel(FRONT, (-1.0, 1.2, -2.9))
    doorway = pixel(FRONT, (float(door_x), 1.0, -2.95))
    assert np.abs(with_set[wall] - without[wall]).sum() > 60  # the wall is drawn there
    assert np.abs(with_set[doorway] - without[doorway]).sum() <= 6  # the world behind
    # Between the two, along the row, the doorway's jamb: wall, then opening.
    row = doorway[0]
    changed = np.abs(with_set[row] - without[row]).sum(axis=1) > 30
    opening = np.flatnonzero(~changed[wall[1] : doorway[1] + 1])
    assert len(opening) and changed[wall[1]]


def test_the_floor_inside_a_house_does_not_stripe(renderer: Renderer) -> None:
    """The issue's picture: a camera inside the house box, looking at its floor."""
    inside = CameraView((0.0, 1.6, 2.5), (0.0, 0.0, -1.0))
    image = draw(renderer, set_scene("house", inside))
    row, left = pixel(inside, (-1.5, 0.01, -0.5))
    _, right = pixel(inside, (1.5, 0.01, -0.5))
    assert_even(image, row, left, right)


def test_a_figure_stands_in_the_kitchen_in_front_of_its_walls(renderer: Renderer) -> None:
    empty = draw(renderer, set_scene("kitchen", FRONT))
    scene = set_scene("kitchen", FRONT, with_figure=True)
    image = draw(renderer, scene)
    figure = np.abs(image - empty).sum(axis=2) > 24
    assert 0.01 < figure.mean() < 0.2
    # Whole, feet on the floor to the top of the head: not hidden by a wall or sunk in the floor.
    rows = np.flatnonzero(figure.any(axis=1))
    feet, _ = pixel(FRONT, (0.0, 0.0, 0.05))
    head, _ = pixel(FRONT, (0.0, 1.74, 0.0))
    assert abs(int(rows.max()) - feet) <= 6 and abs(int(rows.min()) - head) <= 8
    chest = pixel(FRONT, (0.0, 1.3, 0.0))  # seen against the back wall
    assert figure[chest]

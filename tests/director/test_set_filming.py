"""Filming in a set: its walls are boxes of their own (its floor hides nothing), read from the
catalogue's geometry, and a figure standing in an interior set is filmed from its open front
side — never from behind or beside a wall, never from inside one."""

from __future__ import annotations

import numpy as np
import pytest

from studio.director import plan
from studio.director.camera import camera_at
from studio.director.occlusion import Surroundings, blockers
from studio.director.sets import filmed_sets
from studio.director.tracking import tracks_for
from studio.engine.props import catalogue, rest_transform
from studio.model.kinds import Expression
from studio.model.project import Character, Project, Prop, character_tracks
from studio.model.schedule import resolve
from tests.director import feel


def _kitchen_scene(
    set_heading_deg: float, local_spot: tuple[float, float, float], facing_deg: float
) -> Project:
    """A kitchen set at (10, 0, 4) turned `set_heading_deg`, and Anna standing at a spot of its
    frame, facing `facing_deg` relative to the set (180: its back wall)."""
    project = Project(title="Set scene")
    kitchen = Prop("kitchen1", "kitchen", position=(10.0, 0.0, 4.0), heading_deg=set_heading_deg)
    project.props.append(kitchen)
    spot = rest_transform(kitchen).apply(np.array(local_spot))
    anna = Character(
        "anna",
        "Anna",
        position=(float(spot[0]), 0.0, float(spot[2])),
        heading_deg=set_heading_deg + facing_deg,
    )
    project.insert_character(0, anna, character_tracks("anna"))
    feel(project, "anna", Expression.JOY, [(0.0, 0.1), (6.0, 0.1)])  # a long shot, 6 s
    return project


def test_a_sets_walls_are_read_from_the_catalogue_and_its_floor_hides_nothing() -> None:
    p = _kitchen_scene(0.0, (0.0, 0.0, 0.0), 0.0)
    entry = catalogue()["kitchen"]
    boxes = Surroundings(p).around("anna", None).boxes
    assert len(boxes.names) == len(entry.geometry) - len(entry.floors())
    assert np.all(2 * boxes.half_m[:, 1] > 0.02)  # no floor slab among them
    (kitchen,) = filmed_sets(p)
    assert kitchen.back_z_m == pytest.approx(-2.9)  # the back wall's inner face
    assert kitchen.x_range_m == pytest.approx((-3.9, 3.9))


@pytest.mark.parametrize(
    ("set_heading_deg", "spot", "facing_deg"),
    [
        (0.0, (0.0, 0.0, -2.2), 180.0),  # facing the back wall, near it
        (90.0, (-1.0, 0.0, -2.0), 180.0),  # the same in a set turned a quarter
        (0.0, (3.1, 0.0, 0.0), 90.0),  # facing a side wall, near it
        (0.0, (-3.2, 0.0, -2.3), 225.0),  # in a back corner, facing it: only the front is left
        (30.0, (-3.2, 0.0, -2.3), 225.0),
    ],
)
def test_a_figure_in_a_set_is_filmed_from_its_open_side(
    set_heading_deg: float, spot: tuple[float, float, float], facing_deg: float
) -> None:
    p = _kitchen_scene(set_heading_deg, spot, facing_deg)
    schedule = resolve(p)
    (kitchen,) = filmed_sets(p)
    shots = plan(p, schedule).shots
    assert shots and all("the kitchen" in s.rule for s in shots)  # it had to move
    from studio.director import direct

    direct(p, schedule).do(p)
    schedule = resolve(p)
    around = Surroundings(p, schedule)
    head = tracks_for(p, schedule).head("anna", np.array([1.0]))
    for t in (0.5, 3.0, 5.5):
        camera = np.array(camera_at(p, schedule, t).position_m)
        assert kitchen.filmable_from(camera[None])[0], (t, kitchen.local(camera))
        boxes = around.around("anna", (t, t)).boxes
        assert blockers(camera[None, None], head[None], boxes)[0] is None
        inside = np.abs(kitchen.local(camera) - [-3.95, 1.3, 0.05]) <= [0.05, 1.3, 2.95]
        assert not inside.all()  # not in the left wall (nor, by the sight line, any other)


def test_the_framing_is_kept_where_nothing_hides_the_figure_in_a_set() -> None:
    """Facing the open front from the middle of the set, the framing stands in front: kept."""
    p = _kitchen_scene(0.0, (0.0, 0.0, 0.0), 0.0)
    (shot,) = plan(p, resolve(p)).shots
    assert shot.rule == "joy 0.1: eye angle, long shot"

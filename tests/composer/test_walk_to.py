"""'John walked to the door': he stops at the door's front, not inside it — for a door the
sentence brings in (placed where his whole passes end) and for one already on the stage."""

from __future__ import annotations

import numpy as np
import pytest

from studio.composer.compose import compose
from studio.engine.evaluate import Evaluator
from studio.engine.props import catalogue
from studio.model.project import Project, Prop


def end_gap(p: Project, prop_id: str) -> float:
    """How far John's root stops before the prop's front site, along his way (m; < 0: past)."""
    ev = Evaluator(p)
    john = p.characters[0]
    root = ev.pose(john.id, ev.schedule.duration_s).root_translation[0]
    door = next(x for x in p.props if x.id == prop_id)
    front = float(catalogue().resolve(door.kind).entry.site("x_front")[2])
    way = np.array(door.position) - np.array(john.position)
    way[1] = 0.0
    way /= np.linalg.norm(way)
    stop_at = np.array(door.position) - way * front  # its front: that far on the walker's side
    return float(np.dot(stop_at - root, way))


def test_a_new_door_stands_where_the_walk_ends() -> None:
    p = Project()
    c = compose("John walked to the door.", p)
    c.macro.do(p)
    (door,) = p.props
    assert end_gap(p, door.id) == pytest.approx(0.0, abs=0.05)


def test_a_walk_to_a_door_on_the_stage_stops_short_of_it() -> None:
    p = Project()
    compose("John waved.", p).macro.do(p)
    p.props.append(Prop("door1", "door", catalogue().resolve("door").entry.prop_class, "Door",
                        (0.0, 0.0, 4.3)))  # fmt: skip
    c = compose("John walked to the door.", p)
    c.macro.do(p)
    gap = end_gap(p, "door1")
    assert -0.25 <= gap < 1.25  # at most a fifth of a pass past its front, never a pass into it

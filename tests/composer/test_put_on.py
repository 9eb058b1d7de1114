"""'Mary picked up the cup and put it on the table': the cup ends on the table top, her hand
having reached it; 'put it down' and 'on the floor' still end on the floor."""

from __future__ import annotations

import numpy as np
import pytest

from studio.composer.compose import Composition, compose
from studio.engine.evaluate import Evaluator
from studio.engine.grasp import site_transform
from studio.engine.prop_motion import GRASP_EVENTS, prop_transforms
from studio.engine.props import catalogue
from studio.formats.world.props import prop_world
from studio.model.allen import AllenRelation as R
from studio.model.content import AnimationContent
from studio.model.project import Clip, Project, Relation
from studio.model.schedule import resolve


def composed(text: str) -> tuple[Project, Composition, Evaluator]:
    p = Project()
    c = compose(text, p)
    c.macro.do(p)
    return p, c, Evaluator(p)


def body_clips(p: Project) -> dict[str, Clip]:
    return {c.name: c for t, c in p.clips() if isinstance(c.content, AnimationContent)}


def release_s(ev: Evaluator, clip: Clip) -> float:
    assert isinstance(clip.content, AnimationContent)
    span = ev.schedule.clip_ranges[clip.id]
    return span.start_s + GRASP_EVENTS[clip.content.animation][1] * span.duration_s


def grip(ev: Evaluator, character: str, t: float) -> np.ndarray:
    pose = ev.pose(character, t)
    posed = pose.skeleton.global_transforms(pose.rotations[0], pose.root_translation[0])
    return site_transform(pose.skeleton, posed, "r_metacarpal_pha2").translation


def cup_at(ev: Evaluator, t: float) -> np.ndarray:
    return prop_transforms(ev, t)["cup1"].translation


def test_mary_puts_the_cup_on_the_table_top() -> None:
    p, c, ev = composed("Mary picked up the cup and put it on the table.")
    assert c.problems == []
    clips = body_clips(p)
    assert set(clips) == {"pick_up", "walk", "put_on"}
    cup = next(x for x in p.props if x.id == "cup1")
    table = next(x for x in p.props if x.kind == "table")
    # Before the pick-up the cup is where it was placed, on the floor and clear of the table.
    pick = ev.schedule.clip_ranges[clips["pick_up"].id]
    for t in (0.0, pick.start_s + 0.5 * pick.duration_s):
        np.testing.assert_allclose(cup_at(ev, t), cup.position)
    top = catalogue()["table"].top_surface()
    assert top is not None
    assert not top.covers(np.subtract(cup.position, table.position), 0.1)
    # At the end the cup stands on the table top, inside its footprint, and stays.
    end_s = ev.schedule.duration_s
    end = cup_at(ev, end_s + 1.0)
    assert abs(end[1] - (table.position[1] + top.height_m)) < 0.015
    assert top.covers(end - np.asarray(table.position))
    let_go = release_s(ev, clips["put_on"])
    for t in (let_go + 0.1, 0.5 * (let_go + end_s), end_s):
        np.testing.assert_allclose(cup_at(ev, t), end, atol=1e-9)
    # Her hand reaches the table: the grip comes within a few cm of where the handle rests.
    handle = prop_transforms(ev, end_s)["cup1"].apply(catalogue()["cup"].site("handle"))
    put = ev.schedule.clip_ranges[clips["put_on"].id]
    reach = np.linspace(put.start_s + 0.5, let_go, 15)
    assert min(float(np.linalg.norm(grip(ev, "mary", t) - handle)) for t in reach) < 0.03


def test_she_walks_to_a_new_table_then_puts_the_cup_on_it() -> None:
    p, _, _ = composed("Mary picked up the cup and put it on the table.")
    clips = body_clips(p)
    s = resolve(p)
    walk, put = s.clip_ranges[clips["walk"].id], s.clip_ranges[clips["put_on"].id]
    assert walk.end_s == pytest.approx(put.start_s)
    assert Relation(clips["walk"].id, clips["put_on"].id, R.MEETS) in p.relations
    assert Relation(clips["pick_up"].id, clips["walk"].id, R.MEETS) in p.relations


@pytest.mark.parametrize(
    "text",
    [
        "Mary picked up the cup and put it down.",
        "Mary picked up the cup and put it on the floor.",
    ],
)
def test_putting_it_down_or_on_the_floor_ends_on_the_floor(text: str) -> None:
    p, c, ev = composed(text)
    assert c.problems == [] and [x.kind for x in p.props] == ["cup"]
    assert "put_down" in body_clips(p)
    end = cup_at(ev, ev.schedule.duration_s)
    assert end[1] == pytest.approx(0.0, abs=1e-9)
    np.testing.assert_allclose(cup_at(ev, ev.schedule.duration_s + 2.0), end)


def test_after_walking_to_the_table_she_puts_the_cup_on_it_without_walking_again() -> None:
    p, c, ev = composed(
        "John picked up the cup. He walked to the table. He put the cup on the table."
    )
    assert c.problems == []
    assert [x.name for _, x in p.clips()].count("walk") == 1
    table = next(x for x in p.props if x.kind == "table")
    end = cup_at(ev, ev.schedule.duration_s)
    top = catalogue()["table"].top_surface()
    assert top is not None
    assert end[1] == pytest.approx(top.height_m, abs=0.015)
    assert top.covers(end - np.asarray(table.position))


def test_a_cup_put_on_a_chair_rests_on_its_seat() -> None:
    p, c, ev = composed("Mary picked up the cup and placed it onto the chair.")
    assert c.problems == []
    seat = catalogue()["chair"].top_surface()
    assert seat is not None
    chair = next(x for x in p.props if x.kind == "chair")
    end = cup_at(ev, ev.schedule.duration_s)
    assert end[1] == pytest.approx(seat.height_m, abs=1e-6)
    assert seat.covers(end - np.asarray(chair.position))


def test_a_surface_the_catalogue_lacks_is_reported_and_the_cup_goes_on_the_floor() -> None:
    _, c, ev = composed("Mary picked up the cup and put it on the shelf.")
    assert any("shelf" in problem for problem in c.problems)
    assert cup_at(ev, ev.schedule.duration_s)[1] == pytest.approx(0.0, abs=1e-9)


def test_the_vrml_export_keys_the_cup_onto_the_table() -> None:
    p, _, ev = composed("Mary picked up the cup and put it on the table.")
    times = np.arange(0.0, ev.schedule.duration_s + 1e-9, 1 / 30)
    cup = next(x for x in p.props if x.id == "cup1")
    world = prop_world(ev, cup, times, [])
    np.testing.assert_allclose(world.translation.values[-1], cup_at(ev, times[-1]), atol=1e-4)
    np.testing.assert_allclose(world.translation.values[0], cup.position, atol=1e-4)


def test_a_table_brought_in_to_put_on_faces_the_character() -> None:
    from studio.engine.props import prop_site_position

    p, _c, _ev = composed("Mary picked up the cup and put it on the table.")
    table = next(x for x in p.props if x.kind == "table")
    mary = np.array(p.characters[0].position)
    entry = catalogue().resolve("table").entry
    user_side = prop_site_position(table, entry.user_side)
    centre = np.array(table.position)
    assert np.linalg.norm((user_side - mary)[[0, 2]]) < np.linalg.norm((centre - mary)[[0, 2]])

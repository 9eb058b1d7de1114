"""A turned prop is turned wherever it is used: its space and grasp sites in the world, what a
cup set down on it lands on, the director's occluding boxes, the preview's picture, the edit
that sets it, and the composer, whose new chair faces its sitter and new door its walker.

(The brief gave this feature two test files; the placement checks of the layers above the
engine live here beside the engine's, the format ones in tests/formats/test_prop_heading.py.)
"""

from __future__ import annotations

import math
from collections.abc import Iterator

import numpy as np
import pytest

from studio.composer.compose import compose
from studio.edit import AddProp, SetPropField
from studio.engine import quaternion as quat
from studio.engine.evaluate import Evaluator
from studio.engine.humanoid import Skeleton
from studio.engine.library import builtin_library
from studio.engine.prop_motion import prop_transforms, resting_place
from studio.engine.props import (
    RigidTransform,
    catalogue,
    place_at_site,
    prop_site_position,
    rest_transform,
)
from studio.model.kinds import PropClass
from studio.model.project import Character, Project, Prop

Y = np.array([0.0, 1.0, 0.0])


def table(heading_deg: float = 90.0, at: tuple[float, float, float] = (1.0, 0.0, 2.0)) -> Prop:
    return Prop("table1", "table", PropClass.BIG, "table", at, heading_deg)


# -- sites in the world ---------------------------------------------------------------------


def test_a_table_turned_90_degrees_has_its_space_sites_turned_in_the_world() -> None:
    entry = catalogue()["table"]
    front = entry.site("x_front")[2]  # 0.75 m ahead of its centre, in its own frame
    left = entry.site("x_left")[0]
    turned = table(90.0)
    # Turned a quarter left about +Y: its front now faces +X, its left -Z.
    assert np.allclose(prop_site_position(turned, "x_front"), [1.0 + front, 0.0, 2.0])
    assert np.allclose(prop_site_position(turned, "x_back"), [1.0 - front, 0.0, 2.0])
    assert np.allclose(prop_site_position(turned, "x_left"), [1.0, 0.0, 2.0 - left])
    on = entry.site("x_on")
    assert np.allclose(prop_site_position(turned, "x_on"), [1.0, on[1], 2.0])
    side = entry.site("left_side")  # a grasp site turns too
    assert np.allclose(prop_site_position(turned, "left_side"), [1.0, side[1], 2.0 - side[0]])
    unturned = table(0.0)
    assert np.allclose(prop_site_position(unturned, "x_front"), [1.0, 0.0, 2.0 + front])


def test_the_evaluated_table_at_rest_is_turned() -> None:
    p = Project(props=[table(90.0)])
    where = prop_transforms(Evaluator(p), 0.0)["table1"]
    assert np.allclose(quat.rotate(where.rotation, [0.0, 0.0, 1.0]), [1.0, 0.0, 0.0])
    assert np.allclose(where.apply(catalogue()["table"].site("x_front")), [1.75, 0.0, 2.0])


def test_a_cup_let_go_over_a_turned_desk_lands_where_its_top_now_is() -> None:
    cup = Prop("cup1", "cup", PropClass.SMALL, "", (0.0, 0.0, 0.0))
    top = catalogue()["desk"].top_surface()
    assert top is not None
    # Over the desk's top along its length (x), off its narrow depth (z).
    over = RigidTransform.of(quat.identity(), [0.5, top.height_m + 0.02, 0.0])
    for heading_deg, on_top in ((0.0, True), (90.0, False)):
        desk = Prop("desk1", "desk", PropClass.BIG, "", (0.0, 0.0, 0.0), heading_deg)
        rest = resting_place(cup, over, {desk.id: (desk, rest_transform(desk))})
        assert bool(rest.translation[1] > 0.5) is on_top, heading_deg
    # And over a turned desk's length, which now runs along z, it does land on the top.
    desk = Prop("desk1", "desk", PropClass.BIG, "", (0.0, 0.0, 0.0), 90.0)
    along = RigidTransform.of(quat.identity(), [0.0, top.height_m + 0.02, -0.5])
    rest = resting_place(cup, along, {desk.id: (desk, rest_transform(desk))})
    assert rest.translation[1] == pytest.approx(top.height_m)


def test_a_prop_placed_at_a_character_s_site_keeps_the_turn_it_was_given() -> None:
    skeleton = Skeleton.standard(2)
    turn = quat.from_axis_angle(Y, math.radians(90.0))
    placed = place_at_site(skeleton, np.zeros(3), turn, "x_front", Prop("t1", "table"))
    moved = placed.moved(Prop("t1", "table"))
    assert moved.heading_deg == pytest.approx(-90.0)  # its front back towards the character
    again = rest_transform(moved)
    assert np.allclose(again.apply([0.0, 0.0, 1.0]), placed.transform.apply([0.0, 0.0, 1.0]))


# -- the edit -------------------------------------------------------------------------------


def test_set_prop_field_turns_a_prop_undoably_and_refuses_what_eml_cannot_hold() -> None:
    p = Project()
    AddProp(table(0.0)).do(p)
    turn = SetPropField("table1", "heading_deg", 135.0)
    turn.do(p)
    assert p.prop("table1").heading_deg == 135.0
    a = math.radians(135.0)
    front = prop_site_position(p.prop("table1"), "x_front")
    assert np.allclose(front[[0, 2]], [1.0 + 0.75 * math.sin(a), 2.0 + 0.75 * math.cos(a)])
    turn.undo(p)
    assert p.prop("table1").heading_deg == 0.0
    for bad in (400.0, -361.0, math.nan, True, "90"):
        with pytest.raises(ValueError):
            SetPropField("table1", "heading_deg", bad).do(p)
        assert p.prop("table1").heading_deg == 0.0
    with pytest.raises(ValueError):
        AddProp(Prop("t2", "table", heading_deg=720.0)).do(p)


# -- the director's occluders ---------------------------------------------------------------


def _door_hides_mary(heading_deg: float) -> str | None:
    from studio.director.occlusion import Surroundings, blockers, sight_points

    mary = Character("mary", "Mary")
    door = Prop("door1", "door", PropClass.BIG, "door", (0.3, 0.0, 2.5), heading_deg)
    p = Project(characters=[mary], props=[door])
    sight = Surroundings(p).around("mary", None)
    eye = np.array([[[0.3, 1.5, 5.0]]])  # one camera, one time
    return blockers(eye, sight_points(mary)[None], sight.boxes)[0]


def test_a_door_turned_edge_on_no_longer_hides_the_figure_behind_it() -> None:
    assert _door_hides_mary(0.0) == "the door"
    assert _door_hides_mary(90.0) is None


# -- the preview ----------------------------------------------------------------------------


@pytest.fixture(scope="module")
def renderer() -> Iterator[object]:
    from studio.preview.renderer import PreviewUnavailable, Renderer, headless_context

    try:
        ctx = headless_context()
    except PreviewUnavailable as e:
        pytest.skip(f"no off-screen OpenGL here: {e}")
    r = Renderer(ctx, 160, 120)
    yield r
    r.release()


def test_the_preview_draws_a_door_turned_edge_on_much_thinner(renderer: object) -> None:
    import dataclasses

    from studio.preview.camera import orbit_camera
    from studio.preview.renderer import Renderer
    from studio.preview.scene import SceneBuilder

    assert isinstance(renderer, Renderer)
    camera = orbit_camera((0.0, 1.0, 0.0), 0.0, 0.0, 4.0)
    masks = []
    for heading_deg in (0.0, 90.0):
        door = Prop("door1", "door", PropClass.BIG, "door", (0.0, 0.0, 0.0), heading_deg)
        scene = SceneBuilder(Evaluator(Project(props=[door])), 160 / 120).at(0.0)
        empty = dataclasses.replace(scene, props=())
        drawn = renderer.render(scene, camera).astype(int)
        bare = renderer.render(empty, camera).astype(int)
        masks.append(np.abs(drawn - bare).sum(axis=2) > 24)
    facing, edge_on = masks
    assert facing.sum() > 1000  # the door's 0.9 m face fills a good part of the frame
    assert edge_on.sum() < 0.25 * facing.sum()  # its 4 cm edge and handles, seen from the side
    assert (facing != edge_on).sum() > 500


# -- the composer ---------------------------------------------------------------------------


def _composed(text: str, project: Project | None = None) -> Project:
    p = project or Project()
    compose(text, p).macro.do(p)
    return p


def _faces(p: Project, prop_id: str, character_id: str) -> float:
    """Cosine between the prop's front (origin to x_front, in the world) and the way from the
    prop to the character, on the floor: 1 when it faces the character squarely."""
    prop = p.prop(prop_id)
    origin = np.asarray(prop.position)
    front = (prop_site_position(prop, "x_front") - origin)[[0, 2]]
    way = (np.asarray(p.character(character_id).position) - origin)[[0, 2]]
    return float(front @ way / np.linalg.norm(front) / np.linalg.norm(way))


def _seated_root(p: Project, who: str) -> np.ndarray:
    ev = Evaluator(p)
    return np.asarray(ev.pose(who, ev.schedule.duration_s).root_translation[0])


def test_john_sat_on_the_chair_gives_a_chair_behind_him_whose_seat_takes_his_hip() -> None:
    p = _composed("John sat on the chair.")
    (chair,) = p.props
    sit_back = -builtin_library()["sit_down"].advance_m[2]  # how far back the hip goes
    assert chair.kind == "chair" and chair.position == pytest.approx((0.0, 0.0, -sit_back))
    assert chair.heading_deg == pytest.approx(p.character("john").heading_deg)
    root = _seated_root(p, "john")
    assert math.hypot(root[0] - chair.position[0], root[2] - chair.position[2]) < 0.02
    john = np.asarray(p.character("john").position)
    seat_front = np.linalg.norm(prop_site_position(chair, "x_front") - john)
    backrest = np.linalg.norm(prop_site_position(chair, "backrest") - john)
    assert seat_front < backrest  # the backrest is on the far side, not towards John


def test_a_new_chair_stands_behind_a_sitter_who_faces_elsewhere() -> None:
    p = Project()
    _composed("John waved.", p)
    p.character("john").heading_deg = 90.0  # facing +X
    _composed("John sat on the chair.", p)
    chair = p.prop("chair1")
    sit_back = -builtin_library()["sit_down"].advance_m[2]
    assert chair.position == pytest.approx((-sit_back, 0.0, 0.0), abs=1e-6)
    assert chair.heading_deg == pytest.approx(90.0)
    root = _seated_root(p, "john")
    assert math.hypot(root[0] - chair.position[0], root[2] - chair.position[2]) < 0.02


def test_john_walked_to_the_door_stops_at_its_front_in_the_world() -> None:
    p = _composed("John walked to the door.")
    (door,) = p.props
    assert _faces(p, door.id, "john") == pytest.approx(1.0)
    ev = Evaluator(p)
    root = ev.pose("john", ev.schedule.duration_s).root_translation[0]
    stand = root + Skeleton.standard(2).centers[0]
    gaps = [
        np.linalg.norm((prop_site_position(door, site) - stand)[[0, 2]])
        for site in ("x_front", "x_back")
    ]
    assert gaps[0] < 0.1 < gaps[1]  # at the door's front, the side its handle is meant for

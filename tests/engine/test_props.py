"""The prop catalogue, hypernyms, approach sites and placing props at a character's space sites."""

from __future__ import annotations

import math

import numpy as np
import pytest
from numpy.typing import ArrayLike

from studio.core.errors import UsageError
from studio.engine import quaternion as quat
from studio.engine.hand_postures import postures
from studio.engine.humanoid import Skeleton
from studio.engine.props import (
    PropEntry,
    RigidTransform,
    UnknownPropError,
    UnknownPurposeError,
    approach_site,
    catalogue,
    place_at_site,
)
from studio.model.kinds import PropClass
from studio.model.project import Prop

KINDS = {
    "cup": PropClass.SMALL,
    "mug": PropClass.SMALL,
    "ball": PropClass.SMALL,
    "box": PropClass.SMALL,
    "bottle": PropClass.SMALL,
    "table": PropClass.BIG,
    "chair": PropClass.BIG,
    "desk": PropClass.BIG,
    "door": PropClass.BIG,
    "house": PropClass.STAGE,
}
Y = np.array([0.0, 1.0, 0.0])
FRONT = np.array([0.0, 0.0, 1.0])


def entries() -> list[PropEntry]:
    return list(catalogue().entries.values())


@pytest.mark.parametrize(("kind", "prop_class"), KINDS.items())
def test_catalogue_has_every_kind_with_its_class(kind: str, prop_class: PropClass) -> None:
    assert catalogue()[kind].prop_class is prop_class


def test_sizes_are_those_of_the_things() -> None:
    cat = catalogue()
    assert (
        cat["cup"].height_m < cat["mug"].height_m < cat["bottle"].height_m < cat["table"].height_m
    )
    cup_low, cup_high = cat["cup"].bounds_m()
    table_low, table_high = cat["table"].bounds_m()
    assert np.all(cup_high - cup_low < table_high - table_low)
    assert 0.7 <= cat["table"].height_m <= 0.8
    assert 0.7 <= float(cat["table"].site("x_on")[1]) <= 0.8
    assert 0.7 <= float(cat["desk"].site("x_on")[1]) <= 0.8
    assert cat["door"].height_m > 1.9
    assert cat["house"].height_m > 3.0


@pytest.mark.parametrize("entry", entries(), ids=lambda e: e.kind)
def test_geometry_stands_on_the_floor_with_positive_sizes(entry: PropEntry) -> None:
    low, _ = entry.bounds_m()
    assert low[1] == pytest.approx(0.0, abs=1e-9)
    assert all(min(p.size_m) > 0.0 for p in entry.geometry)
    for p in entry.geometry:
        if p.shape != "box":  # round shapes are as wide as they are deep
            assert p.size_m[0] == p.size_m[2]


@pytest.mark.parametrize("entry", entries(), ids=lambda e: e.kind)
def test_space_sites_lie_on_their_sides(entry: PropEntry) -> None:
    low, high = entry.bounds_m()
    sites = entry.space_sites
    assert sites["x_front"][2] > 0.0 > sites["x_back"][2]
    assert sites["x_left"][0] > 0.0 > sites["x_right"][0]
    tops = [p.offset_m[1] + p.size_m[1] / 2 for p in entry.geometry]
    assert min(abs(sites["x_on"][1] - top) for top in tops) < 0.01
    if entry.prop_class is not PropClass.SMALL:  # a figure stands there, clear of the prop
        assert sites["x_front"][2] > high[2] and sites["x_back"][2] < low[2]
        assert sites["x_left"][0] > high[0] and sites["x_right"][0] < low[0]


@pytest.mark.parametrize("entry", entries(), ids=lambda e: e.kind)
def test_every_grasp_pair_names_a_site_a_posture_and_an_approach_it_has(entry: PropEntry) -> None:
    for pair in entry.grasps:
        assert pair.site in entry.grasp_sites
        assert pair.posture in postures()
        assert pair.approach in entry.space_sites
        assert entry.grasp(pair.purpose).purpose == pair.purpose


def test_stage_props_have_no_grasp_pairs_and_small_ones_can_be_picked_up() -> None:
    for entry in entries():
        if entry.prop_class is PropClass.STAGE:
            assert entry.grasps == ()
    for kind in ("cup", "mug", "ball", "box", "bottle"):
        assert catalogue()[kind].grasp("pick_up").posture in ("grip", "pincer_grip")


def test_the_paper_s_grasp_pairs() -> None:
    cat = catalogue()
    assert (cat["cup"].grasp("pick_up").site, cat["cup"].grasp("pick_up").posture) == (
        "handle",
        "grip",
    )
    assert cat["cup"].grasp("pick_up", "pincer_grip").site == "rim"
    assert cat["ball"].grasp("pick_up").site == "surface"
    assert cat["box"].grasp("push").posture == "palm_push"
    assert "top_edge" in cat["box"].grasp("pick_up").site
    desk_open = cat["desk"].grasp("open")
    assert (desk_open.site, desk_open.posture, desk_open.approach) == (
        "drawer_knob",
        "grip",
        "x_back",
    )
    assert (cat["desk"].grasp("push").site, cat["desk"].grasp("push").posture) == (
        "side",
        "palm_push",
    )
    assert (cat["door"].grasp("open").site, cat["door"].grasp("push").site) == ("handle", "panel")
    with pytest.raises(UnknownPurposeError, match="house"):
        cat["house"].grasp("open")


def test_resolve_gives_a_kind_s_own_entry_or_its_hypernym_s_with_a_note() -> None:
    mug = catalogue().resolve("mug")
    assert mug.entry.kind == "mug" and mug.note is None
    glass = catalogue().resolve("Glass")
    assert glass.entry.kind == "cup"
    assert glass.note is not None and "cup" in glass.note and "glass" in glass.note
    assert catalogue().resolve("cottage").entry.prop_class is PropClass.STAGE
    with pytest.raises(UnknownPropError, match="spaceship"):
        catalogue().resolve("spaceship")


def test_approach_site_puts_the_actor_at_the_desk_s_back_to_open_the_drawer() -> None:
    desk = catalogue()["desk"]
    stand = approach_site(desk, "open")
    assert stand.site == "x_back"
    assert stand.heading_rad == pytest.approx(0.0)  # faces +Z: towards the desk
    knob = desk.site("drawer_knob")
    assert abs(knob[2] - stand.position_m[2]) < abs(knob[2] - desk.site("x_front")[2])
    assert approach_site(desk).site == "x_back"  # the desk's user side
    assert abs(approach_site(catalogue()["table"]).heading_rad) == pytest.approx(math.pi)


def test_approach_site_in_the_world_follows_the_prop() -> None:
    turned = RigidTransform.of(quat.from_axis_angle(Y, math.pi / 2), [2.0, 0.0, 1.0])
    stand = approach_site(catalogue()["desk"], "open").in_world(turned)
    assert np.allclose(stand.translation, [2.0 - 0.65, 0.0, 1.0])
    assert np.allclose(quat.rotate(stand.rotation, FRONT), [1.0, 0.0, 0.0])  # towards the desk


def heading(angle_rad: ArrayLike) -> np.ndarray:
    return quat.from_axis_angle(Y, angle_rad)


def test_a_table_at_x_front_stands_in_front_at_the_site_s_distance_facing_the_character() -> None:
    skeleton = Skeleton.standard(2)
    root = np.array([1.0, 0.0, 2.0])
    placed = place_at_site(skeleton, root, heading(math.pi / 2), "x_front", Prop("t1", "table"))
    ground = np.array([skeleton.centers[0, 0] + 1.0, 0.0, skeleton.centers[0, 2] + 2.0])
    front = quat.rotate(heading(math.pi / 2), FRONT)
    offset = placed.transform.translation - ground
    assert placed.site == "x_front"
    assert np.allclose(offset, 0.6 * front)
    assert np.allclose(quat.rotate(placed.transform.rotation, FRONT), -front)
    assert placed.moved(Prop("t1", "table")).position == pytest.approx(tuple(ground + offset))


def test_a_desk_turns_its_user_side_towards_the_character() -> None:
    skeleton = Skeleton.standard(2)
    placed = place_at_site(skeleton, np.zeros(3), quat.identity(), "x_front", Prop("d", "desk"))
    back_of_desk = quat.rotate(placed.transform.rotation, -FRONT)
    assert np.allclose(back_of_desk, -FRONT)  # its x_back towards the character behind it
    stand = approach_site(catalogue()["desk"], "open").in_world(placed.transform)
    character = np.array([skeleton.centers[0, 0], 0.0, skeleton.centers[0, 2]])
    assert np.linalg.norm(stand.translation - character) < 0.1


def test_stage_props_go_to_far_sites() -> None:
    skeleton = Skeleton.standard(1)
    placed = place_at_site(
        skeleton, np.zeros(3), quat.identity(), "x_left", Prop("h", "house", PropClass.STAGE)
    )
    assert placed.site == "x_far_left"
    assert placed.transform.translation[0] - skeleton.centers[0, 0] == pytest.approx(3.0)


def test_placing_follows_a_turning_character_over_frames() -> None:
    skeleton = Skeleton.standard(2, scale=1.1)
    angles = np.linspace(0.0, 2.0 * math.pi, 9)
    roots = np.stack([angles, np.zeros(9), -angles], axis=-1)
    table = catalogue()["table"]
    placed = place_at_site(skeleton, roots, heading(angles), "x_right", table)
    ground = roots + np.array([skeleton.centers[0, 0], 0.0, skeleton.centers[0, 2]])
    right = quat.rotate(heading(angles), [-1.0, 0.0, 0.0])
    assert np.allclose(placed.transform.translation - ground, 0.6 * 1.1 * right)
    towards = quat.rotate(placed.transform.rotation, FRONT)
    assert np.allclose(towards, -right)


def test_placing_needs_a_space_site_and_x_bottom_takes_the_character_s_heading() -> None:
    skeleton = Skeleton.standard(2)
    with pytest.raises(UsageError, match="space site"):
        place_at_site(skeleton, np.zeros(3), quat.identity(), "skull_tip", Prop("b", "box"))
    rug = place_at_site(skeleton, np.zeros(3), heading(1.0), "x_bottom", Prop("x", "unheard_of"))
    assert np.allclose(quat.rotate(rug.transform.rotation, FRONT), quat.rotate(heading(1.0), FRONT))

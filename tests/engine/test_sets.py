"""Places as sets: the catalogue's interiors (a floor, a back wall with a doorway, two side walls,
open at the front), its exteriors (a ground patch, a low boundary at the back, open on three
sides), their space sites, and the lexicon words that name them."""

from __future__ import annotations

import numpy as np
import pytest
from numpy.typing import ArrayLike, NDArray

from studio.composer.lexicon import default_lexicon
from studio.engine.props import PropEntry, catalogue
from studio.model.kinds import PropClass

INTERIORS = ("room", "kitchen", "office", "bedroom", "living_room", "classroom", "shop", "hall")
EXTERIORS = ("garden", "street", "park", "house")
BODY_HALF_WIDTH_M = 0.25
"""Half a walker's width: a way through must be clear this far to either side."""


def up(height_m: float) -> NDArray[np.float64]:
    return np.array([0.0, height_m, 0.0])


def entry(kind: str) -> PropEntry:
    return catalogue()[kind]


def solid(e: PropEntry, point_m: ArrayLike, margin_m: float = 0.0) -> bool:
    """Whether a point of the set's frame is inside anything but its floor."""
    return any(p.contains(point_m, margin_m) for p in e.geometry if p.part != "floor")


def segment(a: ArrayLike, b: ArrayLike, n: int = 60) -> NDArray[np.float64]:
    t = np.linspace(0.0, 1.0, n)[:, None]
    return np.asarray(a, np.float64) * (1 - t) + np.asarray(b, np.float64) * t


def clear(e: PropEntry, a: ArrayLike, b: ArrayLike) -> bool:
    return not any(solid(e, p) for p in segment(a, b))


@pytest.mark.parametrize("kind", INTERIORS + EXTERIORS)
def test_every_place_is_a_set_of_its_setting(kind: str) -> None:
    e = entry(kind)
    assert e.is_set and e.prop_class is PropClass.STAGE
    assert e.is_interior is (kind in INTERIORS)
    assert e.setting == ("interior" if kind in INTERIORS else "exterior")
    assert all(p.shape == "box" for p in e.walls())  # the director reads walls as boxes
    assert all(p.color is not None for p in e.geometry)
    assert len({p.color for p in e.geometry}) >= 3  # a few distinct colours
    assert not entry("cup").is_set and entry("cup").walls() == ()


@pytest.mark.parametrize("kind", INTERIORS)
def test_an_interior_is_a_floor_with_three_walls_open_at_the_front(kind: str) -> None:
    e = entry(kind)
    (floor,) = e.floors()
    assert floor.size_m[0] == pytest.approx(8.0, abs=0.5)
    assert floor.size_m[2] == pytest.approx(6.0, abs=0.5)
    assert 0.0 < floor.offset_m[1] + floor.size_m[1] / 2 <= 0.02  # just above the ground
    tops = [p.offset_m[1] + p.size_m[1] / 2 for p in e.walls()]
    assert tops and all(t == pytest.approx(2.6, abs=0.2) for t in tops)
    half_x, half_z = floor.size_m[0] / 2, floor.size_m[2] / 2
    back_z = -half_z + 0.05
    # Both side walls run from the back to the front edge.
    for x in (half_x - 0.05, -half_x + 0.05):
        assert all(solid(e, (x, 1.3, z)) for z in np.linspace(-half_z + 0.1, half_z - 0.1, 25))
    # Nothing closes the front: a camera in front sees the middle of the floor at any height.
    for height in (0.3, 1.0, 1.7, 2.4):
        eye = e.site("x_front") + up(height)
        assert clear(e, eye, e.site("x_in") + up(1.0))
    assert not any(solid(e, (x, 1.3, half_z + 0.02)) for x in np.linspace(-3.8, 3.8, 40))
    # The back wall is closed but for one doorway, about 1.0 x 2.1 m and off centre.
    xs = np.linspace(-half_x + 0.11, half_x - 0.11, 400)
    gap = xs[[not solid(e, (x, 1.0, back_z)) for x in xs]]
    assert len(gap) and gap.max() - gap.min() == pytest.approx(1.0, abs=0.1)
    assert np.all(np.diff(gap) < 0.05)  # one opening
    door_x = 0.5 * (gap.max() + gap.min())
    assert abs(door_x) > 0.8
    assert not solid(e, (door_x, 2.0, back_z)) and solid(e, (door_x, 2.2, back_z))


@pytest.mark.parametrize("kind", INTERIORS + EXTERIORS)
def test_the_way_in_leads_from_outside_through_the_doorway(kind: str) -> None:
    e = entry(kind)
    outside, inside = e.door_sites()
    assert np.allclose(outside, e.site("x_outside")) and np.allclose(inside, e.site("x_door"))
    side = np.array([BODY_HALF_WIDTH_M, 0.0, 0.0])
    if kind != "house":  # a house's doorway leads into its solid body, hidden
        for height in (0.1, 1.0, 1.9):
            for shift in (-side, np.zeros(3), side):
                lift = up(height) + shift
                assert clear(e, outside + lift, inside + lift), (height, shift)
        assert e.on_floor(inside) and e.on_floor(e.site("x_in"))
    assert not e.on_floor(outside) and not e.on_floor(e.site("x_front"))
    low, high = e.bounds_m()
    assert not solid(e, outside + up(1.0)) and not solid(e, e.site("x_front"))
    beyond = np.linalg.norm(outside - inside)
    assert 1.4 < beyond < 3.0  # a few steps: outside to just inside
    assert e.site("x_front")[2] > high[2] and e.site("x_back")[2] < low[2]


@pytest.mark.parametrize("kind", ("garden", "street", "park"))
def test_an_exterior_does_not_enclose(kind: str) -> None:
    e = entry(kind)
    middle = e.site("x_in") + up(1.6)
    for site in ("x_front", "x_left", "x_right"):
        assert clear(e, middle, e.site(site) + up(1.6)), site
    assert len(e.floors()) >= 1 and e.on_floor(e.site("x_in"))


def test_the_house_is_a_building_seen_from_outside() -> None:
    house = entry("house")
    assert house.setting == "exterior"
    assert solid(house, house.site("x_in") + up(1.0))  # no room to film in
    assert solid(house, house.site("x_door") + up(1.0))
    assert house.site("x_outside")[2] > house.bounds_m()[1][2]  # in front of its door


def test_the_places_the_lexicon_knows_are_the_sets() -> None:
    lex = default_lexicon()
    expected = {
        "kitchen": "kitchen", "room": "room", "office": "office", "bedroom": "bedroom",
        "living room": "living_room", "lounge": "living_room", "classroom": "classroom",
        "shop": "shop", "store": "shop", "hall": "hall", "corridor": "hall",
        "garden": "garden", "yard": "garden", "street": "street", "road": "street",
        "park": "park", "house": "house", "home": "house", "cottage": "house",
        "school": "classroom", "church": "hall", "restaurant": "hall", "hospital": "room",
    }  # fmt: skip
    for word, kind in expected.items():
        assert lex.places[word] == kind, word
    for word in ("garden", "street", "park", "road"):
        assert not lex.listed("nonprops", word), word
    for kind in set(lex.places.values()):
        found = catalogue().resolve(kind)
        assert found.kind == kind and found.note is None, kind
        if kind not in ("door", "table", "desk", "chair"):
            assert found.entry.is_set, kind

"""Setting a held prop down: put_on reaches a table's top and the cup stays on it; put_down, or
a hand let go over nothing, ends on the floor; a give still leaves the prop in the hand's place."""

from __future__ import annotations

import numpy as np
import pytest

from studio.core.time import TimeExpr
from studio.engine.evaluate import Evaluator
from studio.engine.grasp import site_transform
from studio.engine.humanoid import Skeleton
from studio.engine.library import builtin_library
from studio.engine.limits import check_limits
from studio.engine.prop_motion import GRASP_EVENTS, SUPPORT_MARGIN_M, prop_transforms, release_point
from studio.engine.props import RigidTransform, catalogue
from studio.model.content import AnimationContent
from studio.model.kinds import PropClass
from studio.model.project import Character, Clip, Project, Prop, character_tracks

CUP_AT = (0.0, 0.0, 0.6)
TABLE_TOP_M = 0.75
PICK_S, PUT_S, CLIP_S = 0.0, 2.4, 2.4


def _project(put: str, table_at: tuple[float, float, float] | None) -> Project:
    """Nancy picks the cup up from the floor, then sets it down with `put` (same spot)."""
    p = Project()
    p.insert_character(0, Character("nancy", "Nancy"), character_tracks("nancy"))
    p.props.append(Prop("cup1", "cup", PropClass.SMALL, "", CUP_AT))
    if table_at is not None:
        p.props.append(Prop("table1", "table", PropClass.BIG, "", table_at))
    track = p.track("nancy/whole_body")
    pick = AnimationContent("pick_up", prop="cup1")
    track.clips.append(Clip("c1", TimeExpr.at(PICK_S), pick, CLIP_S))
    track.clips.append(Clip("c2", TimeExpr.at(PUT_S), AnimationContent(put, prop="cup1"), CLIP_S))
    return p


def _release_s(put: str) -> float:
    return PUT_S + GRASP_EVENTS[put][1] * CLIP_S


def _cup(ev: Evaluator, t: float) -> RigidTransform:
    return prop_transforms(ev, t)["cup1"]


def _hand(ev: Evaluator, t: float) -> np.ndarray:
    """Where the right hand grips (the cup's handle rides there)."""
    pose = ev.pose("nancy", t)
    posed = pose.skeleton.global_transforms(pose.rotations[0], pose.root_translation[0])
    return site_transform(pose.skeleton, posed, "r_metacarpal_pha2").translation


def _wrist(ev: Evaluator, t: float) -> np.ndarray:
    pose = ev.pose("nancy", t)
    posed = pose.skeleton.global_transforms(pose.rotations[0], pose.root_translation[0])
    wrist: np.ndarray = posed.joint_positions[pose.skeleton.index("r_wrist")]
    return wrist


def _on_table(ev: Evaluator, table_at: tuple[float, float, float], t: float) -> np.ndarray:
    """The cup's base at `t`, checked to lie on the table's top; returned for further checks."""
    cup = _cup(ev, t).translation
    top = catalogue()["table"].top_surface()
    assert top is not None
    assert abs(cup[1] - (table_at[1] + TABLE_TOP_M)) < 0.01
    assert top.covers(cup - np.asarray(table_at))
    return cup


def test_a_table_top_is_its_x_on_box_and_a_ball_has_none() -> None:
    top = catalogue()["table"].top_surface()
    assert top is not None and top.height_m == pytest.approx(TABLE_TOP_M)
    assert top.half_m == pytest.approx((0.6, 0.4))
    assert top.covers((0.55, 0.0, -0.35)) and not top.covers((0.65, 0.0, 0.0))
    assert top.clamp((2.0, 0.0, 0.1), 0.05) == pytest.approx((0.55, 0.1))
    seat = catalogue()["chair"].top_surface()
    assert seat is not None and seat.height_m == pytest.approx(0.47)  # the seat, not the back
    assert catalogue()["ball"].top_surface() is None


def test_put_on_lets_go_at_a_table_top_and_put_down_low() -> None:
    library, skeleton = builtin_library(), Skeleton.standard(2)
    on = release_point(library["put_on"], skeleton)
    down = release_point(library["put_down"], skeleton)
    handle = float(catalogue()["cup"].site("handle")[1])
    assert on[1] == pytest.approx(TABLE_TOP_M + handle, abs=0.01)
    assert on[2] == pytest.approx(0.5, abs=0.01)
    assert down[1] < 0.5


def test_put_on_stays_in_limits_keeps_its_feet_and_starts_as_pick_up_ends() -> None:
    library, skeleton = builtin_library(), Skeleton.standard(2)
    motion = library["put_on"]
    t = np.arange(0.0, motion.duration_s + 1e-9, 1 / 60)
    rotations, translation = motion.sample(t)
    assert check_limits(motion.joints, rotations) == []
    local = skeleton.rest_rotations((len(t),))
    local[:, [skeleton.index(j) for j in motion.joints]] = rotations
    joints = skeleton.global_transforms(local, translation).joint_positions
    assert joints[..., 1].min() > -0.02  # nothing through the floor
    for ankle in ("l_ankle", "r_ankle"):
        track = joints[:, skeleton.index(ankle)]
        assert np.abs(track - track[0]).max() < 0.01  # the feet stay planted
    carry, _ = library["pick_up"].sample(np.array([library["pick_up"].duration_s]))
    start, _ = motion.sample(np.zeros(1))
    shared = [j for j in motion.joints if j in library["pick_up"].joints]
    for j in shared:
        a = carry[0, library["pick_up"].joints.index(j)]
        b = start[0, motion.joints.index(j)]
        assert abs(float(np.dot(a, b))) > 0.999, j


def test_put_on_sets_the_cup_on_the_table_and_it_stays() -> None:
    table_at = (0.0, 0.0, 0.75)  # Nancy stands at the table's x_front
    ev = Evaluator(_project("put_on", table_at))
    np.testing.assert_allclose(_cup(ev, 0.0).translation, CUP_AT)
    attach_s = PICK_S + GRASP_EVENTS["pick_up"][1] * CLIP_S
    np.testing.assert_allclose(_cup(ev, attach_s - 0.01).translation, CUP_AT)
    release_s = _release_s("put_on")
    end = _on_table(ev, table_at, PUT_S + CLIP_S + 1.0)
    for t in (release_s + 0.1, PUT_S + CLIP_S):
        np.testing.assert_allclose(_cup(ev, t).translation, end, atol=1e-9)
    # The hand really goes to the table: the grip reaches where the handle ends up.
    handle = _cup(ev, release_s + 0.1).apply(catalogue()["cup"].site("handle"))
    reach = np.linspace(PUT_S + 0.8, release_s, 12)
    closest = min(float(np.linalg.norm(_hand(ev, t) - handle)) for t in reach)
    assert closest < 0.03
    wrist_low = min(float(_wrist(ev, t)[1]) for t in reach)
    assert wrist_low - TABLE_TOP_M < 0.15
    upright = _cup(ev, release_s + 0.1).rotation
    assert abs(upright[0]) < 1e-9 and abs(upright[2]) < 1e-9  # turned about Y only


def test_a_cup_let_go_just_past_the_edge_is_clamped_onto_the_top() -> None:
    top = catalogue()["table"].top_surface()
    assert top is not None
    # The hand lets go about 0.5 m ahead: put the table's near edge 0.1 m beyond it.
    table_at = (0.0, 0.0, 0.5 + 0.1 + top.half_m[1])
    ev = Evaluator(_project("put_on", table_at))
    let_go = _cup(ev, _release_s("put_on") - 1e-3).translation
    assert not top.covers(let_go - np.asarray(table_at))
    assert top.covers(let_go - np.asarray(table_at), SUPPORT_MARGIN_M)
    end = _on_table(ev, table_at, 6.0)
    radius = catalogue()["cup"].base_radius_m
    assert end[2] - (table_at[2] - top.half_m[1]) == pytest.approx(radius, abs=1e-6)


def test_put_down_beside_a_table_ends_on_the_floor_under_it() -> None:
    ev = Evaluator(_project("put_down", (0.0, 0.0, 0.75)))
    release_s = _release_s("put_down")
    let_go = _cup(ev, release_s - 1e-3).translation
    assert let_go[1] < 0.05  # the squat lets go at the floor, under the table's top...
    end = _cup(ev, 6.0).translation
    assert end[1] == pytest.approx(0.0, abs=1e-9)  # ...so the cup rests on the floor below
    np.testing.assert_allclose(end[[0, 2]], let_go[[0, 2]], atol=0.01)
    np.testing.assert_allclose(_cup(ev, release_s + 1e-3).translation, end, atol=1e-9)


def test_put_on_with_nothing_under_the_hand_drops_to_the_floor() -> None:
    ev = Evaluator(_project("put_on", None))
    assert _cup(ev, 6.0).translation[1] == pytest.approx(0.0, abs=1e-9)


def test_a_give_leaves_the_prop_where_the_hand_let_go() -> None:
    p = _project("give", (0.0, 0.0, 0.75))
    ev = Evaluator(p)
    release_s = _release_s("give")
    let_go = _cup(ev, release_s - 1e-3).translation
    assert let_go[1] > TABLE_TOP_M + 0.05  # over the table: a set-down would land on it
    np.testing.assert_allclose(_cup(ev, 6.0).translation, let_go, atol=0.01)

"""Taking a cup from a table: John stands at a table's front, a cup stands on its top where
`take_point` says, turned as `take_heading_deg` says; `take` brings the hand onto its handle, so
the cup goes into the hand without a jump and is carried up, upright, and the hand never goes
into the table on the way."""

from __future__ import annotations

import math

import numpy as np
import pytest

from studio.core.time import TimeExpr
from studio.engine import quaternion as quat
from studio.engine.evaluate import BLEND_S, Evaluator
from studio.engine.grasp import site_transform
from studio.engine.humanoid import PoseResult, Skeleton
from studio.engine.library import builtin_library
from studio.engine.limits import check_limits
from studio.engine.motion import Motion
from studio.engine.prop_motion import GRASP_EVENTS, prop_places
from studio.engine.props import (
    RigidTransform,
    TopSurface,
    catalogue,
    heading_deg_of,
    rest_transform,
)
from studio.engine.reach import figure_frame, take_heading_deg, take_placement, take_point
from studio.engine.registration import channel_for
from studio.engine.sites import site_position
from studio.model.content import AnimationContent
from studio.model.kinds import BodyChannel, PropClass
from studio.model.project import Character, Clip, Project, Prop, character_tracks

SK = Skeleton.standard(2)
JOHN_AT, JOHN_HEADING_DEG = (1.0, 0.0, 2.0), 90.0
"""John stands off the origin, facing +X: the placement must turn and move with him."""
START_S = 0.5
RATE_HZ = 60.0
CUP = catalogue()["cup"]
HANDLE = CUP.site(CUP.grasp("pick_up").site)


def _table_top() -> TopSurface:
    top = catalogue()["table"].top_surface()
    assert top is not None
    return top


TOP = _table_top()
HAND_POINTS = ["r_wrist", *(n for n in SK.names if SK.regions[SK.index(n)] == "right_hand")]
"""The wrist and every joint of the right hand's fingers."""
TIPS = [f"r_{f}_distal_tip" for f in ("thumb", "index", "middle", "ring", "pinky")]


def _john() -> RigidTransform:
    return figure_frame(SK, JOHN_AT, JOHN_HEADING_DEG)


def take_project() -> Project:
    """John at the table's x_front facing it, the cup where take takes it, one take clip."""
    library = builtin_library()
    p = Project()
    p.insert_character(
        0,
        Character("john", "John", position=JOHN_AT, heading_deg=JOHN_HEADING_DEG),
        character_tracks("john"),
    )
    front = catalogue()["table"].site("x_front")
    table_at = _john().apply(np.array([0.0, 0.0, float(front[2])]))
    p.props.append(
        Prop("table1", "table", PropClass.BIG, "", _xyz(table_at), JOHN_HEADING_DEG + 180.0)
    )
    cup = _john().compose(take_placement(library, SK, CUP))
    p.props.append(
        Prop(
            "cup1", "cup", PropClass.SMALL, "", _xyz(cup.translation), heading_deg_of(cup.rotation)
        )
    )
    clip = Clip("take1", TimeExpr.at(START_S), AnimationContent("take", prop="cup1"), 2.0)
    p.track("john/whole_body").clips.append(clip)
    return p


def _xyz(point: np.ndarray) -> tuple[float, float, float]:
    x, y, z = (float(v) for v in point)
    return (x, y, z)


@pytest.fixture(scope="module")
def ev() -> Evaluator:
    return Evaluator(take_project())


def _posed(ev: Evaluator, t: float) -> PoseResult:
    pose = ev.pose("john", t)
    return pose.skeleton.global_transforms(pose.rotations[0], pose.root_translation[0])


def _grip(ev: Evaluator, t: float) -> np.ndarray:
    return site_transform(SK, _posed(ev, t), "r_metacarpal_pha2").translation


def _attach_s(ev: Evaluator) -> float:
    span = ev.schedule.clip_ranges["take1"]
    return span.start_s + GRASP_EVENTS["take"][1] * span.duration_s


def _table(ev: Evaluator) -> Prop:
    return next(p for p in ev.project.props if p.id == "table1")


def test_take_reaches_a_table_top_ahead_with_the_right_arm_and_a_lean() -> None:
    library = builtin_library()
    motion = library["take"]
    point = take_point(library, SK)
    assert point[1] - HANDLE[1] == pytest.approx(TOP.height_m, abs=0.01)  # a cup on the top
    assert 0.35 <= point[2] <= 0.5 and -0.25 < point[0] < -0.05  # ahead, before the right arm
    assert GRASP_EVENTS["take"][0] == "attach"
    assert motion.duration_s == pytest.approx(2.0)
    regions = {SK.regions[SK.index(j)] for j in motion.registration}
    assert regions <= {"right_arm", "right_hand", "spine"}
    assert channel_for(motion.registration) is BodyChannel.RIGHT_ARM
    t = np.arange(0.0, motion.duration_s + 1e-9, 1.0 / RATE_HZ)
    assert check_limits(motion.joints, motion.sample(t)[0]) == []
    # The hand ends in front of the chest, holding: above the top and nearer than the grasp.
    end = _grip_alone(motion, motion.duration_s)
    assert end[1] > point[1] + 0.25 and end[2] < point[2]


def _grip_alone(motion: Motion, t: float) -> np.ndarray:
    rotations, _ = motion.sample(np.array([t]))
    local = SK.rest_rotations((1,))
    local[:, [SK.index(j) for j in motion.joints]] = rotations
    point: np.ndarray = site_position(SK, SK.global_transforms(local), "r_metacarpal_pha2_pt")[0]
    return point


def test_the_cup_is_turned_with_its_handle_towards_the_hand() -> None:
    library = builtin_library()
    placed = take_placement(library, SK, CUP)
    np.testing.assert_allclose(placed.apply(HANDLE), take_point(library, SK), atol=1e-9)
    heading = take_heading_deg(library, SK, CUP)
    assert heading == pytest.approx(heading_deg_of(placed.rotation), abs=1e-6)
    # The handle is on the cup's side towards the figure's right shoulder, where the hand
    # comes from, and the cup's body stands beyond it.
    handle_side = placed.apply(HANDLE) - placed.translation
    assert handle_side[0] < -0.03 and handle_side[2] < 0.0


def test_the_hand_meets_the_handle_and_the_cup_goes_into_it_without_a_jump(
    ev: Evaluator,
) -> None:
    attach_s = _attach_s(ev)
    cup = next(p for p in ev.project.props if p.id == "cup1")
    handle = rest_transform(cup).apply(HANDLE)
    assert np.linalg.norm(_grip(ev, attach_s) - handle) < 0.03
    before = prop_places(ev, attach_s - 1e-3)["cup1"]
    after = prop_places(ev, attach_s + 1e-3)["cup1"]
    assert before.held_by is None and after.held_by == "john"
    assert np.linalg.norm(after.transform.translation - before.transform.translation) < 0.03
    # The cup stood on the table's top until then.
    top_y = _table(ev).position[1] + TOP.height_m
    assert before.transform.translation[1] == pytest.approx(top_y, abs=0.01)


def test_afterwards_john_carries_the_cup_up_upright(ev: Evaluator) -> None:
    attach_s = _attach_s(ev)
    end_s = ev.schedule.clip_ranges["take1"].end_s
    for t in np.linspace(attach_s + 0.05, end_s, 8):
        place = prop_places(ev, float(t))["cup1"]
        assert place.held_by == "john"
        # Its handle rides on the grip site: the hand carries it.
        np.testing.assert_allclose(place.transform.apply(HANDLE), _grip(ev, float(t)), atol=1e-6)
    # Held at the chest as the clip ends (then, with nothing after it, the arm eases to rest).
    end = prop_places(ev, end_s - BLEND_S)["cup1"].transform
    top_y = _table(ev).position[1] + TOP.height_m
    assert end.translation[1] > top_y + 0.25
    up = quat.rotate(end.rotation, np.array([0.0, 1.0, 0.0]))
    assert math.degrees(math.acos(min(1.0, float(up[1])))) < 10.0  # carried as it stood


def test_the_hand_and_the_cup_never_go_into_the_table(ev: Evaluator) -> None:
    table = rest_transform(_table(ev)).inverse()
    top_y = _table(ev).position[1] + TOP.height_m
    span = ev.schedule.clip_ranges["take1"]
    lowest_m = math.inf
    for t in np.arange(span.start_s, span.end_s + 1e-9, 1.0 / RATE_HZ):
        posed = _posed(ev, float(t))
        points = [posed.joint_positions[SK.index(n)] for n in HAND_POINTS]
        points += [site_position(SK, posed, s) for s in TIPS]
        cup = prop_places(ev, float(t))["cup1"]
        if cup.held_by is not None:
            points.append(cup.transform.translation)  # the cup's base, carried
        for point in points:
            if TOP.covers(table.apply(point)):
                lowest_m = min(lowest_m, float(point[1]) - top_y)
    assert math.isfinite(lowest_m), "the hand reaches over the table's top"
    assert lowest_m > -0.02

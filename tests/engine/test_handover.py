"""A cup handed over: John picks it up and gives it, Mary, facing him at the planned distance,
receives it at the planned offset; the cup goes from his hand into hers where the two hands
meet, and stays there."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pytest

from studio.core.time import TimeExpr
from studio.engine import quaternion as quat
from studio.engine.evaluate import Evaluator
from studio.engine.grasp import site_transform
from studio.engine.handover import (
    HANDOVER_LAG_S,
    Handover,
    event_time_s,
    facing_place,
    grip_point,
    plan_handover,
)
from studio.engine.humanoid import Skeleton
from studio.engine.library import MotionLibrary, builtin_library
from studio.engine.limits import check_limits
from studio.engine.prop_motion import GRASP_EVENTS, prop_places, release_point
from studio.engine.props import catalogue
from studio.engine.registration import channel_for, registration_row
from studio.engine.sites import NEAR_DISTANCE_M
from studio.model.content import AnimationContent
from studio.model.kinds import PropClass
from studio.model.project import Character, Clip, Project, Prop, character_tracks

RATE_HZ = 30.0
GIVE_AT_S = 3.0
CUP = catalogue()["cup"]
HANDLE = CUP.site(CUP.grasp("pick_up").site)


@pytest.fixture(scope="module")
def library() -> MotionLibrary:
    return builtin_library()


@pytest.fixture(scope="module")
def plan(library: MotionLibrary) -> Handover:
    return plan_handover(Skeleton.standard(2), Skeleton.standard(2), library)


def _cup_ahead() -> Prop:
    """The cup on the floor where John's pick_up reaches, its handle turned to him."""
    side = CUP.site(CUP.user_side)
    heading_deg = math.degrees(math.pi - math.atan2(side[0], side[2]))
    return Prop("cup1", "cup", PropClass.SMALL, "", (0.0, 0.0, NEAR_DISTANCE_M), heading_deg)


def _clip(p: Project, library: MotionLibrary, who: str, ident: str, name: str, at_s: float) -> None:
    motion = library[name]
    channel = channel_for(registration_row(motion))
    content = AnimationContent(name, prop="cup1")
    p.track(f"{who}/{channel}").clips.append(
        Clip(ident, TimeExpr.at(at_s), content, motion.duration_s)
    )


def handover_scene(library: MotionLibrary, plan: Handover) -> Project:
    """John at the origin facing +Z, Mary `plan.distance_m` ahead facing him; John picks the
    cup up, gives it at GIVE_AT_S, Mary receives it `plan.receive_offset_s` later; John nods."""
    p = Project()
    where, heading_deg = facing_place((0.0, 0.0, 0.0), 0.0, plan.distance_m)
    p.insert_character(0, Character("john", "John"), character_tracks("john"))
    p.insert_character(
        1,
        Character("mary", "Mary", position=where, heading_deg=heading_deg),
        character_tracks("mary"),
    )
    p.props.append(_cup_ahead())
    _clip(p, library, "john", "pick", "pick_up", 0.0)
    _clip(p, library, "john", "give", "give", GIVE_AT_S)
    _clip(p, library, "mary", "take", "receive", GIVE_AT_S + plan.receive_offset_s)
    # John nods afterwards, so the scene goes on past the end of the receive.
    nod = library["nod"]
    p.track("john/head").clips.append(
        Clip("nod", TimeExpr.at(6.5), AnimationContent("nod"), nod.duration_s)
    )
    return p


@dataclass(frozen=True)
class Played:
    times: np.ndarray
    handle: np.ndarray  # (F, 3) the cup's handle in the world
    holder: list[str | None]
    grips: dict[str, np.ndarray]  # character -> (F, 3) right grip site


def _grip(ev: Evaluator, who: str, t: float) -> np.ndarray:
    pose = ev.pose(who, t)
    posed = pose.skeleton.global_transforms(pose.rotations[0], pose.root_translation[0])
    return site_transform(pose.skeleton, posed, "r_metacarpal_pha2").translation


@pytest.fixture(scope="module")
def played(library: MotionLibrary, plan: Handover) -> tuple[Evaluator, Played]:
    ev = Evaluator(handover_scene(library, plan), library)
    times = np.arange(0.0, ev.schedule.duration_s + 1e-9, 1.0 / RATE_HZ)
    places = [prop_places(ev, float(t))["cup1"] for t in times]
    handle = np.array([place.transform.apply(HANDLE) for place in places])
    grips = {who: np.array([_grip(ev, who, float(t)) for t in times]) for who in ("john", "mary")}
    return ev, Played(times, handle, [place.held_by for place in places], grips)


def _release_s(library: MotionLibrary) -> float:
    return GIVE_AT_S + event_time_s(library["give"], "release")


def test_the_plan_brings_the_two_grips_together(library: MotionLibrary, plan: Handover) -> None:
    # Face to face the grips meet within 5 cm (here a few mm), neither touching the other body.
    assert plan.mismatch_m < 0.05
    assert 0.6 < plan.distance_m < 1.1
    np.testing.assert_allclose(plan.release_m, release_point(library["give"], Skeleton.standard(2)))
    # The receive takes hold just after the give lets go, not before.
    attach_s = plan.receive_offset_s + event_time_s(library["receive"], "attach")
    assert attach_s - event_time_s(library["give"], "release") == pytest.approx(HANDOVER_LAG_S)
    assert 0.0 < HANDOVER_LAG_S < 1.0 / 60.0


def test_the_plan_follows_the_figures(library: MotionLibrary, plan: Handover) -> None:
    tall = plan_handover(Skeleton.standard(2, 1.1), Skeleton.standard(2), library)
    # A taller giver reaches further: the two stand further apart; his hand is higher.
    assert tall.distance_m > plan.distance_m + 0.03
    assert tall.mismatch_m > plan.mismatch_m
    assert tall.receive_offset_s == pytest.approx(plan.receive_offset_s)


def test_receive_reaches_out_and_comes_back_within_limits(library: MotionLibrary) -> None:
    motion = library["receive"]
    assert GRASP_EVENTS["receive"][0] == "attach"
    times = np.arange(0.0, motion.duration_s + 1e-9, 1.0 / 60.0)
    assert check_limits(motion.joints, motion.sample(times)[0]) == []
    held = {j for j, v in motion.registration.items() if v == 2}
    assert held == {"r_shoulder", "r_elbow", "r_wrist"}
    assert {j for j in motion.joints if not j.startswith("r_")} == {"vl5"}
    body = Skeleton.standard(2)
    start, end = grip_point(motion, body, 0.0), grip_point(motion, body, motion.duration_s)
    take = grip_point(motion, body, event_time_s(motion, "attach"))
    assert take[2] > start[2] + 0.3, "the hand goes out to take it"
    assert 1.0 < end[1] < 1.3 and 0.15 < end[2] < 0.4, "and brings it in front of the chest"


def test_the_cup_is_in_johns_hand_then_in_marys(
    library: MotionLibrary, played: tuple[Evaluator, Played]
) -> None:
    _, cup = played
    picked_s = event_time_s(library["pick_up"], "attach")
    release_s = _release_s(library)
    johns = (cup.times > picked_s + 0.05) & (cup.times < release_s - 1e-6)
    marys = cup.times > release_s + HANDOVER_LAG_S + 1e-6
    assert johns.sum() > 30 and cup.times[marys][-1] > 7.0
    assert {cup.holder[i] for i in np.flatnonzero(johns)} == {"john"}
    assert {cup.holder[i] for i in np.flatnonzero(marys)} == {"mary"}
    in_johns = np.linalg.norm(cup.handle[johns] - cup.grips["john"][johns], axis=1)
    in_marys = np.linalg.norm(cup.handle[marys] - cup.grips["mary"][marys], axis=1)
    assert in_johns.max() < 0.05
    assert in_marys.max() < 0.05, "it stays in her hand to the end of the scene"


def test_the_hands_meet_where_the_cup_changes_hands(
    library: MotionLibrary, played: tuple[Evaluator, Played]
) -> None:
    ev, cup = played
    release_s = _release_s(library)
    meet = np.linalg.norm(_grip(ev, "john", release_s) - _grip(ev, "mary", release_s))
    assert meet < 0.05
    # No visible jump: the cup moves no more from frame to frame across the handover than a
    # hand does.
    i = int(np.searchsorted(cup.times, release_s))
    steps = np.linalg.norm(np.diff(cup.handle[i - 5 : i + 5], axis=0), axis=1)
    assert steps.max() < 0.04


def test_mary_faces_john(plan: Handover) -> None:
    where, heading_deg = facing_place((0.0, 0.0, 0.0), 0.0, plan.distance_m)
    assert where == pytest.approx((0.0, 0.0, plan.distance_m))
    assert heading_deg == pytest.approx(180.0)
    # Placed so, she turns about her root's vertical: her grip lands on his along the line.
    axis = Skeleton.standard(2).center("HumanoidRoot") * np.array([1.0, 0.0, 1.0])
    turn = quat.from_axis_angle(np.array([0.0, 1.0, 0.0]), math.radians(heading_deg))
    hers = np.asarray(where) + axis + quat.rotate(turn, plan.attach_m - axis)
    assert hers == pytest.approx(plan.release_m, abs=0.01)

"""Turning and postures that last, played by the built-in library as a viewer would see them:
which way the figure faces and walks, and whether a seated figure stays on its seat."""

from __future__ import annotations

import numpy as np
import pytest

from studio.core.time import TimeExpr
from studio.engine import quaternion as quat
from studio.engine.evaluate import Evaluator
from studio.engine.grasp import site_transform
from studio.engine.humanoid import Skeleton
from studio.engine.library import builtin_library
from studio.engine.motion import Posture
from studio.engine.prop_motion import prop_transforms
from studio.engine.registration import channel_for, registration_row
from studio.model.content import AnimationContent
from studio.model.kinds import PropClass
from studio.model.project import Character, Clip, Project, Prop, character_tracks

LIB = builtin_library()
Item = tuple[str, float, float] | tuple[str, float, float, int, float]


def _project(*clips: Item, heading_deg: float = 0.0) -> Project:
    """Anna, placed at (1, 0, 2) facing `heading_deg`, playing (animation, start, duration
    [, loops, turn_deg]) each on its channel."""
    p = Project()
    anna = Character("anna", "Anna", 1, position=(1.0, 0.0, 2.0), heading_deg=heading_deg)
    p.insert_character(0, anna, character_tracks("anna"))
    for n, item in enumerate(clips):
        anim, start, duration = item[0], item[1], item[2]
        loops, turn = (item[3], item[4]) if len(item) == 5 else (1, 0.0)
        channel = channel_for(registration_row(LIB[anim]))
        p.track(f"anna/{channel.value}").clips.append(
            Clip(
                f"c{n}", TimeExpr.at(start), AnimationContent(anim, turn_deg=turn), duration, loops
            )
        )
    return p


def _facing_deg(ev: Evaluator, times: np.ndarray) -> np.ndarray:
    """The direction the root's front (+Z) points on the floor, degrees from +Z toward +X."""
    front = quat.rotate(ev.pose("anna", times).rotations[:, 0], np.array([0.0, 0.0, 1.0]))
    return np.degrees(np.arctan2(front[:, 0], front[:, 2]))


def _world(ev: Evaluator, t: float, joint: str) -> np.ndarray:
    pose = ev.pose("anna", t)
    posed = pose.skeleton.global_transforms(pose.rotations[0], pose.root_translation[0])
    position: np.ndarray = posed.joint_positions[pose.skeleton.index(joint)]
    return position


def test_the_turn_motion_steps_in_place_on_the_legs_alone() -> None:
    turn = LIB["turn"]
    assert 0.8 <= turn.duration_s <= 1.2
    sk = Skeleton.standard(2)
    regions = {sk.regions[sk.index(j)] for j in [*turn.registration, *turn.joints]}
    assert regions <= {"pelvis", "left_leg", "right_leg"}, "root, pelvis and legs only"
    assert turn.translation is not None and np.allclose(turn.advance_m, 0.0, atol=1e-6)
    t = np.linspace(0.0, turn.duration_s, 61)
    rotations, root = turn.sample(t)
    local = sk.rest_rotations((len(t),))
    local[:, [sk.index(j) for j in turn.joints]] = rotations
    feet = sk.global_transforms(local, root).joint_positions
    lift = {s: feet[:, sk.index(f"{s}_ankle"), 1] - sk.center(f"{s}_ankle")[1] for s in "lr"}
    assert lift["l"].max() > 0.05 and lift["r"].max() > 0.05, "each foot lifts"
    assert abs(lift["l"][-1]) < 0.005 and abs(lift["r"][-1]) < 0.005, "and is set down"
    assert np.all(np.minimum(lift["l"], lift["r"]) < 0.01), "one foot always stands"


def test_a_turn_then_a_walk_walks_the_new_way() -> None:
    ev = Evaluator(_project(("turn", 0.0, 1.0, 1, 90.0), ("walk", 1.0, 1.1, 2, 0.0)))
    heading = ev.heading_deg("anna", np.array([0.0, 0.5, 1.0, 2.0, 4.0]))
    assert np.allclose(heading, [0.0, 45.0, 90.0, 90.0, 90.0])
    times = np.array([0.5, 1.0, 2.0, 3.2])
    assert np.allclose(_facing_deg(ev, times), [45.0, 90.0, 90.0, 90.0], atol=1.0)
    start, end = ev.pose("anna", np.array([1.0, 3.2])).root_translation
    travel = end - start
    assert travel[0] > 2.0 and abs(travel[2]) < 0.05, "walks along +X, where it faces"


def test_turns_add_up_and_a_finished_turn_stays() -> None:
    ev = Evaluator(
        _project(("turn", 0.0, 1.0, 1, 90.0), ("turn", 3.0, 1.0, 2, -135.0), heading_deg=30.0)
    )
    heading = ev.heading_deg("anna", np.array([-1.0, 1.0, 2.5, 4.0, 5.0, 20.0]))
    # The second turn spans both its loops (3 to 5 s): half of it is done at 4 s.
    assert np.allclose(heading, [30.0, 120.0, 120.0, 52.5, -15.0, -15.0])
    facing = _facing_deg(ev, np.array([2.5, 20.0]))
    assert np.allclose(facing, [120.0, -15.0], atol=1.0)


def test_a_clip_that_travels_and_turns_travels_along_its_start_heading() -> None:
    ev = Evaluator(_project(("walk", 0.0, 1.1, 2, 90.0)))
    start, end = ev.pose("anna", np.array([0.0, 2.2])).root_translation
    assert (end - start)[2] > 2.0 and abs((end - start)[0]) < 0.05
    assert np.isclose(_facing_deg(ev, np.array([2.2]))[0], 90.0, atol=1.0)


def test_the_one_frame_path_agrees_with_the_vectorised_one() -> None:
    project = _project(
        ("turn", 0.0, 1.0, 1, 90.0),
        ("walk", 1.0, 1.1, 2, 30.0),
        ("sit_down", 3.5, 2.0),
        ("wave", 7.0, 1.5),
        ("stand_up", 10.0, 2.0),
        ("turn", 12.0, 1.0, 2, -60.0),
        heading_deg=-20.0,
    )
    ev = Evaluator(project)
    times = np.linspace(-0.5, 16.0, 167)
    every = ev.pose("anna", times)
    for i, t in enumerate(times):
        one = ev.pose("anna", float(t))
        assert np.allclose(one.rotations[0], every.rotations[i], atol=1e-9), t
        assert np.allclose(one.root_translation[0], every.root_translation[i], atol=1e-9), t


def test_sit_down_lasts_while_a_wave_plays_over_it() -> None:
    ev = Evaluator(_project(("sit_down", 0.0, 2.0), ("wave", 5.0, 1.5)))
    seated = ev.pose("anna", 2.0).root_translation[0]
    alone = Evaluator(_project(("sit_down", 0.0, 2.0)))
    times = np.arange(2.0, 12.0, 0.1)
    roots = ev.pose("anna", times).root_translation
    assert np.abs(roots[:, 1] - seated[1]).max() < 0.01, "stays seated during and after the wave"
    assert np.abs(roots[:, [0, 2]] - seated[[0, 2]]).max() < 0.01
    waving = _world(ev, 5.75, "r_wrist")
    resting = _world(alone, 5.75, "r_wrist")
    assert waving[1] > _world(ev, 5.75, "skullbase")[1], "the right hand waves above the head"
    assert np.linalg.norm(waving - resting) > 0.3
    assert np.allclose(_world(ev, 9.0, "r_wrist"), _world(alone, 9.0, "r_wrist"), atol=1e-6), (
        "back to the held seated pose after the wave"
    )
    assert np.allclose(_world(ev, 9.0, "l_knee"), _world(alone, 9.0, "l_knee"), atol=1e-9)


def test_sit_down_stand_up_walk_is_standing_again() -> None:
    ev = Evaluator(
        _project(("sit_down", 0.0, 2.0), ("stand_up", 6.0, 2.0), ("walk", 8.5, 1.1, 2, 0.0))
    )
    roots = ev.pose("anna", np.array([4.0, 6.0, 6.1, 6.2, 8.0, 8.3])).root_translation
    seated = roots[0, 1]
    assert seated < -0.4
    assert np.all(np.abs(roots[1:4, 1] - seated) < 0.02), "stand_up starts from the seat"
    assert abs(roots[4, 1]) < 0.01 and abs(roots[5, 1]) < 0.01, "standing after stand_up"
    assert np.allclose(roots[4, [0, 2]], [1.0, 2.0], atol=0.01), "back where it stood"
    walk = ev.pose("anna", np.arange(8.6, 10.7, 0.1)).root_translation
    assert np.all(walk[:, 1] > -0.08), "walks at standing height"
    hip = _world(ev, 8.0, "l_hip")[1]
    assert hip > 0.85, "legs straight again"


def test_a_seated_figure_with_nothing_after_stays_seated() -> None:
    ev = Evaluator(_project(("sit_down", 0.0, 2.0)))
    seated = ev.pose("anna", 2.0)
    later = ev.pose("anna", np.array([30.0, 600.0]))
    assert np.allclose(later.root_translation, seated.root_translation[0], atol=1e-9)
    assert np.allclose(later.rotations, seated.rotations[0], atol=1e-9)


@pytest.mark.parametrize(("name", "posture"), [("lie_down", "lying"), ("sleep", "lying")])
def test_lying_lasts_and_sleep_lies_on_the_floor(name: str, posture: str) -> None:
    assert LIB[name].ends_in is Posture(posture)
    duration = LIB[name].duration_s
    ev = Evaluator(_project((name, 0.0, duration), ("nod", duration + 2.0, 1.0)))
    head = [_world(ev, t, "skullbase")[1] for t in (duration, duration + 2.5, duration + 10.0)]
    assert max(head) < 0.4, "lies on the floor, and keeps lying"


def test_postures_are_set_on_the_library() -> None:
    assert LIB["sit_down"].ends_in is Posture.SEATED
    assert LIB["stand_up"].starts_in is Posture.SEATED
    assert LIB["stand_up"].ends_in is Posture.STANDING
    assert LIB["lie_down"].ends_in is Posture.LYING
    assert LIB["walk"].ends_in is Posture.STANDING and LIB["wave"].ends_in is Posture.STANDING


def _cup_project(turn_deg: float) -> Project:
    """Anna picks up a cup ahead of her, then (at 3 s) turns `turn_deg` holding it."""
    project = _project(("turn", 3.0, 1.0, 1, turn_deg))
    project.props.append(Prop("cup1", "cup", PropClass.SMALL, "", (1.0, 0.0, 2.6), 180.0))
    project.track("anna/whole_body").clips.append(
        Clip("pick", TimeExpr.at(0.0), AnimationContent("pick_up", prop="cup1"), 2.4)
    )
    return project


def test_a_held_cup_turns_with_the_hand() -> None:
    ev = Evaluator(_cup_project(180.0))
    places = [prop_transforms(ev, t)["cup1"].translation for t in (2.9, 3.5, 5.0)]
    hands = [_site(ev, t, "r_metacarpal_pha2") for t in (2.9, 3.5, 5.0)]
    gaps = [float(np.linalg.norm(p - h)) for p, h in zip(places, hands, strict=True)]
    assert max(gaps) - min(gaps) < 1e-3, "the cup keeps its place on the hand"
    # Turned half round about the root, the cup is where it would be unturned, mirrored.
    still = prop_transforms(Evaluator(_cup_project(0.0)), 5.0)["cup1"].translation
    pivot = np.array([1.0, 0.0, 2.0 + Skeleton.standard(1).centers[0][2]])
    mirrored = pivot + (still - pivot) * np.array([-1.0, 1.0, -1.0])
    assert np.linalg.norm(still - places[2]) > 0.1
    assert np.allclose(places[2], mirrored, atol=1e-6)


def _site(ev: Evaluator, t: float, site: str) -> np.ndarray:
    pose = ev.pose("anna", t)
    posed = pose.skeleton.global_transforms(pose.rotations[0], pose.root_translation[0])
    where: np.ndarray = site_transform(pose.skeleton, posed, site).translation
    return where

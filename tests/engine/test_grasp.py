"""Hand postures (Fig. 11) by forward kinematics, grasp targets, and props held in a moving hand."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from studio.core.errors import UsageError
from studio.engine import quaternion as quat
from studio.engine.grasp import attach, grasp_target, pick_up, site_transform
from studio.engine.hand_postures import (
    UnknownPostureError,
    apply_posture,
    hand_joints,
    mirror,
    posture,
    postures,
)
from studio.engine.humanoid import PoseResult, Skeleton
from studio.engine.props import RigidTransform, UnknownPurposeError, catalogue
from studio.engine.sites import canonical_site_name, site_position
from studio.model.project import Prop

LOA2 = Skeleton.standard(2)
FINGERS = ("index", "middle", "ring", "pinky")
Y = np.array([0.0, 1.0, 0.0])


def posed(name: str, hand: str = "right", skeleton: Skeleton = LOA2) -> PoseResult:
    result = apply_posture(skeleton, skeleton.rest_rotations(), name, hand)
    return skeleton.global_transforms(result.local_rotations)


def tip(pose: PoseResult, hand: str, finger: str) -> np.ndarray:
    return site_position(LOA2, pose, f"{hand[0]}_{finger}_distal_tip")


def palm(pose: PoseResult, hand: str) -> np.ndarray:
    """The middle of the palm: halfway between the metacarpal heads of fingers 2 and 5."""
    ends = [site_position(LOA2, pose, f"{hand[0]}_metacarpal_pha{n}") for n in (2, 5)]
    return 0.5 * (ends[0] + ends[1])


def hand_points(pose: PoseResult, hand: str) -> np.ndarray:
    joints = [LOA2.index(j) for j in hand_joints(hand)]
    tips = [tip(pose, hand, f) for f in ("thumb", *FINGERS)]
    return np.vstack([pose.joint_positions[joints], tips])


def test_the_four_postures_attach_where_the_paper_says() -> None:
    assert posture("grip").attach_site == "metacarpal_pha2"
    assert posture("pincer_grip").attach_site == "metacarpal_pha2"
    assert posture("palm_push").attach_site == "metacarpal_pha5"
    assert posture("index_pointing").attach_site == "index_distal_tip"
    assert posture("relaxed").attach_site is None
    assert posture("point") is posture("index_pointing")
    for shape in postures().values():
        for hand in ("left", "right"):
            site = shape.site_for(hand)
            if site is not None:
                assert canonical_site_name(site).startswith(hand[0])
    with pytest.raises(UnknownPostureError, match="fist"):
        posture("fist")


@pytest.mark.parametrize("hand", ["left", "right"])
def test_grip_closes_the_fingers_towards_the_palm(hand: str) -> None:
    rest, grip = posed("open", hand), posed("grip", hand)
    for finger in FINGERS:
        before = np.linalg.norm(tip(rest, hand, finger) - palm(rest, hand))
        after = np.linalg.norm(tip(grip, hand, finger) - palm(grip, hand))
        assert after < before - 0.03, finger
        # the palm faces the thigh: curling brings the tips towards the body's midline
        assert abs(tip(grip, hand, finger)[0]) < abs(tip(rest, hand, finger)[0]) - 0.02
    assert np.linalg.norm(tip(grip, hand, "thumb") - tip(grip, hand, "index")) < 0.05
    extent = np.ptp(hand_points(grip, hand), axis=0)
    rest_extent = np.ptp(hand_points(rest, hand), axis=0)
    assert np.linalg.norm(extent) < 0.8 * np.linalg.norm(rest_extent)
    assert np.all(extent[1:] < rest_extent[1:])


def test_pointing_keeps_the_index_straight_while_the_others_curl() -> None:
    rest, point = posed("open"), posed("index_pointing")
    assert np.allclose(tip(point, "right", "index"), tip(rest, "right", "index"))
    for finger in ("middle", "ring", "pinky"):
        before = np.linalg.norm(tip(rest, "right", finger) - palm(rest, "right"))
        after = np.linalg.norm(tip(point, "right", finger) - palm(point, "right"))
        assert after < before - 0.05, finger


def test_pincer_grip_brings_thumb_and_index_tips_together() -> None:
    pincer = posed("pincer_grip")
    assert np.linalg.norm(tip(pincer, "right", "thumb") - tip(pincer, "right", "index")) < 0.01
    assert (
        np.linalg.norm(tip(posed("open"), "right", "thumb") - tip(posed("open"), "right", "index"))
        > 0.1
    )


def test_palm_push_keeps_the_fingers_flat_and_back_from_the_palm() -> None:
    rest, push = posed("open"), posed("palm_push")
    for finger in FINGERS:
        assert abs(tip(push, "right", finger)[0]) > abs(tip(rest, "right", finger)[0])


@pytest.mark.parametrize("name", sorted(postures()))
def test_the_left_hand_mirrors_the_right_by_forward_kinematics(name: str) -> None:
    # The figure's joint centres are symmetric (its tip sites are not quite): compare joints.
    right, left = posed(name, "right"), posed(name, "left")
    r = [LOA2.index(j) for j in hand_joints("right")]
    m = [LOA2.index(j) for j in hand_joints("left")]
    flip = np.array([-1.0, 1.0, 1.0])
    assert np.allclose(left.joint_positions[m], right.joint_positions[r] * flip, atol=1e-9)
    assert np.allclose(left.global_rotations[m], mirror(right.global_rotations[r]), atol=1e-9)
    # a fingertip carried by the mirrored rotations lands on the mirrored right fingertip
    for finger in ("thumb", *FINGERS):
        end = LOA2.index(f"r_{finger}3")
        offset = tip(posed("open"), "right", finger) - LOA2.centers[end]
        mirrored_end = LOA2.index(f"l_{finger}3")
        left_tip = left.joint_positions[mirrored_end] + quat.rotate(
            left.global_rotations[mirrored_end], offset * flip
        )
        assert np.allclose(left_tip, tip(right, "right", finger) * flip, atol=1e-9)


@given(
    st.lists(st.floats(-1.0, 1.0), min_size=3, max_size=3),
    st.floats(-math.pi, math.pi),
    st.lists(st.floats(-1.0, 1.0), min_size=3, max_size=3),
)
def test_mirror_reflects_a_rotation_across_the_sagittal_plane(
    axis: list[float], angle: float, vector: list[float]
) -> None:
    q = quat.from_axis_angle(np.array(axis), angle)
    flip = np.array([-1.0, 1.0, 1.0])
    v = np.array(vector)
    assert np.allclose(quat.rotate(mirror(q), flip * v), flip * quat.rotate(q, v), atol=1e-9)


def test_loa1_has_no_fingers_to_pose_and_says_so() -> None:
    loa1 = Skeleton.standard(1)
    rest = loa1.rest_rotations()
    result = apply_posture(loa1, rest, "grip", "right")
    assert result.applied == ()
    assert set(result.skipped) == set(hand_joints("right"))
    assert np.array_equal(result.local_rotations, rest)


def test_a_grip_closes_over_frames_by_weight() -> None:
    weights = np.linspace(0.0, 1.0, 6)
    result = apply_posture(LOA2, LOA2.rest_rotations((6,)), "grip", "right", weights)
    pose = LOA2.global_transforms(result.local_rotations)
    distance = np.linalg.norm(tip(pose, "right", "middle") - palm(pose, "right"), axis=-1)
    assert np.all(np.diff(distance) < 0.0)
    assert np.allclose(result.local_rotations[0], LOA2.rest_rotations())
    assert result.applied == hand_joints("right") and result.skipped == ()


def test_grasp_target_finds_the_drawer_knob_of_a_placed_desk() -> None:
    desk = catalogue()["desk"]
    where = RigidTransform.of(quat.from_axis_angle(Y, math.pi), [0.0, 0.0, 1.0])
    target = grasp_target(desk, where, "open")
    assert (target.prop_site, target.posture.name, target.hand_site) == (
        "drawer_knob",
        "grip",
        "metacarpal_pha2",
    )
    assert target.approach == "x_back"
    knob = desk.site("drawer_knob")
    assert np.allclose(target.position, [-knob[0], knob[1], 1.0 - knob[2]])
    assert grasp_target(desk, where, "push").hand_site == "metacarpal_pha5"
    assert grasp_target(catalogue()["cup"], where, "pick_up", "pincer_grip").prop_site == "rim"
    with pytest.raises(UnknownPurposeError):
        grasp_target(catalogue()["house"], where, "pick_up")


def turning_wrist(frames: int = 60) -> PoseResult:
    """The right arm raised and bent, the wrist rolling and bending through a full turn."""
    local = LOA2.rest_rotations((frames,))
    angle = np.linspace(0.0, 2.0 * math.pi, frames)
    local[:, LOA2.index("r_shoulder")] = quat.from_axis_angle([1.0, 0.0, 0.0], -0.8)
    local[:, LOA2.index("r_elbow")] = quat.from_axis_angle([1.0, 0.0, 0.0], -0.4 * angle)
    local[:, LOA2.index("r_wrist")] = quat.from_axis_angle([0.3, 1.0, 0.5], angle)
    local = apply_posture(LOA2, local, "grip", "right").local_rotations
    return LOA2.global_transforms(local, np.stack([0.01 * angle, 0 * angle, angle], -1))


def test_a_picked_up_prop_keeps_its_grasp_site_on_the_hand_site_every_frame() -> None:
    pose = turning_wrist()
    cup = catalogue()["cup"]
    hand_site = site_position(LOA2, pose, "r_metacarpal_pha2")
    start = RigidTransform.of(quat.from_axis_angle(Y, 0.7), hand_site[0] + [0.0, 0.0, 0.02])
    first = PoseResult(pose.global_rotations[0], pose.joint_positions[0])
    held = pick_up(Prop("c1", "cup"), cup, start, LOA2, first, character="ann", hand="right")
    assert (held.prop_id, held.character, held.hand) == ("c1", "ann", "right")
    assert held.site == "r_metacarpal_pha2_pt"
    world = held.transforms(LOA2, pose)
    handle = world.apply(cup.site("handle"))
    assert np.max(np.linalg.norm(handle - hand_site, axis=-1)) < 1e-3
    # the cup keeps the turn it had when taken, then turns with the hand
    assert abs(float(np.dot(world.rotation[0], start.rotation))) == pytest.approx(1.0)
    wrist = pose.global_rotations[:, LOA2.index("r_wrist")]
    relative = quat.multiply(quat.conjugate(wrist), world.rotation)
    assert np.allclose(np.abs(relative @ relative[0]), 1.0)
    assert np.ptp(world.rotation, axis=0).max() > 0.5  # it really moved


def test_attach_rides_on_any_body_site_and_on_loa1_bodies() -> None:
    hat = attach("hat", "hanim skull tip", character="bob")
    assert hat.hand is None and hat.site == "skull_tip"
    loa1 = Skeleton.standard(1)
    pose = loa1.rest_pose()
    held = attach(
        Prop("b", "ball"), "l_index_distal_tip", character="bob", grasp_site_m=[0.1, 0, 0]
    )
    assert held.hand == "left"
    where = held.transforms(loa1, pose).apply([0.1, 0.0, 0.0])
    assert np.allclose(where, site_position(loa1, pose, "l_index_distal_tip"))
    assert np.allclose(site_transform(loa1, pose, "l_index_distal_tip").rotation, quat.identity())
    with pytest.raises(UsageError, match="space site"):
        attach("b", "x_front", character="bob")

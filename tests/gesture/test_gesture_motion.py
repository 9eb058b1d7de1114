"""Gesture keys as arm motion (the Hello World keys), and the four procedural primitives."""

from __future__ import annotations

import numpy as np
import pytest

from studio.engine import quaternion as quat
from studio.engine.humanoid import Skeleton
from studio.engine.motion import LoopMode, Motion
from studio.engine.registration import channel_for
from studio.gesture import ik, primitives
from studio.gesture.gesture_motion import gesture_to_motion
from studio.gesture.hand_shapes import shape_pose
from studio.model.content import GestureContent, HandShapeKey, MotionKey, PalmKey, PhaseTime
from studio.model.kinds import BodyChannel, Handedness

BODY = Skeleton.standard(2)
RIGHT = ik.ArmChain.from_skeleton(BODY, "right")


def _hello(time_s: float, angle: float, xyz: tuple[float, float, float], hand: Handedness):  # type: ignore[no-untyped-def]
    return GestureContent(
        hand,
        (HandShapeKey(PhaseTime(0.0), 7),),
        (PalmKey(PhaseTime(0.0), angle, (0.0, 0.0, -1.0)),),
        (MotionKey(PhaseTime(time_s), xyz),),
    )


RAISE = _hello(0.0, 200.0, (-7.0, 45.0, 3.0), Handedness.RIGHT)
BEAT = _hello(0.1, 120.0, (-15.0, 40.0, 3.0), Handedness.RIGHT)


def _pose(motion: Motion, t: float):  # type: ignore[no-untyped-def]
    rotations, _ = motion.sample(np.array([t]))
    full = BODY.rest_rotations()
    for column, joint in enumerate(motion.joints):
        full[BODY.index(joint)] = rotations[0, column]
    return BODY.global_transforms(full)


def _joint(motion: Motion, t: float, name: str) -> np.ndarray:
    position: np.ndarray = _pose(motion, t).joint_positions[BODY.index(name)]
    return position


def test_the_first_hello_world_key_raises_the_right_hand_above_the_head() -> None:
    motion = gesture_to_motion(RAISE, 0.2, BODY, "hello")
    wrist = _joint(motion, 0.1, "r_wrist")
    assert wrist[1] > _joint(motion, 0.1, "skullbase")[1] + 0.2
    assert _joint(motion, 0.1, "l_wrist")[1] == pytest.approx(BODY.center("l_wrist")[1])


def test_the_palm_faces_the_audience_with_the_fingers_up() -> None:
    pose = _pose(gesture_to_motion(RAISE, 0.2, BODY), 0.1)
    hand = pose.global_rotations[BODY.index("r_wrist")]
    assert ik.palm_normal(hand, "right") @ np.array([0.0, 0.0, 1.0]) > 0.99
    assert quat.rotate(hand, [0.0, -1.0, 0.0])[1] > 0.9


def test_the_second_key_moves_the_right_hand_to_the_figures_right() -> None:
    raised = _joint(gesture_to_motion(RAISE, 0.2, BODY), 0.2, "r_wrist")
    beat = gesture_to_motion(BEAT, 0.2, BODY)
    moved = _joint(beat, 0.1, "r_wrist")
    assert moved[0] < raised[0] - 0.05  # -X is the figure's right
    assert moved[1] > _joint(beat, 0.1, "skullbase")[1]
    # before its key at 0.1 s the hand is on its way there from rest (preparation)
    assert BODY.center("r_wrist")[1] < _joint(beat, 0.05, "r_wrist")[1] < moved[1]


def test_the_hand_shape_is_the_open_claw() -> None:
    motion = gesture_to_motion(RAISE, 0.2, BODY)
    rotations, _ = motion.sample(np.array([0.1]))
    claw = shape_pose(7)
    for joint in ("r_index2", "r_middle2", "r_thumb3"):
        q = rotations[0, motion.joints.index(joint)]
        assert abs(np.dot(q, claw[joint])) == pytest.approx(1.0, abs=1e-6)


def test_the_motion_plays_once_on_the_right_arm_channel() -> None:
    motion = gesture_to_motion(RAISE, 0.2, BODY)
    assert motion.loop is LoopMode.ONCE
    assert {"r_sternoclavicular", "r_wrist", "r_index3"} <= set(motion.registration)
    assert set(motion.registration.values()) == {2}
    assert channel_for(motion.registration, BODY) is BodyChannel.RIGHT_ARM


def test_both_hands_are_mirror_images_on_the_upper_body_channel() -> None:
    both = _hello(0.0, 200.0, (-7.0, 45.0, 3.0), Handedness.BOTH)
    motion = gesture_to_motion(both, 0.2, BODY)
    for joint in ("wrist", "elbow", "index3", "thumb3"):
        right = _joint(motion, 0.1, f"r_{joint}")
        assert np.allclose(_joint(motion, 0.1, f"l_{joint}"), right * [-1, 1, 1], atol=1e-6)
    assert channel_for(motion.registration, BODY) is BodyChannel.UPPER_BODY


def test_a_left_key_puts_the_left_hand_where_it_says() -> None:
    left = _hello(0.0, -200.0, (7.0, 45.0, 3.0), Handedness.LEFT)
    motion = gesture_to_motion(left, 0.2, BODY)
    origin = 0.5 * (BODY.center("r_shoulder") + BODY.center("l_shoulder"))
    assert np.allclose(
        _joint(motion, 0.1, "l_wrist"), origin + np.array([0.07, 0.45, -0.03]), atol=0.01
    )
    assert channel_for(motion.registration, BODY) is BodyChannel.LEFT_ARM


# --- the four primitives ----------------------------------------------------------------------


def test_joint_interpolation_goes_from_one_configuration_to_the_other() -> None:
    start = {"r_elbow": quat.identity()}
    end = {"r_elbow": quat.from_axis_angle((1, 0, 0), np.deg2rad(-90.0))}
    out = primitives.joint_interpolation(start, end, np.linspace(0, 1, 5), 1.0)
    angles = np.rad2deg(quat.to_axis_angle(out["r_elbow"])[:, 3])
    assert angles[0] == pytest.approx(0.0) and angles[-1] == pytest.approx(90.0)
    assert np.all(np.diff(angles) > 0)


def test_function_based_interpolation_follows_the_function() -> None:
    centre = RIGHT.shoulder_m + np.array([0.0, -0.2, 0.3])

    def circle(t: np.ndarray) -> np.ndarray:
        return centre + 0.1 * np.stack([np.cos(t), np.sin(t), 0 * t], axis=-1)

    t = np.linspace(0, 2 * np.pi, 24)
    pose = primitives.function_interpolation(RIGHT, circle, t)
    assert np.allclose(pose.wrist_m, circle(t), atol=1e-9) and pose.reachable.all()


def test_frame_interpolation_ends_at_the_intended_frame() -> None:
    start = (RIGHT.shoulder_m + RIGHT.upper_m + RIGHT.fore_m, quat.identity())
    goal = (
        RIGHT.shoulder_m + np.array([0.05, -0.15, 0.35]),
        ik.hand_rotation((0, -1, 0), 0, "right"),
    )
    pose = primitives.frame_interpolation(RIGHT, start, goal, np.linspace(0, 0.5, 17), 0.5)
    assert np.allclose(pose.wrist_m[-1], goal[0], atol=1e-9)
    hand = quat.multiply(quat.multiply(pose.shoulder[-1], pose.elbow[-1]), pose.wrist[-1])
    assert abs(np.dot(hand, goal[1])) == pytest.approx(1.0, abs=1e-4)
    assert np.allclose(pose.wrist_m[8], 0.5 * (start[0] + goal[0]), atol=0.01)


def test_inverse_velocity_moves_the_hand_along_the_commanded_velocity() -> None:
    arm = ik.solve_arm(RIGHT, RIGHT.shoulder_m + np.array([0.0, -0.25, 0.3]))
    state = primitives.ArmState(arm.shoulder, float(np.deg2rad(arm.flexion_deg)), quat.identity())
    velocity = np.array([0.0, 0.2, 0.1])  # up and forward, m/s
    states = primitives.inverse_velocity(RIGHT, state, velocity, np.zeros(3), 0.5)
    p0, r0 = primitives.hand_frame(RIGHT, states[0])
    p1, r1 = primitives.hand_frame(RIGHT, states[-1])
    assert np.linalg.norm(p1 - (p0 + 0.5 * velocity)) < 0.003
    assert abs(np.dot(r0, r1)) == pytest.approx(1.0, abs=1e-4)  # no turn asked, none made

"""Two-bone arm IK: reaching, clamping, the elbow's hinge, the palm, mirror symmetry."""

from __future__ import annotations

import numpy as np
import pytest

from studio.engine import quaternion as quat
from studio.engine.hand_postures import mirror
from studio.engine.humanoid import Skeleton
from studio.gesture import ik

BODY = Skeleton.standard(2)
RIGHT = ik.ArmChain.from_skeleton(BODY, "right")
LEFT = ik.ArmChain.from_skeleton(BODY, "left")
RNG = np.random.default_rng(7)


def _fk(pose: ik.ArmPose, chain: ik.ArmChain):  # type: ignore[no-untyped-def]
    frames = pose.shoulder.shape[:-1]
    rotations = BODY.rest_rotations(frames)
    for joint, q in zip(chain.joints, (pose.shoulder, pose.elbow, pose.wrist), strict=True):
        rotations[..., BODY.index(joint), :] = q
    return BODY.global_transforms(rotations)


def _reachable_targets(count: int) -> np.ndarray:
    direction = RNG.normal(size=(count, 3))
    direction /= np.linalg.norm(direction, axis=1, keepdims=True)
    near, far = RIGHT.reach_m
    return RIGHT.shoulder_m + direction * RNG.uniform(near + 0.02, far - 0.01, (count, 1))


def test_a_reachable_target_is_reached_within_a_centimetre() -> None:
    targets = _reachable_targets(200)
    pose = ik.reach(RIGHT, targets)
    wrist = _fk(pose, RIGHT).joint_positions[:, BODY.index("r_wrist")]
    assert pose.reachable.all()
    assert np.linalg.norm(wrist - targets, axis=1).max() < 0.01


def test_an_unreachable_target_is_clamped_to_full_reach_on_the_line_to_it() -> None:
    target = RIGHT.shoulder_m + np.array([-1.0, 0.2, 0.3])
    pose = ik.reach(RIGHT, target)
    wrist = _fk(pose, RIGHT).joint_positions[BODY.index("r_wrist")]
    assert not pose.reachable
    along = (wrist - RIGHT.shoulder_m) / np.linalg.norm(wrist - RIGHT.shoulder_m)
    towards = (target - RIGHT.shoulder_m) / np.linalg.norm(target - RIGHT.shoulder_m)
    assert np.linalg.norm(wrist - RIGHT.shoulder_m) == pytest.approx(RIGHT.reach_m[1], abs=1e-6)
    assert np.dot(along, towards) == pytest.approx(1.0, abs=1e-9)


def test_the_elbow_only_flexes_within_its_range() -> None:
    targets = np.concatenate([_reachable_targets(100), RIGHT.shoulder_m + RNG.normal(size=(50, 3))])
    pose = ik.solve_arm(RIGHT, targets)
    assert (pose.flexion_deg >= 0).all() and (pose.flexion_deg <= 150).all()
    # a pure hinge about the upper arm's X, folding the forearm forwards: never backwards
    axis_angle = quat.to_axis_angle(pose.elbow)
    bent = axis_angle[:, 3] > 1e-6
    assert np.allclose(axis_angle[bent, :3], [-1.0, 0.0, 0.0])


def test_the_elbow_points_down_and_out_by_default() -> None:
    target = RIGHT.shoulder_m + np.array([0.05, -0.1, 0.35])  # hand in front of the chest
    elbow = _fk(ik.reach(RIGHT, target), RIGHT).joint_positions[BODY.index("r_elbow")]
    assert elbow[1] < RIGHT.shoulder_m[1] and elbow[0] < target[0]


@pytest.mark.parametrize(
    ("offset", "normal", "angle"),
    [
        ((-0.07, 0.45, -0.03), (0.0, 0.0, 1.0), 200.0),  # Hello World: hand up, palm forward
        ((0.05, -0.15, 0.35), (0.0, -1.0, 0.0), 0.0),  # palm down in front of the chest
        ((0.0, -0.2, 0.3), (1.0, 0.0, 0.0), 90.0),  # palm to the left, fingers forward
    ],
)
def test_the_palm_faces_where_it_is_asked(
    offset: tuple[float, float, float], normal: tuple[float, float, float], angle: float
) -> None:
    origin = 0.5 * (BODY.center("r_shoulder") + BODY.center("l_shoulder"))
    hand = ik.hand_rotation(normal, angle, "right")
    pose = ik.reach(RIGHT, origin + np.array(offset), hand)
    reached = _fk(pose, RIGHT).global_rotations[BODY.index("r_wrist")]
    facing = ik.palm_normal(reached, "right")
    assert np.degrees(np.arccos(np.clip(np.dot(facing, normal), -1, 1))) < 3.0


def test_the_palm_angle_turns_the_fingers_left_handedly_from_pointing_down() -> None:
    fingers = quat.rotate(ik.hand_rotation((0, 0, 1), 90.0, "right"), (0.0, -1.0, 0.0))
    # about +Z (palm forward) a left-handed quarter turn takes "down" to the figure's right (-X)
    assert np.allclose(fingers, [-1.0, 0.0, 0.0], atol=1e-9)


def test_the_left_arm_for_a_mirrored_target_is_the_right_arm_mirrored() -> None:
    targets = _reachable_targets(50)
    normals = RNG.normal(size=(50, 3))
    angles = RNG.uniform(-180, 180, 50)
    right = ik.reach(RIGHT, targets, ik.hand_rotation(normals, angles, "right"))
    left_hand = ik.hand_rotation(ik.mirror_point(normals), -angles, "left")
    left = ik.reach(LEFT, ik.mirror_point(targets), left_hand)
    for r, l_ in zip(right[:3], left[:3], strict=True):
        assert np.allclose(np.abs(np.sum(mirror(r) * l_, axis=-1)), 1.0, atol=1e-6)


def test_a_side_that_is_no_arm_is_refused() -> None:
    with pytest.raises(ik.UsageError):
        ik.ArmChain.from_skeleton(BODY, "middle")

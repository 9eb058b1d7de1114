"""Hand shapes: the numbered library, the mirror for the left hand, blends of two shapes."""

from __future__ import annotations

import numpy as np
import pytest

from studio.engine import quaternion as quat
from studio.engine.humanoid import Skeleton
from studio.engine.sites import site_position
from studio.gesture.hand_shapes import (
    UnknownHandShapeError,
    blend,
    hand_shapes,
    key_pose,
    shape_pose,
)
from studio.model.content import HandShapeKey, PhaseTime

BODY = Skeleton.standard(2)
FINGERS = ("index", "middle", "ring", "pinky")


def _posed(pose: dict[str, np.ndarray]):  # type: ignore[no-untyped-def]
    rotations = BODY.rest_rotations()
    for joint, q in pose.items():
        rotations[BODY.index(joint)] = q
    return BODY.global_transforms(rotations)


def _angle_deg(q: np.ndarray) -> float:
    return float(np.rad2deg(quat.to_axis_angle(q)[3]))


def _palm_centre() -> np.ndarray:
    return 0.5 * (BODY.center("r_wrist") + BODY.center("r_middle1"))


def test_the_library_has_at_least_twelve_documented_shapes() -> None:
    shapes = hand_shapes()
    assert set(range(1, 13)) <= set(shapes)
    assert shapes[7].name == "open claw" and shapes[1].name == "fist"
    assert all(s.description for s in shapes.values())


def test_the_open_claw_bends_the_middle_joints_more_than_the_flat_hand() -> None:
    claw, flat = shape_pose(7), shape_pose(2)
    for finger in FINGERS:
        assert _angle_deg(claw[f"r_{finger}2"]) > _angle_deg(flat[f"r_{finger}2"]) + 45
        # knuckles nearly straight: a claw, not a fist
        assert _angle_deg(claw[f"r_{finger}2"]) > _angle_deg(claw[f"r_{finger}1"])


def test_the_fist_closes_the_fingertips_to_the_palm() -> None:
    fist, flat = _posed(shape_pose(1)), _posed(shape_pose(2))
    for finger in FINGERS:
        closed = site_position(BODY, fist, f"r_{finger}_distal_tip") - _palm_centre()
        open_ = site_position(BODY, flat, f"r_{finger}_distal_tip") - _palm_centre()
        assert np.linalg.norm(closed) < 0.06 < np.linalg.norm(open_)


def test_the_o_shape_brings_thumb_and_index_tips_together() -> None:
    o_shape = _posed(shape_pose(8))
    gap = site_position(BODY, o_shape, "r_thumb_distal_tip") - site_position(
        BODY, o_shape, "r_index_distal_tip"
    )
    assert np.linalg.norm(gap) < 0.025


def test_blend_zero_and_one_are_the_shapes_and_a_half_lies_between() -> None:
    fist, flat = shape_pose(1), shape_pose(5)
    for joint, q in blend(1, 5, 0.0).items():
        assert np.allclose(np.abs(np.dot(q, fist[joint])), 1.0)
    for joint, q in blend(1, 5, 1.0).items():
        assert np.allclose(np.abs(np.dot(q, flat[joint])), 1.0)
    half = blend(1, 5, 0.5)["r_index2"]
    assert _angle_deg(half) == pytest.approx(0.5 * _angle_deg(fist["r_index2"]), abs=0.5)


def test_a_key_with_a_second_shape_blends_by_its_parameter() -> None:
    key = HandShapeKey(PhaseTime(0.0), shape=1, blend_shape=5, blend=0.25)
    assert np.allclose(key_pose(key)["r_index2"], blend(1, 5, 0.25)["r_index2"])


def test_the_left_hand_is_the_mirror_image_of_the_right() -> None:
    for shape in hand_shapes():
        right, left = _posed(shape_pose(shape, "right")), _posed(shape_pose(shape, "left"))
        for finger in ("thumb", *FINGERS):
            r = right.joint_positions[BODY.index(f"r_{finger}3")]
            l_ = left.joint_positions[BODY.index(f"l_{finger}3")]
            assert np.allclose(l_, r * [-1, 1, 1], atol=1e-9)


def test_an_unknown_shape_names_the_known_ones() -> None:
    with pytest.raises(UnknownHandShapeError, match=r"no hand shape 99 .*7 open claw"):
        shape_pose(99)

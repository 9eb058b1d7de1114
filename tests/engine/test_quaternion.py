"""Quaternion math: round trips, slerp, composition, and Euler angles against hand-built matrices."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from studio.engine import quaternion as quat

finite = st.floats(-1.0, 1.0, allow_nan=False)
vectors = st.tuples(finite, finite, finite).map(np.array)
axes = vectors.filter(lambda v: np.linalg.norm(v) > 0.1)
quaternions = (
    st.tuples(finite, finite, finite, finite)
    .map(np.array)
    .filter(lambda q: np.linalg.norm(q) > 0.1)
    .map(lambda q: q / np.linalg.norm(q))
)
angles_rad = st.floats(1e-4, math.pi - 1e-4)
fractions = st.floats(0.0, 1.0)


def same_rotation(a: np.ndarray, b: np.ndarray, atol: float = 1e-9) -> bool:
    """q and -q are one rotation."""
    return bool(np.allclose(a, b, atol=atol) or np.allclose(a, -b, atol=atol))


def matrix(axis: str, angle_deg: float) -> np.ndarray:
    c, s = math.cos(math.radians(angle_deg)), math.sin(math.radians(angle_deg))
    return {
        "X": np.array([[1, 0, 0], [0, c, -s], [0, s, c]]),
        "Y": np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]]),
        "Z": np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]]),
    }[axis]


@given(axes, angles_rad)
def test_axis_angle_round_trip(axis: np.ndarray, angle: float) -> None:
    vrml = quat.to_axis_angle(quat.from_axis_angle(axis, angle))
    assert np.allclose(vrml[:3], axis / np.linalg.norm(axis), atol=1e-6)
    assert vrml[3] == pytest.approx(angle, abs=1e-9)


@given(quaternions)
def test_quaternion_round_trip_through_vrml_form(q: np.ndarray) -> None:
    vrml = quat.to_axis_angle(q)
    assert 0.0 <= vrml[3] <= math.pi
    assert np.linalg.norm(vrml[:3]) == pytest.approx(1.0)
    assert same_rotation(quat.from_vrml_rotation(vrml), q)


def test_zero_axis_is_the_identity_not_nan() -> None:
    q = quat.from_vrml_rotation([[0, 0, 0, 1.57], [0, 0, 0, 0]])
    assert np.array_equal(q, quat.identity((2,)))
    assert np.array_equal(quat.to_axis_angle(quat.identity()), [0.0, 0.0, 1.0, 0.0])
    assert np.array_equal(quat.normalize([0.0, 0.0, 0.0, 0.0]), [0.0, 0.0, 0.0, 1.0])


def test_vrml_rotation_turns_by_the_right_hand_rule() -> None:
    q = quat.from_vrml_rotation([0, 0, 2, math.pi / 2])  # axis need not be unit length
    assert np.allclose(quat.rotate(q, [1.0, 0.0, 0.0]), [0.0, 1.0, 0.0])


@given(quaternions, vectors)
def test_rotation_preserves_length_and_matches_the_matrix(q: np.ndarray, v: np.ndarray) -> None:
    rotated = quat.rotate(q, v)
    assert np.linalg.norm(rotated) == pytest.approx(np.linalg.norm(v), abs=1e-12)
    assert np.allclose(quat.to_matrix(q) @ v, rotated, atol=1e-12)


@given(quaternions, quaternions, quaternions)
def test_multiply_is_associative(a: np.ndarray, b: np.ndarray, c: np.ndarray) -> None:
    left = quat.multiply(quat.multiply(a, b), c)
    right = quat.multiply(a, quat.multiply(b, c))
    assert np.allclose(left, right, atol=1e-12)


@given(quaternions, quaternions, vectors)
def test_product_applies_the_right_factor_first(
    a: np.ndarray, b: np.ndarray, v: np.ndarray
) -> None:
    assert np.allclose(
        quat.rotate(quat.multiply(a, b), v), quat.rotate(a, quat.rotate(b, v)), atol=1e-12
    )


@given(quaternions, st.floats(0.2, 5.0))
def test_inverse_undoes_even_unnormalised(q: np.ndarray, length: float) -> None:
    q = q * length
    assert np.allclose(quat.multiply(q, quat.inverse(q)), quat.identity(), atol=1e-12)
    assert np.allclose(quat.multiply(quat.conjugate(q), q) / length**2, quat.identity())


@given(quaternions, quaternions, fractions)
def test_slerp_has_its_endpoints_and_unit_norm(q0: np.ndarray, q1: np.ndarray, t: float) -> None:
    assert same_rotation(quat.slerp(q0, q1, 0.0), q0)
    assert same_rotation(quat.slerp(q0, q1, 1.0), q1)
    assert np.linalg.norm(quat.slerp(q0, q1, t)) == pytest.approx(1.0, abs=1e-12)


@given(axes, st.floats(0.01, math.pi - 0.01), fractions)
def test_slerp_turns_at_constant_rate(axis: np.ndarray, angle: float, t: float) -> None:
    start = quat.from_axis_angle(axis, 0.0)
    end = quat.from_axis_angle(axis, angle)
    expected = quat.from_axis_angle(axis, t * angle)
    assert same_rotation(quat.slerp(start, end, t), expected, atol=1e-8)


def test_slerp_takes_the_shorter_path_and_survives_parallel_inputs() -> None:
    q = quat.from_axis_angle([0, 1, 0], 0.3)
    assert same_rotation(quat.slerp(q, -q, 0.5), q)  # -q is the same rotation: no turn at all
    nearly = quat.from_axis_angle([0, 1, 0], 0.3 + 1e-12)
    out = quat.slerp(q, nearly, np.linspace(0, 1, 5))
    assert np.all(np.isfinite(out)) and np.allclose(out, q)


def test_slerp_vectorises_over_frames_and_joints() -> None:
    rng = np.random.default_rng(7)
    q0 = quat.normalize(rng.normal(size=(30, 5, 4)))
    q1 = quat.normalize(rng.normal(size=(30, 5, 4)))
    t = rng.uniform(size=(30, 5))
    out = quat.slerp(q0, q1, t)
    assert out.shape == (30, 5, 4)
    for f, j in [(0, 0), (12, 3), (29, 4)]:
        assert np.allclose(out[f, j], quat.slerp(q0[f, j], q1[f, j], t[f, j]))


@given(st.permutations("XYZ"), st.tuples(*[st.floats(-180, 180)] * 3))
def test_from_euler_matches_bvh_matrices(order: list[str], angles: tuple[float, ...]) -> None:
    expected = (
        matrix(order[0], angles[0]) @ matrix(order[1], angles[1]) @ matrix(order[2], angles[2])
    )
    got = quat.to_matrix(quat.from_euler(np.array(angles), "".join(order)))
    assert np.allclose(got, expected, atol=1e-12)


def test_from_euler_zxy_example_and_radians() -> None:
    # BVH "Zrotation Xrotation Yrotation" 90 0 0 turns +X onto +Y.
    q = quat.from_euler([90.0, 0.0, 0.0], "ZXY")
    assert np.allclose(quat.rotate(q, [1.0, 0.0, 0.0]), [0.0, 1.0, 0.0])
    frames = quat.from_euler(np.radians([[10, 20, 30], [0, 0, 0]]), "zxy", degrees=False)
    assert np.allclose(frames[0], quat.from_euler([10, 20, 30], "ZXY"))
    assert np.allclose(frames[1], quat.identity())
    with pytest.raises(ValueError):
        quat.from_euler([0, 0, 0], "XYW")

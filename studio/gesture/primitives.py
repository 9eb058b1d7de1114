"""The EML paper's four procedural primitives for an arm (non-deterministic expression):
joint interpolation, function-based interpolation, frame interpolation and Jacobian-based
inverse velocity. Each turns an intent into arm joint rotations over sample times; positions
and rotations are in the body frame of studio.gesture.ik.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from studio.engine import quaternion as quat
from studio.gesture import ik

Float = NDArray[np.float64]
DAMPING = 0.02
"""Damping (lambda) of the least-squares pseudo-inverse: keeps joint speeds finite near reach."""


def _progress(times_s: ArrayLike, duration_s: float) -> Float:
    t = np.asarray(times_s, np.float64)
    out: Float = np.clip(t / duration_s, 0.0, 1.0) if duration_s > 0 else np.ones_like(t)
    return out


def joint_interpolation(
    start: Mapping[str, ArrayLike],
    end: Mapping[str, ArrayLike],
    times_s: ArrayLike,
    duration_s: float,
) -> dict[str, Float]:
    """(1) Per joint slerp (T, 4) from `start` to `end` local rotations, eased over the duration."""
    u = _progress(times_s, duration_s)
    eased = u * u * (3.0 - 2.0 * u)
    return {j: quat.slerp(start[j], end[j], eased) for j in start}


def function_interpolation(
    chain: ik.ArmChain,
    target: Callable[[Float], ArrayLike],
    times_s: ArrayLike,
    hand: Callable[[Float], ArrayLike] | None = None,
) -> ik.ArmPose:
    """(2) The arm following wrist positions `target(t)` (T, 3) (and, if given, hand rotations
    `hand(t)` (T, 4)) computed by a user function of the sample times, through IK."""
    t = np.asarray(times_s, np.float64)
    return ik.reach(chain, target(t), None if hand is None else hand(t))


def frame_interpolation(
    chain: ik.ArmChain,
    start: tuple[ArrayLike, ArrayLike],
    end: tuple[ArrayLike, ArrayLike],
    times_s: ArrayLike,
    duration_s: float,
) -> ik.ArmPose:
    """(3) From the hand frame `start` (wrist position, hand rotation) to `end`: position
    linearly, rotation by slerp, each sample solved by IK; at the duration it is `end`."""
    u = _progress(times_s, duration_s)
    p0, p1 = np.asarray(start[0], np.float64), np.asarray(end[0], np.float64)
    positions = p0 + u[:, None] * (p1 - p0)
    rotations = quat.slerp(start[1], end[1], u)
    return ik.reach(chain, positions, rotations)


class ArmState(NamedTuple):
    """A 7-DOF arm configuration: shoulder (4,), elbow flexion (radians), wrist (4,)."""

    shoulder: Float
    flexion_rad: float
    wrist: Float


def hand_frame(chain: ik.ArmChain, state: ArmState) -> tuple[Float, Float]:
    """Forward kinematics: the wrist position (3,) and hand rotation (4,) of an arm state."""
    elbow = quat.from_axis_angle(ik.HINGE, -state.flexion_rad)
    wrist_m = chain.shoulder_m + quat.rotate(state.shoulder, chain.wrist_offset(state.flexion_rad))
    hand = quat.multiply(quat.multiply(state.shoulder, elbow), state.wrist)
    return wrist_m, hand


def _rotation_vector(q: Float) -> Float:
    axis_angle = quat.to_axis_angle(q)
    out: Float = axis_angle[:3] * axis_angle[3]
    return out


def _step(state: ArmState, dq: Float) -> ArmState:
    shoulder = quat.multiply(quat.from_axis_angle(dq[:3], np.linalg.norm(dq[:3])), state.shoulder)
    wrist = quat.multiply(state.wrist, quat.from_axis_angle(dq[4:], np.linalg.norm(dq[4:])))
    return ArmState(shoulder, state.flexion_rad + float(dq[3]), wrist)


def jacobian(chain: ik.ArmChain, state: ArmState, eps: float = 1e-6) -> Float:
    """The numeric Jacobian (6, 7) of (wrist velocity, hand angular velocity) per joint rate."""
    p0, r0 = hand_frame(chain, state)
    columns = []
    for k in range(7):
        dq = np.zeros(7)
        dq[k] = eps
        p1, r1 = hand_frame(chain, _step(state, dq))
        turn = _rotation_vector(quat.multiply(r1, quat.conjugate(r0)))
        columns.append(np.concatenate([(p1 - p0) / eps, turn / eps]))
    return np.stack(columns, axis=1)


def inverse_velocity(
    chain: ik.ArmChain,
    state: ArmState,
    linear_m_s: ArrayLike,
    angular_rad_s: ArrayLike,
    duration_s: float,
    step_s: float = 1.0 / 120.0,
) -> list[ArmState]:
    """(4) Integrate joint rates that move the hand at the Cartesian velocities (body frame):
    dq = J^T (J J^T + lambda^2 I)^-1 v per step; the elbow stays within 0..max flexion.

    Returns the states at 0, step_s, 2 step_s, ... up to the duration.
    """
    v = np.concatenate([np.asarray(linear_m_s, float), np.asarray(angular_rad_s, float)])
    states = [state]
    max_flexion = np.deg2rad(chain.max_flexion_deg)
    for _ in range(max(1, round(duration_s / step_s))):
        j = jacobian(chain, states[-1])
        dq = j.T @ np.linalg.solve(j @ j.T + DAMPING**2 * np.eye(6), v * step_s)
        nxt = _step(states[-1], dq)
        states.append(nxt._replace(flexion_rad=float(np.clip(nxt.flexion_rad, 0.0, max_flexion))))
    return states

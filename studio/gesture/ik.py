"""Analytic inverse kinematics of one arm (shoulder, elbow, wrist), vectorised over frames.

Positions are in the body frame: the skeleton's own metres with the spine and clavicles at
rest (Y up, the figure faces +Z, +X its left). The elbow is a hinge about its local X: a
flexion of 0..150 degrees (the `x` range of l/r_elbow in studio/data/joint_limits.json) is a
rotation of -flexion about X, so it can never bend backwards. The shoulder's swivel about the
shoulder-wrist line puts the elbow towards a pole direction, "down and out" unless told.
Orienting the hand adds forearm pronation (a twist about the forearm's own axis, which leaves the
wrist where it is, within the elbow's `y` range) and a wrist rotation clamped to its limits.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from studio.core.errors import UsageError
from studio.engine import quaternion as quat
from studio.engine.humanoid import Skeleton
from studio.engine.limits import JointLimit, standard_limits, to_euler

Float = NDArray[np.float64]
Bool = NDArray[np.bool_]

SIDES = ("right", "left")
HINGE = np.array([1.0, 0.0, 0.0])
"""The elbow's flexion axis in the upper arm's frame (both arms: the mirror keeps x)."""
_OUT = {"right": -1.0, "left": 1.0}
_REACH_TOLERANCE_M = 1e-6


def default_pole(side: str) -> Float:
    """Where the elbow points by default: down, out to the arm's own side and a little back."""
    pole: Float = np.array([0.5 * _OUT[_check_side(side)], -1.0, -0.3]) / np.sqrt(1.34)
    return pole


def mirror_point(p: ArrayLike) -> Float:
    """A point or direction (..., 3) reflected in the sagittal plane: x -> -x."""
    out: Float = np.asarray(p, np.float64) * np.array([-1.0, 1.0, 1.0])
    return out


def _check_side(side: str) -> str:
    if side not in SIDES:
        raise UsageError(f"an arm is 'left' or 'right', not {side!r}")
    return side


def _unit(v: Float, fallback: Float) -> Float:
    length = np.linalg.norm(v, axis=-1, keepdims=True)
    return np.where(length > 1e-9, v / np.where(length > 1e-9, length, 1.0), fallback)


def _perpendicular(v: Float, axis: Float) -> Float:
    """The part of `v` perpendicular to the unit `axis` (both (..., 3))."""
    out: Float = v - np.sum(v * axis, axis=-1, keepdims=True) * axis
    return out


def matrix_to_quaternion(m: ArrayLike) -> Float:
    """Unit quaternions (..., 4) of rotation matrices (..., 3, 3) (Shepperd's method)."""
    m = np.asarray(m, np.float64)
    trace = m[..., 0, 0] + m[..., 1, 1] + m[..., 2, 2]
    diag = np.stack([m[..., 0, 0], m[..., 1, 1], m[..., 2, 2], trace], axis=-1)
    pick = np.argmax(diag, axis=-1)
    m00, m01, m02 = m[..., 0, 0], m[..., 0, 1], m[..., 0, 2]
    m10, m11, m12 = m[..., 1, 0], m[..., 1, 1], m[..., 1, 2]
    m20, m21, m22 = m[..., 2, 0], m[..., 2, 1], m[..., 2, 2]
    rows = [
        [1 + 2 * m00 - trace, m01 + m10, m02 + m20, m21 - m12],
        [m01 + m10, 1 + 2 * m11 - trace, m12 + m21, m02 - m20],
        [m02 + m20, m12 + m21, 1 + 2 * m22 - trace, m10 - m01],
        [m21 - m12, m02 - m20, m10 - m01, 1 + trace],
    ]
    candidates = np.stack([np.stack(row, axis=-1) for row in rows], axis=-2)
    # candidates (..., 4 choices, 4 components): take the best-conditioned choice per frame.
    chosen = np.take_along_axis(candidates, pick[..., None, None], axis=-2)
    return quat.normalize(chosen[..., 0, :])


def frames_rotation(a1: Float, b1: Float, a2: Float, b2: Float) -> Float:
    """The rotation (..., 4) taking the orthonormal pair (a1, b1) onto (a2, b2)."""
    source = np.stack([a1, b1, np.cross(a1, b1)], axis=-1)
    target = np.stack([a2, b2, np.cross(a2, b2)], axis=-1)
    return matrix_to_quaternion(target @ np.swapaxes(source, -1, -2))


@dataclass(frozen=True, eq=False)
class ArmChain:
    """One arm of a skeleton at rest, in the body frame: where it hangs and how far it reaches."""

    side: str
    shoulder_m: Float
    upper_m: Float
    """Elbow centre minus shoulder centre at rest (the upper arm)."""
    fore_m: Float
    """Wrist centre minus elbow centre at rest (the forearm)."""
    max_flexion_deg: float
    twist_range_deg: tuple[float, float]
    wrist_limit: JointLimit

    @classmethod
    def from_skeleton(cls, skeleton: Skeleton, side: str) -> ArmChain:
        s = _check_side(side)[0]
        shoulder, elbow, wrist = (
            skeleton.center(f"{s}_{j}") for j in ("shoulder", "elbow", "wrist")
        )
        limits = standard_limits()
        elbow_limit = limits[f"{s}_elbow"]
        return cls(
            side,
            shoulder.copy(),
            elbow - shoulder,
            wrist - elbow,
            -float(elbow_limit.low_deg[0]),
            (float(elbow_limit.low_deg[1]), float(elbow_limit.high_deg[1])),
            limits[f"{s}_wrist"],
        )

    @property
    def joints(self) -> tuple[str, str, str]:
        """The shoulder, elbow and wrist joint names of this arm."""
        s = self.side[0]
        return (f"{s}_shoulder", f"{s}_elbow", f"{s}_wrist")

    def wrist_offset(self, flexion_rad: ArrayLike) -> Float:
        """Wrist minus shoulder (..., 3) in the upper arm's frame for an elbow flexion."""
        bend = quat.from_axis_angle(HINGE, -np.asarray(flexion_rad, np.float64))
        return self.upper_m + quat.rotate(bend, self.fore_m)

    def _flexion_terms(self) -> tuple[float, float, float]:
        """(c, C, phi): u . R(-theta) f = c + C cos(theta - phi) for the two bones u, f."""
        f_par = np.dot(self.fore_m, HINGE) * HINGE
        f_perp = self.fore_m - f_par
        a = float(np.dot(self.upper_m, f_perp))
        b = -float(np.dot(self.upper_m, np.cross(HINGE, f_perp)))
        return float(np.dot(self.upper_m, f_par)), float(np.hypot(a, b)), float(np.arctan2(b, a))

    @property
    def reach_m(self) -> tuple[float, float]:
        """The nearest and farthest the wrist gets from the shoulder (metres)."""
        phi = self._flexion_terms()[2]
        straightest = min(max(phi, 0.0), np.deg2rad(self.max_flexion_deg))
        near = np.linalg.norm(self.wrist_offset(np.deg2rad(self.max_flexion_deg)))
        return float(near), float(np.linalg.norm(self.wrist_offset(straightest)))

    def flexion_for(self, distance_m: ArrayLike) -> Float:
        """The elbow flexion (radians, ...) that puts the wrist `distance_m` from the shoulder."""
        c, big_c, phi = self._flexion_terms()
        d = np.asarray(distance_m, np.float64)
        uu, ff = np.dot(self.upper_m, self.upper_m), np.dot(self.fore_m, self.fore_m)
        cosine = np.clip(((d * d - uu - ff) / 2.0 - c) / big_c, -1.0, 1.0)
        flexion: Float = np.clip(phi + np.arccos(cosine), 0.0, np.deg2rad(self.max_flexion_deg))
        return flexion


class ArmSolution(NamedTuple):
    """Local rotations (..., 4) of shoulder and elbow, the flexion, where the wrist got to."""

    shoulder: Float
    elbow: Float
    flexion_deg: Float
    wrist_m: Float
    reachable: Bool
    """False where the target was out of reach and the wrist stops on the line towards it."""


def solve_arm(chain: ArmChain, target_m: ArrayLike, pole: ArrayLike | None = None) -> ArmSolution:
    """Shoulder and elbow rotations that put the wrist at `target_m` (..., 3), body frame.

    A target nearer or farther than the arm can reach is clamped to the reachable shell on the
    line from the shoulder through it (reported in `reachable`). `pole` (3,) or (..., 3) is the
    direction the elbow points to; the default is `default_pole(chain.side)`.
    """
    target = np.asarray(target_m, np.float64)
    pole_dir = default_pole(chain.side) if pole is None else np.asarray(pole, np.float64)
    offset = target - chain.shoulder_m
    distance = np.linalg.norm(offset, axis=-1)
    down = np.array([0.0, -1.0, 0.0])
    direction = _unit(offset, down)
    near, far = chain.reach_m
    reached = np.clip(distance, near, far)
    reachable = (distance >= near - _REACH_TOLERANCE_M) & (distance <= far + _REACH_TOLERANCE_M)
    flexion = chain.flexion_for(reached)
    local = chain.wrist_offset(flexion)
    a1 = _unit(local, down)
    b1 = _unit(np.cross(HINGE, a1), np.array([0.0, 0.0, -1.0]))
    swing = _perpendicular(np.broadcast_to(pole_dir, direction.shape), direction)
    backup = _perpendicular(np.broadcast_to([0.0, 0.0, -1.0], direction.shape), direction)
    weak = np.linalg.norm(swing, axis=-1, keepdims=True) < 1e-3
    b2 = _unit(np.where(weak, backup, swing), np.array([1.0, 0.0, 0.0]))
    shoulder = frames_rotation(a1, b1, direction, b2)
    elbow = quat.from_axis_angle(HINGE, -flexion)
    wrist = chain.shoulder_m + reached[..., None] * direction
    return ArmSolution(shoulder, elbow, np.rad2deg(flexion), wrist, np.asarray(reachable))


# --- the hand's orientation ---------------------------------------------------------------

_FINGERS_REST = np.array([0.0, -1.0, 0.0])
_PALM_REST = {"right": np.array([1.0, 0.0, 0.0]), "left": np.array([-1.0, 0.0, 0.0])}


def hand_rotation(normal: ArrayLike, angle_deg: ArrayLike, side: str) -> Float:
    """The hand's rotation (..., 4) in the body frame for a palm normal and an angle about it.

    The palm faces along `normal` (..., 3). At angle 0 the fingers point as nearly down as the
    palm's plane allows (forward, +Z, when the palm faces straight up or down); the angle turns
    them about the normal left-handedly, as EML's orientation angle is: by -angle_deg under the
    right-hand rule. The left hand's rotation for a mirrored normal and the negated angle is the
    mirror image of the right's.
    """
    n = _unit(np.asarray(normal, np.float64), _PALM_REST[_check_side(side)])
    down = _perpendicular(np.broadcast_to(_FINGERS_REST, n.shape), n)
    forward = _perpendicular(np.broadcast_to([0.0, 0.0, 1.0], n.shape), n)
    weak = np.linalg.norm(down, axis=-1, keepdims=True) < 1e-6
    zero = _unit(np.where(weak, forward, down), _FINGERS_REST)
    turn = quat.from_axis_angle(n, -np.deg2rad(np.asarray(angle_deg, np.float64)))
    fingers = quat.rotate(turn, zero)
    rest_fingers = np.broadcast_to(_FINGERS_REST, n.shape)
    rest_palm = np.broadcast_to(_PALM_REST[side], n.shape)
    return frames_rotation(rest_fingers, rest_palm, fingers, n)


def palm_normal(hand_global: ArrayLike, side: str) -> Float:
    """The direction (..., 3) the palm faces for a hand's rotation in the body frame."""
    return quat.rotate(hand_global, _PALM_REST[_check_side(side)])


class HandOrientation(NamedTuple):
    """The elbow with forearm twist, the wrist's local rotation, and what the limits cost."""

    elbow: Float
    wrist: Float
    twist_deg: Float
    error_deg: Float
    """Angle (...) between the palm normal asked for and the one reached."""


def _clamp_to_box(rotation: Float, limit: JointLimit) -> Float:
    angles = to_euler(rotation, limit.order)
    clamped = np.clip(angles, np.asarray(limit.low_deg), np.asarray(limit.high_deg))
    return quat.from_euler(clamped, limit.order)


def _forearm_twist(chain: ArmChain, relative: Float, mix: float) -> Float:
    """The forearm twist (radians, ...) that leaves the wrist a flexion rather than a deviation.

    Turning the forearm about its axis until the fingers lie in the wrist's flexion plane (the
    plane of the fingers and the palm normal at rest) leaves the wrist's wide flexion range to
    do the bending; where the fingers run along the forearm that plane is undefined and the
    twist is the relative rotation's own twist about the axis instead. `mix` goes from that
    own twist (0) to the flexion-plane twist (1).
    """
    axis = chain.fore_m / np.linalg.norm(chain.fore_m)
    along = np.sum(relative[..., :3] * axis, axis=-1)
    roll = 2.0 * np.arctan2(along, relative[..., 3])
    e1 = _perpendicular(_PALM_REST[chain.side], axis)
    e1 = e1 / np.linalg.norm(e1)
    e2 = np.cross(axis, e1)
    fingers = _perpendicular(quat.rotate(relative, _FINGERS_REST), axis)
    beta = np.arctan2(np.sum(fingers * e2, axis=-1), np.sum(fingers * e1, axis=-1))
    flex_side = np.where(np.abs(_wrap(beta)) <= np.pi / 2, _wrap(beta), _wrap(beta - np.pi))
    weight = mix * np.clip(np.linalg.norm(fingers, axis=-1) / np.sin(np.deg2rad(20.0)), 0.0, 1.0)
    mixed = weight * np.exp(1j * flex_side) + (1.0 - weight) * np.exp(1j * roll)
    twist: Float = np.angle(mixed)
    return twist


def _wrap(angle: Float) -> Float:
    wrapped: Float = (angle + np.pi) % (2.0 * np.pi) - np.pi
    return wrapped


def orient_hand(
    chain: ArmChain, arm: ArmSolution, hand_global: ArrayLike, mix: float = 0.0
) -> HandOrientation:
    """Forearm twist and wrist rotation that turn the hand (on a solved arm) to `hand_global`.

    The twist about the forearm's axis (within the elbow's pronation range) is the hand's own
    twist about it, or with `mix` towards 1 the one that leaves the wrist a flexion; the wrist takes the rest, clamped to its joint-limit box, so a hand beyond the
    limits stops short (see `error_deg`).
    """
    target = np.asarray(hand_global, np.float64)
    forearm = quat.multiply(arm.shoulder, arm.elbow)
    relative = quat.multiply(quat.conjugate(forearm), target)
    axis = chain.fore_m / np.linalg.norm(chain.fore_m)
    low, high = np.deg2rad(chain.twist_range_deg)
    twist = np.clip(_forearm_twist(chain, relative, mix), low, high)
    turn = quat.from_axis_angle(axis, twist)
    wrist = _clamp_to_box(quat.multiply(quat.conjugate(turn), relative), chain.wrist_limit)
    reached = quat.multiply(quat.multiply(forearm, turn), wrist)
    wanted_n, got_n = palm_normal(target, chain.side), palm_normal(reached, chain.side)
    cosine = np.clip(np.sum(wanted_n * got_n, axis=-1), -1.0, 1.0)
    elbow = quat.multiply(arm.elbow, turn)
    return HandOrientation(elbow, wrist, np.rad2deg(twist), np.rad2deg(np.arccos(cosine)))


# --- position and orientation together ------------------------------------------------------

SWIVEL_OFFSETS_DEG = np.arange(-90.0, 90.1, 5.0)
"""Swivels about the shoulder-wrist line tried around the pole's elbow to orient the hand."""
_SWIVEL_COST_PER_DEG = 0.1
_MIXES = (0.0, 0.25, 0.5, 0.75, 1.0)
"""Forearm twists tried per swivel: from the hand's own twist to the wrist-flexion one."""
_NORMAL_WEIGHT = 3.0
"""The palm normal (where the palm faces) counts more than the turn about it."""
"""Degrees of hand error one degree of swivel away from the pole is worth (ties keep the pole)."""


class ArmPose(NamedTuple):
    """Local rotations (..., 4) of shoulder, elbow and wrist that place and turn the hand."""

    shoulder: Float
    elbow: Float
    wrist: Float
    flexion_deg: Float
    wrist_m: Float
    reachable: Bool
    palm_error_deg: Float
    swivel_deg: Float
    """How far (...) the elbow was swung from the pole's position to turn the hand."""


def _rotation_angle_deg(a: Float, b: Float) -> Float:
    dot = np.abs(np.sum(quat.normalize(a) * quat.normalize(b), axis=-1))
    out: Float = np.rad2deg(2.0 * np.arccos(np.clip(dot, -1.0, 1.0)))
    return out


def reach(
    chain: ArmChain,
    target_m: ArrayLike,
    hand_global: ArrayLike | None = None,
    pole: ArrayLike | None = None,
) -> ArmPose:
    """The arm that puts the wrist at `target_m` (..., 3) and, if given, the hand at
    `hand_global` (..., 4) (body frame, see `hand_rotation`).

    Without a hand rotation the elbow points to the pole and the wrist stays straight. With
    one, the elbow may swing up to 90 degrees about the shoulder-wrist line (the swivel a
    person uses to turn the palm; the wrist stays put), taking the swivel whose hand, after
    forearm twist and the wrist's limits, comes nearest the one asked for.
    """
    arm = solve_arm(chain, target_m, pole)
    if hand_global is None:
        wrist = quat.identity(arm.flexion_deg.shape)
        zero = np.zeros(arm.flexion_deg.shape)
        return ArmPose(arm.shoulder, arm.elbow, wrist, *arm[2:5], zero, zero)
    target = np.asarray(hand_global, np.float64)
    line = _unit(arm.wrist_m - chain.shoulder_m, np.array([0.0, -1.0, 0.0]))
    shape = (len(SWIVEL_OFFSETS_DEG),) + (1,) * (line.ndim - 1)
    offsets = np.deg2rad(SWIVEL_OFFSETS_DEG).reshape(shape)
    swings = quat.multiply(quat.from_axis_angle(line, offsets), arm.shoulder)
    trial = arm._replace(shoulder=swings)
    tries = [orient_hand(chain, trial, np.broadcast_to(target, swings.shape), m) for m in _MIXES]
    hand = HandOrientation(*(np.concatenate(parts) for parts in zip(*tries, strict=True)))
    swings = np.concatenate([swings] * len(_MIXES))
    reached = quat.multiply(quat.multiply(swings, hand.elbow), hand.wrist)
    swivel = np.broadcast_to(
        np.tile(SWIVEL_OFFSETS_DEG, len(_MIXES)).reshape((-1, *shape[1:])), hand.error_deg.shape
    )
    cost = _rotation_angle_deg(reached, target) + _NORMAL_WEIGHT * hand.error_deg
    cost = cost + _SWIVEL_COST_PER_DEG * np.abs(swivel)
    # The first candidate within 0.001 degrees (arccos noise) of the best, so that mirror
    # images break ties alike.
    best = np.argmax(cost <= cost.min(axis=0) + 1e-3, axis=0)[None, ...]

    def pick(values: Float) -> Float:
        index = best[..., None] if values.ndim > best.ndim else best
        chosen: Float = np.take_along_axis(values, index, axis=0)[0]
        return chosen

    return ArmPose(
        pick(swings),
        pick(hand.elbow),
        pick(hand.wrist),
        arm.flexion_deg,
        arm.wrist_m,
        arm.reachable,
        pick(hand.error_deg),
        pick(np.asarray(swivel)),
    )

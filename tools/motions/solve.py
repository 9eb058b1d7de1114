"""Kinematic solving: forward kinematics, arm reach IK, and root translations that plant the feet."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from studio.engine import quaternion as quat
from studio.engine.motion import Motion

from .curves import key_times
from .rig import CHECK_RATE_HZ, SK, Float, Pose
from .spec import Spec


def fk(names: Sequence[str], euler: Float, translation: Float | None = None) -> Float:
    """Joint centres (F, J_skeleton, 3) of Euler tracks (F, N, 3) for joints `names`."""
    local = SK.rest_rotations((euler.shape[0],))
    idx = [SK.index(n) for n in names]
    local[:, idx] = quat.from_euler(euler, "XYZ")
    return SK.global_transforms(local, translation).joint_positions


def reach(pose: Pose, side: str, target: Sequence[float], twist: float = 0.0) -> Pose:
    """`pose` with the arm's shoulder and elbow set so the wrist centre reaches `target` (m).

    Damped least squares on (shoulder x, shoulder z, elbow x), shoulder y fixed at `twist`.
    """
    names = list(pose)
    for j in (f"{side}_shoulder", f"{side}_elbow"):
        if j not in names:
            names.append(j)
    base = {j: np.asarray(pose.get(j, (0.0, 0.0, 0.0)), float) for j in names}
    sh, el = base[f"{side}_shoulder"].copy(), base[f"{side}_elbow"].copy()
    sh[1] = twist
    wrist = SK.index(f"{side}_wrist")
    goal = np.asarray(target, float)

    def wrist_at(p: Float) -> Float:
        b = dict(base)
        b[f"{side}_shoulder"] = np.array([p[0], twist, p[1]])
        b[f"{side}_elbow"] = np.array([p[2], el[1], el[2]])
        e = np.stack([b[j] for j in names])[None]
        return fk(names, e)[0, wrist]

    sign = 1.0 if side == "l" else -1.0
    p = np.array([sh[0], sh[2], min(el[0], -10.0)])
    for _ in range(60):
        err = goal - wrist_at(p)
        if np.linalg.norm(err) < 1e-4:
            break
        jac = np.stack([(wrist_at(p + dp) - wrist_at(p)) / 0.01 for dp in np.eye(3) * 0.01], 1)
        step = jac.T @ np.linalg.solve(jac @ jac.T + 1e-4 * np.eye(3), err)
        p = p + np.clip(step, -15, 15)
        p[0] = np.clip(p[0], -170, 80)
        p[1] = np.clip(p[1] * sign, -40, 170) * sign
        p[2] = np.clip(p[2], -145, -5)
    out = dict(pose)
    out[f"{side}_shoulder"] = (round(p[0], 2), twist, round(p[1], 2))
    out[f"{side}_elbow"] = (round(p[2], 2), float(el[1]), float(el[2]))
    return out


def planted_root(names: Sequence[str], euler: Float, anchor: str = "l_ankle") -> Float:
    """Root translation (F, 3) that keeps `anchor` where it stands at rest (feet planted)."""
    rel = fk(names, euler)[:, SK.index(anchor)]
    return SK.center(anchor)[None] - rel


def relative_positions(motion: Motion, tt: Float, joints: Sequence[str]) -> Float:
    rotations, _ = motion.sample(tt)
    local = SK.rest_rotations((len(tt),))
    local[:, [SK.index(j) for j in motion.joints]] = rotations
    pos = SK.global_transforms(local).joint_positions
    return np.stack([pos[:, SK.index(j)] for j in joints], 1)


def planted(spec: Spec) -> Spec:
    spec.root = lambda m: planted_root_motion(m)
    return spec


def planted_root_motion(motion: Motion, anchor: str = "l_ankle") -> Float:
    tt = key_times(motion.duration_s, CHECK_RATE_HZ)
    return SK.center(anchor)[None] - relative_positions(motion, tt, [anchor])[:, 0]


def crouch_target(body: Pose, floor: Sequence[float]) -> Sequence[float]:
    """The floor point as seen from the crouched body's root (reach works without translation)."""
    names = list(body)
    e = np.stack([body[j] for j in names])[None].astype(float)
    drop = SK.center("l_ankle") - fk(names, e)[0, SK.index("l_ankle")]
    return tuple(np.asarray(floor) - drop)

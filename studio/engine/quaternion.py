"""Unit quaternions for joint rotations, vectorised over any leading axes (frames, joints, ...).

A quaternion is a float64 array of shape (..., 4) in (x, y, z, w) order, w the scalar part.
`multiply(a, b)` is the rotation "first b, then a", so `rotate(multiply(a, b), v)` equals
`rotate(a, rotate(b, v))`. Angles are radians unless a name says degrees; rotations follow the
right-hand rule, as VRML's SFRotation and BVH do.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

Float = NDArray[np.float64]

# Below this sin(angle/2) an axis is too short to trust: the rotation is the identity.
_TINY = 1e-12
# Past this |cos(angle between)| slerp divides by a vanishing sine: interpolate linearly instead.
_NEARLY_PARALLEL = 1.0 - 1e-9

_AXES = {"X": 0, "Y": 1, "Z": 2}


def _as_float(values: ArrayLike) -> Float:
    return np.asarray(values, dtype=np.float64)


def identity(shape: tuple[int, ...] = ()) -> Float:
    """Identity rotations of the given leading shape: (*shape, 4)."""
    q = np.zeros((*shape, 4), dtype=np.float64)
    q[..., 3] = 1.0
    return q


def from_axis_angle(axis: ArrayLike, angle_rad: ArrayLike) -> Float:
    """Rotations of `angle_rad` about `axis` (..., 3), which need not be unit length.

    A zero axis gives the identity (never NaN), as VRML browsers treat `0 0 0 a`.
    """
    axis = _as_float(axis)
    half = 0.5 * _as_float(angle_rad)
    length = np.linalg.norm(axis, axis=-1)
    usable = length > _TINY
    unit = axis / np.where(usable, length, 1.0)[..., None]
    sin_half = np.where(usable, np.sin(half), 0.0)
    cos_half = np.where(usable, np.cos(half), 1.0)
    return np.concatenate([unit * sin_half[..., None], cos_half[..., None]], axis=-1)


def from_vrml_rotation(rotation: ArrayLike) -> Float:
    """Rotations from VRML/X3D SFRotation values (..., 4): axis x y z, then angle in radians."""
    rotation = _as_float(rotation)
    return from_axis_angle(rotation[..., :3], rotation[..., 3])


def to_axis_angle(q: ArrayLike) -> Float:
    """The VRML SFRotation form (..., 4) of rotations: unit axis, then angle in [0, π] radians.

    The identity (and anything within float noise of it) gives (0, 0, 1, 0).
    """
    q = normalize(q)
    q = np.where(q[..., 3:4] < 0.0, -q, q)  # q and -q are one rotation: pick w >= 0
    sin_half = np.linalg.norm(q[..., :3], axis=-1)
    angle = 2.0 * np.arctan2(sin_half, q[..., 3])
    usable = sin_half > _TINY
    axis = q[..., :3] / np.where(usable, sin_half, 1.0)[..., None]
    axis = np.where(usable[..., None], axis, np.array([0.0, 0.0, 1.0]))
    return np.concatenate([axis, np.where(usable, angle, 0.0)[..., None]], axis=-1)


def multiply(a: ArrayLike, b: ArrayLike) -> Float:
    """Hamilton product a·b (broadcast): the rotation b followed by the rotation a."""
    a = _as_float(a)
    b = _as_float(b)
    ax, ay, az, aw = np.moveaxis(a, -1, 0)
    bx, by, bz, bw = np.moveaxis(b, -1, 0)
    return np.stack(
        [
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
            aw * bw - ax * bx - ay * by - az * bz,
        ],
        axis=-1,
    )


def conjugate(q: ArrayLike) -> Float:
    """The conjugate (-x, -y, -z, w): the inverse rotation of a unit quaternion."""
    q = _as_float(q)
    return np.concatenate([-q[..., :3], q[..., 3:]], axis=-1)


def inverse(q: ArrayLike) -> Float:
    """The multiplicative inverse, also for quaternions that are not unit length."""
    q = _as_float(q)
    norm_squared: Float = np.sum(q * q, axis=-1, keepdims=True)
    return conjugate(q) / norm_squared


def normalize(q: ArrayLike) -> Float:
    """Unit-length copies; a zero quaternion becomes the identity rather than NaN."""
    q = _as_float(q)
    length = np.linalg.norm(q, axis=-1, keepdims=True)
    usable = length > _TINY
    return np.where(usable, q / np.where(usable, length, 1.0), identity())


def rotate(q: ArrayLike, v: ArrayLike) -> Float:
    """Vectors v (..., 3) rotated by unit quaternions q (..., 4), broadcast together."""
    q = _as_float(q)
    v = _as_float(v)
    u = q[..., :3]
    t = 2.0 * np.cross(u, v)
    return v + q[..., 3:4] * t + np.cross(u, t)


def slerp(q0: ArrayLike, q1: ArrayLike, t: ArrayLike) -> Float:
    """Spherical linear interpolation from q0 (t=0) to q1 (t=1), along the shorter arc.

    `t` (...) broadcasts with the quaternions' leading axes. Nearly equal rotations are
    interpolated linearly and renormalised (nlerp), where slerp's sine would vanish.
    """
    q0 = normalize(q0)
    q1 = normalize(q1)
    t = _as_float(t)[..., None]
    cos_between = np.sum(q0 * q1, axis=-1, keepdims=True)
    q1 = np.where(cos_between < 0.0, -q1, q1)
    cos_between = np.abs(cos_between)
    parallel = cos_between > _NEARLY_PARALLEL
    theta = np.arccos(np.clip(cos_between, -1.0, 1.0))
    sin_theta = np.where(parallel, 1.0, np.sin(theta))
    w0 = np.where(parallel, 1.0 - t, np.sin((1.0 - t) * theta) / sin_theta)
    w1 = np.where(parallel, t, np.sin(t * theta) / sin_theta)
    return normalize(w0 * q0 + w1 * q1)


def from_euler(angles: ArrayLike, order: str, *, degrees: bool = True) -> Float:
    """Rotations from Euler angles (..., 3) in BVH's convention.

    `order` names the axes as a BVH CHANNELS line lists them, e.g. "ZXY" for
    `Zrotation Xrotation Yrotation`; angles[..., i] is about axis order[i] (degrees unless
    `degrees=False`). BVH composes them intrinsically, the first listed outermost:
    R = R_Z · R_X · R_Y, so the last listed axis acts on a vector first.
    """
    axes = order.upper()
    if len(axes) != 3 or any(a not in _AXES for a in axes):
        raise ValueError(f"Euler order must be three of X, Y, Z, not {order!r}")
    angles = _as_float(angles)
    if degrees:
        angles = np.deg2rad(angles)
    result = identity(angles.shape[:-1])
    for i, name in enumerate(axes):
        axis = np.zeros(3)
        axis[_AXES[name]] = 1.0
        result = multiply(result, from_axis_angle(axis, angles[..., i]))
    return result


def to_matrix(q: ArrayLike) -> Float:
    """Rotation matrices (..., 3, 3) of unit quaternions, acting on column vectors."""
    x, y, z, w = np.moveaxis(normalize(q), -1, 0)
    rows = [
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ]
    return np.stack([np.stack(row, axis=-1) for row in rows], axis=-2)

"""The preview's cameras as matrices: the director's shot camera, a free orbit camera the user
steers, and a default camera framing every character's whole body. Pure numpy, no GL.

The default framing (and its turn off what would hide someone) is the director's
(studio/director/camera.py), so the exports frame alike.

World axes are the studio's: metres, Y up. Matrices are row-major numpy (column vectors,
`clip = projection @ view @ world`); the renderer transposes them for GL.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from studio.director.camera import (
    DEFAULT_FILL,
    DEFAULT_FOV_RAD,
    DEFAULT_PITCH_RAD,
    NEAR_M,
    FramingTurn,
    default_turn,
    framing_eyes,
    vertical_fov_rad,
)
from studio.director.cinematography import ShotCamera

Float = NDArray[np.float64]

FAR_M = 200.0
__all__ = [  # the default framing and its turn are the director's, named here too
    "CameraView",
    "FramingTurn",
    "close_up_camera",
    "default_turn",
    "framing_camera",
    "from_shot",
    "orbit_camera",
]


@dataclass(frozen=True)
class CameraView:
    """A pinhole camera: where it stands, what it looks at, and its field of view.

    `field_of_view_rad` is VRML's: the smaller of the picture's two angles (vertical for a
    landscape picture, horizontal for a portrait one), as the director's shots use it."""

    eye_m: tuple[float, float, float]
    target_m: tuple[float, float, float]
    field_of_view_rad: float = DEFAULT_FOV_RAD
    near_m: float = NEAR_M
    far_m: float = FAR_M

    def basis(self) -> tuple[Float, Float, Float]:
        """(right, up, forward) unit vectors; +Y stays up (looking straight down turns +Z up)."""
        eye, target = np.array(self.eye_m), np.array(self.target_m)
        forward = target - eye
        forward = forward / max(float(np.linalg.norm(forward)), 1e-12)
        right = np.cross(forward, [0.0, 1.0, 0.0])
        if np.linalg.norm(right) < 1e-9:
            right = np.cross(forward, [0.0, 0.0, -1.0])
        right = right / np.linalg.norm(right)
        return right, np.cross(right, forward), forward

    def view_matrix(self) -> Float:
        """World to camera (4, 4): the camera at the origin looking along -Z, +Y up."""
        right, up, forward = self.basis()
        eye = np.array(self.eye_m)
        m = np.identity(4)
        m[0, :3], m[1, :3], m[2, :3] = right, up, -forward
        m[:3, 3] = -m[:3, :3] @ eye
        return m

    def vertical_fov_rad(self, aspect: float) -> float:
        return vertical_fov_rad(self.field_of_view_rad, aspect)

    def projection_matrix(self, aspect: float) -> Float:
        """Camera to clip space (4, 4), OpenGL's perspective (depth -1..1)."""
        f = 1.0 / math.tan(self.vertical_fov_rad(aspect) / 2.0)
        n, far = self.near_m, self.far_m
        m = np.zeros((4, 4))
        m[0, 0], m[1, 1] = f / aspect, f
        m[2, 2], m[2, 3] = (far + n) / (n - far), 2.0 * far * n / (n - far)
        m[3, 2] = -1.0
        return m

    def view_projection(self, aspect: float) -> Float:
        vp: Float = self.projection_matrix(aspect) @ self.view_matrix()
        return vp

    def project(self, points_m: Float, width: int, height: int) -> Float:
        """Pixel coordinates (..., 2) of world points: x to the right, y down from the top row
        (as an image array is indexed); points behind the camera come out as NaN."""
        p = np.asarray(points_m, np.float64)
        h = np.concatenate([p, np.ones((*p.shape[:-1], 1))], axis=-1)
        clip = h @ self.view_projection(width / height).T
        w = np.where(clip[..., 3:] > 1e-9, clip[..., 3:], np.nan)
        ndc = clip[..., :2] / w
        x = (ndc[..., 0] + 1.0) * 0.5 * width
        y = (1.0 - ndc[..., 1]) * 0.5 * height
        out: Float = np.stack([x, y], axis=-1)
        return out


def from_shot(shot: ShotCamera) -> CameraView:
    """The director's shot camera as a view: its position, look-at point and lens."""
    return CameraView(shot.position_m, shot.look_at_m, shot.field_of_view_rad)


def orbit_camera(
    target_m: tuple[float, float, float],
    yaw_rad: float,
    pitch_rad: float,
    distance_m: float,
    field_of_view_rad: float = DEFAULT_FOV_RAD,
) -> CameraView:
    """A free camera on a sphere around `target_m`: yaw 0 stands on +Z looking back along -Z,
    positive yaw turns it towards +X, positive pitch raises it."""
    c = math.cos(pitch_rad)
    offset = np.array([c * math.sin(yaw_rad), math.sin(pitch_rad), c * math.cos(yaw_rad)]) * max(
        distance_m, 1e-3
    )
    eye = np.asarray(target_m, np.float64) + offset
    return CameraView((float(eye[0]), float(eye[1]), float(eye[2])), target_m, field_of_view_rad)


CLOSE_UP_DISTANCE_M = 0.75  # from the face: a head and a little of the shoulders fill the picture
CLOSE_UP_FOV_RAD = math.radians(24.0)


def close_up_camera(
    head_m: tuple[float, float, float], facing: tuple[float, float, float]
) -> CameraView:
    """A camera in front of a face: `head_m` is the middle of the head, `facing` the way the
    face looks (its level part is used; a face looking straight up or down is filmed from +Z)."""
    forward = np.array([facing[0], 0.0, facing[2]])
    length = float(np.linalg.norm(forward))
    forward = forward / length if length > 1e-6 else np.array([0.0, 0.0, 1.0])
    head = np.asarray(head_m, np.float64)
    eye = head + forward * CLOSE_UP_DISTANCE_M
    return CameraView(_vec(eye), _vec(head), CLOSE_UP_FOV_RAD)


def framing_camera(
    points_m: Float,
    aspect: float,
    field_of_view_rad: float = DEFAULT_FOV_RAD,
    fill: float = DEFAULT_FILL,
    yaw_rad: float = 0.0,
    pitch_rad: float = DEFAULT_PITCH_RAD,
) -> CameraView:
    """A camera on the +Z side of the points (turned by `yaw_rad` about their centre, as
    `orbit_camera`), `pitch_rad` above them, backed off until every point lies within `fill`
    of the half field of view (studio.director.camera.framing_eyes)."""
    pts = np.asarray(points_m, np.float64).reshape(1, -1, 3)
    centre, eye = framing_eyes(pts, aspect, field_of_view_rad, yaw_rad, pitch_rad, fill)
    return CameraView(_vec(eye[0]), _vec(centre[0]), field_of_view_rad)


def _vec(v: Float) -> tuple[float, float, float]:
    return (float(v[0]), float(v[1]), float(v[2]))

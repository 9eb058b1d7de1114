"""The preview's cameras as matrices: the director's shot camera, a free orbit camera the user
steers, and a default camera framing every character's whole body. Pure numpy, no GL.

The default camera turns (`default_turn`) where a prop or a character would hide another
character while the project plays, as the director's shots do (studio/director/occlusion.py).

World axes are the studio's: metres, Y up. Matrices are row-major numpy (column vectors,
`clip = projection @ view @ world`); the renderer transposes them for GL.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from studio.director.cinematography import ShotCamera
from studio.director.occlusion import (
    CANDIDATES,
    Blocking,
    CameraMove,
    Surroundings,
    blocking,
    choose,
    sight_points,
)
from studio.engine import quaternion as quat
from studio.engine.humanoid import Skeleton
from studio.engine.sites import body_sites
from studio.model.project import Character, Project
from studio.model.schedule import Schedule

Float = NDArray[np.float64]

NEAR_M, FAR_M = 0.05, 200.0
DEFAULT_FOV_RAD = math.radians(45.0)
DEFAULT_PITCH_RAD = math.radians(8.0)
"""The default camera stands a little above what it frames, looking down by this much."""
DEFAULT_FILL = 0.9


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
        if aspect >= 1.0:
            return self.field_of_view_rad
        return 2.0 * math.atan(math.tan(self.field_of_view_rad / 2.0) / aspect)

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
    of the half field of view."""
    pts = np.asarray(points_m, np.float64).reshape(-1, 3)
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    centre = 0.5 * (lo + hi)
    target = (float(centre[0]), float(centre[1]), float(centre[2]))
    pitch = pitch_rad
    # The view's axes do not depend on the distance, so the nearest distance at which every
    # point fits is found in closed form: a point at lateral offsets (x, y) and depth e + d
    # fits when |x| <= tan_x (e + d) and |y| <= tan_y (e + d).
    right, up, forward = orbit_camera(target, yaw_rad, pitch, 1.0, field_of_view_rad).basis()
    rel = pts - centre
    tan_y = math.tan(CameraView(target, target, field_of_view_rad).vertical_fov_rad(aspect) / 2.0)
    tan_y *= fill
    tan_x = tan_y * aspect
    along = rel @ forward
    need = np.maximum(np.abs(rel @ right) / tan_x, np.abs(rel @ up) / tan_y) - along
    need = np.maximum(need, NEAR_M * 1.01 - along)
    distance = float(min(max(need.max(initial=0.1) * (1.0 + 1e-9), 0.1), 500.0))
    return orbit_camera(target, yaw_rad, pitch, distance, field_of_view_rad)


def _framing_eyes(
    points_m: Float, aspect: float, field_of_view_rad: float, yaw_rad: float, pitch_rad: float
) -> Float:
    """(K, 3) where `framing_camera` stands for each of K sets of points (K, N, 3)."""
    lo, hi = points_m.min(axis=1), points_m.max(axis=1)
    centre = 0.5 * (lo + hi)
    right, up, forward = orbit_camera((0.0, 0.0, 0.0), yaw_rad, pitch_rad, 1.0).basis()
    rel = points_m - centre[:, None]
    tan_y = math.tan(
        CameraView((0, 0, 0), (0, 0, 0), field_of_view_rad).vertical_fov_rad(aspect) / 2
    )
    tan_y *= DEFAULT_FILL
    along = rel @ forward
    need = np.maximum(np.abs(rel @ right) / (tan_y * aspect), np.abs(rel @ up) / tan_y) - along
    need = np.maximum(need, NEAR_M * 1.01 - along)
    distance = np.clip(need.max(axis=1) * (1.0 + 1e-9), 0.1, 500.0)
    eyes: Float = centre - forward * distance[:, None]
    return eyes


@dataclass(frozen=True)
class FramingTurn:
    """How the default camera stands around what it frames: `framing_camera`'s yaw and pitch,
    and the move off the plain framing that gave them."""

    yaw_rad: float = 0.0
    pitch_rad: float = DEFAULT_PITCH_RAD
    move: CameraMove = field(default_factory=CameraMove)


def _rest_points(character: Character) -> Float:
    """What the default camera frames of a figure, at rest: its joints, their feet on the floor
    and the top of its head, placed (as the preview frames the posed figure)."""
    skeleton = Skeleton.standard(character.loa, character.scale)
    feet = skeleton.centers.copy()
    feet[:, 1] = 0.0
    top = skeleton.rest_point(body_sites()["skull_tip"].position_m)
    local = np.vstack([skeleton.centers, feet, top[None]])
    heading = quat.from_axis_angle((0.0, 1.0, 0.0), math.radians(character.heading_deg))
    placed: Float = np.asarray(character.position, np.float64) + quat.rotate(heading, local)
    return placed


def default_turn(
    project: Project,
    aspect: float,
    schedule: Schedule | None = None,
    field_of_view_rad: float = DEFAULT_FOV_RAD,
) -> FramingTurn:
    """The default camera's turn for the whole project (decided once, so that it does not jump
    while the project plays), chosen as a shot's is (`occlusion.choose`): the first of
    `CANDIDATES` from which no prop or character hides any character's head or chest at the
    times sampled over the project, its figures walking as the built-in motions move them.
    Pass the turn's yaw and pitch to `framing_camera`."""
    around = Surroundings(project, schedule)
    if around.empty or not project.characters:
        return FramingTurn()
    span = (0.0, around.schedule.duration_s) if around.moving else None
    times = around.sample_times(span)
    sights = [around.around(c.id, span) for c in project.characters]
    framed = [np.zeros((len(times), 1, 3))]
    for c, sight in zip(project.characters, sights, strict=True):
        framed.append(_rest_points(c)[None] + sight.travel_m[:, None])
    points = np.concatenate(framed, axis=1)
    turns = [(-math.radians(t), DEFAULT_PITCH_RAD + math.radians(r)) for t, r in CANDIDATES]
    eyes = np.array([_framing_eyes(points, aspect, field_of_view_rad, y, p) for y, p in turns])
    found: list[Blocking] | None = None
    for c, sight in zip(project.characters, sights, strict=True):
        targets = sight_points(c)[None] + sight.travel_m[:, None]
        each = blocking(eyes, targets, sight.boxes)
        found = each if found is None else [a.merged(b) for a, b in zip(found, each, strict=True)]
    assert found is not None
    best, move = choose(found)
    return FramingTurn(*turns[best], move)

"""Where the camera stands for a shot: position, orientation and field of view, framed from the
target character's skeleton (its sites, scale, placement and heading).

Distances frame a region of the figure (a box in its own axes, +Z its front): long = the whole
body, medium = waist up, close-up = head and shoulders, extreme close-up = the face. The camera
stands in front of the figure, looks at the region's centre, and backs off until every corner of
the region lies within `FRAME_FILL` of the half field of view (the field of view is VRML's, the
smaller of the picture's two angles, so the region fits any aspect ratio of at least 1).
Angles: eye level = the camera at eye height (sellion); low = from below, 25° under the look-at
point and never higher than the chin (so below the head, pitched up); high = 30° above it and
never lower than the top of the head (pitched down). The camera looks along its -Z with +Y up, as
a VRML Viewpoint does.

A shot is then placed in its scene and its time (`place_in_time`, `shot_placement`,
`shot_camera`): framed where its target is during the shot — turned to the way it faces then,
raised or lowered with its head when it sits, kneels or lies (studio/director/tracking.py) —
and, where a prop, a set's wall or another character would hide the figure while the shot
plays, the camera turns around it, rises or comes closer (studio/director/occlusion.py), and
the move says why. While the shot plays the camera follows its target's walk on the floor.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from numpy.typing import NDArray

from studio.director.occlusion import (
    CameraMove,
    Sight,
    Surroundings,
    clear_view,
    placed_points,
    sight_points,
)
from studio.director.tracking import figure_during
from studio.engine import quaternion as quat
from studio.engine.humanoid import Skeleton
from studio.engine.sites import body_sites
from studio.model.content import CameraShotContent
from studio.model.kinds import CameraAngle, ShotDistance
from studio.model.project import Character, Clip, Project
from studio.model.schedule import Schedule

Float = NDArray[np.float64]
Vec3 = tuple[float, float, float]

FRAME_FILL = 0.9
"""The framed region fills at most this share of the half field of view (a little headroom)."""
LOW_ELEVATION_RAD = math.radians(25.0)
HIGH_ELEVATION_RAD = math.radians(30.0)
LOWEST_CAMERA_M = 0.3
"""A low-angle camera stays this high above the floor (scaled with the figure)."""
CLEARANCE_M = 0.1
"""Low angles stay this far below the chin, high ones this far above the skull."""


@dataclass(frozen=True)
class ShotFrame:
    """A distance's region of the reference figure and its lens."""

    bottom_site: str | None
    """The site whose height is the region's bottom (None: the floor)."""
    top_site: str
    half_width_m: float
    half_depth_m: float
    field_of_view_rad: float


FRAMES: dict[ShotDistance, ShotFrame] = {
    ShotDistance.LONG: ShotFrame(None, "skull_tip", 0.4, 0.2, 0.8),
    ShotDistance.MEDIUM: ShotFrame("navel_pt", "skull_tip", 0.3, 0.15, 0.6),
    ShotDistance.CLOSE_UP: ShotFrame("l_thelion_pt", "skull_tip", 0.24, 0.15, 0.45),
    ShotDistance.EXTREME_CLOSE_UP: ShotFrame("supramenton_pt", "skull_tip", 0.1, 0.1, 0.35),
}


@dataclass(frozen=True)
class ShotCamera:
    position_m: Vec3
    orientation: tuple[float, float, float, float]
    """Quaternion (x, y, z, w) turning the camera's -Z (view) and +Y (up) into the world."""
    look_at_m: Vec3
    field_of_view_rad: float

    @property
    def forward(self) -> Float:
        return quat.rotate(np.array(self.orientation), np.array([0.0, 0.0, -1.0]))

    @property
    def pitch_rad(self) -> float:
        """Positive looking up, negative looking down."""
        return math.asin(max(-1.0, min(1.0, float(self.forward[1]))))

    @property
    def vrml_orientation(self) -> tuple[float, float, float, float]:
        """The orientation as a VRML SFRotation (axis x y z, angle in radians)."""
        x, y, z, a = (float(v) for v in quat.to_axis_angle(np.array(self.orientation)))
        return (x, y, z, a)


def _site_y(skeleton: Skeleton, site: str | None) -> float:
    if site is None:
        return float(skeleton.origin_m[1])
    return float(skeleton.rest_point(body_sites()[site].position_m)[1])


def _local_to_world(character: Character, points: Float, root_offset_m: Vec3) -> Float:
    heading = quat.from_axis_angle((0.0, 1.0, 0.0), math.radians(character.heading_deg))
    base = np.asarray(character.position, np.float64) + np.asarray(root_offset_m, np.float64)
    world: Float = base + quat.rotate(heading, points)
    return world


def region_corners(skeleton: Skeleton, shot: ShotDistance) -> Float:
    """(8, 3) corners of the framed region in the figure's own axes (metres)."""
    f = FRAMES[shot]
    lo, hi = _site_y(skeleton, f.bottom_site), _site_y(skeleton, f.top_site)
    w, d = f.half_width_m * skeleton.scale, f.half_depth_m * skeleton.scale
    z0 = float(skeleton.rest_point(body_sites()["skull_tip"].position_m)[2])
    return np.array([(x, y, z0 + z) for x in (-w, w) for y in (lo, hi) for z in (-d, d)])


def _camera_height(skeleton: Skeleton, angle: CameraAngle, look_y: float, d: float) -> float:
    s = skeleton.scale
    if angle is CameraAngle.EYE:
        return _site_y(skeleton, "sellion_pt")
    if angle is CameraAngle.LOW:
        below = min(look_y - d * math.tan(LOW_ELEVATION_RAD), _site_y(skeleton, "supramenton_pt"))
        return max(LOWEST_CAMERA_M * s, below - CLEARANCE_M * s)
    above = max(look_y + d * math.tan(HIGH_ELEVATION_RAD), _site_y(skeleton, "skull_tip"))
    return above + CLEARANCE_M * s


def view_basis(eye: Float, target: Float) -> tuple[Float, Float, Float]:
    """(right, up, forward) unit vectors of a camera at `eye` looking at `target`, +Y up."""
    forward = target - eye
    forward = forward / np.linalg.norm(forward)
    right = np.cross(forward, [0.0, 1.0, 0.0])
    right = right / np.linalg.norm(right)
    return right, np.cross(right, forward), forward


def fits(eye: Float, target: Float, corners: Float, fov_rad: float, fill: float = 1.0) -> bool:
    """Whether every corner lies in front of the camera and inside fill × the half fov."""
    right, up, forward = view_basis(eye, target)
    v = corners - eye
    depth = v @ forward
    if np.any(depth <= 1e-6):
        return False
    limit = math.tan(fov_rad / 2.0) * fill
    return bool(
        np.all(np.abs(v @ right) / depth <= limit) and np.all(np.abs(v @ up) / depth <= limit)
    )


def _fitted_distance(skeleton: Skeleton, shot: ShotDistance, angle: CameraAngle) -> float:
    corners = region_corners(skeleton, shot)
    look = corners.mean(axis=0)
    fov = FRAMES[shot].field_of_view_rad

    def ok(d: float) -> bool:
        eye = np.array([look[0], _camera_height(skeleton, angle, float(look[1]), d), look[2] + d])
        return fits(eye, look, corners, fov, FRAME_FILL)

    near, far = 0.05, 200.0 * skeleton.scale
    for _ in range(40):
        mid = 0.5 * (near + far)
        near, far = (near, mid) if ok(mid) else (mid, far)
    return far


@lru_cache(maxsize=256)
def _figure_framing(loa: int, scale: float, shot: ShotDistance, angle: CameraAngle) -> Float:
    """(2, 3) camera and look-at point of a shot in the figure's own axes: fitting the distance
    is slow and depends only on the figure, so it is done once per figure and shot."""
    skeleton = Skeleton.standard(loa, scale)
    d = _fitted_distance(skeleton, shot, angle)
    look = region_corners(skeleton, shot).mean(axis=0)
    eye = np.array([look[0], _camera_height(skeleton, angle, float(look[1]), d), look[2] + d])
    out = np.array([eye, look])
    out.flags.writeable = False
    return out


def _local_framing(character: Character, shot: ShotDistance, angle: CameraAngle) -> Float:
    return _figure_framing(character.loa, float(character.scale), shot, angle)


def orientation_towards(forward: Float) -> tuple[float, float, float, float]:
    """The quaternion turning -Z into `forward` with no roll (the camera's up stays up)."""
    f = forward / np.linalg.norm(forward)
    pitch = math.asin(max(-1.0, min(1.0, float(f[1]))))
    yaw = math.atan2(-float(f[0]), -float(f[2]))
    q = quat.multiply(
        quat.from_axis_angle((0.0, 1.0, 0.0), yaw), quat.from_axis_angle((1.0, 0.0, 0.0), pitch)
    )
    x, y, z, w = (float(v) for v in q)
    return (x, y, z, w)


def frame_character(
    character: Character,
    shot: ShotDistance,
    angle: CameraAngle,
    root_offset_m: Vec3 = (0.0, 0.0, 0.0),
) -> ShotCamera:
    """The camera for one shot of one character, standing at its placement (+ `root_offset_m`)."""
    world = _local_to_world(character, _local_framing(character, shot, angle), root_offset_m)
    position, target = world[0], world[1]
    return ShotCamera(
        (float(position[0]), float(position[1]), float(position[2])),
        orientation_towards(target - position),
        (float(target[0]), float(target[1]), float(target[2])),
        FRAMES[shot].field_of_view_rad,
    )


def framed_region(character: Character, shot: ShotDistance) -> Float:
    """(8, 3) world corners of what a shot of the character frames."""
    skeleton = Skeleton.standard(character.loa, character.scale)
    return _local_to_world(character, region_corners(skeleton, shot), (0.0, 0.0, 0.0))


def shot_target(project: Project, target: str) -> Character:
    """The character a shot films: its target, else (a point-of-interest id) the first
    character, else a standard figure at the origin."""
    for c in project.characters:
        if c.id == target:
            return c
    return project.characters[0] if project.characters else Character("scenery", "scenery")


@dataclass(frozen=True)
class PlacedShot:
    """A shot's camera where it films from in its scene, and how it moved off the framing."""

    camera: ShotCamera
    move: CameraMove


def shot_move(
    character: Character,
    shot: ShotDistance,
    angle: CameraAngle,
    sight: Sight | None,
    lift_m: float = 0.0,
) -> tuple[Float, Float, CameraMove]:
    """(camera (3,), look-at point (3,), move) of the shot framed at the character's placement
    (its head `lift_m` above standing height), moved (if need be) to the nearest place from
    which nothing in `sight` hides the figure."""
    up = np.array([0.0, lift_m, 0.0])
    eye, look = placed_points(character, _local_framing(character, shot, angle)) + up
    if sight is None or sight.empty:
        return eye, look, CameraMove()
    moved, move = clear_view(eye, look, sight_points(character) + up, sight)
    return moved, look, move


def place_shot(
    character: Character,
    shot: ShotDistance,
    angle: CameraAngle,
    sight: Sight | None,
    lift_m: float = 0.0,
) -> PlacedShot:
    """The shot framed at the character's placement (its head `lift_m` above standing height),
    moved (if need be) to the nearest place from which nothing in `sight` hides the figure;
    None or an empty sight: the framing."""
    eye, look, move = shot_move(character, shot, angle, sight, lift_m)
    if not move.moved:
        return PlacedShot(frame_character(character, shot, angle, (0.0, lift_m, 0.0)), move)
    moved = ShotCamera(
        (float(eye[0]), float(eye[1]), float(eye[2])),
        orientation_towards(look - eye),
        (float(look[0]), float(look[1]), float(look[2])),
        FRAMES[shot].field_of_view_rad,
    )
    return PlacedShot(moved, move)


@dataclass(frozen=True)
class TimedShot:
    """A shot placed over its time: its camera (before the target's walk moves it), how it
    moved off what hides the target, and the figure and head height it was framed at."""

    placed: PlacedShot
    figure: Character
    lift_m: float

    @property
    def reframed(self) -> bool:
        """Whether it is framed otherwise than at the character's placement, standing."""
        return bool(self.placed.move.moved or self.lift_m)


def place_in_time(
    character: Character,
    shot: ShotDistance,
    angle: CameraAngle,
    around: Surroundings,
    span_s: tuple[float, float] | None,
) -> TimedShot:
    """The shot of `character` over `span_s` (project seconds): framed where the figure is
    during it (its heading; its head's height, but for a long shot, which frames the floor
    up), moved off whatever would hide it."""
    figure, lift = figure_during(around.tracks, character, span_s)
    if shot is ShotDistance.LONG:
        lift = 0.0  # floor to skull top: it holds the figure standing, seated or lying
    sight = None if around.empty else around.around(character.id, span_s)
    placed = place_shot(figure, shot, angle, sight, lift)
    return TimedShot(placed, figure, lift)


def shot_placement(
    project: Project,
    clip: Clip,
    schedule: Schedule | None = None,
    surroundings: Surroundings | None = None,
) -> PlacedShot:
    """Where a camera clip films from, before its target's walk moves it: framed where the
    target is during the clip, moved off whatever would hide it while the clip plays (on
    `schedule`, the project's resolved one when not given)."""
    return _timed(project, clip, schedule, surroundings).placed


def _timed(
    project: Project,
    clip: Clip,
    schedule: Schedule | None,
    surroundings: Surroundings | None,
) -> TimedShot:
    content = clip.content
    if not isinstance(content, CameraShotContent):
        raise TypeError(f"clip {clip.id} is not a camera shot")
    character = shot_target(project, content.target)
    around = surroundings or Surroundings(project, schedule)
    span = around.schedule.clip_ranges.get(clip.id)
    when = (span.start_s, span.end_s) if span else None
    return place_in_time(character, content.shot, content.angle, around, when)


def shot_camera(
    project: Project,
    clip: Clip,
    t: float,
    root_offset_m: Vec3 = (0.0, 0.0, 0.0),
    schedule: Schedule | None = None,
) -> ShotCamera:
    """The camera of a camera clip at project time `t`. Characters are framed where they are
    during the clip; a caller that evaluated the body passes the root's travel on the floor
    at `t` as `root_offset_m` (the camera follows it). Where something would hide the target
    during the clip, the camera films from the nearest clear place instead (`shot_placement`,
    on `schedule`)."""
    content = clip.content
    if not isinstance(content, CameraShotContent):
        raise TypeError(f"clip {clip.id} is not a camera shot")
    timed = _timed(project, clip, schedule, None)
    if not timed.reframed:
        return frame_character(timed.figure, content.shot, content.angle, root_offset_m)
    return moved_camera(timed.placed.camera, root_offset_m)


def moved_camera(camera: ShotCamera, offset_m: Vec3 | Float) -> ShotCamera:
    """The camera carried along by `offset_m` (its target's walk), turned alike."""
    d = np.asarray(offset_m, np.float64)
    position, look = np.array(camera.position_m) + d, np.array(camera.look_at_m) + d
    return ShotCamera(
        (float(position[0]), float(position[1]), float(position[2])),
        camera.orientation,
        (float(look[0]), float(look[1]), float(look[2])),
        camera.field_of_view_rad,
    )


def in_view(
    camera: ShotCamera, travel_m: Float, points_m: Float, fill: float = 1.0
) -> NDArray[np.bool_]:
    """(K,) whether each of `points_m` (K, 3) is in the picture of the camera carried by
    `travel_m` (K, 3): in front of it and within `fill` of the half field of view both across
    and up (the field of view is the picture's smaller angle, so this holds for any picture
    at least as wide as it is tall)."""
    eyes = np.asarray(camera.position_m) + travel_m
    forward = camera.forward
    up = quat.rotate(np.array(camera.orientation), np.array([0.0, 1.0, 0.0]))
    right = np.cross(forward, up)
    v = points_m - eyes
    depth = v @ forward
    limit = math.tan(camera.field_of_view_rad / 2.0) * fill
    with np.errstate(divide="ignore", invalid="ignore"):
        across, high = np.abs(v @ right) / depth, np.abs(v @ up) / depth
    inside: NDArray[np.bool_] = (depth > 1e-6) & (across <= limit) & (high <= limit)
    return inside

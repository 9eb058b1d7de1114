"""The camera and the three lights at any project time, worked out once for everyone who shows
the scene: the preview, `studio render` and every export call `SceneCamera` (`at` for one time,
`over` for many at once), so what a viewer of an exported world sees is what the preview shows.

The camera is the director's shot playing then (the latest-starting one), placed over its clip
and carried along by its target's walk; with no shot playing, a default camera frames every
character's whole body (docs/exports.md, "How the worlds look").
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from studio.core.time import TIME_TOLERANCE_S
from studio.director.cinematography import (
    ShotCamera,
    Vec3,
    orientation_towards,
    place_in_time,
    shot_target,
)
from studio.director.lighting import DEFAULT_LIGHTS, PlacedLight, three_point_positions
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
from studio.engine.evaluate import Evaluator
from studio.engine.humanoid import Skeleton
from studio.engine.sites import body_sites
from studio.model.content import CameraShotContent, LightContent
from studio.model.kinds import LightRole, TrackKind
from studio.model.project import Character, Clip, Project
from studio.model.schedule import Schedule

Float = NDArray[np.float64]

NEAR_M = 0.05
DEFAULT_FOV_RAD = math.radians(45.0)
DEFAULT_PITCH_RAD = math.radians(8.0)
"""The default camera stands a little above what it frames, looking down by this much."""
DEFAULT_FILL = 0.9
DEFAULT_ASPECT = 16 / 9
"""The picture's width over its height where a caller has none (an exported world)."""


def orbit_axes(yaw_rad: float, pitch_rad: float) -> tuple[Float, Float, Float]:
    """(right, up, forward) of a camera on a sphere around a point: yaw 0 stands on +Z looking
    back along -Z, positive yaw turns it towards +X, positive pitch raises it."""
    c = math.cos(pitch_rad)
    forward = -np.array([c * math.sin(yaw_rad), math.sin(pitch_rad), c * math.cos(yaw_rad)])
    right = np.cross(forward, [0.0, 1.0, 0.0])
    if np.linalg.norm(right) < 1e-9:
        right = np.cross(forward, [0.0, 0.0, -1.0])
    right = right / np.linalg.norm(right)
    return right, np.cross(right, forward), forward


def vertical_fov_rad(field_of_view_rad: float, aspect: float) -> float:
    """The vertical angle of a picture whose smaller angle is `field_of_view_rad` (VRML's)."""
    if aspect >= 1.0:
        return field_of_view_rad
    return 2.0 * math.atan(math.tan(field_of_view_rad / 2.0) / aspect)


def framing_eyes(
    points_m: Float,
    aspect: float,
    field_of_view_rad: float = DEFAULT_FOV_RAD,
    yaw_rad: float = 0.0,
    pitch_rad: float = DEFAULT_PITCH_RAD,
    fill: float = DEFAULT_FILL,
) -> tuple[Float, Float]:
    """(centres (K, 3), eyes (K, 3)) of the cameras framing each of K sets of points (K, N, 3):
    looking at their box's centre from `yaw_rad`/`pitch_rad`, backed off until every point lies
    within `fill` of the half field of view (in closed form: the view's axes do not depend on
    the distance)."""
    pts = np.asarray(points_m, np.float64)
    centre = 0.5 * (pts.min(axis=1) + pts.max(axis=1))
    right, up, forward = orbit_axes(yaw_rad, pitch_rad)
    rel = pts - centre[:, None]
    tan_y = math.tan(vertical_fov_rad(field_of_view_rad, aspect) / 2.0) * fill
    along = rel @ forward
    need = np.maximum(np.abs(rel @ right) / (tan_y * aspect), np.abs(rel @ up) / tan_y) - along
    need = np.maximum(need, NEAR_M * 1.01 - along)
    distance = np.clip(need.max(axis=1, initial=0.1) * (1.0 + 1e-9), 0.1, 500.0)
    eyes: Float = centre - forward * np.maximum(distance, 1e-3)[:, None]
    return centre, eyes


@dataclass(frozen=True)
class FramingTurn:
    """How the default camera stands around what it frames (yaw and pitch), and the move off
    the plain framing that gave them."""

    yaw_rad: float = 0.0
    pitch_rad: float = DEFAULT_PITCH_RAD
    move: CameraMove = field(default_factory=CameraMove)


def _rest_points(character: Character) -> Float:
    """What the default camera frames of a figure at rest: joints, feet on the floor, head top."""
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
    """The default camera's turn for the whole project (once, so it does not jump): the first of
    `CANDIDATES` from which no prop or character hides any character's head or chest at the
    times sampled over the project (`occlusion.choose`, as a shot's is)."""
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
    eyes = np.array([framing_eyes(points, aspect, field_of_view_rad, y, p)[1] for y, p in turns])
    found: list[Blocking] | None = None
    for c, sight in zip(project.characters, sights, strict=True):
        targets = sight_points(c)[None] + sight.travel_m[:, None]
        each = blocking(eyes, targets, sight.boxes)
        found = each if found is None else [a.merged(b) for a, b in zip(found, each, strict=True)]
    assert found is not None
    best, move = choose(found)
    return FramingTurn(*turns[best], move)


@dataclass(frozen=True)
class Posed:
    """A character's world joint centres (N, J, 3) and head tops (N, 3) at N times."""

    joint_positions: Float
    head_top: Float
    skeleton: Skeleton

    @property
    def root_translation(self) -> Float:
        """(N, 3) the HumanoidRoot's translation (placement included)."""
        root: Float = self.joint_positions[:, 0] - self.skeleton.centers[0]
        return root


def posed(skeleton: Skeleton, rotations: Float, root_translation: Float) -> Posed:
    """The character's `Posed` from its local rotations (N, J, 4) and root translation (N, 3)."""
    world = skeleton.global_transforms(rotations, root_translation)
    j = skeleton.index("skullbase")
    offset = skeleton.rest_point(body_sites()["skull_tip"].position_m) - skeleton.centers[j]
    top = world.joint_positions[:, j] + quat.rotate(world.global_rotations[:, j], offset)
    return Posed(np.asarray(world.joint_positions), np.asarray(top), skeleton)


@dataclass(frozen=True)
class CameraPath:
    """The camera at N times: where it stands and looks (N, 3), its field of view (N,) and
    whether a director's shot (else the default framing) is seen then (N,)."""

    position_m: Float
    look_at_m: Float
    field_of_view_rad: Float
    directed: NDArray[np.bool_]

    def orientations(self) -> Float:
        """(N, 4) quaternions turning the camera's -Z onto its view, +Y kept up."""
        forward = self.look_at_m - self.position_m
        return np.array([orientation_towards(f) for f in forward], np.float64)

    def camera(self, i: int) -> ShotCamera:
        p, a = self.position_m[i], self.look_at_m[i]
        return ShotCamera(
            (float(p[0]), float(p[1]), float(p[2])),
            orientation_towards(a - p),
            (float(a[0]), float(a[1]), float(a[2])),
            float(self.field_of_view_rad[i]),
        )


@dataclass(frozen=True)
class LightPath:
    """One role's light at N times: its place (N, 3), colour (N, 3) and intensity (N,)."""

    role: LightRole
    position_m: Float
    color: Float
    intensity: Float


class SceneCamera:
    """The camera and lights of one project state (build one per evaluator)."""

    def __init__(self, evaluator: Evaluator, aspect: float = DEFAULT_ASPECT) -> None:
        self.ev, self.project, self.aspect = evaluator, evaluator.project, aspect
        self.schedule: Schedule = evaluator.schedule
        self._around: Surroundings | None = None
        self._shots: dict[str, ShotCamera] = {}
        self._turn: FramingTurn | None = None

    def shot_spans(self) -> list[tuple[float, float, Clip]]:
        """The camera clips with their times, by start."""
        ranges = self.schedule.clip_ranges
        clips = [c for t in self.project.tracks if t.kind is TrackKind.CAMERA for c in t.clips]
        spans = [(ranges[c.id].start_s, ranges[c.id].end_s, c) for c in clips if c.id in ranges]
        return sorted(spans, key=lambda s: s[0])

    def _placed(self, clip: Clip, span_s: tuple[float, float]) -> ShotCamera:
        """A shot placed over its clip (before its target's walk moves it), once per clip."""
        found = self._shots.get(clip.id)
        if found is None:
            content = clip.content
            assert isinstance(content, CameraShotContent)
            if self._around is None:
                self._around = Surroundings(self.project, self.schedule)
            character = shot_target(self.project, content.target)
            timed = place_in_time(character, content.shot, content.angle, self._around, span_s)
            found = self._shots[clip.id] = timed.placed.camera
        return found

    def posed(self, times: Float, ids: list[str] | None = None) -> dict[str, Posed]:
        """The characters' (all, or those of `ids`) `Posed` at `times`, evaluated."""
        out = {}
        for c in self.project.characters:
            if ids is None or c.id in ids:
                pose = self.ev.pose(c.id, times)
                out[c.id] = posed(pose.skeleton, pose.rotations, pose.root_translation)
        return out

    def over(self, times: Float, figures: Mapping[str, Posed] | None = None) -> CameraPath:
        """The camera at each of `times` (seconds); `figures` are the characters posed at those
        times where the caller has them (else those a camera needs are evaluated)."""
        t = np.atleast_1d(np.asarray(times, np.float64))
        shots = [s for s in self.shot_spans() if isinstance(s[2].content, CameraShotContent)]
        which = np.full(len(t), -1)
        for i, (start, end, _clip) in enumerate(shots):
            which[(start - TIME_TOLERANCE_S <= t) & (t <= end + TIME_TOLERANCE_S)] = i
        path = CameraPath(
            np.empty((len(t), 3)), np.empty((len(t), 3)), np.empty(len(t)), which >= 0
        )
        for i in np.unique(which).tolist():
            at = which == i
            if i < 0:
                self._default(at, self._figures(t, at, figures, None), path)
            else:
                target = getattr(shots[i][2].content, "target", "")
                self._shot(shots[i], at, self._figures(t, at, figures, target), path)
        return path

    def _figures(
        self,
        t: Float,
        at: NDArray[np.bool_],
        given: Mapping[str, Posed] | None,
        only: str | None,
    ) -> dict[str, Posed]:
        """The characters (all, or `only` one) posed at the times `at` of `t`."""
        wanted = [c.id for c in self.project.characters if only is None or c.id == only]
        if given is not None:
            return {
                cid: Posed(
                    given[cid].joint_positions[at], given[cid].head_top[at], given[cid].skeleton
                )
                for cid in wanted
                if cid in given
            }
        return self.posed(t[at], wanted)

    def _shot(
        self,
        shot: tuple[float, float, Clip],
        at: NDArray[np.bool_],
        figures: Mapping[str, Posed],
        path: CameraPath,
    ) -> None:
        start, end, clip = shot
        camera = self._placed(clip, (start, end))
        target = getattr(clip.content, "target", "")
        offset = np.zeros((int(at.sum()), 3))
        for c in self.project.characters:
            if c.id == target and c.id in figures:
                offset = figures[c.id].root_translation - np.asarray(c.position, np.float64)
                offset[:, 1] = 0.0
        path.position_m[at] = np.asarray(camera.position_m) + offset
        path.look_at_m[at] = np.asarray(camera.look_at_m) + offset
        path.field_of_view_rad[at] = camera.field_of_view_rad

    def turn(self) -> FramingTurn:
        """The default camera's turn, decided once for the whole project."""
        if self._turn is None:
            self._turn = default_turn(self.project, self.aspect, self.schedule)
        return self._turn

    def _default(
        self, at: NDArray[np.bool_], figures: Mapping[str, Posed], path: CameraPath
    ) -> None:
        """Every character's whole body framed (its joints, their feet on the floor and the
        top of its head, with the origin), from the project's default turn."""
        n = int(at.sum())
        points = [np.zeros((n, 1, 3))]
        for c in self.project.characters:
            if c.id not in figures:
                continue
            joints = figures[c.id].joint_positions
            feet = joints.copy()
            feet[..., 1] = 0.0
            points += [joints, feet, figures[c.id].head_top[:, None]]
        if len(points) == 1:
            points.append(np.tile([[[0.0, 1.7, 0.0]]], (n, 1, 1)))
        turn = self.turn()
        centre, eyes = framing_eyes(
            np.concatenate(points, axis=1), self.aspect, DEFAULT_FOV_RAD, turn.yaw_rad,
            turn.pitch_rad,
        )  # fmt: skip
        path.position_m[at], path.look_at_m[at] = eyes, centre
        path.field_of_view_rad[at] = DEFAULT_FOV_RAD

    def at(self, t: float, figures: Mapping[str, Posed] | None = None) -> tuple[ShotCamera, bool]:
        """The camera at `t`, and whether it is a director's shot (`over` at one time)."""
        path = self.over(np.array([t]), figures)
        return path.camera(0), bool(path.directed[0])

    def lights_over(self, times: Float, path: CameraPath) -> list[LightPath]:
        """The key, fill and back lights at `times` for the camera `path`: each role's
        latest-starting light clip playing then (else the neutral `DEFAULT_LIGHTS`), placed by
        `three_point_positions` around what the camera looks at."""
        t = np.atleast_1d(np.asarray(times, np.float64))
        places = _light_places(path.position_m, path.look_at_m)
        out = []
        for role, (color, level) in DEFAULT_LIGHTS.items():
            colors, levels = (
                np.tile(np.array(color, np.float64), (len(t), 1)),
                np.full(len(t), level),
            )
            for start, end, content in self._light_clips(role):
                on = (start - TIME_TOLERANCE_S <= t) & (t <= end + TIME_TOLERANCE_S)
                colors[on], levels[on] = content.color, content.intensity
            out.append(LightPath(role, places[role], colors, levels))
        return out

    def _light_clips(self, role: LightRole) -> list[tuple[float, float, LightContent]]:
        """The role's light clips, by start (a later one overrides an earlier one)."""
        ranges = self.schedule.clip_ranges
        found = [
            (ranges[c.id].start_s, ranges[c.id].end_s, c.content)
            for track in self.project.tracks
            if track.kind is TrackKind.LIGHT
            for c in track.clips
            if c.id in ranges and isinstance(c.content, LightContent) and c.content.role is role
        ]
        return sorted(found, key=lambda f: f[0])


def _light_places(positions: Float, looks: Float) -> dict[LightRole, Float]:
    """Each role's light position (N, 3) for cameras at `positions` filming `looks`, worked out
    once per distinct camera (a shot without travel is one)."""
    pairs = np.round(np.concatenate([positions, looks], axis=1), 9)
    unique, back = np.unique(pairs, axis=0, return_inverse=True)
    placed = [three_point_positions(_vec(u[:3]), _vec(u[3:])) for u in unique]
    return {
        role: np.array([p[role] for p in placed], np.float64)[back.ravel()] for role in LightRole
    }


def _vec(v: Float) -> Vec3:
    return (float(v[0]), float(v[1]), float(v[2]))


_KEPT: dict[tuple[int, int], SceneCamera] = {}
KEPT = 4
"""Project states whose cameras `scene_camera` keeps (a loop over times asks for one state)."""


def scene_camera(project: Project, schedule: Schedule) -> SceneCamera:
    """The `SceneCamera` of a project state (its schedule resolved), kept for the latest few."""
    from studio.director.tracking import tracks_for

    key = (id(project), id(schedule))
    found = _KEPT.get(key)
    if found is None or found.project is not project or found.schedule is not schedule:
        found = SceneCamera(tracks_for(project, schedule).evaluator)
        if len(_KEPT) >= KEPT:
            _KEPT.pop(next(iter(_KEPT)))
        _KEPT[key] = found
    return found


def camera_at(project: Project, schedule: Schedule, t: float) -> ShotCamera:
    """The camera at project time `t` as the preview and the exports show it (the scalar form
    of studio.director.camera.SceneCamera, for callers holding a project and its schedule)."""
    return scene_camera(project, schedule).at(t)[0]


def lights_at(project: Project, schedule: Schedule, t: float) -> list[PlacedLight]:
    """The lights at project time `t` (the default ones where no light clip of a role plays),
    placed by `three_point_positions` from the camera at `t` and what it looks at."""
    filming = scene_camera(project, schedule)
    times = np.array([t])
    lights = filming.lights_over(times, filming.over(times))
    return [
        PlacedLight(
            light.role,
            (
                float(light.position_m[0, 0]),
                float(light.position_m[0, 1]),
                float(light.position_m[0, 2]),
            ),
            (float(light.color[0, 0]), float(light.color[0, 1]), float(light.color[0, 2])),
            float(light.intensity[0]),
        )
        for light in lights
    ]

"""The evaluated scene at a time, as the renderer draws it: every character's posed joints and
face parameters, the props' transforms, the camera and the three lights. Pure data, no GL.

The camera and the lights are the director's at the time (studio/director/camera.py, which
the exports call too): the shot playing then, else every character framed whole; the key, fill
and back lights placed around what the camera looks at.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Iterator, Mapping
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from studio.director import lighting
from studio.director.camera import CameraPath, Posed, SceneCamera
from studio.engine import quaternion as quat
from studio.engine.clip_plan import PoseFrames
from studio.engine.evaluate import Evaluator
from studio.engine.humanoid import Skeleton
from studio.engine.prop_motion import prop_transforms
from studio.engine.sites import body_sites
from studio.face.model import face_model
from studio.model.kinds import LightRole, VisemeSet
from studio.model.project import Project
from studio.preview.camera import CameraView, close_up_camera, from_shot

Float = NDArray[np.float64]
Color = tuple[float, float, float]

DEFAULT_LIGHTS = lighting.DEFAULT_LIGHTS
"""Neutral three-point lighting where the project has no light clips playing (the director's)."""


@dataclass(frozen=True)
class CharacterFrame:
    character_id: str
    skeleton: Skeleton
    global_matrices: Float  # (J, 3, 3) world rotations
    joint_positions: Float  # (J, 3) world metres
    face_parameters: Mapping[str, float]  # atomic parameter values, 0..1
    index: int = 0  # the character's place in the project (its shirt colour)

    def joint(self, name: str) -> Float:
        p: Float = self.joint_positions[self.skeleton.index(name)]
        return p


@dataclass(frozen=True)
class PropFrame:
    prop_id: str
    kind: str
    rotation: Float  # (4,) quaternion
    translation: Float  # (3,) metres


@dataclass(frozen=True)
class LightFrame:
    role: LightRole
    position_m: tuple[float, float, float]
    color: Color
    intensity: float


@dataclass(frozen=True)
class Scene:
    time_s: float
    characters: tuple[CharacterFrame, ...]
    props: tuple[PropFrame, ...]
    lights: tuple[LightFrame, ...]
    camera: CameraView
    director_camera: bool
    """Whether `camera` is a shot of the project's camera track (else the default framing)."""


def face_parameters(
    viseme: Mapping[str, float],
    expression: Mapping[str, float],
    viseme_set: VisemeSet | str = VisemeSet.MINIMAL,
) -> dict[str, float]:
    """The face model's atomic parameter values for viseme and expression weights."""
    return face_model().parameters(viseme, expression, viseme_set)


class _FaceOnDemand(Mapping[str, float]):
    """A character's face parameters at a time, evaluated when first read: the renderer
    leaves the faces of figures beyond the face's LOD distance still and never reads them, so
    a crowd's far faces cost nothing to build."""

    def __init__(self, ev: Evaluator, character_id: str, t: float, viseme_set: VisemeSet) -> None:
        self._ev, self._id, self._t, self._set = ev, character_id, t, viseme_set
        self._found: dict[str, float] | None = None

    def _values(self) -> dict[str, float]:
        if self._found is None:
            face = self._ev.face(self._id, self._t)
            self._found = face_parameters(face["viseme"], face["expression"], self._set)
        return self._found

    def __getitem__(self, name: str) -> float:
        return self._values()[name]

    def __iter__(self) -> Iterator[str]:
        return iter(self._values())

    def __len__(self) -> int:
        return len(self._values())


def with_face(
    scene: Scene, character_id: str, viseme: Mapping[str, float], expression: Mapping[str, float]
) -> Scene:
    """The scene with one character's face set to other viseme and expression weights."""
    params = face_parameters(viseme, expression)
    chars = tuple(
        dataclasses.replace(c, face_parameters=params) if c.character_id == character_id else c
        for c in scene.characters
    )
    return dataclasses.replace(scene, characters=chars)


def head_top(frame: CharacterFrame) -> Float:
    """The skull tip of a posed character (world metres)."""
    sk = frame.skeleton
    j = sk.index("skullbase")
    offset = sk.rest_point(body_sites()["skull_tip"].position_m) - sk.centers[j]
    top: Float = frame.joint_positions[j] + frame.global_matrices[j] @ offset
    return top


def close_up(scene: Scene, character_id: str) -> CameraView | None:
    """A camera filming `character_id`'s face from the front at this moment (None if the
    character is not in the scene). H-Anim figures face +Z in their head's frame."""
    frame = next((c for c in scene.characters if c.character_id == character_id), None)
    if frame is None:
        return None
    j = frame.skeleton.index("skullbase")
    # The skull base is about at the ears, the skull tip above the forehead: the eyes and
    # the mouth lie around a third of the way up.
    middle = frame.joint_positions[j] + (head_top(frame) - frame.joint_positions[j]) * 0.3
    facing = frame.global_matrices[j] @ np.array([0.0, 0.0, 1.0])
    return close_up_camera(_vec(middle), _vec(facing))


def forward_kinematics(
    skeleton: Skeleton, local_rotations: Float, root_translation: Float
) -> tuple[Float, Float]:
    """World rotation matrices (J, 3, 3) and joint centres (J, 3) of one frame: the result of
    `Skeleton.global_transforms`, with 3×3 matrices (a few numpy calls per tree level)."""
    local = quat.to_matrix(local_rotations)
    offsets = skeleton.centers - skeleton.centers[np.maximum(skeleton.parents, 0)]
    rot = np.empty_like(local)
    pos = np.empty((len(skeleton), 3))
    rot[0] = local[0]
    pos[0] = skeleton.centers[0] + root_translation
    for level in _levels(skeleton)[1:]:
        parent = skeleton.parents[level]
        rot[level] = rot[parent] @ local[level]
        pos[level] = pos[parent] + np.einsum("jab,jb->ja", rot[parent], offsets[level])
    return rot, pos


def cast_kinematics(
    skeletons: list[Skeleton], local_rotations: Float, root_translations: Float
) -> tuple[Float, Float]:
    """`forward_kinematics` of C figures of one joint tree at once (sizes may differ): world
    rotation matrices (C, J, 3, 3) and joint centres (C, J, 3) from local rotations (C, J, 4)
    and root translations (C, 3)."""
    tree = skeletons[0]
    centers = np.stack([sk.centers for sk in skeletons])
    local = quat.to_matrix(local_rotations)
    offsets = centers - centers[:, np.maximum(tree.parents, 0)]
    rot = np.empty_like(local)
    pos = np.empty(centers.shape)
    rot[:, 0] = local[:, 0]
    pos[:, 0] = centers[:, 0] + root_translations
    for level in _levels(tree)[1:]:
        parent = tree.parents[level]
        rot[:, level] = rot[:, parent] @ local[:, level]
        pos[:, level] = pos[:, parent] + np.einsum(
            "cjab,cjb->cja", rot[:, parent], offsets[:, level]
        )
    return rot, pos


def _same_build(poses: Mapping[str, PoseFrames]) -> list[list[str]]:
    """The characters grouped by joint tree (their parents), in cast order."""
    groups: dict[bytes, list[str]] = {}
    for cid, pose in poses.items():
        groups.setdefault(pose.skeleton.parents.tobytes(), []).append(cid)
    return list(groups.values())


def _levels(skeleton: Skeleton) -> list[NDArray[np.int64]]:
    found = _LEVELS.get(id(skeleton))
    if found is None or found[0] is not skeleton:
        depth = np.zeros(len(skeleton), np.int64)
        for j in range(1, len(skeleton)):
            depth[j] = depth[skeleton.parents[j]] + 1
        found = (skeleton, [np.flatnonzero(depth == d) for d in range(int(depth.max()) + 1)])
        _LEVELS[id(skeleton)] = found
    return found[1]


_LEVELS: dict[int, tuple[Skeleton, list[NDArray[np.int64]]]] = {}


def _vec(v: Float) -> tuple[float, float, float]:
    return (float(v[0]), float(v[1]), float(v[2]))


class SceneBuilder:
    """Evaluates a project's scene at any time (build one per project state)."""

    def __init__(self, evaluator: Evaluator, aspect: float = 16 / 9) -> None:
        self.ev = evaluator
        self.project: Project = evaluator.project
        self.aspect = aspect
        self._has_props = bool(self.project.props)
        self.filming = SceneCamera(evaluator, aspect)

    def characters(self, t: float) -> tuple[CharacterFrame, ...]:
        """Every character posed at `t`: one batched evaluation of the whole cast
        (studio.engine.cast), then forward kinematics for all figures of one build at once;
        each face is evaluated when it is first read."""
        poses = self.ev.poses(t)
        ids = list(poses)
        posed: dict[str, tuple[Float, Float]] = {}
        for group in _same_build(poses):
            rot, pos = cast_kinematics(
                [poses[c].skeleton for c in group],
                np.stack([poses[c].rotations[0] for c in group]),
                np.stack([poses[c].root_translation[0] for c in group]),
            )
            posed.update((c, (rot[k], pos[k])) for k, c in enumerate(group))
        viseme_set = self.project.settings.viseme_set
        frames = []
        for index, cid in enumerate(ids):
            params = _FaceOnDemand(self.ev, cid, t, viseme_set)
            rot, pos = posed[cid]
            frames.append(CharacterFrame(cid, poses[cid].skeleton, rot, pos, params, index))
        return tuple(frames)

    def props(self, t: float) -> tuple[PropFrame, ...]:
        if not self._has_props:
            return ()
        where = prop_transforms(self.ev, t)
        return tuple(
            PropFrame(p.id, p.kind, where[p.id].rotation, where[p.id].translation)
            for p in self.project.props
            if p.id in where
        )

    def camera(self, t: float, chars: tuple[CharacterFrame, ...]) -> tuple[CameraView, bool]:
        """The director's camera at `t` (studio.director.camera: the shot playing then, else
        every character framed whole), from the characters as they are posed at `t`."""
        figures = {
            c.character_id: Posed(c.joint_positions[None], head_top(c)[None], c.skeleton)
            for c in chars
        }
        shot, directed = self.filming.at(t, figures)
        return from_shot(shot), directed

    def lights(self, t: float, camera: CameraView) -> tuple[LightFrame, ...]:
        """The key, fill and back lights at `t` around `camera` (the director's, else the
        neutral defaults)."""
        times = np.array([t])
        path = CameraPath(
            np.array([camera.eye_m]), np.array([camera.target_m]),
            np.array([camera.field_of_view_rad]), np.array([True]),
        )  # fmt: skip
        return tuple(
            LightFrame(
                light.role,
                _vec(light.position_m[0]),
                _vec(light.color[0]),
                float(light.intensity[0]),
            )
            for light in self.filming.lights_over(times, path)
        )

    def at(self, t: float) -> Scene:
        chars = self.characters(t)
        camera, directed = self.camera(t, chars)
        return Scene(t, chars, self.props(t), self.lights(t, camera), camera, directed)

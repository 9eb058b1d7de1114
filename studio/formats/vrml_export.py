"""The world a project exports as: every track sampled on one master clock, encoding-free.

`build_world` turns a project (its merged body motion, face, props, speech, music, camera and
lights) into curves of keys against project time; studio.formats.vrml_writer writes them as
VRML97 with H-Anim 1.1 PROTOs and studio.formats.x3d_export as X3D with HAnim 2.0 nodes. Keys
that add nothing (a value equal to both neighbours at the printed precision) are dropped.
"""

from __future__ import annotations

import itertools
import os
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from studio.director.cinematography import ShotCamera, frame_character, shot_target
from studio.director.lighting import three_point_positions
from studio.engine import quaternion as quat
from studio.engine.evaluate import Evaluator
from studio.engine.face_keys import curve_value  # noqa: F401  (the curve rule face_curves follows)
from studio.engine.humanoid import Skeleton
from studio.engine.prop_motion import prop_events, prop_transforms
from studio.engine.props import Primitive, catalogue
from studio.face.model import face_model
from studio.model.content import CameraShotContent, LightContent, MusicContent, SpeechContent
from studio.model.kinds import (
    CameraAngle,
    Interpolation,
    LightRole,
    ShotDistance,
    TrackKind,
    VisemeSet,
)
from studio.model.project import Character, Clip, ExpressionKey, Project, Prop, VisemeKey

Float = NDArray[np.float64]
DECIMALS = 4
"""Printed precision of every number: 0.1 mm, 1e-4 rad."""
CUT_S = 1e-3
"""A camera cut steps within this time: the keys just before and at the cut."""
PLACEHOLDER = (Primitive("box", (0.3, 0.3, 0.3), (0.0, 0.15, 0.0)),)
"""What a prop the catalogue does not know is drawn as."""


@dataclass(frozen=True)
class Curve:
    """Keys of one animated field: times (K,) seconds, values (K, n)."""

    times: Float
    values: Float

    @property
    def animated(self) -> bool:
        return len(self.times) > 1

    @property
    def first(self) -> Float:
        first: Float = self.values[0]
        return first


def reduced(times: Float, values: Float, decimals: int = DECIMALS) -> Curve:
    """Drop keys equal to both neighbours at `decimals` (the first and last stay)."""
    q = np.round(values.reshape(len(times), -1), decimals) + 0.0
    if len(times) <= 2:
        same = np.all(q == q[0]) if len(times) else True
        return Curve(times[:1], q[:1]) if same else Curve(times, q)
    change = np.any(q[1:] != q[:-1], axis=1)
    keep = np.zeros(len(times), bool)
    keep[1:] |= change
    keep[:-1] |= change
    keep[0] = True
    if not change.any():
        return Curve(times[:1], q[:1])
    keep[-1] = True
    return Curve(times[keep], q[keep])


@dataclass(frozen=True)
class HumanoidWorld:
    character: Character
    prefix: str
    """Prefix of the DEF names ("" when the project has one character)."""
    skeleton: Skeleton
    rotations: dict[int, Curve]
    """Per joint index: quaternion keys (x, y, z, w); a one-key curve is a still joint."""
    root_translation: Curve
    face: FaceMorph
    root_samples: Float
    """The root's translation at every frame (the camera follows it)."""


@dataclass(frozen=True)
class PropWorld:
    prop: Prop
    primitives: tuple[Primitive, ...]
    translation: Curve
    rotation: Curve
    """Quaternion keys (x, y, z, w)."""


@dataclass(frozen=True)
class SoundWorld:
    ident: str
    url: str
    start_s: float
    kind: str  # "speech" or "music"
    location: tuple[float, float, float]


@dataclass(frozen=True)
class LightWorld:
    role: LightRole
    location: Curve
    color: Curve
    intensity: Curve


@dataclass
class World:
    title: str
    duration_s: float
    fps: float
    humanoids: list[HumanoidWorld]
    props: list[PropWorld]
    sounds: list[SoundWorld]
    camera_position: Curve
    camera_orientation: Curve
    field_of_view_rad: float
    lights: list[LightWorld]
    warnings: list[str] = field(default_factory=list)


def def_name(text: str) -> str:
    """A VRML identifier from an id: letters, digits and underscores, not starting with a digit."""
    out = "".join(ch if ch.isalnum() or ch == "_" else "_" for ch in text)
    return out if out and not out[0].isdigit() else f"_{out}"


def _grid(ev: Evaluator, duration_s: float, fps: float) -> Float:
    frames = max(1, int(np.ceil(duration_s * fps - 1e-9)))
    times = np.linspace(0.0, frames / fps, frames + 1)
    return np.minimum(times, duration_s)


def _humanoid(
    ev: Evaluator, character: Character, times: Float, prefix: str, project: Project
) -> HumanoidWorld:
    rot, root = sampled_pose(ev, character.id, times)
    skeleton = ev.plans[character.id].skeleton
    rotations = {}
    for j in range(len(skeleton)):
        rotations[j] = reduced(times, rot[:, j], 5)
    translation = reduced(times, root)
    face = face_morph(ev, character, float(times[-1]), project.settings.viseme_set)
    return HumanoidWorld(character, prefix, skeleton, rotations, translation, face, root)


CHUNK_FRAMES = 300
"""Frames evaluated at once: a window of a long project has few clips playing."""


def sampled_pose(ev: Evaluator, character_id: str, times: Float) -> tuple[Float, Float]:
    """Local rotations (F, J, 4) and root translation (F, 3) at `times`, window by window."""
    rotations, roots = [], []
    for i in range(0, len(times), CHUNK_FRAMES):
        pose = ev.pose(character_id, times[i : i + CHUNK_FRAMES])
        rotations.append(pose.rotations)
        roots.append(pose.root_translation)
    return np.concatenate(rotations), np.concatenate(roots)


def _prop_world(ev: Evaluator, prop: Prop, times: Float, warnings: list[str]) -> PropWorld:
    if prop.kind in catalogue():
        primitives = catalogue().resolve(prop.kind).entry.geometry
    else:
        warnings.append(f"prop {prop.id}: no geometry for kind '{prop.kind}', drawn as a box")
        primitives = PLACEHOLDER
    events = [e.time_s for e in prop_events(ev) if e.prop_id == prop.id]
    still = np.array([0.0])
    moving = times[times >= min(events) - 1e-9] if events else still
    if events and moving[0] > 0.0:
        moving = np.concatenate([still, moving])
    places = [prop_transforms(ev, float(t))[prop.id] for t in moving]
    translation = np.array([p.translation for p in places])
    rotation = np.array([quat.normalize(p.rotation) for p in places])
    rotation *= np.where(rotation[:, 3:] < 0, -1.0, 1.0)
    return PropWorld(prop, primitives, reduced(moving, translation), reduced(moving, rotation, 5))


def _audio_url(project_file: Path, audio: str, out_dir: Path) -> tuple[str, bool]:
    source = (project_file.parent / audio).resolve()
    return os.path.relpath(source, out_dir.resolve()).replace(os.sep, "/"), source.is_file()


def _sounds(
    ev: Evaluator, project_file: Path, out_dir: Path, warnings: list[str]
) -> list[SoundWorld]:
    out = []
    project = ev.project
    for track, clip in project.clips():
        span = ev.schedule.clip_ranges.get(clip.id)
        if span is None:
            continue
        content = clip.content
        if isinstance(content, SpeechContent):
            where = (
                project.character(track.character_id).position
                if track.character_id
                else (0.0, 0.0, 0.0)
            )
            if content.audio is None:
                warnings.append(f"speech {clip.id}: no audio yet (run 'studio speak'), left silent")
                continue
            url, found = _audio_url(project_file, content.audio, out_dir)
            kind, location = "speech", (where[0], where[1] + 1.6, where[2])
        elif isinstance(content, MusicContent):
            url, found = _music_url(content.piece, out_dir)
            kind, location = "music", (0.0, 2.0, 0.0)
        else:
            continue
        if not found:
            warnings.append(
                f"{kind} {clip.id}: audio file {url} is missing; the world plays without it"
            )
            continue
        out.append(SoundWorld(def_name(clip.id), url, span.start_s, kind, location))
    return out


def _music_url(piece: str, out_dir: Path) -> tuple[str, bool]:
    from studio.director.music import MusicLibrary

    try:
        found = MusicLibrary.catalogue().piece(piece)
    except (KeyError, ValueError, OSError, LookupError):
        return piece, False
    path = Path(found.file).resolve()
    return os.path.relpath(path, out_dir.resolve()).replace(os.sep, "/"), path.is_file()


Shots = list[tuple[float, float, Clip]]


def _shots(project: Project, ev: Evaluator) -> Shots:
    spans = [(ev.schedule.clip_ranges.get(c.id), c) for c in project.track("camera").clips]
    return sorted((r.start_s, r.end_s, c) for r, c in spans if r is not None)


def _shot_at(shots: Shots, t: float) -> Clip | None:
    """The latest-starting shot playing at `t`."""
    best: Clip | None = None
    for start, end, clip in shots:
        if start <= t < end + 1e-9:
            best = clip
    return best


def _camera_at(
    project: Project, shots: Shots, t: float, travel: dict[str, Float], fps: float
) -> ShotCamera:
    """The director's camera at `t`, following its target's travel on the floor."""
    clip = _shot_at(shots, t)
    if clip is not None and isinstance(clip.content, CameraShotContent):
        c = clip.content
        character = shot_target(project, c.target)
        shot, angle = c.shot, c.angle
    elif project.characters:
        character, shot, angle = project.characters[0], ShotDistance.MEDIUM, CameraAngle.EYE
    else:
        character, shot, angle = Character("scene", "scene"), ShotDistance.MEDIUM, CameraAngle.EYE
    base = _framed(character, shot, angle)
    offset = travel.get(character.id)
    if offset is None:
        return base
    k = min(round(t * fps), len(offset) - 1)
    d = offset[k] - np.asarray(character.position, np.float64)
    d[1] = 0.0
    return ShotCamera(
        tuple(float(v) for v in np.asarray(base.position_m) + d),  # type: ignore[arg-type]
        base.orientation,
        tuple(float(v) for v in np.asarray(base.look_at_m) + d),  # type: ignore[arg-type]
        base.field_of_view_rad,
    )


_FRAMED: dict[tuple[str, ShotDistance, CameraAngle], ShotCamera] = {}


def _framed(character: Character, shot: ShotDistance, angle: CameraAngle) -> ShotCamera:
    """The shot at the character's placement (fitting a shot is slow: once per shot kind)."""
    key = (
        f"{character.id}{character.position}{character.heading_deg}{character.scale}",
        shot,
        angle,
    )
    if key not in _FRAMED:
        _FRAMED[key] = frame_character(character, shot, angle)
    return _FRAMED[key]


def _local_travel(character: Character, world_root: Float) -> tuple[float, float, float]:
    heading = quat.from_axis_angle((0.0, 1.0, 0.0), np.radians(character.heading_deg))
    d = np.asarray(world_root) - np.asarray(character.position, np.float64)
    x, _, z = (float(v) for v in quat.rotate(quat.conjugate(heading), d))
    return (x, 0.0, z)


def _cut_times(
    project: Project, ev: Evaluator, kinds: tuple[str, ...], duration_s: float
) -> list[float]:
    cuts = []
    for kind in kinds:
        for clip in project.track(kind).clips:
            span = ev.schedule.clip_ranges.get(clip.id)
            if span is not None:
                cuts += [span.start_s, span.end_s]
    return [t for t in cuts if 0.0 < t < duration_s]


def _with_cuts(times: Float, cuts: list[float]) -> Float:
    extra = [c - CUT_S for c in cuts] + cuts
    return np.unique(np.concatenate([times, np.array(extra, np.float64)]))


def _light_content(
    project: Project, ev: Evaluator, role: LightRole, t: float
) -> LightContent | None:
    found, start = None, -np.inf
    for clip in project.track("light").clips:
        span = ev.schedule.clip_ranges.get(clip.id)
        content = clip.content
        if (
            span is not None
            and isinstance(content, LightContent)
            and content.role is role
            and span.start_s <= t < span.end_s
            and span.start_s >= start
        ):
            found, start = content, span.start_s
    return found


def _scene(
    world: World, ev: Evaluator, project: Project, times: Float, travel: dict[str, Float]
) -> None:
    """The camera and the three-point lights, sampled on `times` with steps at cues."""
    t_cam = _with_cuts(times, _cut_times(project, ev, ("camera", "light"), world.duration_s))
    # Travel was sampled on the frame grid: index it by frame.
    shots = _shots(project, ev)
    cams = [_camera_at(project, shots, float(t), travel, world.fps) for t in t_cam]
    world.camera_position = reduced(t_cam, np.array([c.position_m for c in cams]))
    orient = np.array([quat.normalize(np.array(c.orientation)) for c in cams])
    world.camera_orientation = reduced(t_cam, orient, 5)
    world.field_of_view_rad = cams[0].field_of_view_rad
    if not project.track("light").clips:
        return
    for role in LightRole:
        contents = [_light_content(project, ev, role, float(t)) for t in t_cam]
        if not any(contents):
            continue
        places = [three_point_positions(c.position_m, c.look_at_m)[role] for c in cams]
        colors = [c.color if c else (0.0, 0.0, 0.0) for c in contents]
        levels = [[c.intensity if c else 0.0] for c in contents]
        world.lights.append(
            LightWorld(
                role,
                reduced(t_cam, np.array(places)),
                reduced(t_cam, np.array(colors)),
                reduced(t_cam, np.array(levels)),
            )
        )


def build_world(
    ev: Evaluator, project_file: Path, out_file: Path, fps: float = 30.0, title: str | None = None
) -> World:
    """Sample the whole project on one clock at `fps` frames per second."""
    project = ev.project
    duration = max(ev.schedule.duration_s, 1.0 / fps)
    times = _grid(ev, duration, fps)
    warnings: list[str] = []
    several = len(project.characters) > 1
    humanoids = [
        _humanoid(ev, c, times, f"{def_name(c.id)}_" if several else "", project)
        for c in project.characters
    ]
    travel = {h.character.id: h.root_samples for h in humanoids}
    world = World(
        title or project.title,
        duration,
        fps,
        humanoids,
        [_prop_world(ev, p, times, warnings) for p in project.props],
        _sounds(ev, project_file, out_file.parent, warnings),
        Curve(np.zeros(1), np.zeros((1, 3))),
        Curve(np.zeros(1), np.array([[0.0, 0.0, 0.0, 1.0]])),
        0.785398,
        [],
        warnings,
    )
    _scene(world, ev, project, times, travel)
    return world


@dataclass(frozen=True)
class FacePart:
    """One IndexedFaceSet of the face: its rest points and triangles, and the points' keys."""

    name: str
    triangles: NDArray[np.int64]
    points: Curve
    """Keys of the whole point field, flattened: values (K, 3 * points)."""


@dataclass(frozen=True)
class FaceMorph:
    """The shared face model on one character: parts moved by visemes ("mouth") and the rest."""

    parts: tuple[FacePart, ...]
    origin_m: Float
    """The skullbase centre the model's vertices are relative to."""
    scale: float


SMOOTH_SAMPLES = 4
"""Extra samples inside a smooth key's segment (linear and step keys are exact at the knots)."""

FaceKeys = dict[str, list[tuple[float, float, Interpolation]]]


def _face_keys(ev: Evaluator, character_id: str, kind: TrackKind) -> FaceKeys:
    curves: FaceKeys = {}
    for track in ev.project.tracks_of(character_id):
        if track.kind is not kind:
            continue
        for i, key in enumerate(track.keys):
            time = ev.schedule.key_times.get((track.id, i))
            if time is None or not isinstance(key, VisemeKey | ExpressionKey):
                continue
            name = key.viseme if isinstance(key, VisemeKey) else key.expression.value
            curves.setdefault(name, []).append((time, key.weight, key.interpolation))
    for keys in curves.values():
        keys.sort(key=lambda k: k[0])
    return curves


def curve_at(keys: list[tuple[float, float, Interpolation]], times: Float) -> Float:
    """studio.engine.face_keys.curve_value at many times at once."""
    kt = np.array([k[0] for k in keys])
    kv = np.array([k[1] for k in keys])
    step = np.array([k[2] is Interpolation.STEP for k in keys])
    smooth = np.array([k[2] is Interpolation.SMOOTH for k in keys])
    i = np.searchsorted(kt, times, side="right") - 1
    inside = (i >= 0) & (i < len(kt) - 1)
    i0 = np.clip(i, 0, len(kt) - 1)
    i1 = np.minimum(i0 + 1, len(kt) - 1)
    span = np.where(kt[i1] > kt[i0], kt[i1] - kt[i0], 1.0)
    u = np.clip((times - kt[i0]) / span, 0.0, 1.0)
    u = np.where(smooth[i0], u * u * (3.0 - 2.0 * u), np.where(step[i0], 0.0, u))
    out = np.where(inside, kv[i0] + (kv[i1] - kv[i0]) * u, kv[i0])
    return np.where(i < 0, 0.0, out)


def _knots(curves: list[FaceKeys], duration_s: float) -> Float:
    found = [0.0, duration_s]
    for group in curves:
        for keys in group.values():
            for (t0, _, how), (t1, _, _) in itertools.pairwise(keys):
                found.append(t0)
                if how is Interpolation.SMOOTH and t1 > t0:
                    found += list(np.linspace(t0, t1, SMOOTH_SAMPLES + 2)[1:-1])
                if how is Interpolation.STEP:
                    found.append(max(t0, t1 - CUT_S))
            found += [keys[-1][0]] if keys else []
    t = np.unique(np.clip(np.array(found), 0.0, duration_s))
    return t


def _displacements(
    visemes: FaceKeys, expressions: FaceKeys, times: Float, viseme_set: VisemeSet
) -> Float:
    """(K, V*3) offsets of every face vertex at `times`."""
    model = face_model()
    names = list(model.atomic)
    fields = np.stack([model.field(n).ravel() for n in names])
    vis = {n: curve_at(k, times) for n, k in visemes.items()}
    exp = {n: curve_at(k, times) for n, k in expressions.items()}
    params = np.zeros((len(times), len(names)))
    column = {n: i for i, n in enumerate(names)}
    for f in range(len(times)):
        values = model.parameters(
            {n: float(v[f]) for n, v in vis.items()},
            {n: float(v[f]) for n, v in exp.items()},
            viseme_set,
        )
        for name, value in values.items():
            params[f, column[name]] = value
    out: Float = params @ fields
    return out


def _split(viseme_set: VisemeSet) -> list[tuple[str, NDArray[np.int64]]]:
    """Triangles touching a vertex that a viseme moves ("mouth"), and the others ("upper")."""
    model = face_model()
    moved = np.zeros(len(model.rest), bool)
    for pose in model.visemes[viseme_set.value].values():
        for name in pose:
            moved[model.atomic[name].indices] = True
    mouth = moved[model.triangles].any(axis=1)
    return [("mouth", model.triangles[mouth]), ("upper", model.triangles[~mouth])]


def face_morph(
    ev: Evaluator, character: Character, duration_s: float, viseme_set: VisemeSet
) -> FaceMorph:
    """The face of one character as two morphing point sets, keyed where its keys are."""
    model = face_model()
    visemes = _face_keys(ev, character.id, TrackKind.VISEME)
    expressions = _face_keys(ev, character.id, TrackKind.EXPRESSION)
    parts = []
    for name, triangles in _split(viseme_set):
        used = np.unique(triangles)
        local = np.searchsorted(used, triangles)
        groups = [visemes, expressions] if name == "mouth" else [expressions]
        times = _knots(groups, duration_s)
        moves = _displacements(visemes, expressions, times, viseme_set).reshape(len(times), -1, 3)
        points = model.rest[used][None] + moves[:, used]
        parts.append(FacePart(name, local, reduced(times, points.reshape(len(times), -1))))
    skeleton = Skeleton.standard(character.loa, character.scale)
    return FaceMorph(tuple(parts), skeleton.center("skullbase"), character.scale)

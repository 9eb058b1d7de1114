"""The scene around the figures: speech and music as Sounds on the master clock, the director's
camera and the three-point lights, sampled where they step (at cuts and cues) for one
Viewpoint and its PointLights.
Each shot's camera films from where the preview's does: moved off props and characters that
would hide its target (studio/director/occlusion.py).
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from studio.core.atomic import atomic_write_bytes
from studio.director.cinematography import ShotCamera, place_in_time, shot_target
from studio.director.lighting import three_point_positions
from studio.director.occlusion import Surroundings
from studio.director.tracking import figure_during
from studio.engine import quaternion as quat
from studio.engine.evaluate import Evaluator
from studio.formats.world.records import (
    CUT_S,
    Float,
    LightWorld,
    SoundWorld,
    World,
    def_name,
    reduced,
)
from studio.model.content import CameraShotContent, LightContent, MusicContent, SpeechContent
from studio.model.kinds import CameraAngle, LightRole, ShotDistance
from studio.model.project import Character, Clip, Project
from studio.model.schedule import Schedule


def _audio_url(project_file: Path, audio: str, out_dir: Path) -> tuple[str, bool]:
    source = (project_file.parent / audio).resolve()
    return os.path.relpath(source, out_dir.resolve()).replace(os.sep, "/"), source.is_file()


def sounds(
    ev: Evaluator, project_file: Path, out_dir: Path, warnings: list[str]
) -> list[SoundWorld]:
    """Speech and music clips whose audio file is there, started at their clip's time."""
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
    """The piece copied beside the world (`music/PIECE.wav`), so the world plays elsewhere too."""
    from studio.director.music import MusicLibrary

    try:
        found = MusicLibrary.builtin().piece(piece)  # writes the piece once, into the cache
    except (KeyError, ValueError, OSError, LookupError):
        return piece, False
    source = Path(found.file)
    if not source.is_file():
        return piece, False
    target = out_dir / "music" / source.name
    if not target.is_file() or target.stat().st_size != source.stat().st_size:
        target.parent.mkdir(parents=True, exist_ok=True)
        atomic_write_bytes(target, source.read_bytes(), keep_backup=False)
    return f"music/{source.name}", True


Shots = list[tuple[float, float, Clip]]


def _shots(project: Project, ev: Evaluator) -> Shots:
    spans = [(ev.schedule.clip_ranges.get(c.id), c) for c in project.track("camera").clips]
    return sorted((r.start_s, r.end_s, c) for r, c in spans if r is not None)


def _shot_subject(
    project: Project, clip: Clip | None
) -> tuple[Character, ShotDistance, CameraAngle]:
    """Who a shot films, how far and from which angle (no shot: a medium shot of the first)."""
    if clip is not None and isinstance(clip.content, CameraShotContent):
        c = clip.content
        return shot_target(project, c.target), c.shot, c.angle
    if project.characters:
        return project.characters[0], ShotDistance.MEDIUM, CameraAngle.EYE
    return Character("scene", "scene"), ShotDistance.MEDIUM, CameraAngle.EYE


def _cameras(
    project: Project,
    shots: Shots,
    t: Float,
    travel: dict[str, Float],
    fps: float,
    schedule: Schedule | None = None,
) -> tuple[Float, Float, Float, float]:
    """The director's camera at each of `t`: positions (N, 3), orientations (N, 4) and the
    points looked at (N, 3), following the target's travel on the floor; and the field of view
    at the first time. At each time the last shot (by start) playing then is the one seen."""
    which = np.full(len(t), -1)
    for i, (start, end, _clip) in enumerate(shots):
        which[(start <= t) & (t < end + 1e-9)] = i
    positions, looks = np.empty((len(t), 3)), np.empty((len(t), 3))
    orientations = np.empty((len(t), 4))
    fov = 0.0
    around = Surroundings(project, schedule)
    for i in np.unique(which).tolist():
        at = which == i
        character, shot, angle = _shot_subject(project, shots[i][2] if i >= 0 else None)
        # A shot is placed over its clip's time (as the preview places it), the default
        # camera over the times it is seen.
        span = shots[i][:2] if i >= 0 else (float(t[at].min()), float(t[at].max()))
        base = _framed(around, character, shot, angle, span)
        d = np.zeros((int(at.sum()), 3))
        offset = travel.get(character.id)
        if offset is not None:
            k = np.minimum(np.round(t[at] * fps).astype(np.int64), len(offset) - 1)
            d = offset[k] - np.asarray(character.position, np.float64)
            d[:, 1] = 0.0
        positions[at] = np.asarray(base.position_m, np.float64) + d
        looks[at] = np.asarray(base.look_at_m, np.float64) + d
        orientations[at] = quat.normalize(np.asarray(base.orientation, np.float64))
        if at[0]:
            fov = base.field_of_view_rad
    return positions, orientations, looks, fov


_FRAMED: dict[tuple[object, ...], ShotCamera] = {}
FRAMED_KEPT = 512
"""Placed shots kept between exports (their keys hold the surroundings' samples)."""


def _framed(
    around: Surroundings,
    character: Character,
    shot: ShotDistance,
    angle: CameraAngle,
    span_s: tuple[float, float],
) -> ShotCamera:
    """The shot at the character's placement, moved off what would hide it over `span_s`
    (fitting and placing a shot is slow: once per shot kind and surroundings)."""
    c = character
    sight = None if around.empty else around.around(c.id, span_s)
    turned, lift = figure_during(around.tracks, c, span_s)  # heading, head height then
    figure = (c.id, c.loa, c.scale, c.position, turned.heading_deg, lift)
    key = (figure, shot, angle, sight.key if sight is not None else None, span_s)
    if key not in _FRAMED:
        if len(_FRAMED) >= FRAMED_KEPT:
            _FRAMED.clear()
        # Framed where the figure is during the shot, as the preview frames it.
        _FRAMED[key] = place_in_time(character, shot, angle, around, span_s).placed.camera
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


def _light_contents(
    project: Project, ev: Evaluator, role: LightRole, t: Float
) -> list[LightContent | None]:
    """The `role` light at each of `t`: of the clips playing then, the latest-starting one."""
    clips: list[LightContent] = []
    which, best = np.full(len(t), -1), np.full(len(t), -np.inf)
    for clip in project.track("light").clips:
        span, content = ev.schedule.clip_ranges.get(clip.id), clip.content
        if span is None or not isinstance(content, LightContent) or content.role is not role:
            continue
        on = (span.start_s <= t) & (t < span.end_s) & (span.start_s >= best)
        which[on], best[on] = len(clips), span.start_s
        clips.append(content)
    return [clips[i] if i >= 0 else None for i in which.tolist()]


def _light_places(positions: Float, looks: Float) -> dict[LightRole, Float]:
    """Each role's light position (N, 3) for cameras at `positions` filming `looks`, worked out
    once per distinct camera (a shot without travel is one)."""
    pairs = np.round(np.concatenate([positions, looks], axis=1), 9)
    unique, back = np.unique(pairs, axis=0, return_inverse=True)
    placed = [three_point_positions(tuple(u[:3]), tuple(u[3:])) for u in unique]
    return {
        role: np.array([placed[i][role] for i in range(len(unique))], np.float64)[back.ravel()]
        for role in LightRole
    }


def sample_scene(
    world: World, ev: Evaluator, project: Project, times: Float, travel: dict[str, Float]
) -> None:
    """The camera and the three-point lights, sampled on `times` with steps at cues."""
    t_cam = _with_cuts(times, _cut_times(project, ev, ("camera", "light"), world.duration_s))
    # Travel was sampled on the frame grid: index it by frame.
    positions, orientations, looks, fov = _cameras(
        project, _shots(project, ev), t_cam, travel, world.fps, ev.schedule
    )
    world.camera_position = reduced(t_cam, positions)
    world.camera_orientation = reduced(t_cam, orientations, 5)
    world.field_of_view_rad = fov
    if not project.track("light").clips:
        return
    places: dict[LightRole, Float] | None = None
    for role in LightRole:
        contents = _light_contents(project, ev, role, t_cam)
        if not any(contents):
            continue
        places = places or _light_places(positions, looks)
        colors = [c.color if c else (0.0, 0.0, 0.0) for c in contents]
        levels = [[c.intensity if c else 0.0] for c in contents]
        world.lights.append(
            LightWorld(
                role,
                reduced(t_cam, places[role]),
                reduced(t_cam, np.array(colors)),
                reduced(t_cam, np.array(levels)),
            )
        )

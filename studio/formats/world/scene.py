"""The scene around the figures: speech and music as Sounds on the master clock, the director's
camera and the three-point lights (studio.director.camera, the function the preview calls),
sampled where they step (at cuts and cues) for one Viewpoint and its PointLights.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from studio.core.atomic import atomic_write_bytes
from studio.director.camera import SceneCamera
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
from studio.model.content import MusicContent, SpeechContent
from studio.model.project import Project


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


def sample_scene(world: World, ev: Evaluator, project: Project, times: Float) -> None:
    """The director's camera and three-point lights (studio.director.camera, as the preview
    shows them), sampled on `times` with steps at cues."""
    t_cam = _with_cuts(times, _cut_times(project, ev, ("camera", "light"), world.duration_s))
    filming = SceneCamera(ev, world.aspect)
    path = filming.over(t_cam)
    world.camera_position = reduced(t_cam, path.position_m)
    world.camera_orientation = reduced(t_cam, path.orientations(), 5)
    world.field_of_view_rad = float(path.field_of_view_rad[0])
    world.camera_field_of_view = reduced(t_cam, path.field_of_view_rad[:, None])
    for light in filming.lights_over(t_cam, path):
        world.lights.append(
            LightWorld(
                light.role,
                reduced(t_cam, light.position_m),
                reduced(t_cam, light.color),
                reduced(t_cam, light.intensity[:, None]),
            )
        )


def lens_runs(world: World) -> list[tuple[float, float, float]]:
    """(start_s, end_s, field of view rad) of each stretch the camera keeps one lens: viewers
    do not all change a bound Viewpoint's fieldOfView, so the writers give each lens its own
    Viewpoint and bind it at its cuts."""
    curve = world.camera_field_of_view
    values = np.round(curve.values[:, 0], 4)
    runs: list[tuple[float, float, float]] = []
    start, current = 0.0, float(values[0])
    for t, v in zip(curve.times[1:].tolist(), values[1:].tolist(), strict=True):
        if v != current:
            runs.append((start, t, current))
            start, current = t, v
    runs.append((start, world.duration_s, current))
    return runs


def lenses(world: World) -> list[float]:
    """The distinct lenses (fields of view, rad) the camera uses, the first one's first."""
    return list(dict.fromkeys(fov for _, _, fov in lens_runs(world)))


def camera_def(k: int) -> str:
    """The DEF name of the Viewpoint of the `k`-th lens (`Camera` for the first)."""
    return "Camera" if k == 0 else f"Camera_lens{k + 1}"

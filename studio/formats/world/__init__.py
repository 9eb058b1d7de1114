"""The world a project exports as: every track sampled on one master clock, encoding-free.

`build_world` turns a project (its merged body motion, face, props, speech, music, camera and
lights) into curves of keys against project time; studio.formats.write.vrml97 writes them as
VRML97 with H-Anim 1.1 PROTOs and studio.formats.write.x3d as X3D with HAnim 2.0 nodes. Keys
that add nothing (a value equal to both neighbours at the printed precision) are dropped.

The records are in `records`; the humanoids, faces, props and the scene around them are
sampled by `humanoid`, `face`, `props` and `scene`, and `looks` holds the parts and colours both
writers draw. Their public names are importable from here too.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np

from studio.director.camera import DEFAULT_ASPECT
from studio.engine.evaluate import Evaluator
from studio.formats.world.face import SMOOTH_SAMPLES, FaceKeys, curve_at, face_morph
from studio.formats.world.humanoid import CHUNK_FRAMES, humanoid_world, sampled_pose
from studio.formats.world.props import PLACEHOLDER, prop_world
from studio.formats.world.records import (
    CUT_S,
    DECIMALS,
    Curve,
    FaceMorph,
    FacePart,
    Float,
    HumanoidWorld,
    LightWorld,
    PropWorld,
    SoundWorld,
    World,
    def_name,
    reduced,
)
from studio.formats.world.scene import sample_scene, sounds

__all__ = [
    "CHUNK_FRAMES",
    "CUT_S",
    "DECIMALS",
    "PLACEHOLDER",
    "SMOOTH_SAMPLES",
    "Curve",
    "FaceKeys",
    "FaceMorph",
    "FacePart",
    "Float",
    "HumanoidWorld",
    "LightWorld",
    "PropWorld",
    "SoundWorld",
    "World",
    "build_world",
    "curve_at",
    "def_name",
    "face_morph",
    "reduced",
    "sampled_pose",
]


def _grid(ev: Evaluator, duration_s: float, fps: float) -> Float:
    frames = max(1, int(np.ceil(duration_s * fps - 1e-9)))
    times = np.linspace(0.0, frames / fps, frames + 1)
    return np.minimum(times, duration_s)


def build_world(
    ev: Evaluator,
    project_file: Path,
    out_file: Path,
    fps: float = 30.0,
    title: str | None = None,
    aspect: float = DEFAULT_ASPECT,
) -> World:
    """Sample the whole project on one clock at `fps` frames per second (the default camera
    framing everyone for pictures `aspect` wide over high, as the preview does)."""
    project = ev.project
    duration = max(ev.schedule.duration_s, 1.0 / fps)
    times = _grid(ev, duration, fps)
    warnings: list[str] = []
    several = len(project.characters) > 1
    humanoids = [
        replace(
            humanoid_world(ev, c, times, f"{def_name(c.id)}_" if several else "", project),
            index=i,
        )
        for i, c in enumerate(project.characters)
    ]
    world = World(
        title or project.title,
        duration,
        fps,
        humanoids,
        [prop_world(ev, p, times, warnings) for p in project.props],
        sounds(ev, project_file, out_file.parent, warnings),
        Curve(np.zeros(1), np.zeros((1, 3))),
        Curve(np.zeros(1), np.array([[0.0, 0.0, 0.0, 1.0]])),
        0.785398,
        [],
        warnings,
        aspect=aspect,
    )
    sample_scene(world, ev, project, times)
    return world

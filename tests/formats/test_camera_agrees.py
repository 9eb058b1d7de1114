"""The exported worlds' camera is the preview's: for every example, at sampled times, the camera
the export keys (its Viewpoint's position and orientation, read from its keys as a VRML browser
reads them) stands within 1 cm of the preview's and looks within half a degree of its way."""

from __future__ import annotations

import math
import shutil
from pathlib import Path

import numpy as np
import pytest

from studio.engine import quaternion as quat
from studio.formats.world import Curve, World, build_world
from studio.pipeline.spoken import evaluator_for, load_spoken
from studio.preview.scene import SceneBuilder

EXAMPLES = Path(__file__).resolve().parents[2] / "projects_example"
ASPECT = 16 / 9
SAMPLES = 12


def staged(example: Path, folder: Path) -> Path:
    """The example copied (with its assets) into `folder`: the tests never write beside it."""
    shutil.copyfile(example, folder / example.name)
    assets = example.with_suffix(".assets")
    if assets.is_dir():
        shutil.copytree(assets, folder / assets.name)
    return folder / example.name


def _between(curve: Curve, t: float) -> np.ndarray:
    """The curve's value at `t` as a PositionInterpolator gives it (linear between keys)."""
    times, values = curve.times, curve.values
    if len(times) == 1 or t <= times[0]:
        return np.asarray(values[0])
    k = min(int(np.searchsorted(times, t, side="right")), len(times) - 1)
    u = (t - times[k - 1]) / max(times[k] - times[k - 1], 1e-12)
    return np.asarray(values[k - 1] + (values[k] - values[k - 1]) * min(u, 1.0))


def _turned(curve: Curve, t: float) -> np.ndarray:
    """The orientation at `t` as an OrientationInterpolator gives it (slerp between keys)."""
    times, values = curve.times, curve.values
    if len(times) == 1 or t <= times[0]:
        return np.asarray(values[0])
    k = min(int(np.searchsorted(times, t, side="right")), len(times) - 1)
    u = min((t - times[k - 1]) / max(times[k] - times[k - 1], 1e-12), 1.0)
    return np.asarray(quat.slerp(values[k - 1], values[k], u))


@pytest.mark.parametrize("example", sorted(EXAMPLES.glob("*.eml")), ids=lambda p: p.stem)
def test_the_exported_camera_is_the_previews(example: Path, tmp_path: Path) -> None:
    path = staged(example, tmp_path)
    result, _, schedule = load_spoken(path)
    ev = evaluator_for(result, schedule)
    world = build_world(ev, path, tmp_path / "out.wrl", aspect=ASPECT)
    builder = SceneBuilder(evaluator_for(result, schedule), ASPECT)
    # Times the export samples (its frame grid: the default camera follows every gesture, so
    # between frames a key's straight line may cut a corner), the first and the last.
    frames = np.unique(np.linspace(0, math.floor(world.duration_s * world.fps), SAMPLES).round())
    times = np.minimum(frames / world.fps, world.duration_s)
    for t in times.tolist():
        preview = builder.at(t).camera
        eye = _between(world.camera_position, t)
        assert np.linalg.norm(eye - np.array(preview.eye_m)) <= 0.01, (example.name, t)
        view = quat.rotate(_turned(world.camera_orientation, t), np.array([0.0, 0.0, -1.0]))
        forward = np.array(preview.target_m) - np.array(preview.eye_m)
        forward /= np.linalg.norm(forward)
        angle_deg = math.degrees(math.acos(min(1.0, float(view @ forward))))
        assert angle_deg <= 0.5, (example.name, t, angle_deg)
        fov = float(_between(world.camera_field_of_view, t)[0])
        assert abs(fov - preview.field_of_view_rad) < 1e-3 or not _steady(world, t), (
            example.name,
            t,
        )


def _steady(world: World, t: float) -> bool:
    """Whether `t` is away from a step of the lens (between two keys of one value)."""
    curve = world.camera_field_of_view
    k = int(np.searchsorted(curve.times, t))
    return k == 0 or k >= len(curve.times) or bool(curve.values[k - 1, 0] == curve.values[k, 0])

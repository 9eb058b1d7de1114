"""The exported worlds look like the preview: for every example, view3dscene's frame of the
X3D and of the VRML97 export (its figures at LOA1 and at LOA2) and the studio's render at the
same three times and size show the same figures in the same places (their silhouettes, segmented
against the sky and the floor, overlap by IoU >= 0.8) and pictures close to each other (mean
absolute difference per colour channel at 64 x 36 <= 25 of 255). Both pictures of every case are
saved side by side under the test's tmp folder; a failure prints where."""

from __future__ import annotations

import dataclasses
import os
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from studio.formats import eml
from studio.formats.world import looks
from studio.pipeline.exports import ExportRequest, export_project
from studio.pipeline.spoken import evaluator_for, load_spoken
from studio.preview.png import write_png
from studio.preview.renderer import PreviewUnavailable, offscreen_renderer
from studio.preview.scene import SceneBuilder
from studio.preview.video import frame_image
from tests.formats.test_camera_agrees import EXAMPLES, staged
from tests.test_viewer import read_png

TOOLS = ("view3dscene", "xvfb-run")
missing = [t for t in TOOLS if shutil.which(t) is None]
pytestmark = pytest.mark.skipif(
    bool(missing), reason=f"{', '.join(missing)} not installed (packaging/debian-packages.txt)"
)
W, H = 320, 180
SMALL = (64, 36)
FRACTIONS = (0.2, 0.5, 0.8)
"""The three times of each example, as shares of its duration (a screenshot range's steps)."""
MAX_MEAN_DIFFERENCE = 25.0
MIN_IOU = 0.8
QUIET = {**os.environ, "ALSOFT_DRIVERS": "null"}
CASES = ("x3d", "vrml_loa1", "vrml_loa2")


def background(image: np.ndarray) -> np.ndarray:
    """(H, W) True where a pixel is sky or floor: near the sky's colour, or a light grey (the
    floor's checks, however lit); the figures (clothes, skin, hair, shoes) and props are not."""
    rgb = image.astype(np.float64)
    sky = np.array(looks.SKY_COLOR) * 255.0
    near_sky = np.abs(rgb - sky).max(axis=-1) < 14.0
    chroma = rgb.max(axis=-1) - rgb.min(axis=-1)
    grey_floor = (chroma < 22.0) & (rgb.mean(axis=-1) > 105.0)
    found: np.ndarray = near_sky | grey_floor
    return found


def iou(a: np.ndarray, b: np.ndarray) -> float:
    union = int((a | b).sum())
    return 1.0 if union == 0 else int((a & b).sum()) / union


def small(image: np.ndarray) -> np.ndarray:
    """The picture box-averaged down to 64 x 36."""
    w, h = SMALL
    averaged: np.ndarray = (
        image.astype(np.float64).reshape(h, H // h, w, W // w, 3).mean(axis=(1, 3))
    )
    return averaged


def _variant(project_file: Path, case: str) -> Path:
    """The staged project as the case exports it: its characters at the case's LOA."""
    if case == "x3d":
        return project_file
    loa = int(case[-1])
    result = eml.read(project_file)
    project = result.project
    project.characters = [dataclasses.replace(c, loa=loa) for c in project.characters]
    out = project_file.with_name(f"{project_file.stem}_loa{loa}.eml")
    eml.write(project, out)
    return out


def _viewer_frames(world: Path, times: list[float], folder: Path) -> list[np.ndarray]:
    """view3dscene's frames of `world` at `times` (equally spaced: one screenshot range)."""
    step = times[1] - times[0]
    pattern = folder / f"{world.stem}_{world.suffix[1:]}_@counter(1).png"
    subprocess.run(
        ["xvfb-run", "-a", "view3dscene", str(world), "--geometry", f"{W}x{H}",
         "--screenshot-range", f"{times[0]}", f"{step}", str(len(times)), str(pattern)],
        capture_output=True, timeout=240, check=True, env=QUIET,
    )  # fmt: skip
    frames = [folder / pattern.name.replace("@counter(1)", str(k)) for k in range(1, 4)]
    return [read_png(f)[..., :3].astype(np.uint8) for f in frames]


@pytest.fixture(scope="module")
def renderer() -> object:
    try:
        return offscreen_renderer(W, H)
    except PreviewUnavailable as e:
        pytest.skip(str(e))


@pytest.mark.parametrize("case", CASES)
@pytest.mark.parametrize("example", sorted(EXAMPLES.glob("*.eml")), ids=lambda p: p.stem)
def test_the_viewer_shows_what_the_preview_shows(
    example: Path, case: str, renderer: object, tmp_path: Path
) -> None:
    project_file = _variant(staged(example, tmp_path), case)
    result, _, schedule = load_spoken(project_file)
    times = [round(f * schedule.duration_s, 3) for f in FRACTIONS]
    suffix = ".x3d" if case == "x3d" else ".wrl"
    world = tmp_path / f"{project_file.stem}{suffix}"
    request = ExportRequest(x3d=world) if case == "x3d" else ExportRequest(vrml=world)
    export_project(project_file, request)
    builder = SceneBuilder(evaluator_for(result, schedule), W / H)
    seen = _viewer_frames(world, times, tmp_path)
    problems = []
    for t, theirs in zip(times, seen, strict=True):
        ours = frame_image(renderer, builder, t, "director")  # type: ignore[arg-type]
        pair = tmp_path / f"{case}_{t:.2f}s_preview_vs_view3dscene.png"
        write_png(pair, np.ascontiguousarray(np.concatenate([ours, theirs], axis=1)))
        overlap = iou(~background(ours), ~background(theirs))
        difference = float(np.abs(small(ours) - small(theirs)).mean())
        print(f"{example.stem} {case} t={t}: IoU {overlap:.3f}, difference {difference:.1f}")
        if overlap < MIN_IOU or difference > MAX_MEAN_DIFFERENCE:
            problems.append(f"t={t}: IoU {overlap:.2f}, difference {difference:.1f} ({pair})")
    assert not problems, "; ".join(problems)

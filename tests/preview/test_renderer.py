"""The off-screen renderer, checked by pixels: the figure fills a plausible part of the frame,
its mouth moves with visemes, a wave lifts the hand above the head, the director's low angle
films from below, and `studio render` writes a PNG of the asked size."""

from __future__ import annotations

import argparse
import dataclasses
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from numpy.typing import NDArray

from studio.cli import main, render_cmd
from studio.core.time import TimeExpr
from studio.engine.evaluate import Evaluator
from studio.model.content import CameraShotContent
from studio.model.kinds import CameraAngle, ShotDistance, TrackKind
from studio.model.project import Character, Clip, Project, character_tracks
from studio.pipeline.spoken import evaluator_for, load_spoken
from studio.preview.camera import CameraView, framing_camera, orbit_camera
from studio.preview.png import decode_png, encode_png, png_size
from studio.preview.renderer import PreviewUnavailable, Renderer, headless_context
from studio.preview.scene import Scene, SceneBuilder, forward_kinematics, head_top, with_face
from tests.conftest import EXAMPLES

W, H = 320, 240
Image = NDArray[np.uint8]


@pytest.fixture(scope="module")
def renderer() -> Iterator[Renderer]:
    try:
        ctx = headless_context()
    except PreviewUnavailable as e:
        pytest.skip(f"no off-screen OpenGL here: {e}")
    r = Renderer(ctx, W, H)
    yield r
    r.release()


def _builder(name: str) -> SceneBuilder:
    result, _, schedule = load_spoken(str(EXAMPLES / name))
    return SceneBuilder(evaluator_for(result, schedule), W / H)


def _figure_mask(renderer: Renderer, scene: Scene, camera: CameraView | None = None) -> Any:
    """Pixels where the characters change the picture (the scene drawn without them)."""
    empty = dataclasses.replace(scene, characters=())
    with_cast = renderer.render(scene, camera).astype(int)
    without = renderer.render(empty, camera or scene.camera).astype(int)
    return np.abs(with_cast - without).sum(axis=2) > 24


def test_png_round_trip() -> None:
    image = np.random.default_rng(1).integers(0, 256, (7, 5, 3), dtype=np.uint8)
    data = encode_png(image)
    assert png_size(data) == (5, 7)
    assert np.array_equal(decode_png(data), image)


@pytest.mark.parametrize(("name", "t"), [("hello_world.eml", 1.0), ("walk_and_wave.eml", 2.0)])
def test_the_figure_covers_a_plausible_part_of_the_frame(
    renderer: Renderer, name: str, t: float
) -> None:
    scene = _builder(name).at(t)
    image = renderer.render(scene)
    assert image.shape == (H, W, 3)
    share = _figure_mask(renderer, scene).mean()
    assert 0.03 < share < 0.6, share
    # The figure is lit and shaded, not a flat silhouette: many different colours.
    assert len(np.unique(image.reshape(-1, 3), axis=0)) > 200


def _head_camera(scene: Scene) -> tuple[CameraView, NDArray[np.float64]]:
    c = scene.characters[0]
    head = c.joint("skullbase")
    mouth = head + c.global_matrices[c.skeleton.index("skullbase")] @ np.array([0, -0.045, 0.06])
    target = head + np.array([0.0, -0.01, 0.0])
    return orbit_camera(
        (float(target[0]), float(target[1]), float(target[2])), 0.0, 0.0, 0.5, 0.6
    ), mouth


def test_viseme_a_and_o_differ_in_the_mouth_region(renderer: Renderer) -> None:
    scene = _builder("hello_world.eml").at(1.0)
    camera, mouth = _head_camera(scene)
    a = renderer.render(with_face(scene, "actor", {"a": 1.0}, {}), camera).astype(int)
    o = renderer.render(with_face(scene, "actor", {"o": 1.0}, {}), camera).astype(int)
    x, y = (round(v) for v in camera.project(mouth, W, H))
    assert 0 < x < W and 0 < y < H
    diff = np.abs(a - o).sum(axis=2) > 30
    box = diff[y - 25 : y + 25, x - 35 : x + 35]
    assert box.sum() > 40, box.sum()
    # Everything that moves is around the mouth and jaw: the top of the head stays put.
    assert diff[: max(1, y - 60)].sum() < 10


def test_a_wave_shows_the_hand_above_the_head(renderer: Renderer) -> None:
    builder = _builder("walk_and_wave.eml")
    waving, resting = builder.at(1.6), builder.at(0.5)
    c = waving.characters[0]
    # Filmed from behind: the door John walks to stands between him and a camera in front.
    both = np.concatenate([c.joint_positions, resting.characters[0].joint_positions])
    camera = framing_camera(both, W / H, yaw_rad=np.pi)
    for scene, expect_above in ((waving, True), (resting, False)):
        figure = scene.characters[0]
        top_y = camera.project(head_top(figure), W, H)[1]
        head_px = camera.project(figure.joint("skullbase"), W, H)[1] - top_y
        mask = _figure_mask(renderer, scene, camera)
        # Hair stands a little above the skull tip: count only what is half a head higher.
        above = mask[: int(top_y - 0.5 * head_px)].sum()
        assert bool(above > 15) is expect_above, (above, top_y, head_px)
    fingers = camera.project(c.joint("r_middle3"), W, H)
    assert fingers[1] < camera.project(head_top(c), W, H)[1] - 10
    x, y = (round(v) for v in fingers)
    assert _figure_mask(renderer, waving, camera)[y - 2 : y + 3, x - 2 : x + 3].any()


def _low_angle_project() -> Project:
    project = Project()
    project.characters.append(Character("ann", "Ann"))
    project.tracks += character_tracks("ann")
    camera = next(t for t in project.tracks if t.kind is TrackKind.CAMERA)
    shot = CameraShotContent("ann", ShotDistance.CLOSE_UP, CameraAngle.LOW)
    camera.clips.append(Clip("cam1", TimeExpr.at(0.0), shot, 3.0))
    return project


def test_the_directors_low_angle_puts_the_camera_below_the_head() -> None:
    scene = SceneBuilder(Evaluator(_low_angle_project()), W / H).at(1.0)
    assert scene.director_camera
    c = scene.characters[0]
    head = c.joint("skullbase")
    assert scene.camera.eye_m[1] < head[1] - 0.05
    view = scene.camera.view_matrix()
    assert view[2, 1] < 0.0  # the camera's -Z (its view) points upwards: it looks up
    head_in_camera = view @ np.append(head, 1.0)
    assert head_in_camera[1] > 0.0 and head_in_camera[2] < 0.0  # above the centre, in front
    x, y = scene.camera.project(head, W, H)
    assert 0 < x < W and 0 < y < H / 2


def test_the_default_camera_frames_every_character_whole() -> None:
    scene = _builder("hello_world.eml").at(1.0)
    assert not scene.director_camera
    c = scene.characters[0]
    pts = scene.camera.project(np.vstack([c.joint_positions, head_top(c)]), W, H)
    assert np.all((pts >= 0) & (pts <= [W, H]))
    assert np.ptp(pts[:, 1]) > 0.6 * H  # whole body, and large


def test_forward_kinematics_agrees_with_the_skeleton() -> None:
    builder = _builder("walk_and_wave.eml")
    pose = builder.ev.pose("john", 1.6)
    expected = pose.skeleton.global_transforms(pose.rotations[0], pose.root_translation[0])
    rot, pos = forward_kinematics(pose.skeleton, pose.rotations[0], pose.root_translation[0])
    assert np.allclose(pos, expected.joint_positions, atol=1e-9)
    from studio.engine import quaternion as quat

    assert np.allclose(rot, quat.to_matrix(expected.global_rotations), atol=1e-9)


def test_studio_render_writes_a_png_of_the_asked_size(tmp_path: Path, renderer: Renderer) -> None:
    out = tmp_path / "frame.png"
    run = subprocess.run(
        [
            sys.executable,
            "-m",
            "studio",
            "render",
            str(EXAMPLES / "walk_and_wave.eml"),
            "--time",
            "1.6",
            "-o",
            str(out),
            "--size",
            "200x150",
        ],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert run.returncode == 0, run.stderr
    data = out.read_bytes()
    assert png_size(data) == (200, 150)
    image = decode_png(data)
    assert image.shape == (150, 200, 3) and image.std() > 10


def test_a_video_without_ffmpeg_is_a_numbered_png_sequence(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, renderer: Renderer
) -> None:
    monkeypatch.setattr(render_cmd.shutil, "which", lambda name: None)
    args = argparse.Namespace(
        file=str(EXAMPLES / "walk_and_wave.eml"), time=None, out=None, size="64x48",
        camera="director", video=str(tmp_path / "clip.mp4"), fps=2.0,
    )  # fmt: skip
    assert render_cmd.cmd_render(args) == 0
    frames = sorted((tmp_path / "clip_frames").glob("frame_*.png"))
    assert len(frames) == 10  # 4.8 s at 2 fps
    assert frames[0].name == "frame_00001.png"
    assert png_size(frames[-1].read_bytes()) == (64, 48)


def test_no_gl_context_is_exit_2_with_the_reason(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    def unavailable(width: int, height: int) -> Renderer:
        raise PreviewUnavailable("no OpenGL 3.3 context could be made off screen (egl: none)")

    monkeypatch.setattr(render_cmd, "offscreen_renderer", unavailable)
    code = main(
        ["render", str(EXAMPLES / "hello_world.eml"), "--time", "1", "-o", str(tmp_path / "x.png")]
    )
    assert code == 2
    assert "no OpenGL 3.3 context" in capsys.readouterr().err

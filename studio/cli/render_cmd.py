"""`studio render`: one preview frame off screen as a PNG, or a video of the whole project
(an MP4 through ffmpeg where it is installed, else a folder of numbered PNG frames)."""

from __future__ import annotations

import argparse
import math
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from studio.core.errors import UsageError
from studio.preview.camera import CameraView, orbit_camera
from studio.preview.png import write_png
from studio.preview.renderer import Renderer, offscreen_renderer
from studio.preview.scene import Scene, SceneBuilder

MAX_SIDE_PX = 8192


def parse_size(text: str) -> tuple[int, int]:
    """'WxH' as (width, height) pixels."""
    parts = text.lower().split("x")
    try:
        width, height = (int(p) for p in parts)
    except ValueError:
        raise UsageError(
            f"--size must be WIDTHxHEIGHT in pixels (e.g. 640x480), not '{text}'"
        ) from None
    if not (0 < width <= MAX_SIDE_PX and 0 < height <= MAX_SIDE_PX):
        raise UsageError(f"--size {text}: each side must be 1 to {MAX_SIDE_PX} pixels")
    return width, height


def add_parser(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    p = sub.add_parser(
        "render",
        help="render one preview frame (or a video) off screen",
        description="Draws the 3D preview off screen (EGL, no window): one frame at --time as a"
        " PNG, or with --video the whole project at --fps (an MP4 through ffmpeg, else a folder"
        " of numbered PNGs beside OUT).",
    )
    p.add_argument("file", metavar="FILE.eml")
    p.add_argument("--time", type=float, default=None, metavar="T", help="seconds")
    p.add_argument("-o", dest="out", default=None, metavar="OUT.png")
    p.add_argument("--size", default="640x480", metavar="WxH")
    p.add_argument("--camera", choices=("director", "free"), default="director")
    p.add_argument("--video", default=None, metavar="OUT.mp4")
    p.add_argument("--fps", type=float, default=30.0)
    p.set_defaults(run=cmd_render)


def free_camera(scene: Scene) -> CameraView:
    """The free camera's start: orbiting what the scene's camera looks at, from 30° to the
    right and 15° up, as far away as the scene's camera stands."""
    eye, target = scene.camera.eye_m, scene.camera.target_m
    distance = math.dist(eye, target)
    return orbit_camera(target, math.radians(30.0), math.radians(15.0), distance)


def cmd_render(args: argparse.Namespace) -> int:
    from studio.formats.spoken import evaluator_for, load_spoken

    if args.video is None and (args.time is None or args.out is None):
        raise UsageError("studio render needs --time T and -o OUT.png (or --video OUT.mp4)")
    if args.video is not None and not args.fps > 0:
        raise UsageError(f"--fps must be positive, not {args.fps}")
    width, height = parse_size(args.size)
    result, _, schedule = load_spoken(args.file)
    builder = SceneBuilder(evaluator_for(result, schedule), width / height)
    renderer = offscreen_renderer(width, height)
    if args.out is not None and args.time is not None:
        out = Path(args.out)
        _check_folder(out)
        write_png(out, _frame(renderer, builder, float(args.time), args.camera))
        print(f"{out}: {width}x{height} frame at {args.time:g} s")
    if args.video is not None:
        _video(
            renderer, builder, Path(args.video), float(args.fps), schedule.duration_s, args.camera
        )
    return 0


def _check_folder(out: Path) -> None:
    if not out.parent.is_dir():
        raise UsageError(f"cannot write {out}: the folder {out.parent} does not exist")


def _frame(renderer: Renderer, builder: SceneBuilder, t: float, camera: str) -> NDArray[np.uint8]:
    scene = builder.at(t)
    return renderer.render(scene, free_camera(scene) if camera == "free" else None)


def _video(
    renderer: Renderer, builder: SceneBuilder, out: Path, fps: float, duration_s: float, camera: str
) -> None:
    _check_folder(out)
    count = max(1, math.ceil(duration_s * fps))
    ffmpeg = shutil.which("ffmpeg")
    if ffmpeg is None:
        folder = out.with_suffix("")
        folder = folder.with_name(folder.name + "_frames")
        folder.mkdir(exist_ok=True)
        for i in range(count):
            write_png(folder / f"frame_{i + 1:05d}.png", _frame(renderer, builder, i / fps, camera))
        print(
            f"{folder}/: {count} PNG frames at {fps:g} fps (no video encoder: ffmpeg is not"
            f" installed; e.g. ffmpeg -framerate {fps:g} -i {folder}/frame_%05d.png {out})",
            file=sys.stderr,
        )
        return
    size = f"{renderer.width}x{renderer.height}"
    command = [ffmpeg, "-y", "-loglevel", "error", "-f", "rawvideo", "-pix_fmt", "rgb24",
               "-s", size, "-r", f"{fps:g}", "-i", "-", "-pix_fmt", "yuv420p", str(out)]  # fmt: skip
    with subprocess.Popen(command, stdin=subprocess.PIPE) as encoder:
        assert encoder.stdin is not None
        for i in range(count):
            encoder.stdin.write(_frame(renderer, builder, i / fps, camera).tobytes())
        encoder.stdin.close()
        if encoder.wait() != 0:
            raise UsageError(f"ffmpeg could not write {out} (exit {encoder.returncode})")
    print(f"{out}: {count} frames at {fps:g} fps, {size}")

"""A rendered video's frames, in order, and where they go: ffmpeg's stdin (an MP4) where ffmpeg
is installed, else numbered PNG files in a folder beside OUT. The one-process render and the
distributed one (studio.preview.distributed) draw each frame with `frame_image` and write
through the same sinks, so their outputs are the same frame for frame."""

from __future__ import annotations

import math
import subprocess
from pathlib import Path
from typing import Protocol

import numpy as np
from numpy.typing import NDArray

from studio.core.errors import UsageError
from studio.preview.camera import CameraView, orbit_camera
from studio.preview.renderer import Renderer
from studio.preview.scene import Scene, SceneBuilder


def frame_count(duration_s: float, fps: float) -> int:
    """How many frames a video of `duration_s` at `fps` has (at least one)."""
    return max(1, math.ceil(duration_s * fps))


def free_camera(scene: Scene) -> CameraView:
    """The free camera's start: orbiting what the scene's camera looks at, from 30° to the
    right and 15° up, as far away as the scene's camera stands."""
    eye, target = scene.camera.eye_m, scene.camera.target_m
    distance = math.dist(eye, target)
    return orbit_camera(target, math.radians(30.0), math.radians(15.0), distance)


def frame_image(
    renderer: Renderer, builder: SceneBuilder, t: float, camera: str
) -> NDArray[np.uint8]:
    """The picture at `t` seconds through the director's camera or the free one."""
    scene = builder.at(t)
    return renderer.render(scene, free_camera(scene) if camera == "free" else None)


class FrameSink(Protocol):
    """Takes a video's frames in order: PNG bytes where `wants_png`, else raw RGB bytes."""

    wants_png: bool

    def add(self, frame: bytes) -> None: ...

    def close(self) -> str:
        """Finishes the output and says what was written."""
        ...


def frames_folder(out: Path) -> Path:
    """Where the numbered PNGs of OUT go when there is no encoder: OUT's stem + `_frames`."""
    folder = out.with_suffix("")
    return folder.with_name(folder.name + "_frames")


class PngFolder:
    """Numbered PNG files frame_00001.png, ... in a folder."""

    wants_png = True

    def __init__(self, out: Path, fps: float) -> None:
        self.out, self.fps = out, fps
        self.folder = frames_folder(out)
        self.folder.mkdir(exist_ok=True)
        self.count = 0

    def add(self, frame: bytes) -> None:
        self.count += 1
        (self.folder / f"frame_{self.count:05d}.png").write_bytes(frame)

    def close(self) -> str:
        return (
            f"{self.folder}/: {self.count} PNG frames at {self.fps:g} fps (no video encoder:"
            f" ffmpeg is not installed; e.g. ffmpeg -framerate {self.fps:g} -i"
            f" {self.folder}/frame_%05d.png {self.out})"
        )


class Encoder:
    """An MP4 (H.264 through ffmpeg) fed raw RGB frames on its stdin."""

    wants_png = False

    def __init__(self, ffmpeg: str, out: Path, width: int, height: int, fps: float) -> None:
        self.out, self.fps, self.size = out, fps, f"{width}x{height}"
        command = [ffmpeg, "-y", "-loglevel", "error", "-f", "rawvideo", "-pix_fmt", "rgb24",
                   "-s", self.size, "-r", f"{fps:g}", "-i", "-", "-pix_fmt", "yuv420p", str(out)]  # fmt: skip
        self.process = subprocess.Popen(command, stdin=subprocess.PIPE)
        self.count = 0

    def add(self, frame: bytes) -> None:
        assert self.process.stdin is not None
        self.process.stdin.write(frame)
        self.count += 1

    def close(self) -> str:
        assert self.process.stdin is not None
        self.process.stdin.close()
        if self.process.wait() != 0:
            raise UsageError(f"ffmpeg could not write {self.out} (exit {self.process.returncode})")
        return f"{self.out}: {self.count} frames at {self.fps:g} fps, {self.size}"


def open_sink(ffmpeg: str | None, out: Path, width: int, height: int, fps: float) -> FrameSink:
    """An MP4 encoder when `ffmpeg` (its path) is there, else a folder of numbered PNGs."""
    if not out.parent.is_dir():
        raise UsageError(f"cannot write {out}: the folder {out.parent} does not exist")
    if ffmpeg is None:
        return PngFolder(out, fps)
    return Encoder(ffmpeg, out, width, height, fps)

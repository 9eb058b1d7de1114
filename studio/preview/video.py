"""A rendered video's frames, in order, and where they go: ffmpeg's stdin (an MP4, with the
project's sound track as AAC) where ffmpeg is installed, else numbered PNG files in a folder
beside OUT and the sound track as a WAV beside them. The one-process render and the distributed
one (studio.preview.distributed) draw each frame with `frame_image` and write through the same
sinks, so their outputs are the same frame for frame."""

from __future__ import annotations

import contextlib
import math
import os
import subprocess
import tempfile
from pathlib import Path
from typing import TYPE_CHECKING, Protocol

import numpy as np
from numpy.typing import NDArray

from studio.core.errors import UsageError
from studio.preview.camera import CameraView, orbit_camera
from studio.preview.renderer import Renderer
from studio.preview.scene import Scene, SceneBuilder

if TYPE_CHECKING:
    from studio.pipeline.soundtrack import Soundtrack


def frame_count(duration_s: float, fps: float) -> int:
    """How many frames a video of `duration_s` at `fps` has (at least one)."""
    return max(1, math.ceil(duration_s * fps))


def video_length_s(duration_s: float, fps: float) -> float:
    """How long the video of a `duration_s` project at `fps` runs: its whole frames (the sound
    track is cut or padded to this, so picture and sound end together)."""
    return frame_count(duration_s, fps) / fps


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
    """Numbered PNG files frame_00001.png, ... in a folder, and the sound track as OUT.wav."""

    wants_png = True

    def __init__(self, out: Path, fps: float, sound: Soundtrack | None = None) -> None:
        self.out, self.fps = out, fps
        self.folder = frames_folder(out)
        self.folder.mkdir(exist_ok=True)
        self.count = 0
        self.wav = out.with_suffix(".wav") if sound is not None else None
        if sound is not None and self.wav is not None:
            sound.write_wav(self.wav)

    def add(self, frame: bytes) -> None:
        self.count += 1
        (self.folder / f"frame_{self.count:05d}.png").write_bytes(frame)

    def close(self) -> str:
        frames = f"-framerate {self.fps:g} -i {self.folder}/frame_%05d.png"
        sound = f" -i {self.wav}" if self.wav is not None else ""
        beside = f", the sound track in {self.wav}" if self.wav is not None else ""
        return (
            f"{self.folder}/: {self.count} PNG frames at {self.fps:g} fps{beside} (no video"
            f" encoder: ffmpeg is not installed; e.g. ffmpeg {frames}{sound} {self.out})"
        )


AAC_CONTAINERS = {".mp4", ".m4v", ".mov"}


class Encoder:
    """An MP4 (H.264 through ffmpeg) fed raw RGB frames on its stdin, with the sound track
    (AAC) read from a WAV file written for it, so picture and sound are muxed in one pass."""

    wants_png = False

    def __init__(
        self,
        ffmpeg: str,
        out: Path,
        size: tuple[int, int],
        fps: float,
        sound: Soundtrack | None = None,
    ) -> None:
        self.out, self.fps, self.size = out, fps, f"{size[0]}x{size[1]}"
        self.sound_s = sound.duration_s if sound is not None else None
        command = [ffmpeg, "-y", "-loglevel", "error", "-f", "rawvideo", "-pix_fmt", "rgb24",
                   "-s", self.size, "-r", f"{fps:g}", "-i", "-"]  # fmt: skip
        self.wav: Path | None = None
        if sound is not None:
            handle, name = tempfile.mkstemp(prefix="studio-sound-", suffix=".wav")
            os.close(handle)
            self.wav = Path(name)
            sound.write_wav(self.wav)
            command += ["-i", str(self.wav), "-map", "0:v:0", "-map", "1:a:0"]
            if out.suffix.lower() in AAC_CONTAINERS:
                command += ["-c:a", "aac", "-b:a", "128k"]
        command += ["-pix_fmt", "yuv420p", str(out)]
        self.process = subprocess.Popen(command, stdin=subprocess.PIPE)
        self.count = 0

    def add(self, frame: bytes) -> None:
        assert self.process.stdin is not None
        try:
            self.process.stdin.write(frame)
        except BrokenPipeError:  # ffmpeg gave up (an odd size for yuv420p, a full disk ...)
            code = self._finish()
            raise UsageError(f"ffmpeg stopped writing {self.out} (exit {code})") from None
        self.count += 1

    def _finish(self) -> int:
        """Ends ffmpeg's input, waits for it and removes the sound file; its exit status."""
        assert self.process.stdin is not None
        with contextlib.suppress(BrokenPipeError):
            self.process.stdin.close()
        code = self.process.wait()
        if self.wav is not None:
            self.wav.unlink(missing_ok=True)
        return code

    def close(self) -> str:
        code = self._finish()
        if code != 0:
            raise UsageError(f"ffmpeg could not write {self.out} (exit {code})")
        sound = f", sound {self.sound_s:.2f} s (AAC)" if self.sound_s is not None else ""
        return f"{self.out}: {self.count} frames at {self.fps:g} fps, {self.size}{sound}"


def open_sink(
    ffmpeg: str | None,
    out: Path,
    size: tuple[int, int],
    fps: float,
    sound: Soundtrack | None = None,
) -> FrameSink:
    """An MP4 encoder when `ffmpeg` (its path) is there, else a folder of numbered PNGs; either
    way with `sound` (muxed into the MP4, or OUT.wav beside the PNGs)."""
    if not out.parent.is_dir():
        raise UsageError(f"cannot write {out}: the folder {out.parent} does not exist")
    if ffmpeg is None:
        return PngFolder(out, fps, sound)
    return Encoder(ffmpeg, out, size, fps, sound)

"""`studio render`: one preview frame off screen as a PNG, or a video of the whole project with
its sound track (an MP4 through ffmpeg where it is installed, else a folder of numbered PNG
frames and a WAV), its frames spread over worker processes on Dask's distributed scheduler
(studio.preview.distributed)."""

from __future__ import annotations

import argparse
import shutil
import sys
from pathlib import Path
from typing import TYPE_CHECKING

from studio.cli.engine_cmds import frame_rate_argument, time_argument
from studio.core.errors import UsageError
from studio.preview.png import write_png
from studio.preview.renderer import offscreen_renderer
from studio.preview.scene import SceneBuilder
from studio.preview.video import FrameSink, frame_image, free_camera, open_sink, video_length_s

if TYPE_CHECKING:
    from studio.formats.eml.reader import LoadResult
    from studio.model.schedule import Schedule
    from studio.preview.distributed import RenderJob

__all__ = ["add_parser", "add_render_options", "cmd_render", "free_camera", "parse_size"]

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


def add_render_options(p: argparse.ArgumentParser) -> None:
    """The options `studio render` and `studio render-batch` share."""
    p.add_argument("--size", default="640x480", metavar="WxH")
    p.add_argument("--camera", choices=("director", "free"), default="director")
    p.add_argument("--fps", type=frame_rate_argument, default=30.0)
    p.add_argument(
        "--workers",
        type=int,
        default=None,
        metavar="N",
        help="worker processes of the local cluster (default: one per core; 0: this process)",
    )
    p.add_argument(
        "--scheduler",
        default=None,
        metavar="ADDR",
        help="a running Dask scheduler (tcp://HOST:PORT) instead of a local cluster",
    )


def add_parser(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    p = sub.add_parser(
        "render",
        help="render one preview frame (or a video) off screen",
        description="Draws the 3D preview off screen (EGL, no window): one frame at --time as a"
        " PNG, or with --video the whole project at --fps with its speech and music (an MP4"
        " with AAC sound through ffmpeg, else a folder of numbered PNGs and a WAV beside OUT),"
        " its frames drawn by worker processes on Dask's distributed scheduler: a local"
        " cluster, or the one at --scheduler.",
    )
    p.add_argument("file", metavar="FILE.eml")
    p.add_argument("--time", type=time_argument, default=None, metavar="T", help="seconds")
    p.add_argument("-o", dest="out", default=None, metavar="OUT.png")
    p.add_argument("--video", default=None, metavar="OUT.mp4")
    add_render_options(p)
    p.set_defaults(run=cmd_render)


def check_video_options(args: argparse.Namespace) -> None:
    if not args.fps > 0:
        raise UsageError(f"--fps must be positive, not {args.fps}")
    workers = getattr(args, "workers", None)
    if workers is not None and workers < 0:
        raise UsageError(f"--workers must be 0 (this process) or more, not {workers}")


def cmd_render(args: argparse.Namespace) -> int:
    from studio.pipeline.spoken import evaluator_for, load_spoken

    if args.video is None and (args.time is None or args.out is None):
        raise UsageError("studio render needs --time T and -o OUT.png (or --video OUT.mp4)")
    if args.video is not None:
        check_video_options(args)
    width, height = parse_size(args.size)
    if args.out is not None and args.time is not None:
        result, _, schedule = load_spoken(args.file)
        builder = SceneBuilder(evaluator_for(result, schedule), width / height)
        renderer = offscreen_renderer(width, height)
        out = Path(args.out)
        _check_folder(out)
        write_png(out, frame_image(renderer, builder, float(args.time), args.camera))
        print(f"{out}: {width}x{height} frame at {args.time:g} s")
    if args.video is None:
        return 0
    workers, scheduler = getattr(args, "workers", None), getattr(args, "scheduler", None)
    if workers == 0 and scheduler is None:
        _render_here(Path(args.file), Path(args.video), args, (width, height))
    else:
        render_on_cluster([Path(args.file)], [Path(args.video)], args, (width, height))
    return 0


def open_video(
    file: Path, out: Path, args: argparse.Namespace, size: tuple[int, int], ffmpeg: str | None
) -> tuple[LoadResult, Schedule, RenderJob, FrameSink]:
    """One project's video: the project loaded and spoken once, its sound track mixed to the
    video's length, the sink its frames go into and the job the workers draw them from."""
    from studio.pipeline.soundtrack import mix_soundtrack
    from studio.pipeline.spoken import load_spoken
    from studio.preview.distributed import RenderJob

    fps = float(args.fps)
    result, speech, schedule = load_spoken(file)
    length_s = video_length_s(schedule.duration_s, fps)
    sound = mix_soundtrack(result.project, speech, schedule, file, length_s)
    for message in sound.warnings:
        print(f"{file}: warning: {message}", file=sys.stderr)
    sink = open_sink(ffmpeg, out, size, fps, sound)
    job = RenderJob(
        str(file.resolve()), *size, fps, args.camera, sink.wants_png, schedule.duration_s
    )
    return result, schedule, job, sink


def render_on_cluster(
    files: list[Path], outs: list[Path], args: argparse.Namespace, size: tuple[int, int]
) -> None:
    """Renders each file into its OUT on Dask (a local cluster unless --scheduler): the
    chunks joined in frame order, then the sound track added."""
    from studio.preview.distributed import cluster_client, render_videos

    ffmpeg = shutil.which("ffmpeg")
    jobs = []
    for file, out in zip(files, outs, strict=True):
        _, _, job, sink = open_video(file, out, args, size, ffmpeg)
        jobs.append((job, sink))
    with cluster_client(getattr(args, "workers", None), getattr(args, "scheduler", None)) as client:
        for report in render_videos(client, jobs):
            print(report, file=sys.stderr if ffmpeg is None else sys.stdout)


def _check_folder(out: Path) -> None:
    if not out.parent.is_dir():
        raise UsageError(f"cannot write {out}: the folder {out.parent} does not exist")


def _render_here(file: Path, out: Path, args: argparse.Namespace, size: tuple[int, int]) -> None:
    """The one-process render: every frame drawn here, in order, llvmpipe on all its threads."""
    from studio.pipeline.spoken import evaluator_for
    from studio.preview.png import encode_png

    renderer = offscreen_renderer(*size)  # first: no GL context, no files written
    ffmpeg = shutil.which("ffmpeg")
    result, schedule, job, sink = open_video(file, out, args, size, ffmpeg)
    builder = SceneBuilder(evaluator_for(result, schedule), size[0] / size[1])
    for i in range(job.frames):
        image = frame_image(renderer, builder, i / job.fps, job.camera)
        sink.add(encode_png(image) if sink.wants_png else image.tobytes())
    renderer.release()
    print(sink.close(), file=sys.stdout if not sink.wants_png else sys.stderr)

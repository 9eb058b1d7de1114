"""`studio render`: one preview frame off screen as a PNG, or a video of the whole project
(an MP4 through ffmpeg where it is installed, else a folder of numbered PNG frames), its frames
spread over worker processes on Dask's distributed scheduler (studio.preview.distributed)."""

from __future__ import annotations

import argparse
import shutil
import sys
from pathlib import Path

from studio.cli.engine_cmds import frame_rate_argument, time_argument
from studio.core.errors import UsageError
from studio.preview.png import write_png
from studio.preview.renderer import Renderer, offscreen_renderer
from studio.preview.scene import SceneBuilder
from studio.preview.video import frame_count, frame_image, free_camera, open_sink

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
        " PNG, or with --video the whole project at --fps (an MP4 through ffmpeg, else a folder"
        " of numbered PNGs beside OUT), its frames drawn by worker processes on Dask's"
        " distributed scheduler: a local cluster, or the one at --scheduler.",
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
        result, _, schedule = load_spoken(args.file)
        builder = SceneBuilder(evaluator_for(result, schedule), width / height)
        _video(offscreen_renderer(width, height), builder, args, schedule.duration_s)
    else:
        render_on_cluster([Path(args.file)], [Path(args.video)], args, (width, height))
    return 0


def render_on_cluster(
    files: list[Path], outs: list[Path], args: argparse.Namespace, size: tuple[int, int]
) -> None:
    """Renders each file into its OUT on Dask (a local cluster unless --scheduler)."""
    from studio.preview.distributed import cluster_client, job_for, render_videos

    ffmpeg = shutil.which("ffmpeg")
    jobs = []
    for file, out in zip(files, outs, strict=True):
        sink = open_sink(ffmpeg, out, *size, float(args.fps))
        jobs.append((job_for(file, *size, float(args.fps), args.camera, sink.wants_png), sink))
    with cluster_client(getattr(args, "workers", None), getattr(args, "scheduler", None)) as client:
        for report in render_videos(client, jobs):
            print(report, file=sys.stderr if ffmpeg is None else sys.stdout)


def _check_folder(out: Path) -> None:
    if not out.parent.is_dir():
        raise UsageError(f"cannot write {out}: the folder {out.parent} does not exist")


def _video(
    renderer: Renderer, builder: SceneBuilder, args: argparse.Namespace, duration_s: float
) -> None:
    """The one-process render: every frame drawn here, in order."""
    from studio.preview.png import encode_png

    fps = float(args.fps)
    sink = open_sink(shutil.which("ffmpeg"), Path(args.video), renderer.width, renderer.height, fps)
    for i in range(frame_count(duration_s, fps)):
        image = frame_image(renderer, builder, i / fps, args.camera)
        sink.add(encode_png(image) if sink.wants_png else image.tobytes())
    print(sink.close(), file=sys.stdout if not sink.wants_png else sys.stderr)

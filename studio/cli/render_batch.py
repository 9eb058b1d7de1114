"""`studio render-batch A.eml B.eml ... --out DIR`: many projects' videos at once on Dask's
distributed scheduler, each into DIR/NAME.mp4 with its sound track (or DIR/NAME_frames/ and
DIR/NAME.wav without ffmpeg)."""

from __future__ import annotations

import argparse
from pathlib import Path

from studio.cli.render_cmd import (
    add_render_options,
    check_video_options,
    parse_size,
    render_on_cluster,
)
from studio.core.errors import UsageError


def add_parser(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    p = sub.add_parser(
        "render-batch",
        help="render many projects' videos on a cluster",
        description="Renders each project as `studio render FILE --video DIR/NAME.mp4` would,"
        " all of them together on one Dask cluster: a local one unless --scheduler names one.",
    )
    p.add_argument("files", nargs="+", metavar="FILE.eml")
    p.add_argument("--out", required=True, metavar="DIR", help="folder for the videos")
    add_render_options(p)
    p.set_defaults(run=cmd_render_batch)


def cmd_render_batch(args: argparse.Namespace) -> int:
    check_video_options(args)
    size = parse_size(args.size)
    folder = Path(args.out)
    if not folder.is_dir():
        raise UsageError(f"--out {folder}: no such folder")
    files = [Path(f) for f in args.files]
    names = [f.stem for f in files]
    twice = sorted({n for n in names if names.count(n) > 1})
    if twice:
        raise UsageError(f"two projects would write the same video: {', '.join(twice)}")
    for f in files:
        if not f.is_file():
            raise UsageError(f"{f}: no such project file")
    if args.workers == 0 and args.scheduler is None:
        args.workers = 1  # a batch always runs on a cluster; 0 means one worker here
    render_on_cluster(files, [folder / f"{n}.mp4" for n in names], args, size)
    return 0

"""A contact sheet of a scene: frames rendered every few seconds, tiled in one PNG, to look at
a composed story at a glance (docs/composer.md shows three).

    .venv/bin/python tools/contact_sheet.py FILE.eml OUT.png [--every 2] [--columns 4]
        [--size 400x225] [--camera director|free]

Frames come from the same renderer as `studio render` (the director's camera when the project
has been directed, else the preview's framing of everyone); frame k is at k * every seconds,
left to right, top to bottom.
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import numpy as np

from studio.cli.render_cmd import free_camera, parse_size
from studio.pipeline.spoken import evaluator_for, load_spoken
from studio.preview.png import write_png
from studio.preview.renderer import offscreen_renderer
from studio.preview.scene import SceneBuilder

GAP_PX = 4


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("file", type=Path)
    parser.add_argument("out", type=Path)
    parser.add_argument("--every", type=float, default=2.0)
    parser.add_argument("--columns", type=int, default=4)
    parser.add_argument("--size", default="400x225")
    parser.add_argument("--camera", choices=("director", "free"), default="director")
    args = parser.parse_args()
    width, height = parse_size(args.size)
    result, _, schedule = load_spoken(args.file)
    builder = SceneBuilder(evaluator_for(result, schedule), width / height)
    renderer = offscreen_renderer(width, height)
    count = max(1, math.floor(schedule.duration_s / args.every) + 1)
    rows = math.ceil(count / args.columns)
    sheet = np.full(
        (rows * (height + GAP_PX) + GAP_PX, args.columns * (width + GAP_PX) + GAP_PX, 3),
        255,
        np.uint8,
    )
    for k in range(count):
        scene = builder.at(k * args.every)
        frame = renderer.render(scene, free_camera(scene) if args.camera == "free" else None)
        r, c = divmod(k, args.columns)
        y, x = GAP_PX + r * (height + GAP_PX), GAP_PX + c * (width + GAP_PX)
        sheet[y : y + height, x : x + width] = frame[..., :3]
    write_png(args.out, sheet)
    print(f"{args.out}: {count} frames every {args.every:g} s ({schedule.duration_s:.1f} s)")


if __name__ == "__main__":
    main()

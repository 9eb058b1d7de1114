"""Benchmark of the 3D preview's renderer: 1280×720 frames of three LOA2 characters walking and
waving, with speaking faces, props and the director's lights, on whatever OpenGL the machine
has off screen (Mesa's llvmpipe where there is no GPU), against a baseline in the same run.

    .venv/bin/python -m benchmarks.preview

A frame is: evaluate the scene (poses, faces, props, camera, lights), upload the per-frame
data (instance rows and face weights), draw and read the pixels back. The baseline draws the
same frames but re-uploads all geometry (meshes, face mesh and its displacement texture) every
frame, as a renderer without persistent buffers would. Goal: < 16 ms median with MSAA off (the
interactive preview); the MSAA ×4 frame of `studio render` is reported too.
"""

from __future__ import annotations

import statistics
import time

import numpy as np

from studio.core.time import TimeExpr
from studio.engine.evaluate import Evaluator
from studio.gesture.player import GesturePlayer
from studio.model.content import AnimationContent, LightContent
from studio.model.kinds import Expression, LightRole, PropClass, TrackKind
from studio.model.project import (
    Character,
    Clip,
    ExpressionKey,
    Project,
    Prop,
    VisemeKey,
    character_tracks,
)
from studio.model.schedule import resolve
from studio.preview.renderer import Renderer, headless_context
from studio.preview.scene import SceneBuilder

WIDTH, HEIGHT = 1280, 720
CAST = ("ann", "ben", "cat")
FRAMES = 40
GOAL_MS = 16.0


def _project() -> Project:
    p = Project(title="Preview benchmark")
    for i, cid in enumerate(CAST):
        p.insert_character(
            i, Character(cid, cid, position=(1.2 * (i - 1), 0.0, 0.0)), character_tracks(cid)
        )
        body = {
            t.channel.value: t for t in p.tracks_of(cid) if t.kind is TrackKind.BODY and t.channel
        }
        body["lower_body"].clips.append(
            Clip(f"{cid}_walk", TimeExpr.at(0.0), AnimationContent("walk"), 1.2, 4)
        )
        body["right_arm"].clips.append(
            Clip(f"{cid}_wave", TimeExpr.at(0.5), AnimationContent("wave"), 1.5, 2)
        )
        tracks = {t.kind: t for t in p.tracks_of(cid)}
        for k, (viseme, t) in enumerate((("a", 0.3), ("o", 0.6), ("i", 0.9)) * 4):
            tracks[TrackKind.VISEME].keys.append(VisemeKey(TimeExpr.at(t + 0.9 * (k // 3)), viseme))
        tracks[TrackKind.EXPRESSION].keys.append(
            ExpressionKey(TimeExpr.at(0.0), Expression.JOY, 0.8)
        )
    p.props += [
        Prop("table1", "table", PropClass.BIG, position=(0.0, 0.0, -1.5)),
        Prop("cup1", "cup", PropClass.SMALL, position=(0.2, 0.75, -1.5)),
        Prop("ball1", "ball", PropClass.SMALL, position=(-1.5, 0.0, 0.8)),
    ]
    light = next(t for t in p.tracks if t.kind is TrackKind.LIGHT)
    for role, colour, level in (
        (LightRole.KEY, (1.0, 0.9, 0.75), 0.9),
        (LightRole.FILL, (0.8, 0.85, 1.0), 0.4),
        (LightRole.BACK, (1.0, 1.0, 1.0), 0.5),
    ):
        light.clips.append(
            Clip(f"light_{role.value}", TimeExpr.at(0.0), LightContent(role, colour, level), 4.8)
        )
    return p


def _frames(builder: SceneBuilder, renderer: Renderer, reupload: bool) -> dict[str, list[float]]:
    out: dict[str, list[float]] = {"total": [], "evaluate": [], "upload": [], "draw": []}
    times = np.linspace(0.0, 4.0, FRAMES)
    renderer.render(builder.at(0.0))  # warm-up: shader compilation, first buffers
    for t in times:
        start = time.perf_counter()
        if reupload:
            renderer.reupload_geometry()
        reuploaded = time.perf_counter()
        scene = builder.at(float(t))
        evaluated = time.perf_counter()
        renderer.render(scene)
        total = time.perf_counter() - start
        extra = reuploaded - start
        out["total"].append(total * 1e3)
        out["evaluate"].append((evaluated - reuploaded) * 1e3)
        out["upload"].append((renderer.timings["upload_s"] + extra) * 1e3)
        out["draw"].append(renderer.timings["draw_s"] * 1e3)
    return out


def _report(name: str, m: dict[str, list[float]]) -> float:
    med = {k: statistics.median(v) for k, v in m.items()}
    parts = med["evaluate"] + med["upload"] + med["draw"]
    shares = ", ".join(
        f"{k} {100 * med[k] / parts:.0f} % ({med[k]:.2f} ms)"
        for k in ("evaluate", "upload", "draw")
    )
    print(f"  {name:<34} median {med['total']:6.2f} ms  {1000 / med['total']:5.1f} fps  [{shares}]")
    return med["total"]


def main() -> None:
    project = _project()
    schedule = resolve(project)
    ev = Evaluator(project, schedule=schedule, procedural=GesturePlayer(project, schedule))
    builder = SceneBuilder(ev, WIDTH / HEIGHT)
    ctx = headless_context()
    print(f"preview benchmark: {WIDTH}x{HEIGHT}, {len(CAST)} LOA2 characters with faces,"
          f" {len(project.props)} props, 3 lights; {FRAMES} frames; {ctx.info['GL_RENDERER']}")  # fmt: skip
    fast = Renderer(ctx, WIDTH, HEIGHT, samples=0)
    scene = builder.at(2.0)
    counts = {k.name.lower(): len(v) for k, v in fast.instances(scene).items() if len(v)}
    print(f"  instances per frame: {counts}")
    instanced = _report("instanced, no MSAA (the preview)", _frames(builder, fast, False))
    baseline = _report("baseline: re-upload geometry", _frames(builder, fast, True))
    fast.release()
    msaa = Renderer(ctx, WIDTH, HEIGHT)
    _report(f"instanced, MSAA x{msaa.samples} (studio render)", _frames(builder, msaa, False))
    msaa.release()
    verdict = "met" if instanced < GOAL_MS else "NOT met"
    print(f"  goal < {GOAL_MS:g} ms median: {verdict} ({instanced:.2f} ms; baseline"
          f" {baseline:.2f} ms, {baseline / instanced:.2f}x)")  # fmt: skip


if __name__ == "__main__":
    main()

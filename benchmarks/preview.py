"""Benchmark of the 3D preview's renderer: 1280×720 frames of three LOA2 characters walking and
waving, with speaking faces, props and the director's lights, on whatever OpenGL the machine
has off screen (Mesa's llvmpipe where there is no GPU), against a baseline in the same run.

    .venv/bin/python -m benchmarks.preview            # both parts
    .venv/bin/python -m benchmarks.preview --crowd    # only the 20-character part

A frame is: evaluate the scene (poses, faces, props, camera, lights), upload the per-frame
data (instance rows and face weights), draw and read the pixels back. The baseline draws the
same frames but re-uploads all geometry (meshes, face mesh and its displacement texture) every
frame, as a renderer without persistent buffers would. Goal: < 16 ms median with MSAA off (the
interactive preview); the MSAA ×4 frame of `studio render` is reported too.

The second part is a crowd: 20 characters in four rows of five, through the director's framing
of them all and through a free camera among the front row (half the crowd out of view), with
MSAA ×4 (what the preview widget asks Qt for) and without. Each frame is timed as evaluation
(`SceneBuilder.at`: poses, faces, props, camera, lights), scene build (the renderer's level of
detail, culling, instance rows and their upload) and draw (GL draw, MSAA resolve, read-back),
with level of detail and culling (`Renderer(lod=True)`, the default) against the renderer
without them (`lod=False`, every figure in full, every face evaluated: the path before), frame
by frame in the same run. Goal: 60 fps (16.7 ms) with MSAA ×4.
"""

from __future__ import annotations

import dataclasses
import statistics
import sys
import time
from typing import Any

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
from studio.preview.camera import CameraView, orbit_camera
from studio.preview.renderer import Renderer, headless_context
from studio.preview.scene import SceneBuilder

WIDTH, HEIGHT = 1280, 720
CAST = ("ann", "ben", "cat")
FRAMES = 40
GOAL_MS = 16.0
CROWD_ROWS, CROWD_COLUMNS = 4, 5
CROWD_FRAMES = 16
CROWD_GOAL_MS = 1000.0 / 60.0


def _project(places: dict[str, tuple[float, float, float]] | None = None) -> Project:
    p = Project(title="Preview benchmark")
    places = places or {cid: (1.2 * (i - 1), 0.0, 0.0) for i, cid in enumerate(CAST)}
    for i, (cid, place) in enumerate(places.items()):
        p.insert_character(i, Character(cid, cid, position=place), character_tracks(cid))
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


def _crowd_places() -> dict[str, tuple[float, float, float]]:
    """Four rows of five, 1.5 m apart across and 2.5 m deep, each row a little to the side."""
    return {
        f"p{row}{col}": (1.5 * (col - 2) + 0.4 * row, 0.0, -2.5 * row)
        for row in range(CROWD_ROWS)
        for col in range(CROWD_COLUMNS)
    }


def _crowd_frame(
    builder: SceneBuilder, renderer: Renderer, t: float, camera: CameraView | None
) -> tuple[float, float, float]:
    """(evaluate, scene build, draw) of one frame, in ms. Without LOD the renderer is the path
    before it, which evaluated every face: they are read here as it did."""
    start = time.perf_counter()
    scene = builder.at(t)
    if not renderer.lod:
        for c in scene.characters:
            len(c.face_parameters)
    evaluated = time.perf_counter()
    renderer.render(scene, camera)
    return (
        (evaluated - start) * 1e3,
        renderer.timings["upload_s"] * 1e3,
        renderer.timings["draw_s"] * 1e3,
    )


def _drawn(renderer: Renderer) -> str:
    details = renderer.details
    full = sum(1 for d in details if d is not None and d.full)
    culled = sum(1 for d in details if d is None)
    return f"{full} full, {len(details) - full - culled} reduced, {culled} culled"


def _crowd_case(
    builder: SceneBuilder, pair: tuple[Renderer, Renderer], camera: CameraView | None, name: str
) -> None:
    """Frames through LOD and the baseline renderer alternately (same scenes, same load)."""
    times = np.linspace(0.0, 4.0, CROWD_FRAMES)
    split: dict[bool, list[tuple[float, float, float]]] = {True: [], False: []}
    triangles: dict[bool, int] = {}
    for r in pair:
        _crowd_frame(builder, r, 0.0, camera)  # warm-up: shaders, buffers
    for t in times:
        for r in pair:
            split[r.lod].append(_crowd_frame(builder, r, float(t), camera))
            triangles[r.lod] = r.triangles
    totals = {}
    for lod_on in (True, False):
        parts = [statistics.median(p[k] for p in split[lod_on]) for k in range(3)]
        total = statistics.median(sum(p) for p in split[lod_on])
        totals[lod_on] = total
        label = "LOD + culling" if lod_on else "baseline (lod=False)"
        drawn = f"; {_drawn(pair[0])}" if lod_on else ""
        print(f"  {name:<34} {label:<21} median {total:6.1f} ms {1000 / total:5.1f} fps"
              f"  [evaluate {parts[0]:5.2f} ms, scene build {parts[1]:5.2f} ms,"
              f" draw {parts[2]:6.2f} ms; {triangles[lod_on]} triangles{drawn}]")  # fmt: skip
    verdict = "met" if totals[True] <= CROWD_GOAL_MS else "NOT met"
    print(f"  {name:<34} speed-up {totals[False] / totals[True]:.2f}x; 60 fps: {verdict}")


def _empty_frame(builder: SceneBuilder, renderer: Renderer) -> None:
    """What every frame costs whoever is in it: the sky, the floor and the props drawn,
    resolved and read back, through the same cameras."""
    scenes = [
        dataclasses.replace(builder.at(float(t)), characters=())
        for t in np.linspace(0.0, 4.0, CROWD_FRAMES)
    ]
    renderer.render(scenes[0])
    spent = []
    for scene in scenes:
        start = time.perf_counter()
        renderer.render(scene)
        spent.append((time.perf_counter() - start) * 1e3)
    print(f"  {'no one in the frame, MSAA x' + str(renderer.samples):<34} {'floor, props, sky':<21}"
          f" median {statistics.median(spent):6.1f} ms (clear, draw, resolve, read-back)")  # fmt: skip


def crowd(ctx: Any) -> None:
    """The 20-character part: director's framing and a free camera, MSAA ×4 and off."""
    project = _project(_crowd_places())
    schedule = resolve(project)
    ev = Evaluator(project, schedule=schedule, procedural=GesturePlayer(project, schedule))
    builder = SceneBuilder(ev, WIDTH / HEIGHT)
    front = builder.at(0.0).characters[2].joint("skullbase")
    cameras: dict[str, CameraView | None] = {
        "director's framing": None,
        "free camera in the front row": orbit_camera(
            (float(front[0]), 1.3, float(front[2])), 0.35, 0.15, 3.0
        ),
    }
    print(f"preview crowd: {WIDTH}x{HEIGHT}, {len(project.characters)} LOA2 characters with"
          f" faces, {len(project.props)} props, 3 lights; {CROWD_FRAMES} frames a case")  # fmt: skip
    for samples in (4, 0):
        pair = (
            Renderer(ctx, WIDTH, HEIGHT, samples=samples, lod=True),
            Renderer(ctx, WIDTH, HEIGHT, samples=samples, lod=False),
        )
        for name, camera in cameras.items():
            _crowd_case(builder, pair, camera, f"{name}, MSAA x{pair[0].samples}")
        _empty_frame(builder, pair[0])
        for r in pair:
            r.release()


def three(ctx: Any) -> None:
    """The three-character part (instancing against re-uploading every frame)."""
    project = _project()
    schedule = resolve(project)
    ev = Evaluator(project, schedule=schedule, procedural=GesturePlayer(project, schedule))
    builder = SceneBuilder(ev, WIDTH / HEIGHT)
    print(f"preview benchmark: {WIDTH}x{HEIGHT}, {len(CAST)} LOA2 characters with faces,"
          f" {len(project.props)} props, 3 lights; {FRAMES} frames; {ctx.info['GL_RENDERER']}")  # fmt: skip
    fast = Renderer(ctx, WIDTH, HEIGHT, samples=0)
    scene = builder.at(2.0)
    counts = {
        f"{k.name.lower()}{' (back faces culled)' if culled else ''}": len(v)
        for (k, culled), v in fast.instances(scene).items()
    }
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


def main() -> None:
    ctx = headless_context()
    if "--crowd" not in sys.argv[1:]:
        three(ctx)
    crowd(ctx)


if __name__ == "__main__":
    main()

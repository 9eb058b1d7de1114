"""Benchmark of renders that scale out (issue 19): frames per second of a 60 s scene drawn off
screen at a modest size, in this one process (the baseline), on a Dask local cluster of one
worker and of two, same run; and whether all three gave the same frames.

    .venv/bin/python -m benchmarks.render

The frames travel as raw RGB (what ffmpeg is fed) into a sink that only hashes them, so the
figures are drawing and joining, not encoding. The cluster's start (worker processes, their GL
contexts) is timed apart from the render, which includes each worker loading the project.
"""

from __future__ import annotations

import hashlib
import json
import tempfile
import time
from pathlib import Path

from studio.core.time import TimeExpr
from studio.formats import eml
from studio.model.content import AnimationContent
from studio.model.project import Character, Clip, Project, character_tracks
from studio.pipeline.spoken import evaluator_for, load_spoken
from studio.preview.distributed import RenderJob, cluster_client, job_for, render_videos
from studio.preview.renderer import offscreen_renderer
from studio.preview.scene import SceneBuilder
from studio.preview.video import frame_image

WIDTH, HEIGHT, FPS, SCENE_S = 320, 180, 10.0, 60.0


class HashSink:
    """Keeps only a digest of the frames, in order."""

    wants_png = False

    def __init__(self) -> None:
        self.digest = hashlib.sha256()
        self.count = 0

    def add(self, frame: bytes) -> None:
        self.digest.update(frame)
        self.count += 1

    def close(self) -> str:
        return self.digest.hexdigest()


def _scene(folder: Path) -> Path:
    """Two figures walking back and forth, one waving, for 60 s."""
    p = Project()
    for i, (cid, x) in enumerate((("anna", -0.8), ("tom", 0.8))):
        p.insert_character(
            i, Character(cid, cid.title(), position=(x, 0.0, 0.0)), character_tracks(cid)
        )
        walk = Clip(f"{cid}_walk", TimeExpr.at(0.0), AnimationContent("walk", turn_deg=180.0 * (i + 1)), 1.1, int(SCENE_S / 1.1))  # fmt: skip
        p.track(f"{cid}/lower_body").clips.append(walk)
    p.track("tom/right_arm").clips.append(
        Clip("tom_wave", TimeExpr.at(1.0), AnimationContent("wave"), 2.0, int(SCENE_S / 2.0) - 1)
    )
    path = folder / "scene.eml"
    eml.write(p, path)
    return path


def _one_process(job: RenderJob) -> tuple[float, str]:
    result, _, schedule = load_spoken(job.project)
    start = time.perf_counter()
    builder = SceneBuilder(evaluator_for(result, schedule), WIDTH / HEIGHT)
    renderer = offscreen_renderer(WIDTH, HEIGHT)
    sink = HashSink()
    for i in range(job.frames):
        sink.add(frame_image(renderer, builder, i / FPS, "director").tobytes())
    elapsed = time.perf_counter() - start
    renderer.release()
    return elapsed, sink.close()


def _cluster(job: RenderJob, workers: int) -> tuple[float, float, str]:
    start = time.perf_counter()
    with cluster_client(workers=workers) as client:
        client.wait_for_workers(workers)
        ready = time.perf_counter()
        sink = HashSink()
        (digest,) = render_videos(client, [(job, sink)])
        done = time.perf_counter()
    return ready - start, done - ready, digest


def main() -> None:
    with tempfile.TemporaryDirectory() as tmp:
        job = job_for(_scene(Path(tmp)), WIDTH, HEIGHT, FPS, "director", png=False)
        base_s, base_digest = _one_process(job)
        runs = {n: _cluster(job, n) for n in (1, 2)}
    fps = {n: job.frames / run[1] for n, run in runs.items()}
    report = {
        "scene": f"{job.duration_s:g} s, 2 figures, {WIDTH}x{HEIGHT}, {FPS:g} fps: {job.frames} frames",
        "baseline_one_process_fps": round(job.frames / base_s, 1),
        "local_cluster_1_worker_fps": round(fps[1], 1),
        "local_cluster_2_workers_fps": round(fps[2], 1),
        "speedup_2_workers_over_one_process": round(fps[2] * base_s / job.frames, 2),
        "speedup_2_workers_over_1_worker": round(fps[2] / fps[1], 2),
        "cluster_start_s": {str(n): round(run[0], 2) for n, run in runs.items()},
        "same_frames_in_all_runs": all(run[2] == base_digest for run in runs.values()),
        "goals": {"speedup_2_workers": 1.7},
    }
    print(json.dumps(report, indent=2))


if __name__ == "__main__":
    main()

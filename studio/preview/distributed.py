"""Videos rendered on Dask's distributed scheduler: a project's frames are cut into chunks, each
chunk a task that a worker process draws off screen (EGL, as `studio render` does), and the
client joins the chunks in frame order into the output. A local cluster of one worker per core
unless a scheduler's address is given. Each worker process keeps one GL context, a renderer per
frame size and the projects it loaded for its whole life, and is warmed up (imports, context,
shaders) as the client connects, so a render's time is drawing. The scheduler redoes the chunks
of a lost worker; a chunk whose task fails is retried. Workers must see the project files at the
same paths (one machine, or a shared file system)."""

from __future__ import annotations

import logging
import os
import threading
import time
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import distributed
from dask import config as dask_config

from studio.preview.png import encode_png
from studio.preview.renderer import Renderer, headless_context
from studio.preview.scene import SceneBuilder
from studio.preview.video import FrameSink, frame_count, frame_image

RETRIES = 3
"""How often a chunk whose task raised is tried again (a lost worker's are always redone)."""
CHUNKS_PER_WORKER = 2
"""A chunk is at most this share of the frames left per worker: chunks shrink towards the end
of the video, so the workers finish together and a slow or lost worker holds up little."""
MAX_CHUNK_FRAMES = 60
MIN_CHUNK_FRAMES = 8
WARM_UP_SIZE = (64, 48)
"""The frame a worker draws as it is warmed up: small, it only compiles the shaders."""
dask: Any = distributed  # its Client and LocalCluster carry no type hints
Client = Any


@dataclass(frozen=True)
class RenderJob:
    """One project's video: the EML file (an absolute path the workers can read), frame size,
    rate, camera ("director" or "free") and whether frames travel as PNG bytes or raw RGB."""

    project: str
    width: int
    height: int
    fps: float
    camera: str = "director"
    png: bool = True
    duration_s: float = 0.0

    @property
    def frames(self) -> int:
        return frame_count(self.duration_s, self.fps)


KEPT_PROJECTS = 4
"""Loaded projects a worker keeps: a batch's chunks interleave its projects on every worker."""

_RENDERERS: dict[int, dict[tuple[int, int], Renderer]] = {}
"""Per worker process, by drawing thread: a renderer per frame size on that thread's one GL
context (a context is current on the thread that made it; a worker started with several
threads gets one each), kept for the worker's life: programs compiled once, whatever it draws."""
_BUILDERS: dict[tuple[str, int, int, float], SceneBuilder] = {}
"""Per worker process: the loaded projects (by path, file version and aspect), last used last."""


def _renderer(width: int, height: int) -> Renderer:
    mine = _RENDERERS.setdefault(threading.get_ident(), {})
    found = mine.get((width, height))
    if found is None:
        # One worker process per core: llvmpipe's own raster threads would only compete with
        # the other workers (and hand work between threads), so it draws on the task's thread.
        # Mesa reads this when the first context is made.
        os.environ.setdefault("LP_NUM_THREADS", "0")
        context = next(iter(mine.values())).ctx if mine else headless_context()
        found = mine[(width, height)] = Renderer(context, width, height)
    return found


def _builder(job: RenderJob) -> SceneBuilder:
    from studio.pipeline.spoken import evaluator_for, load_spoken

    stat = os.stat(job.project)
    key = (job.project, stat.st_mtime_ns, stat.st_size, job.width / job.height)
    found = _BUILDERS.pop(key, None)
    if found is None:
        result, _, schedule = load_spoken(job.project)
        found = SceneBuilder(evaluator_for(result, schedule), job.width / job.height)
    _BUILDERS[key] = found  # last used last
    while len(_BUILDERS) > KEPT_PROJECTS:
        del _BUILDERS[next(iter(_BUILDERS))]
    return found


def _prepared(job: RenderJob) -> tuple[SceneBuilder, Renderer]:
    """The job's loaded project and a renderer of its size, made once per worker process."""
    return _builder(job), _renderer(job.width, job.height)


def warm_up() -> float:
    """Readies this worker process (run as a task, on the thread that draws): the studio's
    modules imported, the GL context made, the shaders compiled by drawing one small frame of a
    figure walking. Returns the seconds it took."""
    from studio.core.time import TimeExpr
    from studio.engine.evaluate import Evaluator
    from studio.gesture.player import GesturePlayer
    from studio.model.content import AnimationContent
    from studio.model.project import Character, Clip, Project, character_tracks
    from studio.model.schedule import resolve

    start = time.perf_counter()
    project = Project()
    project.insert_character(0, Character("a", "A"), character_tracks("a"))
    walk = Clip("walk", TimeExpr.at(0.0), AnimationContent("walk"), 1.1)
    project.track("a/lower_body").clips.append(walk)
    schedule = resolve(project)
    evaluator = Evaluator(project, schedule=schedule, procedural=GesturePlayer(project, schedule))
    width, height = WARM_UP_SIZE
    _renderer(width, height).render(SceneBuilder(evaluator, width / height).at(0.5))
    return time.perf_counter() - start


def warm_workers(client: Client) -> list[float]:
    """Runs `warm_up` once on every worker the scheduler has; the seconds each took."""
    workers = list(client.scheduler_info().get("workers", {}))
    futures = [
        client.submit(warm_up, workers=[w], allow_other_workers=True, pure=False) for w in workers
    ]
    return [float(t) for t in client.gather(futures)]


def render_chunk(job: RenderJob, first: int, count: int) -> list[bytes]:
    """Frames `first` .. `first + count - 1` of the job (run on a worker): PNG or raw RGB."""
    builder, renderer = _prepared(job)
    frames = []
    for i in range(first, first + count):
        image = frame_image(renderer, builder, i / job.fps, job.camera)
        frames.append(encode_png(image) if job.png else image.tobytes())
    return frames


def chunks(frames: int, workers: int) -> list[tuple[int, int]]:
    """(first frame, count) of each chunk of a video of `frames` over `workers` workers, in
    frame order: MAX_CHUNK_FRAMES while much is left, then smaller (down to MIN_CHUNK_FRAMES)."""
    out: list[tuple[int, int]] = []
    first, share = 0, max(1, workers * CHUNKS_PER_WORKER)
    while first < frames:
        left = frames - first
        size = min(left, max(MIN_CHUNK_FRAMES, min(MAX_CHUNK_FRAMES, -(-left // share))))
        out.append((first, size))
        first += size
    return out


@contextmanager
def cluster_client(workers: int | None = None, scheduler: str | None = None) -> Iterator[Client]:
    """A client of the scheduler at `scheduler` (tcp://HOST:PORT), else of a local cluster of
    `workers` single-threaded worker processes (default: one per core)."""
    if scheduler is not None:
        with dask.Client(scheduler) as client:
            warm_workers(client)
            yield client
        return
    count = workers if workers is not None else (os.cpu_count() or 1)
    # The workers' statistical profiler samples their threads every 10 ms: on a render it
    # only takes time from the drawing (the workers get this config from their nanny).
    quiet = {"distributed.worker.profile.enabled": False}
    with (
        dask_config.set(quiet),
        dask.LocalCluster(
            n_workers=count,
            threads_per_worker=1,  # one GL context per process, used from its one thread
            processes=True,
            dashboard_address=None,
            silence_logs=logging.ERROR,
        ) as cluster,
        dask.Client(cluster) as client,
    ):
        client.wait_for_workers(count)
        warm_workers(client)
        yield client


def _submit(client: Client, job: RenderJob) -> list[Any]:
    workers = max(1, len(client.scheduler_info().get("workers", {})))
    return [
        client.submit(render_chunk, job, first, count, retries=RETRIES, pure=False)
        for first, count in chunks(job.frames, workers)
    ]


def _drain(futures: list[Any], sink: FrameSink, done: Callable[[int], None] | None) -> None:
    """Writes each chunk as it is its turn, then lets the cluster forget it."""
    for future in futures:
        frames = future.result()
        for frame in frames:
            sink.add(frame)
        future.release()
        if done is not None:
            done(len(frames))


def render_videos(
    client: Client,
    jobs: Sequence[tuple[RenderJob, FrameSink]],
    done: Callable[[int], None] | None = None,
) -> list[str]:
    """Renders every job on the cluster at once and writes each one's frames in order into its
    sink; `done(frames)` is called after each chunk is written. Returns what each sink wrote."""
    submitted = [(_submit(client, job), sink) for job, sink in jobs]
    reports = []
    for futures, sink in submitted:
        _drain(futures, sink, done)
        reports.append(sink.close())
    return reports


def job_for(path: Path, width: int, height: int, fps: float, camera: str, png: bool) -> RenderJob:
    """The job of one project, its duration from the schedule (speech timed as the workers
    will time it)."""
    from studio.pipeline.spoken import load_spoken

    _, _, schedule = load_spoken(path)
    return RenderJob(str(path.resolve()), width, height, fps, camera, png, schedule.duration_s)

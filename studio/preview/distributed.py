"""Videos rendered on Dask's distributed scheduler: a project's frames are cut into chunks, each
chunk a task that a worker process draws off screen (EGL, as `studio render` does), and the
client joins the chunks in frame order into the output. A local cluster of one worker per core
unless a scheduler's address is given. The scheduler redoes the chunks of a lost worker; a chunk
whose task fails is retried. Workers must see the project files at the same paths (one machine,
or a shared file system)."""

from __future__ import annotations

import logging
import os
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import distributed
from dask import config as dask_config

from studio.preview.png import encode_png
from studio.preview.renderer import Renderer, offscreen_renderer
from studio.preview.scene import SceneBuilder
from studio.preview.video import FrameSink, frame_count, frame_image

RETRIES = 3
"""How often a chunk whose task raised is tried again (a lost worker's are always redone)."""
CHUNKS_PER_WORKER = 4
"""Chunks per worker: enough that a slow or lost worker holds up little of the video."""
MAX_CHUNK_FRAMES = 60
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


_PREPARED: dict[tuple[str, int, int, int, int], tuple[SceneBuilder, Renderer]] = {}
"""Per worker process: the loaded project and its off-screen renderer, kept between chunks."""


def _prepared(job: RenderJob) -> tuple[SceneBuilder, Renderer]:
    from studio.pipeline.spoken import evaluator_for, load_spoken

    stat = os.stat(job.project)
    key = (job.project, stat.st_mtime_ns, stat.st_size, job.width, job.height)
    found = _PREPARED.get(key)
    if found is None:
        for _, old in _PREPARED.values():  # one project at a time per worker: free the last
            old.release()
        _PREPARED.clear()
        # One worker process per core: llvmpipe's own raster threads would only compete with
        # the other workers (and hand work between threads), so it draws on the task's thread.
        os.environ.setdefault("LP_NUM_THREADS", "0")
        result, _, schedule = load_spoken(job.project)
        builder = SceneBuilder(evaluator_for(result, schedule), job.width / job.height)
        found = (builder, offscreen_renderer(job.width, job.height))
        _PREPARED[key] = found
    return found


def render_chunk(job: RenderJob, first: int, count: int) -> list[bytes]:
    """Frames `first` .. `first + count - 1` of the job (run on a worker): PNG or raw RGB."""
    builder, renderer = _prepared(job)
    frames = []
    for i in range(first, first + count):
        image = frame_image(renderer, builder, i / job.fps, job.camera)
        frames.append(encode_png(image) if job.png else image.tobytes())
    return frames


def chunks(frames: int, workers: int) -> list[tuple[int, int]]:
    """(first frame, count) of each chunk of a video of `frames` over `workers` workers."""
    size = max(1, min(MAX_CHUNK_FRAMES, -(-frames // max(1, workers * CHUNKS_PER_WORKER))))
    return [(first, min(size, frames - first)) for first in range(0, frames, size)]


@contextmanager
def cluster_client(workers: int | None = None, scheduler: str | None = None) -> Iterator[Client]:
    """A client of the scheduler at `scheduler` (tcp://HOST:PORT), else of a local cluster of
    `workers` single-threaded worker processes (default: one per core)."""
    if scheduler is not None:
        with dask.Client(scheduler) as client:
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

"""Benchmark of renders that scale out (issue 19): frames per second of a 60 s scene drawn off
screen at a modest size, in this one process (the baseline: llvmpipe with all its threads), on
a Dask local cluster of one worker and of two (what `studio render --workers N` starts), and on
a cluster of two workers started apart with Dask's own `dask scheduler` / `dask worker`
commands (what `--scheduler` uses); same run, and whether every run gave the same frames.

    .venv/bin/python -m benchmarks.render

The frames travel as raw RGB (what ffmpeg is fed) into a sink that only hashes them, so the
figures are drawing and joining, not encoding. A cluster's start (worker processes, their
imports, GL contexts and shaders: `warm_workers`) is timed apart from the render, which
includes each worker loading the project. Each run is done three times, alternating, and the
fastest is kept; each reports the CPU it used (`cores_used`: CPU seconds per second, the workers'
added up) and what the rest of the machine used meanwhile (`other_load_cores`, from
/proc/stat), since the machine may be shared.
"""

from __future__ import annotations

import hashlib
import json
import os
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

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
REPEATS = 3
ROOT = Path(__file__).resolve().parents[1]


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


def _busy_s() -> float:
    """CPU seconds the whole machine has spent busy since boot (all cores)."""
    fields = [int(v) for v in Path("/proc/stat").read_text().split("\n", 1)[0].split()[1:]]
    idle = fields[3] + (fields[4] if len(fields) > 4 else 0)
    return (sum(fields[:8]) - idle) / os.sysconf("SC_CLK_TCK")


def _measured(run: Callable[[], str], cpu_s: Callable[[], float]) -> dict[str, Any]:
    """Times `run` (which returns the frames' digest): fps, the CPU it used, the others' load."""
    busy, cpu, start = _busy_s(), cpu_s(), time.perf_counter()
    digest = run()
    wall = time.perf_counter() - start
    ours = cpu_s() - cpu
    return {
        "wall_s": wall,
        "digest": digest,
        "cores_used": round(ours / wall, 2),
        "other_load_cores": round(max(0.0, (_busy_s() - busy - ours) / wall), 2),
    }


def _one_process(job: RenderJob) -> dict[str, Any]:
    result, _, schedule = load_spoken(job.project)

    def run() -> str:
        builder = SceneBuilder(evaluator_for(result, schedule), WIDTH / HEIGHT)
        renderer = offscreen_renderer(WIDTH, HEIGHT)
        sink = HashSink()
        for i in range(job.frames):
            sink.add(frame_image(renderer, builder, i / FPS, "director").tobytes())
        renderer.release()
        return sink.close()

    return _measured(run, time.process_time)


def _draw_part(job: RenderJob, first: int, count: int) -> tuple[str, float]:
    """In a child process: frames `first` .. of the job drawn on one thread (as a worker
    draws), hashed here; the digest and the CPU seconds it took."""
    os.environ.setdefault("LP_NUM_THREADS", "0")
    start = time.process_time()
    result, _, schedule = load_spoken(job.project)
    builder = SceneBuilder(evaluator_for(result, schedule), WIDTH / HEIGHT)
    renderer = offscreen_renderer(WIDTH, HEIGHT)
    sink = HashSink()
    for i in range(first, first + count):
        sink.add(frame_image(renderer, builder, i / FPS, "director").tobytes())
    return sink.close(), time.process_time() - start


def _ready(_: int) -> int:
    """In a child process: there, with this module (and the studio) imported."""
    time.sleep(0.5)  # long enough that the pool starts its second process for the other
    return os.getpid()


def _two_plain_processes(job: RenderJob) -> dict[str, Any]:
    """The ceiling: two processes started beforehand, no Dask, each drawing half the frames
    and keeping them (nothing sent back)."""
    from concurrent.futures import ProcessPoolExecutor
    from multiprocessing import get_context

    half = job.frames // 2
    with ProcessPoolExecutor(2, mp_context=get_context("spawn")) as pool:
        list(pool.map(_ready, range(2)))  # both started, the studio imported, before the clock
        cpu: list[float] = []

        def run() -> str:
            parts = [pool.submit(_draw_part, job, 0, half),
                     pool.submit(_draw_part, job, half, job.frames - half)]  # fmt: skip
            done = [p.result() for p in parts]
            cpu.extend(c for _, c in done)
            return "+".join(d for d, _ in done)

        out = _measured(run, lambda: sum(cpu) + time.process_time())
    out["digest"] = None  # halves hashed apart: not comparable with the joined runs
    return out


def _on(client: Any, job: RenderJob, start_s: float) -> dict[str, Any]:
    def workers_cpu_s() -> float:
        return float(sum(client.run(time.process_time).values())) + time.process_time()

    def run() -> str:
        (digest,) = render_videos(client, [(job, HashSink())])
        return str(digest)

    return {**_measured(run, workers_cpu_s), "start_s": round(start_s, 2)}


def _local_cluster(job: RenderJob, workers: int) -> dict[str, Any]:
    start = time.perf_counter()
    with cluster_client(workers=workers) as client:
        return _on(client, job, time.perf_counter() - start)


@contextmanager
def _dask_cli_cluster(workers: int, folder: Path) -> Iterator[str]:
    """`dask scheduler` and `dask worker --nworkers N --nthreads 1` as their own processes;
    yields the scheduler's address once every worker has joined."""
    import distributed

    file = folder / "scheduler.json"
    env = {**os.environ, "PYTHONPATH": str(ROOT), "DASK_DISTRIBUTED__WORKER__PROFILE__ENABLED": "False"}  # fmt: skip
    dask = [sys.executable, "-m", "dask"]
    quiet = {"stdout": subprocess.DEVNULL, "stderr": subprocess.DEVNULL, "env": env}
    scheduler = subprocess.Popen([*dask, "scheduler", "--scheduler-file", str(file), "--port", "0", "--no-dashboard"], **quiet)  # fmt: skip
    worker = subprocess.Popen([*dask, "worker", "--scheduler-file", str(file), "--nworkers", str(workers), "--nthreads", "1", "--no-dashboard"], **quiet)  # fmt: skip
    try:
        for _ in range(600):
            if file.is_file():
                break
            time.sleep(0.05)
        address = json.loads(file.read_text())["address"]
        with distributed.Client(address) as probe:
            probe.wait_for_workers(workers, timeout=120)
        yield address
    finally:
        for process in (worker, scheduler):
            process.terminate()
            process.wait(timeout=60)


def _dask_cli(job: RenderJob, workers: int, folder: Path) -> dict[str, Any]:
    with _dask_cli_cluster(workers, folder) as address:
        start = time.perf_counter()
        with cluster_client(scheduler=address) as client:
            return _on(client, job, time.perf_counter() - start)


def _best(runs: list[dict[str, Any]], frames: int) -> dict[str, Any]:
    """The faster run's figures, with every run's frames per second."""
    best = min(runs, key=lambda r: float(r["wall_s"]))
    out = {k: v for k, v in best.items() if k not in ("wall_s", "digest")}
    each = [round(frames / r["wall_s"], 1) for r in runs]
    return {"fps": round(frames / best["wall_s"], 1), **out, "fps_each_run": each}


def main() -> None:
    runs: dict[str, list[dict[str, Any]]] = {}
    with tempfile.TemporaryDirectory() as tmp:
        job = job_for(_scene(Path(tmp)), WIDTH, HEIGHT, FPS, "director", png=False)
        plans: dict[str, Callable[[], dict[str, Any]]] = {
            "one_process": lambda: _one_process(job),
            "local_cluster_1_worker": lambda: _local_cluster(job, 1),
            "local_cluster_2_workers": lambda: _local_cluster(job, 2),
            "dask_cli_cluster_2_workers": lambda: _dask_cli(job, 2, Path(tmp)),
            "ceiling_two_plain_processes": lambda: _two_plain_processes(job),
        }
        for _ in range(REPEATS):
            for name, plan in plans.items():
                runs.setdefault(name, []).append(plan())
    figures = {name: _best(r, job.frames) for name, r in runs.items()}
    base = figures["one_process"]["fps"]
    digests = {r["digest"] for rs in runs.values() for r in rs if r["digest"] is not None}
    report = {
        "scene": f"{job.duration_s:g} s, 2 figures, {WIDTH}x{HEIGHT}, {FPS:g} fps: {job.frames} frames",
        "cpus": os.cpu_count(),
        "baseline_one_process_fps": base,
        **figures,
        "speedup_2_workers_over_one_process": round(figures["local_cluster_2_workers"]["fps"] / base, 2),
        "speedup_dask_cli_2_workers_over_one_process": round(figures["dask_cli_cluster_2_workers"]["fps"] / base, 2),
        "ceiling_two_plain_processes_over_one_process": round(figures["ceiling_two_plain_processes"]["fps"] / base, 2),
        "speedup_2_workers_over_1_worker": round(figures["local_cluster_2_workers"]["fps"] / figures["local_cluster_1_worker"]["fps"], 2),
        "same_frames_in_all_runs": len(digests) == 1,
        "goals": {"speedup_2_workers": 1.7},
    }  # fmt: skip
    print(json.dumps(report, indent=2))


if __name__ == "__main__":
    main()

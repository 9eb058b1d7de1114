"""Renders that scale out (issue 19): `studio render --video` and `studio render-batch` on a
Dask local cluster give the same frames, byte for byte, as a render in one process, and a batch
still completes when a worker is killed in the middle of it."""

from __future__ import annotations

import os
import signal
from pathlib import Path

import pytest

from studio.cli import main, render_cmd
from studio.preview.distributed import cluster_client, job_for, render_videos
from studio.preview.png import decode_png
from studio.preview.renderer import PreviewUnavailable, headless_context
from studio.preview.video import PngFolder
from tests.conftest import EXAMPLES

SIZE = "64x48"
FPS = "5"
PROJECTS = ("walk_and_wave", "props")


@pytest.fixture(scope="module", autouse=True)
def _gl() -> None:
    try:
        headless_context().release()
    except PreviewUnavailable as e:
        pytest.skip(f"no off-screen OpenGL here: {e}")


@pytest.fixture(autouse=True)
def _no_ffmpeg(monkeypatch: pytest.MonkeyPatch) -> None:
    """Numbered PNGs, whether or not ffmpeg is installed: they can be compared byte for byte."""
    monkeypatch.setattr(render_cmd.shutil, "which", lambda name: None)


def _frames(folder: Path) -> list[bytes]:
    return [f.read_bytes() for f in sorted(folder.glob("frame_*.png"))]


@pytest.fixture(scope="module")
def one_process(tmp_path_factory: pytest.TempPathFactory) -> dict[str, list[bytes]]:
    """Each project rendered in this process (--workers 0), as the reference."""
    folder = tmp_path_factory.mktemp("one_process")
    out = {}
    with pytest.MonkeyPatch.context() as patch:  # module-scoped: before the autouse fixture
        patch.setattr(render_cmd.shutil, "which", lambda name: None)
        for name in PROJECTS:
            video = folder / f"{name}.mp4"
            args = ["render", str(EXAMPLES / f"{name}.eml"), "--video", str(video)]
            assert main([*args, "--fps", FPS, "--size", SIZE, "--workers", "0"]) == 0
            out[name] = _frames(folder / f"{name}_frames")
    return out


def test_two_workers_render_the_same_frames_as_one_process(
    tmp_path: Path, one_process: dict[str, list[bytes]]
) -> None:
    video = tmp_path / "walk.mp4"
    file = str(EXAMPLES / "walk_and_wave.eml")
    code = main(["render", file, "--video", str(video), "--fps", FPS, "--size", SIZE, "--workers", "2"])  # fmt: skip
    assert code == 0
    frames = _frames(tmp_path / "walk_frames")
    want = one_process["walk_and_wave"]
    assert len(frames) == len(want) == 24  # 4.8 s at 5 fps
    assert frames == want
    first, middle = decode_png(frames[0]), decode_png(frames[12])
    assert (first != middle).any()  # the figure moves: the comparison is of a real video


def test_a_batch_completes_when_a_worker_is_killed(
    tmp_path: Path, one_process: dict[str, list[bytes]]
) -> None:
    with cluster_client(workers=2) as client:
        pids = client.run(os.getpid)
        assert len(pids) == 2
        jobs = []
        for name in PROJECTS:
            sink = PngFolder(tmp_path / f"{name}.mp4", float(FPS))
            jobs.append(
                (job_for(EXAMPLES / f"{name}.eml", 64, 48, float(FPS), "director", True), sink)
            )
        killed: list[int] = []

        def kill_one(frames: int) -> None:
            if not killed:  # after the first chunk, while the others are being drawn
                victim = next(iter(pids.values()))
                os.kill(victim, signal.SIGKILL)
                killed.append(victim)

        render_videos(client, jobs, kill_one)
        assert killed and killed[0] not in client.run(os.getpid).values()
    for name in PROJECTS:
        assert _frames(tmp_path / f"{name}_frames") == one_process[name]


def test_render_batch_writes_each_project_into_the_folder(
    tmp_path: Path, one_process: dict[str, list[bytes]]
) -> None:
    files = [str(EXAMPLES / f"{n}.eml") for n in PROJECTS]
    args = ["render-batch", *files, "--out", str(tmp_path), "--fps", FPS, "--size", SIZE]
    assert main([*args, "--workers", "1"]) == 0
    for name in PROJECTS:
        assert _frames(tmp_path / f"{name}_frames") == one_process[name]


def test_render_batch_usage_errors_are_exit_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    file = str(EXAMPLES / "props.eml")
    assert main(["render-batch", file, "--out", str(tmp_path / "missing")]) == 2
    assert "no such folder" in capsys.readouterr().err
    assert main(["render-batch", file, file, "--out", str(tmp_path)]) == 2
    assert "same video" in capsys.readouterr().err
    assert main(["render", file, "--video", str(tmp_path / "v.mp4"), "--workers", "-1"]) == 2
    assert "--workers" in capsys.readouterr().err

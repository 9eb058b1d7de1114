"""No input breaks the command line (issue 20, the cases outside the importers): hostile clock
values, folders that cannot be written, no display, times that are not times, and what killed
saves leave behind. Each case runs `python -m studio` as a user would and checks the exit code
(2) and the message."""

from __future__ import annotations

import json
import os
import re
import socket
import stat
import subprocess
import sys
import tempfile
import time
from collections.abc import Mapping
from pathlib import Path

import pytest

from studio.cli import display_problem
from studio.core.time import MAX_CLOCK_VALUE_S
from tests.conftest import EXAMPLES, REFERENCE

BVH = REFERENCE / "bvh" / "test_freebvh.bvh"
NINES = "9" * 400


def studio(
    *args: str, env: Mapping[str, str] | None = None, cwd: Path | None = None
) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "studio", *args],
        capture_output=True,
        text=True,
        timeout=120,
        env=None if env is None else dict(env),
        cwd=cwd,
    )


def hello_with(tmp_path: Path, old: str, new: str) -> Path:
    """The paper's example with one attribute value replaced (the first place it occurs)."""
    text = (EXAMPLES / "hello_world.eml").read_text("utf-8")
    assert old in text
    path = tmp_path / "hostile.eml"
    path.write_text(text.replace(old, new, 1), "utf-8")
    return path


def located(stderr: str, path: Path) -> list[str]:
    """The `FILE:LINE:COL: message` lines about `path`."""
    return [
        line for line in stderr.splitlines() if re.match(rf"{re.escape(str(path))}:\d+:\d+: ", line)
    ]


# -- case 6: clock values that overflow ----------------------------------------------------------

OVERFLOWING = [
    pytest.param("duration='0.2'", f"duration='{NINES}'", "duration", id="duration-400-digits"),
    pytest.param("time='t2'", f"time='{NINES}h'", "time", id="time-400-digits-hours"),
    pytest.param("time='t2'", f"time='{'9' * 5000}:00:00'", "time", id="clock-5000-digit-hours"),
    pytest.param("time='t2'", "time='t1+1000001s'", "time", id="offset-over-the-limit"),
]


@pytest.mark.parametrize(("old", "new", "attribute"), OVERFLOWING)
def test_overflowing_clock_values_are_located_errors(
    tmp_path: Path, old: str, new: str, attribute: str
) -> None:
    path = hello_with(tmp_path, old, new)
    run = studio("validate", str(path))
    assert run.returncode == 2, run.stdout + run.stderr
    lines = located(run.stderr, path)
    assert lines and all(f"'{attribute}': bad time value" in line for line in lines), run.stderr
    assert "longest time" in lines[0] and len(lines[0]) < 200  # the digits are not all echoed
    assert "internal error" not in run.stderr

    info = studio("info", "--json", str(path))
    assert info.returncode == 2 and "Infinity" not in info.stdout and located(info.stderr, path)
    out = tmp_path / "out.wrl"
    export = studio("export", str(path), "--vrml", str(out))
    assert export.returncode == 2 and located(export.stderr, path) and not out.exists()


def test_the_longest_clock_value_still_loads_and_info_is_strict_json(tmp_path: Path) -> None:
    path = hello_with(tmp_path, "duration='0.2'", f"duration='{MAX_CLOCK_VALUE_S:.0f}s'")
    run = studio("info", "--json", str(path))
    assert run.returncode == 0, run.stderr

    def refuse(name: str) -> float:
        raise AssertionError(f"studio info --json printed {name}, which is not JSON")

    info = json.loads(run.stdout, parse_constant=refuse)
    assert info["duration"] >= MAX_CLOCK_VALUE_S


def test_a_project_too_long_to_sample_is_refused(tmp_path: Path) -> None:
    text = (EXAMPLES / "walk_and_wave.eml").read_text("utf-8")
    text = text.replace('duration="1.5s" loops="2"', 'duration="1000000s" loops="100000"')
    path = tmp_path / "long.eml"
    path.write_text(text, "utf-8")
    run = studio("export", str(path), "--vrml", str(tmp_path / "long.wrl"))
    assert run.returncode == 2 and located(run.stderr, path), run.stderr


# -- case 8: folders that cannot be written ------------------------------------------------------


def blocked_output(tmp_path: Path) -> Path:
    """An output path whose folder is a plain file: refused even to root, unlike chmod."""
    blocker = tmp_path / "not-a-folder"
    blocker.write_text("a file where a folder should be\n")
    return blocker / "out.eml"


def test_import_into_a_blocked_folder_cannot_write(tmp_path: Path) -> None:
    out = blocked_output(tmp_path)
    run = studio("import", str(BVH), "-o", str(out))
    assert run.returncode == 2, run.stderr[-2000:]
    assert f"studio: cannot write {out.parent}/out.assets: Not a directory" in run.stderr
    assert "internal error" not in run.stderr


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes into a read-only folder regardless")
def test_import_into_a_read_only_folder_cannot_write(tmp_path: Path) -> None:
    folder = tmp_path / "read-only"
    folder.mkdir()
    folder.chmod(stat.S_IRUSR | stat.S_IXUSR)
    try:
        run = studio("import", str(BVH), "-o", str(folder / "out.eml"))
    finally:
        folder.chmod(stat.S_IRWXU)
    assert run.returncode == 2
    assert f"cannot write {folder}/out.assets: Permission denied" in run.stderr
    assert list(folder.iterdir()) == []


def test_every_command_that_writes_says_cannot_write(tmp_path: Path) -> None:
    out = blocked_output(tmp_path)
    project = tmp_path / "walk_and_wave.eml"
    project.write_bytes((EXAMPLES / "walk_and_wave.eml").read_bytes())
    before = project.read_bytes()
    runs = {
        "direct": studio("direct", str(project), "-o", str(out)),
        "compose": studio("compose", "John waved.", "--no-speech", "-o", str(out)),
        "import --into": studio("import", str(BVH), "--into", str(project), "-o", str(out)),
    }
    for name, run in runs.items():
        assert run.returncode == 2, (name, run.stderr[-2000:])
        assert re.search(rf"studio: cannot write {re.escape(str(out.parent))}\S*: ", run.stderr), (
            name,
            run.stderr[-2000:],
        )
    assert project.read_bytes() == before


# -- case 9: the window with no display, or no GL ------------------------------------------------


def gui_env(**changes: str | None) -> dict[str, str]:
    env = dict(os.environ)
    for name in ("DISPLAY", "WAYLAND_DISPLAY"):
        env.pop(name, None)
    for name, value in changes.items():
        if value is None:
            env.pop(name, None)
        else:
            env[name] = value
    return env


def test_the_studio_without_a_display_says_what_is_missing() -> None:
    run = studio(env=gui_env(QT_QPA_PLATFORM="xcb"))
    assert run.returncode == 2, (run.returncode, run.stderr[-2000:])  # not Qt's SIGABRT (134)
    assert run.stderr.startswith("studio: no display to open the window on: DISPLAY is not set")
    assert "xvfb-run" in run.stderr and "QT_QPA_PLATFORM=offscreen" in run.stderr


def test_the_studio_with_a_broken_libgl_says_so(tmp_path: Path) -> None:
    libs = tmp_path / "broken-gl"
    libs.mkdir()
    for name in ("libGL.so.1", "libEGL.so.1", "libOpenGL.so.0"):
        (libs / name).write_bytes(b"")  # what a half-removed driver leaves: not a library
    run = studio(env=gui_env(QT_QPA_PLATFORM="offscreen", LD_LIBRARY_PATH=str(libs)))
    assert run.returncode == 2, (run.returncode, run.stderr[-2000:])
    assert run.stderr.startswith("studio: cannot load Qt or OpenGL for the window (")
    assert "libGL.so.1" in run.stderr and "packaging/setup.sh" in run.stderr


def test_display_problems_follow_qt_platform_rules() -> None:
    assert display_problem({"QT_QPA_PLATFORM": "offscreen"}) is None
    assert display_problem({"QT_QPA_PLATFORM": "minimal:enable_fonts"}) is None
    assert display_problem({"WAYLAND_DISPLAY": "wayland-0"}) is None
    assert "DISPLAY is not set" in (display_problem({}) or "")
    assert "WAYLAND_DISPLAY" in (display_problem({"QT_QPA_PLATFORM": "wayland"}) or "")
    # A local display number with no X server behind it.
    free = next(n for n in range(6000, 7000) if not Path(f"/tmp/.X11-unix/X{n}").exists())
    assert f"DISPLAY=:{free}" in (display_problem({"DISPLAY": f":{free}"}) or "")


def test_a_listening_x_socket_counts_as_a_display() -> None:
    # Stands in for an X server on Linux's abstract socket (no file is made): display_problem
    # only connects, it never speaks X11.
    folder = Path("/tmp/.X11-unix")
    number = next(n for n in range(7000, 8000) if not (folder / f"X{n}").exists())
    with socket.socket(socket.AF_UNIX, socket.SOCK_STREAM) as server:
        server.bind(f"\0{folder}/X{number}")
        server.listen(1)
        problem = display_problem({"DISPLAY": f":{number}.0", "QT_QPA_PLATFORM": "xcb"})
    assert problem is None or "libxcb-cursor0" in problem


# -- case 10: times that are not times; what killed saves leave ----------------------------------


@pytest.mark.parametrize(
    ("value", "message"),
    [
        ("nan", "must be a finite number of seconds"),
        ("inf", "must be a finite number of seconds"),
        ("-1", "must be 0 or more seconds"),
        ("1e999", "must be a finite number of seconds"),
    ],
)
def test_render_and_pose_refuse_times_that_are_not_times(
    tmp_path: Path, value: str, message: str
) -> None:
    out = tmp_path / "frame.png"
    project = str(EXAMPLES / "walk_and_wave.eml")
    run = studio("render", project, f"--time={value}", "-o", str(out))
    assert run.returncode == 2 and f"argument --time: {message}" in run.stderr
    assert run.stderr.rstrip().endswith(f"not '{value}'")
    assert not out.exists()
    pose = studio("pose", project, f"--time={value}")
    assert pose.returncode == 2 and f"argument --time: {message}" in pose.stderr


def test_add_refuses_a_start_that_is_not_a_time(tmp_path: Path) -> None:
    out = tmp_path / "new.eml"
    run = studio("add", str(out), "--character", "Ann", "--animation", "wave", "--start", "nan")
    assert run.returncode == 2 and "argument --start: must be a finite number" in run.stderr
    assert not out.exists()


def temp_of(project: Path, age_s: float) -> Path:
    """A temporary file named as the studio's atomic save names them, `age_s` old."""
    fd, name = tempfile.mkstemp(prefix=f".{project.name}.", suffix=".tmp", dir=project.parent)
    os.write(fd, b"<eml>half a save")
    os.close(fd)
    then = time.time() - age_s
    os.utime(name, (then, then))
    return Path(name)


def test_the_next_save_removes_what_killed_saves_left(tmp_path: Path) -> None:
    project = tmp_path / "scene.eml"
    assert studio("add", str(project), "--character", "Ann", "--animation", "wave").returncode == 0
    stale = [temp_of(project, 60.0) for _ in range(5)]
    stale_backup = temp_of(tmp_path / "scene.eml~", 60.0)
    young = temp_of(project, 0.0)  # may be another process's save in progress
    not_ours = [tmp_path / ".scene.eml.old-copy.tmp", tmp_path / ".other.eml.abcdefgh.tmp"]
    for path in not_ours:
        path.write_text("the user's")
        os.utime(path, (time.time() - 60, time.time() - 60))

    run = studio("add", str(project), "--character", "Ann", "--animation", "nod")
    assert run.returncode == 0, run.stderr
    assert not any(p.exists() for p in [*stale, stale_backup])
    assert young.exists() and all(p.exists() for p in not_ours)
    assert studio("validate", str(project)).returncode == 0

"""The exports checked by a viewer nobody here wrote: Castle Game Engine's tovrmlx3d and
view3dscene (Debian's view3dscene package, installed by packaging/debian-packages.txt)."""

from __future__ import annotations

import os
import shutil
import struct
import subprocess
import zlib
from pathlib import Path

import numpy as np
import pytest

from studio.cli import main
from studio.core.time import TimeExpr
from studio.edit import AddCharacter, InsertClip, Macro
from studio.engine import quaternion as quat
from studio.formats import eml
from studio.formats.world import build_world
from studio.formats.world.looks import SKY_COLOR
from studio.model.content import AnimationContent, CameraShotContent
from studio.model.kinds import ShotDistance
from studio.model.project import Character, Clip, Project
from studio.pipeline.spoken import evaluator_for, load_spoken
from tests.formats.test_vrml_export import EXAMPLES, composed_project

TOOLS = ("tovrmlx3d", "view3dscene", "xvfb-run")
missing = [t for t in TOOLS if shutil.which(t) is None]
pytestmark = pytest.mark.skipif(
    bool(missing),
    reason=f"{', '.join(missing)} not installed (packaging/debian-packages.txt: view3dscene, xvfb)",
)
W, H = 320, 240
QUIET = {**os.environ, "ALSOFT_DRIVERS": "null"}
"""OpenAL's null device: with no sound card, ALSA's own complaints would drown the parser's."""


def problems(path: Path, *flags: str) -> str:
    """What tovrmlx3d says on stderr while reading `path` (its exit code is always 0)."""
    run = subprocess.run(
        ["tovrmlx3d", str(path), *flags], capture_output=True, text=True, timeout=120, env=QUIET
    )
    return run.stderr.strip()


def read_png(path: Path) -> np.ndarray:
    """RGB pixels (H, W, 3) of an 8-bit, non-interlaced PNG (what view3dscene writes)."""
    data = path.read_bytes()
    pos, idat = 8, b""
    while pos < len(data):
        n, kind = struct.unpack(">I4s", data[pos : pos + 8])
        body = data[pos + 8 : pos + 8 + n]
        pos += 12 + n
        if kind == b"IHDR":
            w, h, _, ctype = struct.unpack(">IIBB", body[:10])
        elif kind == b"IDAT":
            idat += body
    ch = {2: 3, 6: 4}[ctype]
    raw = np.frombuffer(zlib.decompress(idat), np.uint8).reshape(h, 1 + w * ch)
    out = np.zeros((h, w * ch), np.int64)
    prev = np.zeros(w * ch, np.int64)
    for y in range(h):
        f, line = int(raw[y, 0]), raw[y, 1:].astype(np.int64)
        if f in (0, 2):
            cur = line if f == 0 else (line + prev) & 255
        else:
            cur = np.zeros_like(line)
            for x in range(w * ch):
                a = int(cur[x - ch]) if x >= ch else 0
                b, c = int(prev[x]), int(prev[x - ch]) if x >= ch else 0
                if f == 1:
                    p = a
                elif f == 3:
                    p = (a + b) // 2
                else:
                    pa, pb, pc = abs(b - c), abs(a - c), abs(a + b - 2 * c)
                    p = a if pa <= pb and pa <= pc else b if pb <= pc else c
                cur[x] = (int(line[x]) + p) & 255
        out[y], prev = cur, cur
    return out.reshape(h, w, ch)[..., :3]


def screenshot(world: Path, t: float, out: Path) -> np.ndarray:
    subprocess.run(
        [
            "xvfb-run",
            "-a",
            "view3dscene",
            str(world),
            "--geometry",
            f"{W}x{H}",
            "--screenshot",
            str(t),
            str(out),
        ],
        capture_output=True,
        timeout=180,
        check=True,
        env=QUIET,
    )
    return read_png(out)


def figure_box(image: np.ndarray) -> tuple[int, int, int, int]:
    """(left, top, right, bottom) of the pixels that are not the export's sky or floor."""
    from tests.test_viewer_compare import background  # it reads PNGs with this module

    ys, xs = np.nonzero(~background(image))
    return int(xs.min()), int(ys.min()), int(xs.max()), int(ys.max())


@pytest.fixture(scope="module")
def exported(tmp_path_factory: pytest.TempPathFactory) -> dict[str, tuple[Path, Path]]:
    folder = tmp_path_factory.mktemp("viewer")
    projects = {p.stem: p for p in sorted(EXAMPLES.glob("*.eml"))}
    projects["composed"] = composed_project(folder)
    out = {}
    for name, path in projects.items():
        wrl, x3d = folder / f"{name}.wrl", folder / f"{name}.x3d"
        assert main(["export", str(path), "--vrml", str(wrl), "--x3d", str(x3d)]) == 0
        out[name] = (wrl, x3d)
    return out


@pytest.mark.parametrize("name", ["hello_world", "walk_and_wave", "composed"])
def test_tovrmlx3d_reads_the_vrml_and_the_x3d_without_a_warning(
    exported: dict[str, tuple[Path, Path]], name: str
) -> None:
    wrl, x3d = exported[name]
    assert problems(wrl, "--encoding", "classic", "--no-x3d-extensions") == ""
    assert problems(x3d, "--encoding", "xml", "--no-x3d-extensions") == ""


def test_two_times_differ_where_the_figure_moves(
    exported: dict[str, tuple[Path, Path]], tmp_path: Path
) -> None:
    wrl, _ = exported["walk_and_wave"]
    early = screenshot(wrl, 0.3, tmp_path / "a.png")
    late = screenshot(wrl, 2.2, tmp_path / "b.png")
    changed = np.abs(early - late).sum(axis=-1) > 24
    assert changed.sum() > 200
    sky = np.round(np.array(SKY_COLOR) * 255)
    on_figure = (np.abs(early - sky).sum(-1) > 24) | (np.abs(late - sky).sum(-1) > 24)
    assert (changed & ~on_figure).sum() == 0  # the change is the figure, not the sky


def waving_project(folder: Path) -> tuple[Path, float]:
    """A figure waving in a long shot, and the time its right wrist is highest."""
    p = Project(title="Wave")
    Macro(
        "wave",
        [
            AddCharacter(Character("ann", "Ann", loa=1)),  # LOA1: view3dscene loads it fast
            InsertClip("ann/right_arm", Clip("w1", TimeExpr.at(0), AnimationContent("wave"), 3.0)),
            InsertClip(
                "camera",
                Clip("cam", TimeExpr.at(0), CameraShotContent("ann", ShotDistance.LONG), 3.0),
            ),
        ],
    ).do(p)
    path = folder / "wave.eml"
    eml.write(p, path)
    result, _, schedule = load_spoken(str(path))
    ev = evaluator_for(result, schedule)
    times = np.linspace(0.5, 2.5, 41)
    pose = ev.pose("ann", times)
    posed = pose.skeleton.global_transforms(pose.rotations, pose.root_translation)
    wrist = posed.joint_positions[:, pose.skeleton.index("r_wrist"), 1]
    return path, float(times[int(np.argmax(wrist))])


def expected_box(
    path: Path, out: Path, t: float
) -> tuple[tuple[float, float, float, float], float]:
    """The figure's bounding box, projecting the engine's joints with the exported camera."""
    result, _, schedule = load_spoken(str(path))
    ev = evaluator_for(result, schedule)
    world = build_world(ev, path, out)
    pose = ev.pose("ann", t)
    sk = pose.skeleton
    posed = sk.global_transforms(pose.rotations[0], pose.root_translation[0])
    head = posed.joint_positions[sk.index("skullbase")] + quat.rotate(
        posed.global_rotations[sk.index("skullbase")], np.array([0.0, 0.13, 0.0])
    )
    points = np.vstack([posed.joint_positions, head])
    eye, q = world.camera_position.first, world.camera_orientation.first
    local = quat.rotate(quat.conjugate(q), points - eye)
    f = (min(W, H) / 2) / np.tan(world.field_of_view_rad / 2)
    x = W / 2 + f * local[:, 0] / -local[:, 2]
    y = H / 2 - f * local[:, 1] / -local[:, 2]
    x, y = np.clip(x, 0, W - 1), np.clip(y, 0, H - 1)
    ends = local[[sk.index("l_ankle"), len(points) - 1]]  # an ankle and the top of the head
    height_px = float(f * abs(ends[0, 1] / -ends[0, 2] - ends[1, 1] / -ends[1, 2]))
    return (float(x.min()), float(y.min()), float(x.max()), float(y.max())), height_px


def test_the_raised_arm_shows_where_the_engine_puts_it(tmp_path: Path) -> None:
    path, t_wave = waving_project(tmp_path)
    wrl = tmp_path / "wave.wrl"
    assert main(["export", str(path), "--vrml", str(wrl)]) == 0
    shot = figure_box(screenshot(wrl, t_wave, tmp_path / "wave.png"))
    rest = figure_box(screenshot(wrl, 0.0, tmp_path / "rest.png"))
    want, height_px = expected_box(path, wrl, t_wave)
    tolerance = 0.1 * height_px
    for got, expect in zip(shot, want, strict=True):
        assert abs(got - expect) <= tolerance, (shot, want, height_px)
    assert shot[1] < rest[1] - 5  # the raised hand reaches above the head at rest

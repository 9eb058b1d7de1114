"""The GL preview widget, on a real (virtual) screen: a child process under `xvfb-run` with the
xcb platform shows the widget on an example project, grabs its framebuffer and reports what it
saw; QOpenGLWidget cannot draw on the offscreen platform the rest of the suite uses.

The free camera's arithmetic (no GL) is checked here directly.
"""

from __future__ import annotations

import dataclasses
import json
import math
import os
import shutil
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest

from tests.conftest import EXAMPLES, REPO

PROJECT = EXAMPLES / "walk_and_wave.eml"


def _colours(image: Any) -> set[int]:
    return {
        image.pixel(x, y) for x in range(0, image.width(), 5) for y in range(0, image.height(), 5)
    }


def _differing(a: Any, b: Any) -> float:
    """The share of sampled pixels where two pictures differ."""
    same = total = 0
    for x in range(0, a.width(), 4):
        for y in range(0, a.height(), 4):
            total += 1
            same += a.pixel(x, y) == b.pixel(x, y)
    return 1.0 - same / max(total, 1)


def child(out: Path) -> int:
    """Run under Xvfb: show the widget, grab its framebuffer, write what was seen to `out`."""
    from PySide6.QtWidgets import QApplication

    from studio.pipeline.spoken import evaluator_for, load_spoken
    from studio.preview.scene import SceneBuilder
    from studio.preview.widget import GLPreview, PreviewView

    app = QApplication([])
    result, _, schedule = load_spoken(str(PROJECT))
    builder = SceneBuilder(evaluator_for(result, schedule), 4 / 3)
    state = {"cast": True, "t": 2.0}

    def source(aspect: float) -> Any:
        builder.aspect = aspect
        scene = builder.at(state["t"])
        return scene if state["cast"] else dataclasses.replace(scene, characters=())

    view = PreviewView(source, use_gl=True)
    view.resize(400, 300)
    view.show()
    for _ in range(20):
        app.processEvents()
    report: dict[str, Any] = {"platform": app.platformName(), "uses_gl": view.uses_gl}
    gl = view.gl
    if not isinstance(gl, GLPreview):
        report["reason"] = view.reason
        out.write_text(json.dumps(report))
        return 0
    with_cast = gl.grabFramebuffer()
    state["cast"] = False
    without = gl.grabFramebuffer()
    state["cast"] = True
    gl.set_camera_mode("free")
    gl.free.orbit(200, 0)
    orbited = gl.grabFramebuffer()
    top = with_cast.pixelColor(5, 2)
    report.update(
        top=[top.red(), top.green(), top.blue()],
        size=[with_cast.width(), with_cast.height()],
        colours=len(_colours(with_cast)),
        figure_share=_differing(with_cast, without),
        orbit_share=_differing(with_cast, orbited),
        gl_reason=gl.reason,
        renderer=str(gl.ctx.info.get("GL_RENDERER", "")) if gl.ctx is not None else "",
    )
    out.write_text(json.dumps(report))
    return 0


@pytest.fixture(scope="module")
def seen(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Any]:
    if shutil.which("xvfb-run") is None:
        pytest.skip("xvfb-run is not installed (Debian: xvfb xauth); the GL widget needs a screen")
    out = tmp_path_factory.mktemp("widget") / "seen.json"
    env = {**os.environ, "QT_QPA_PLATFORM": "xcb"}
    command = ["xvfb-run", "-a", "-s", "-screen 0 1280x1024x24"]
    command += [sys.executable, "-m", "tests.preview.test_widget", str(out)]
    done = subprocess.run(command, cwd=REPO, env=env, capture_output=True, text=True, timeout=240)
    assert done.returncode == 0, done.stderr[-3000:]
    report: dict[str, Any] = json.loads(out.read_text())
    return report


def test_the_gl_widget_draws_the_scene_into_its_framebuffer(seen: dict[str, Any]) -> None:
    assert seen["platform"] == "xcb"
    assert seen["uses_gl"], f"no GL widget: {seen.get('reason')}"
    assert not seen["gl_reason"]
    assert seen["size"][0] >= 300 and seen["size"][1] >= 200
    assert seen["colours"] > 40  # a lit figure on a checkered floor, not a cleared frame
    assert 0.01 < seen["figure_share"] < 0.6  # the characters are in the picture
    assert seen["top"] == pytest.approx([199, 214, 230], abs=3)  # the sky on top: upright


def test_orbiting_the_free_camera_changes_the_picture(seen: dict[str, Any]) -> None:
    assert seen["orbit_share"] > 0.05


def test_the_free_camera_starts_where_the_director_stands() -> None:
    from studio.preview.camera import CameraView
    from studio.preview.widget import FreeCamera

    director = CameraView((1.0, 1.5, 4.0), (0.0, 1.0, 0.0), math.radians(30))
    free = FreeCamera()
    free.start_from(director)
    assert free.view().eye_m == pytest.approx(director.eye_m)
    assert free.view().target_m == pytest.approx(director.target_m)
    before = free.distance_m
    free.zoom(1)
    assert free.distance_m == pytest.approx(before * 0.9)
    free.orbit(0, 10_000)
    assert free.pitch_rad < math.pi / 2  # never over the top
    free.pan(100, 0, 300)
    assert free.target_m[0] != pytest.approx(0.0)


if __name__ == "__main__":
    sys.exit(child(Path(sys.argv[1])))

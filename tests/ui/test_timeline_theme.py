"""The timeline follows the window's palette when the theme switches at run time, and paints
its cached lane images at the screen's device pixel ratio (crisp on High-DPI)."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path

import pytest
from PySide6.QtCore import QPointF
from PySide6.QtGui import QColor, QImage, QPalette
from PySide6.QtWidgets import QApplication
from pytestqt.qtbot import QtBot

from studio.formats import eml
from studio.timeline.items import LANE_FILL
from studio.timeline.view import TimelineView
from studio.ui.session import Session

pytestmark = pytest.mark.gui

REPO = Path(__file__).resolve().parents[2]
WALK_AND_WAVE = REPO / "projects_example" / "walk_and_wave.eml"


def dark_palette() -> QPalette:
    pal = QPalette()
    for role, colour in (
        (QPalette.ColorRole.Window, "#2b2b2b"),
        (QPalette.ColorRole.WindowText, "#e0e0e0"),
        (QPalette.ColorRole.Base, "#1e1e1e"),
        (QPalette.ColorRole.AlternateBase, "#262626"),
        (QPalette.ColorRole.Text, "#e0e0e0"),
        (QPalette.ColorRole.Button, "#3a3a3a"),
        (QPalette.ColorRole.ButtonText, "#e0e0e0"),
        (QPalette.ColorRole.Mid, "#505050"),
        (QPalette.ColorRole.Highlight, "#2f65ca"),
        (QPalette.ColorRole.HighlightedText, "#ffffff"),
        (QPalette.ColorRole.Link, "#6ea8ff"),
    ):
        pal.setColor(role, QColor(colour))
    return pal


def lightness(image: QImage, x: int, y: int) -> int:
    return int(image.pixelColor(x, y).lightness())


@pytest.fixture
def view(qtbot: QtBot) -> Iterator[TimelineView]:
    app = QApplication.instance()
    assert isinstance(app, QApplication)
    light = QPalette(app.palette())
    result = eml.read(WALK_AND_WAVE)
    v = TimelineView(Session(result.project, WALK_AND_WAVE, result.library))
    qtbot.addWidget(v)
    v.resize(900, 500)
    v.show()
    qtbot.waitExposed(v)
    yield v
    app.setPalette(light)


def where(view: TimelineView, t_s: float, row: float) -> tuple[int, int]:
    p = view.mapFromScene(view.view_box.mapViewToScene(QPointF(t_s, row)))
    return p.x(), p.y()


def test_switching_the_application_to_a_dark_palette_darkens_the_timeline(
    view: TimelineView,
) -> None:
    lane = view.lane_of("john/lower_body")
    clip = view.session.schedule.clip_ranges["c1"]
    view.view_box.setXRange(0.0, clip.end_s + 2.0, padding=0)
    inside = where(view, (clip.start_s + clip.end_s) / 2, lane + 0.5 + LANE_FILL / 4)
    empty = where(view, clip.end_s + 0.5, lane + 0.5)
    before = view.grab().toImage()
    assert lightness(before, *empty) > 200 and lightness(before, *inside) > 150
    image_before = view.items[lane].lane_image
    assert image_before is not None
    app = QApplication.instance()
    assert isinstance(app, QApplication)
    app.setPalette(dark_palette())
    QApplication.processEvents()
    after = view.grab().toImage()
    # The lane's background and the clip's block are dark now, as the palette says.
    assert lightness(after, *empty) < 60
    assert lightness(after, *inside) < 90
    assert after.pixelColor(*inside) == QColor("#3a3a3a")
    # The lane was painted again, not its light image blitted.
    assert view.items[lane].lane_image is not image_before


def test_a_palette_set_on_the_window_alone_reaches_the_timeline(view: TimelineView) -> None:
    lane = view.lane_of("john/lower_body")
    clip = view.session.schedule.clip_ranges["c1"]
    view.view_box.setXRange(0.0, clip.end_s + 2.0, padding=0)
    empty = where(view, clip.end_s + 0.5, lane + 0.5)
    view.setPalette(dark_palette())  # what a main window's palette does to its children
    QApplication.processEvents()
    assert lightness(view.grab().toImage(), *empty) < 60


HIDPI = """
import json, sys
from pathlib import Path
from PySide6.QtWidgets import QApplication
app = QApplication(sys.argv[:1])
import numpy as np
from PySide6.QtCore import QPointF
from PySide6.QtGui import QImage
from studio.formats import eml
from studio.timeline.view import TimelineView
from studio.ui.session import Session

def pixels(image):
    image = image.convertToFormat(QImage.Format.Format_RGBA8888)
    raw = np.frombuffer(image.constBits(), np.uint8)
    return raw.reshape(image.height(), image.bytesPerLine() // 4, 4)[:, : image.width()].copy()

path = Path(sys.argv[1])
result = eml.read(path)
view = TimelineView(Session(result.project, path, result.library))
view.resize(900, 500)
view.show()
app.processEvents()
cached = view.grab()
box = view.view_box.sceneBoundingRect()  # logical pixels: the scene maps 1:1 to the widget

def lane_px(row):
    return abs(view.view_box.mapViewToScene(QPointF(0, row + 1)).y()
               - view.view_box.mapViewToScene(QPointF(0, row)).y())

images = [
    {"size": list(i.lane_image.size().toTuple()), "ratio": i.lane_image.devicePixelRatio(),
     "logical": [box.width(), lane_px(i.row) + 4]}  # the lane's rows, a little margin
    for i in view.items if i.lane_image is not None
]
for item in view.items:
    item.cache_images = False
    item.update()
direct = view.grab()
a, b = pixels(cached.toImage()), pixels(direct.toImage())
print(json.dumps({
    "ratio": view.devicePixelRatioF(),
    "grab": [cached.width(), cached.height()],
    "images": images,
    "differing_pixels": int(np.any(a != b, axis=2).sum()),
}))
"""


def test_cached_lane_images_are_drawn_at_the_device_pixel_ratio(tmp_path: Path) -> None:
    env = {**os.environ, "QT_QPA_PLATFORM": "offscreen", "QT_SCALE_FACTOR": "2"}
    run = subprocess.run(
        [sys.executable, "-c", HIDPI, str(WALK_AND_WAVE)],
        capture_output=True,
        text=True,
        env=env,
        cwd=REPO,
        timeout=120,
        check=False,
    )
    assert run.returncode == 0, run.stderr
    out = json.loads(run.stdout.strip().splitlines()[-1])
    assert out["ratio"] == 2.0
    assert out["grab"] == [1800, 1000]  # the widget's device pixels
    assert out["images"], "the clip lanes keep images"
    for image in out["images"]:
        # Each image has two device pixels per logical one, and says so.
        assert image["ratio"] == 2.0
        for device_px, logical_px in zip(image["size"], image["logical"], strict=True):
            assert abs(device_px - 2 * logical_px) <= 4
    # Blitting the images looks exactly like painting the lanes directly: nothing blurred.
    assert out["differing_pixels"] == 0

"""The window as it first opens on a real X screen (Xvfb) of 1366×768 and of 1920×1080, with the
GL preview: tools/layout_screenshots.py opens dialogue.eml with fresh settings, films Mary's
face and grabs the screen. What a user sees in that picture: the window fits the screen, every
lane's header fits the timeline, every face slider is in view, and the preview, a GL widget,
shows a face that fills much of it."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PySide6.QtGui import QImage

ROOT = Path(__file__).resolve().parents[2]
TOOL = ROOT / "tools" / "layout_screenshots.py"

pytestmark = [
    pytest.mark.gui,
    pytest.mark.skipif(shutil.which("xvfb-run") is None, reason="xvfb-run not installed"),
]


def skin_share(image: QImage, box: list[int]) -> float:
    x0, y0, w, h = box
    pixels = np.array(
        [
            [image.pixelColor(x, y).getRgb()[:3] for x in range(x0, x0 + w, 6)]
            for y in range(y0, y0 + h, 6)
        ],
        dtype=float,
    )
    r, g, b = pixels[..., 0], pixels[..., 1], pixels[..., 2]
    return float(((r > 190) & (g > 150) & (b > 120) & (r - b > 25) & (r - g < 60)).mean())


@pytest.mark.parametrize(
    ("width", "height", "min_preview_px"), [(1366, 768, 280), (1920, 1080, 430)]
)
def test_the_first_window_on_a_screen_shows_lanes_face_and_sliders(
    tmp_path: Path, width: int, height: int, min_preview_px: int
) -> None:
    out = tmp_path / "window.png"
    run = subprocess.run(
        [
            "xvfb-run",
            "-a",
            "-s",
            f"-screen 0 {width}x{height}x24",
            sys.executable,
            str(TOOL),
            "--one",
            str(out),
            f"{width}x{height}",
        ],
        capture_output=True,
        text=True,
        timeout=180,
        env={**os.environ, "QT_QPA_PLATFORM": "xcb"},
    )
    assert run.returncode == 0, run.stderr[-2000:]
    facts = json.loads(run.stdout.strip().splitlines()[-1])
    assert facts["gl"], "the preview is the GL widget on a real screen"
    assert facts["camera"] == "Close-up: Mary"
    assert facts["minimum_height"] <= height
    assert facts["lanes_shown"] >= facts["lanes"], facts  # every lane's header on screen
    assert facts["sliders"] >= 9 and facts["sliders_in_view"]
    x, y, w, h = facts["preview"]
    assert h >= min_preview_px and y + h <= height and x + w <= width
    image = QImage(str(out))
    assert (image.width(), image.height()) == (width, height)
    # Her face fills much of the picture (filmed wide, the faces are about 1 % of it:
    # tests/ui/test_preview_close_up.py).
    assert skin_share(image, facts["preview"]) > 0.05

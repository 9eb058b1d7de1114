"""Screenshots of the whole studio window, as it first opens on a screen of a given size, for
the user guide: dialogue.eml at 1366×768 and 1920×1080.

    .venv/bin/python tools/layout_screenshots.py docs/images

runs itself once per size under `xvfb-run` with a screen of exactly that size (so the window's
default arrangement is the one a user with that screen gets), opens a copy of
projects_example/dialogue.eml with fresh settings (no stored layout), puts the playhead where
Mary speaks happily, films her face (Close-up: Mary) and grabs the screen: docs/images/window-1366x768.png and
window-1920x1080.png.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

SIZES = ((1366, 768), (1920, 1080))
PLAYHEAD_S = 1.0
ROOT = Path(__file__).resolve().parent.parent


def main(argv: list[str]) -> int:
    if len(argv) == 3 and argv[0] == "--one":
        return shoot(Path(argv[1]), argv[2])
    if len(argv) != 1:
        print(__doc__, file=sys.stderr)
        return 2
    out_dir = Path(argv[0]).resolve()
    out_dir.mkdir(parents=True, exist_ok=True)
    for width, height in SIZES:
        out = out_dir / f"window-{width}x{height}.png"
        command = [
            "xvfb-run",
            "-a",
            "-s",
            f"-screen 0 {width}x{height}x24",
            sys.executable,
            __file__,
            "--one",
            str(out),
            f"{width}x{height}",
        ]
        subprocess.run(command, check=True)
    return 0


def shoot(out: Path, size: str) -> int:
    """In the virtual screen: open the copy, let the window settle, grab the whole screen."""
    os.environ.setdefault("QT_QPA_PLATFORM", "xcb")
    with tempfile.TemporaryDirectory(prefix="layout-shots-") as tmp:
        folder = Path(tmp)
        os.environ["XDG_CONFIG_HOME"] = str(folder / "config")
        os.environ["XDG_DATA_HOME"] = str(folder / "data")
        shutil.copy(ROOT / "projects_example" / "dialogue.eml", folder)
        shutil.copytree(ROOT / "projects_example" / "dialogue.assets", folder / "dialogue.assets")
        return grab(folder / "dialogue.eml", out, size)


def grab(project: Path, out: Path, size: str) -> int:
    from PySide6.QtWidgets import QApplication, QMessageBox

    from studio.ui.app import start_window

    app = QApplication(sys.argv[:1])
    app.setApplicationName("Studio")
    app.setOrganizationName("vh-studio")
    window = start_window(project)

    def settle(seconds: float) -> None:
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            app.processEvents()
            time.sleep(0.01)

    settle(1.5)
    # The preview films Mary's face, so that what the face sliders show can be read.
    camera = window.preview.camera_box
    camera.setCurrentIndex(camera.findText("Close-up: Mary"))
    window.session.set_playhead(PLAYHEAD_S)
    settle(1.5)
    screen = app.primaryScreen()
    picture = screen.grabWindow(0)
    if not picture.save(str(out)):
        raise SystemExit(f"could not write {out}")
    geometry = window.frameGeometry()
    print(
        f"wrote {out} ({size}): window {geometry.width()}×{geometry.height()},"
        f" minimum height {window.minimumSizeHint().height()} px"
    )
    print(json.dumps(facts(window)))
    window._ask_unsaved = lambda: QMessageBox.StandardButton.Discard  # type: ignore[method-assign]
    window.autosave_timer.stop()
    window.close()
    return 0


def facts(window: Any) -> dict[str, Any]:
    """What the picture should show, for tests/ui/test_layout_on_screens.py: where the preview's
    picture is on the screen, whether it is the GL widget, the window's minimum height, how many
    lane rows there are and fit, and whether every face slider is inside the Face dock's view."""
    from PySide6.QtCore import QPoint

    view = window.preview.view
    picture = view.gl if view is not None and view.gl is not None else window.preview.image
    corner = picture.mapToGlobal(QPoint(0, 0))
    from PySide6.QtWidgets import QScrollArea

    scroll = window.face.parentWidget()
    while scroll is not None and not isinstance(scroll, QScrollArea):
        scroll = scroll.parentWidget()
    sliders = list(window.face.sliders.values())
    port = scroll.viewport() if scroll is not None else window.face
    inside = all(
        port.rect().contains(s.mapTo(port, s.rect().center())) and s.isVisible() for s in sliders
    )
    return {
        "preview": [corner.x(), corner.y(), picture.width(), picture.height()],
        "gl": picture is not window.preview.image,
        "camera": window.preview.camera_box.currentText(),
        "minimum_height": window.minimumSizeHint().height(),
        "lanes": len(window.timeline.lanes),
        "lanes_shown": window.timeline.rows_shown(),
        "sliders": len(sliders),
        "sliders_in_view": inside,
    }


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

"""Screenshots of the real studio window for docs/user-guide.md.

Run under a virtual screen:

    xvfb-run -a .venv/bin/python tools/guide_screenshots.py docs/images

It composes a small scene with the real composer command into a temporary folder, opens the
studio window on it (`studio.ui.app.start_window`) and grabs, in order:

- guide-window.png        the whole window after composing
- guide-timeline.png      the timeline dock, the wave clip selected, the playhead at 1.5 s
- guide-registration.png  the Registration tab raised ("Only animations in use" ticked)
- guide-face.png          the Face sliders with the joy slider moved
- guide-director.png      the Director panel after Direct
- guide-preview.png       the Preview dock at 1.6 s, while John waves

The studio's stored layout and recent files are kept out of it: QSettings and the recovery
folder point into the temporary folder for the run.
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

SENTENCE = 'John waved while he walked to the door. Mary said "Hello John!" happily.'
EXTRA_SENTENCE = "Then Mary nodded twice."
WINDOW_SIZE = (1440, 1000)

os.environ.setdefault("QT_QPA_PLATFORM", "xcb")


def compose_scene(folder: Path) -> Path:
    """`studio compose SENTENCE -o scene.eml` in `folder`, as a user would type it."""
    out = folder / "scene.eml"
    subprocess.run(
        [sys.executable, "-m", "studio", "compose", SENTENCE, "-o", str(out)],
        cwd=folder,
        check=True,
    )
    return out


def main(argv: list[str]) -> int:
    if len(argv) != 1:
        print(__doc__, file=sys.stderr)
        return 2
    out_dir = Path(argv[0]).resolve()
    out_dir.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(prefix="guide-shots-") as tmp:
        folder = Path(tmp)
        # A fresh settings/recovery home: no layout from an earlier run changes the pictures.
        os.environ["XDG_CONFIG_HOME"] = str(folder / "config")
        os.environ["XDG_DATA_HOME"] = str(folder / "data")
        scene = compose_scene(folder)
        return shoot(scene, out_dir)


def shoot(scene: Path, out_dir: Path) -> int:
    from PySide6.QtCore import Qt, QTimer
    from PySide6.QtWidgets import (
        QAbstractItemView,
        QApplication,
        QMessageBox,
        QTabWidget,
        QWidget,
    )

    from studio.ui.app import start_window

    app = QApplication(sys.argv[:1])
    app.setApplicationName("Studio")
    app.setOrganizationName("vh-studio")
    window = start_window(scene)
    window.resize(*WINDOW_SIZE)
    written: list[Path] = []

    def settle(ms: int = 400) -> None:
        """Let the window lay out and paint (the GL preview draws on its own frame)."""
        end = time.monotonic() + ms / 1000
        while time.monotonic() < end:
            app.processEvents()
            time.sleep(0.01)

    def save(widget: QWidget, name: str) -> None:
        settle()
        path = out_dir / name
        if not widget.grab().save(str(path)):
            raise SystemExit(f"could not write {path}")
        written.append(path)
        print(f"wrote {path} ({path.stat().st_size // 1024} KB)")

    def window_shot() -> None:
        # One more sentence typed into the Composer box at the end (End, then Enter), so the
        # box shows what it understood.
        window.transport.end()
        window.composer.submit(EXTRA_SENTENCE)
        window.timeline.zoom_to_fit()
        for text in window.warnings:
            print(f"window warning: {text}")
        save(window, "guide-window.png")

    def timeline_shot() -> None:
        window.docks["timeline"].raise_()
        wave = next(
            c.id for t in window.project.tracks for c in t.clips if getattr(c, "name", "") == "wave"
        )
        window.timeline.select([wave])
        window.session.set_playhead(1.5)
        floating(window.docks["timeline"], 1280, 560, "guide-timeline.png")

    def floating(dock: QWidget, width: int, height: int, name: str) -> None:
        """Shoot `dock` floated at a size that shows all of it, then put it back."""
        dock.setFloating(True)  # type: ignore[attr-defined]
        dock.resize(width, height)
        save(dock, name)
        dock.setFloating(False)  # type: ignore[attr-defined]

    def registration_shot() -> None:
        window.docks["registrationTable"].raise_()
        panel = window.registration
        panel.only_in_use.setChecked(True)
        # Scroll to the right arm, where wave holds its joints at 2.
        model = panel.model
        column = next(
            c
            for c in range(model.columnCount())
            if model.headerData(c, Qt.Orientation.Horizontal) == "r_shoulder"
        )
        settle()
        panel.table.scrollTo(
            panel.proxy.index(0, column), QAbstractItemView.ScrollHint.PositionAtCenter
        )
        save(window.docks["registrationTable"], "guide-registration.png")
        window.docks["timeline"].raise_()

    def face_shot() -> None:
        window.docks["faceSliders"].raise_()
        window.face.character.setCurrentIndex(window.face.character.findData("john"))
        window.face.set_value("expression", "joy", 0.7)
        floating(window.docks["faceSliders"], 520, 480, "guide-face.png")

    def director_shot() -> None:
        window.docks["director"].raise_()
        if not window.director.direct():
            print("Direct was refused", file=sys.stderr)
        window.session.set_playhead(1.5)
        tabs = window.director.findChild(QTabWidget)
        if tabs is not None:  # the points of interest and emotions over time
            tabs.setCurrentIndex(1)
        floating(window.docks["director"], 760, 720, "guide-director.png")

    def preview_shot() -> None:
        window.face.follow()  # the sliders back to the tracks' values
        window.session.set_playhead(1.6)
        settle(600)
        # The default camera films John past the door (it turns until nothing is in the way).
        floating(window.docks["preview"], 760, 520, "guide-preview.png")

    steps: list[Callable[[], None]] = [
        window_shot,
        timeline_shot,
        registration_shot,
        face_shot,
        preview_shot,
        director_shot,
    ]
    failed: list[BaseException] = []

    def run_all() -> None:
        try:
            for step in steps:
                step()
        except BaseException as e:  # report it after the event loop ends
            failed.append(e)
        # Qt 6's quit() closes the window, which asks about unsaved changes: the scene lives
        # in the temporary folder, so answer "Discard" for the user.
        window._ask_unsaved = lambda: QMessageBox.StandardButton.Discard  # type: ignore[method-assign]
        window.autosave_timer.stop()
        app.quit()

    QTimer.singleShot(1200, run_all)
    app.exec()
    window.autosave_timer.stop()
    if failed:
        raise failed[0]
    return 0 if len(written) == len(steps) else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

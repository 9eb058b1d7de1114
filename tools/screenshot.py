"""The README's screenshot of the real studio window.

Run under a virtual screen:

    xvfb-run -a .venv/bin/python tools/screenshot.py OUT.png [FILE.eml] [--time SECONDS]

Without FILE it composes the README's story (Anna and Tom in the kitchen) with the real `studio
compose` command and directs it (`studio direct`: camera, lights and music), in a temporary
folder, as a user would. The window opens on the project with the playhead at `--time`
(default 20 s: Tom waves at Anna, who sits on her chair) and the wave clip selected. The studio's stored layout and recent files are
kept out of it (settings and the recovery folder point into the temporary folder).
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
from pathlib import Path

SENTENCE = (
    "Anna walked into the kitchen and sat down on the chair. Tom came in. He waved at her and"
    ' smiled. "Good morning, Anna!" he said cheerfully. She looked at him angrily and said'
    ' "You ate my cake!" Tom was afraid. He ran to the door and left the room. Anna laughed.'
)
WINDOW_SIZE = (1440, 1080)

os.environ.setdefault("QT_QPA_PLATFORM", "xcb")


def compose_scene(folder: Path) -> Path:
    out = folder / "scene.eml"
    for args in (["compose", SENTENCE, "-o", str(out)], ["direct", str(out)]):
        subprocess.run([sys.executable, "-m", "studio", *args], cwd=folder, check=True)
    return out


def shoot(scene: Path, out: Path, at_s: float) -> None:
    from PySide6.QtCore import Qt, QTimer
    from PySide6.QtWidgets import QApplication

    from studio.model.content import AnimationContent
    from studio.ui.app import start_window

    app = QApplication(sys.argv[:1])
    app.setApplicationName("Studio")
    app.setOrganizationName("vh-studio")
    window = start_window(scene)
    window.resize(*WINDOW_SIZE)
    window.session.set_playhead(at_s)
    waves = [
        c.id
        for _, c in window.project.clips()
        if isinstance(c.content, AnimationContent) and c.content.animation == "wave"
    ]
    window.timeline.select(waves)
    window.session.select(waves)

    def arrange() -> None:
        vertical, docks = Qt.Orientation.Vertical, window.docks
        window.docks["director"].raise_()
        window.resizeDocks([docks["composer"]], [70], vertical)
        window.resizeDocks([docks["timeline"]], [600], vertical)
        window.resizeDocks([docks["preview"], docks["director"]], [300, 130], vertical)
        QTimer.singleShot(1200, grab)

    def grab() -> None:
        window.preview.refresh()
        window.grab().save(str(out))
        app.quit()

    QTimer.singleShot(600, arrange)
    app.exec()


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out", type=Path)
    parser.add_argument("file", type=Path, nargs="?")
    parser.add_argument("--time", type=float, default=20.0)
    args = parser.parse_args(argv)
    out = args.out.resolve()
    with tempfile.TemporaryDirectory(prefix="studio-shot-") as tmp:
        folder = Path(tmp)
        os.environ["XDG_CONFIG_HOME"] = str(folder / "config")
        os.environ["XDG_DATA_HOME"] = str(folder / "data")
        scene = args.file.resolve() if args.file else compose_scene(folder)
        shoot(scene, out, args.time)
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

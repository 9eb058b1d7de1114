"""Screenshots of the real studio window for the README and docs.

Run under a virtual screen: `xvfb-run -a .venv/bin/python tools/screenshot.py OUT.png [FILE.eml]`.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

os.environ.setdefault("QT_QPA_PLATFORM", "xcb")

from PySide6.QtCore import QTimer
from PySide6.QtWidgets import QApplication

from studio.ui.app import start_window


def main(argv: list[str]) -> int:
    out = Path(argv[0])
    project = Path(argv[1]) if len(argv) > 1 else None
    app = QApplication(sys.argv[:1])
    window = start_window(project)
    window.resize(1440, 900)

    def grab() -> None:
        window.grab().save(str(out))
        app.quit()

    QTimer.singleShot(800, grab)
    app.exec()
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

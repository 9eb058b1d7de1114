"""The user guide's picture of a recorded line dropped on a speech lane: the real window under a
virtual screen, on a copy of projects_example/dialogue.eml, with a take made by eSpeak NG.

    xvfb-run -a -s "-screen 0 1600x1000x24" .venv/bin/python tools/voice_screenshot.py OUT.png
"""

from __future__ import annotations

import os
import shutil
import sys
import tempfile
import wave
from pathlib import Path

os.environ.setdefault("QT_QPA_PLATFORM", "xcb")
ROOT = Path(__file__).resolve().parents[1]
TEXT = "The kettle is boiling, come and have some tea."


def main(out: Path) -> None:
    from PySide6.QtCore import QTimer
    from PySide6.QtWidgets import QApplication

    from studio.speech.audio_io import to_int16
    from studio.speech.synthesis import VoiceSettings
    from studio.speech.voice_eval import synthesised_take
    from studio.ui.app import start_window

    folder = Path(tempfile.mkdtemp(prefix="studio-voice-shot-"))
    os.environ["XDG_CONFIG_HOME"] = str(folder / "config")
    shutil.copytree(ROOT / "projects_example" / "dialogue.assets", folder / "dialogue.assets")
    shutil.copy(ROOT / "projects_example" / "dialogue.eml", folder / "dialogue.eml")
    take = folder / "take.wav"
    known = synthesised_take(TEXT, VoiceSettings("en-us", 140, 40))
    with wave.open(str(take), "wb") as w:
        w.setnchannels(1)
        w.setsampwidth(2)
        w.setframerate(16000)
        w.writeframes(to_int16(known.samples).tobytes())
    take.with_suffix(".txt").write_text(TEXT, "utf-8")  # the transcript it is aligned to
    app = QApplication(sys.argv[:1])
    window = start_window(folder / "dialogue.eml")
    window.resize(1440, 900)
    view = window.timeline
    lane = next(i for i, ln in enumerate(view.lanes) if ln.track_id == "mary/speech")

    def grab(_result: object) -> None:
        view.zoom_to_fit()
        window.session.set_playhead(7.0)

        def save() -> None:
            window.grab().save(str(out))
            print(f"wrote {out}", flush=True)
            os._exit(0)  # the window holds an unsaved edit: no "save changes?" on the way out

        QTimer.singleShot(1500, save)

    window.composer.jobs.voiced.connect(grab)
    QTimer.singleShot(800, lambda: view.drop_voice(take, lane, 6.0))
    app.exec()


if __name__ == "__main__":
    main(Path(sys.argv[1]).resolve())

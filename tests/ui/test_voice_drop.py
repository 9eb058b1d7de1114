"""A recorded line dropped on a speech lane becomes a line with its words, aligned in the
background, and a mouth that moves: what `studio voice` does, from the window."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import wave
from pathlib import Path

import numpy as np
import pytest
from PySide6.QtCore import QMimeData, QUrl
from PySide6.QtWidgets import QMessageBox
from pytestqt.qtbot import QtBot

from studio.engine.evaluate import Evaluator
from studio.model.content import SpeechContent
from studio.model.project import Project
from studio.model.schedule import resolve
from studio.speech.audio_io import to_int16
from studio.speech.project_speech import speak_project, timings_of
from studio.speech.synthesis import VoiceSettings
from studio.speech.voice_eval import synthesised_take
from studio.timeline.view import TimelineView
from studio.ui.main_window import MainWindow

pytestmark = pytest.mark.gui
EXAMPLES = Path(__file__).resolve().parents[2] / "projects_example"
TEXT = "The kettle is boiling, come and have some tea."


class QuietWindow(MainWindow):
    def _ask_unsaved(self) -> QMessageBox.StandardButton:
        return QMessageBox.StandardButton.Discard


@pytest.fixture
def window(qtbot: QtBot, tmp_path: Path) -> MainWindow:
    shutil.copytree(EXAMPLES / "dialogue.assets", tmp_path / "dialogue.assets")
    shutil.copy(EXAMPLES / "dialogue.eml", tmp_path / "dialogue.eml")
    w = QuietWindow(Project())
    qtbot.addWidget(w)
    w.show()
    assert w.open_path(tmp_path / "dialogue.eml")
    return w


def _take(folder: Path) -> Path:
    """A recorded-style take: an eSpeak NG line at 16 kHz, slower, with a little noise."""
    known = synthesised_take(TEXT, VoiceSettings("en-us", 140, 40))
    noisy = known.samples + np.random.default_rng(3).normal(0.0, 0.003, len(known.samples))
    path = folder / "take.wav"
    with wave.open(str(path), "wb") as w:
        w.setnchannels(1)
        w.setsampwidth(2)
        w.setframerate(16000)
        w.writeframes(to_int16(noisy).tobytes())
    return path


def _lane(view: TimelineView, track_id: str) -> int:
    return next(i for i, lane in enumerate(view.lanes) if lane.track_id == track_id)


def test_a_wav_dropped_on_a_speech_lane_becomes_an_aligned_line(
    window: MainWindow, qtbot: QtBot, tmp_path: Path
) -> None:
    take = _take(tmp_path)
    mime = QMimeData()
    mime.setUrls([QUrl.fromLocalFile(str(take))])
    assert TimelineView._accepts(mime)  # the drag is taken, not refused
    view = window.timeline
    before = {c.id for _, c in window.project.clips()}
    with qtbot.waitSignal(window.composer.jobs.voiced, timeout=120_000):
        assert view.drop_voice(take, _lane(view, "mary/speech"), 6.0)
    project = window.project
    (new,) = [c for t, c in project.clips() if c.id not in before and t.id == "mary/speech"]
    assert isinstance(new.content, SpeechContent) and new.content.audio
    assert (tmp_path / new.content.audio).is_file()  # the take is in dialogue.assets/
    # No transcript was given: the words are recognised (most of them right; the user can
    # correct the text on the clip).
    heard = set(new.name.lower().replace(",", "").split())
    said = set(TEXT.lower().replace(",", "").replace(".", "").split())
    assert len(heard & said) >= len(said) // 2
    speech = speak_project(project)
    schedule = resolve(project, timings_of(project, speech))
    span = schedule.clip_ranges[new.id]
    assert span.start_s == pytest.approx(6.0)
    words = speech.results[new.id].timing.words
    assert len(words) == len(new.name.split())
    starts = [w.start_s for w in words]
    assert starts == sorted(starts) and 0.0 <= starts[0] < starts[-1] < span.duration_s
    # The mouth moves while the take plays, as the preview shows it.
    ev = Evaluator(project, schedule=schedule)
    weights = [
        sum(ev.face("mary", float(t))["viseme"].values())
        for t in np.arange(span.start_s, span.end_s, 0.05)
    ]
    assert max(weights) > 0.5 and min(weights) < max(weights) - 0.3
    assert new.id in view.waveforms()  # the take's own audio is drawn under its words
    window.session.stack.undo()  # one step takes it off again
    assert {c.id for _, c in window.project.clips()} == before


def test_a_transcript_beside_the_take_is_aligned_to(
    window: MainWindow, qtbot: QtBot, tmp_path: Path
) -> None:
    take = _take(tmp_path)
    take.with_suffix(".txt").write_text(TEXT + "\n", "utf-8")
    view = window.timeline
    with qtbot.waitSignal(window.composer.jobs.voiced, timeout=120_000) as done:
        assert view.drop_voice(take, _lane(view, "john/speech"), 10.0)
    line = done.args[0]
    assert line.text == TEXT
    speech = speak_project(window.project)
    words = [w.text.strip(",.").lower() for w in speech.results[line.clip_id].timing.words]
    assert words == TEXT.replace(",", "").replace(".", "").lower().split()


def test_a_wav_dropped_elsewhere_is_refused_with_the_reason(
    window: MainWindow, qtbot: QtBot, tmp_path: Path
) -> None:
    take = tmp_path / "take.wav"
    take.write_bytes(b"")
    view = window.timeline
    window.empty_lanes_action.setChecked(True)  # Mary's body lanes hold nothing
    with qtbot.waitSignal(view.message) as said:
        assert not view.drop_voice(take, _lane(view, "mary/right_arm"), 1.0)
    assert "speech lane" in said.args[0]


def test_the_drop_in_the_real_window_under_xvfb(tmp_path: Path) -> None:
    """The user guide's picture is made by dropping a take in the real window on a (virtual)
    X screen, with the GL preview: it must keep working."""
    if shutil.which("xvfb-run") is None:
        pytest.skip("xvfb-run is not installed (Debian: xvfb xauth)")
    out = tmp_path / "voice.png"
    root = Path(__file__).resolve().parents[2]
    shot = [sys.executable, str(root / "tools" / "voice_screenshot.py"), str(out)]
    run = subprocess.run(
        ["xvfb-run", "-a", "-s", "-screen 0 1600x1000x24", *shot],
        capture_output=True,
        text=True,
        timeout=240,
        env={**os.environ, "QT_QPA_PLATFORM": "xcb"},
    )
    assert run.returncode == 0, run.stderr[-2000:]
    assert out.is_file() and out.stat().st_size > 50_000  # a whole window, not a blank grab

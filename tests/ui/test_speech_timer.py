"""Long speech is synthesised off the GUI thread: the schedule answers at once with the line
estimated, then times it as spoken when the background job is done; short lines are spoken
at once; a cancelled line stays estimated and says so."""

from __future__ import annotations

import os

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")

import dataclasses
import uuid
from pathlib import Path

import pytest
from pytestqt.qtbot import QtBot

from studio.formats import eml
from studio.formats.eml.writer import to_bytes
from studio.model.content import SpeechContent
from studio.model.markup import Markup
from studio.model.project import Project
from studio.model.schedule import resolve
from studio.speech.project_speech import speak_project, timings_of
from studio.speech.synthesis import available_engine
from studio.ui.session import Session
from studio.ui.speech_timer import SYNC_CHARACTERS
from tests.ui.pool import pool_held

pytestmark = [
    pytest.mark.gui,
    pytest.mark.skipif(available_engine() is None, reason="eSpeak NG is not installed"),
]

HELLO = Path(__file__).resolve().parents[2] / "projects_example" / "hello_world.eml"


def saying(text: str) -> tuple[Project, str]:
    """Hello world with its one line replaced by `text`; and that clip's id."""
    project = eml.read(HELLO).project
    for track in project.tracks:
        for i, clip in enumerate(track.clips):
            if isinstance(clip.content, SpeechContent):
                content = dataclasses.replace(clip.content, markup=Markup.plain(text))
                track.clips[i] = dataclasses.replace(clip, content=content)
                return project, clip.id
    raise AssertionError("hello world has no speech")


def long_text() -> str:
    """Never cached before: a fresh word in a page of text."""
    fresh = "zed" + uuid.uuid4().hex[:6]
    text = f"{fresh} said the quick brown fox jumps over the lazy dog while Mary waves. " * 12
    assert len(text) > SYNC_CHARACTERS
    return text


def test_a_short_line_is_spoken_at_once(qtbot: QtBot) -> None:
    project, cid = saying(f"Hello {uuid.uuid4().hex[:4]} world")
    session = Session(project)
    speech = session.speech
    assert speech is not None and cid in speech.results and not speech.pending
    assert session.speech_timer.job is None


def test_a_long_line_is_estimated_then_timed_as_spoken(qtbot: QtBot) -> None:
    project, cid = saying(long_text())
    session = Session(project)
    estimated = resolve(project).clip_ranges[cid]
    with qtbot.waitSignal(session.changed, timeout=60_000) as blocker:
        first = session.schedule.clip_ranges[cid]
        assert session.speech_timer.busy  # the answer came before the synthesis was done
        assert first == estimated
        assert any("being synthesised" in w for w in session.speech.warnings)  # type: ignore[union-attr]
    assert blocker.args[0].ids == {cid}
    spoken = resolve(project, timings_of(project, speak_project(project))).clip_ranges[cid]
    assert session.schedule.clip_ranges[cid] == spoken != estimated
    assert not session.speech.pending  # type: ignore[union-attr]
    assert session.speech_timer.job is not None and not session.speech_timer.busy


def test_a_cancelled_line_stays_estimated_and_says_so(qtbot: QtBot) -> None:
    project, cid = saying(long_text())
    session = Session(project)
    estimated = resolve(project).clip_ranges[cid]
    with pool_held():  # the job is cancelled before it speaks
        _ = session.schedule
        job = session.speech_timer.job
        assert job is not None and job.running
        with qtbot.waitSignal(session.changed, timeout=5000):
            session.speech_timer.cancel()
    assert session.schedule.clip_ranges[cid] == estimated
    assert any("not synthesised" in w for w in session.speech.warnings)  # type: ignore[union-attr]
    assert session.speech_timer.job is job  # not started again until the line changes


def test_the_window_shows_the_synthesis_and_its_cancel(qtbot: QtBot) -> None:
    from studio.ui.main_window import MainWindow

    project, _cid = saying(long_text())
    window = MainWindow(project)
    qtbot.addWidget(window)
    window.show()
    job = window.session.speech_timer.job
    assert job is not None and window.job is job
    if job.running:
        assert window.progress.isVisible() and window.cancel_button.isVisible()
        assert window.progress.format().startswith("Synthesising 1 long line")
    qtbot.waitUntil(lambda: not job.running, timeout=60_000)
    assert not window.progress.isVisible()


def test_relations_hold_once_a_long_line_is_spoken(qtbot: QtBot, tmp_path: Path) -> None:
    """Composed without speech, the wave is laid out on the line's estimated length; when the
    background synthesis gives the real one, the wave is fitted to it as one undo step."""
    from studio.cli import main
    from studio.core.time import TimeRange
    from studio.model.allen import relation_between

    # eSpeak says letters much quicker than the estimate: the line ends before the wave would.
    words = " ".join(f"{chr(65 + n % 26)}." for n in range(160))
    path = tmp_path / "scene.eml"
    assert (
        main(["compose", f'John waved while he said "{words}"', "-o", str(path), "--no-speech"])
        == 0
    )
    result = eml.read(path)
    session = Session(result.project, path, result.library)

    def broken() -> list[str]:
        spans = session.schedule.clip_ranges
        return [
            f"{r.a} {r.relation.value} {r.b}"
            for r in session.project.relations
            if relation_between(TimeRange(spans[r.a].start_s, spans[r.a].duration_s),
                                TimeRange(spans[r.b].start_s, spans[r.b].duration_s))
            is not r.relation
        ]  # fmt: skip

    assert broken() == []  # on the estimate
    assert session.speech_timer.busy
    qtbot.waitUntil(lambda: session.stack.count() == 1, timeout=60_000)
    assert session.stack.text(0).startswith("Keep relations")
    assert broken() == []  # on the spoken line
    before_fix = to_bytes(session.project)
    session.stack.undo()
    assert to_bytes(session.project) != before_fix

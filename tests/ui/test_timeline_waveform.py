"""The speech lane shows each synthesised line's waveform behind its words: loud where the
audio is loud, flat in silence, at the clip's place in time; without an engine, words only."""

from __future__ import annotations

import numpy as np
import pytest
from PySide6.QtCore import QPoint, QPointF
from PySide6.QtGui import QImage
from pytestqt.qtbot import QtBot

from studio.core.time import TimeExpr
from studio.model.content import SpeechContent
from studio.model.markup import Markup, MarkupElement
from studio.model.project import Character, Clip, Project, character_tracks
from studio.speech.synthesis import available_engine
from studio.timeline.items import LANE_FILL
from studio.timeline.view import TimelineView
from studio.timeline.waveform import BASE_BLOCK, WaveformEnvelope
from studio.ui.session import Session

pytestmark = pytest.mark.gui

LINE = Markup(
    (
        "Hello there, my friend.",
        MarkupElement("break", (("msec", "900"),)),
        "Good morning everybody.",
    )
)
START_S = 0.5


def speech_project() -> Project:
    p = Project(title="Speech")
    p.insert_character(0, Character("ann", "Ann"), character_tracks("ann"))
    p.track("ann/speech").clips.append(Clip("s1", TimeExpr.at(START_S), SpeechContent(LINE)))
    return p


def pixels(image: QImage) -> np.ndarray:
    """The image as rows x columns x RGBA (ints)."""
    image = image.convertToFormat(QImage.Format.Format_RGBA8888)
    raw = np.frombuffer(image.constBits(), np.uint8)
    rows = raw.reshape(image.height(), image.bytesPerLine() // 4, 4)
    return rows[:, : image.width()].astype(int)


def open_view(qtbot: QtBot, session: Session) -> TimelineView:
    view = TimelineView(session)
    qtbot.addWidget(view)
    view.resize(1400, 520)
    view.show()
    qtbot.waitExposed(view)
    return view


def widget_x(view: TimelineView, t_s: float, row: float) -> tuple[int, int]:
    p = view.mapFromScene(view.view_box.mapViewToScene(QPointF(t_s, row)))
    return p.x(), p.y()


def widget_time(view: TimelineView, x: float, y: int) -> float:
    return float(view.view_box.mapSceneToView(view.mapToScene(QPoint(int(x), y))).x())


def waveform_extents(view: TimelineView, row: int, t0: float, t1: float) -> dict[int, int]:
    """Per widget column between times t0 and t1: how many pixel rows of the lane's block the
    waveform covers (what changes when waveforms are switched off)."""
    with_wave = pixels(view.grab().toImage())
    view.show_waveforms = False
    words_only = pixels(view.grab().toImage())
    view.show_waveforms = True
    x0, top = widget_x(view, t0, row + (1 - LANE_FILL) / 2)
    x1, bottom = widget_x(view, t1, row + (1 + LANE_FILL) / 2)
    changed = np.any(with_wave[top : bottom + 1] != words_only[top : bottom + 1], axis=2)
    extents = {}
    for x in range(x0 + 2, x1 - 1):
        hit = np.flatnonzero(changed[:, x])
        extents[x] = int(hit[-1] - hit[0] + 1) if len(hit) else 0
    return extents


needs_espeak = pytest.mark.skipif(available_engine() is None, reason="needs eSpeak NG")


def drawn_and_expected(
    view: TimelineView, session: Session, clip_id: str
) -> tuple[np.ndarray, np.ndarray, float]:
    """Per pixel column under the clip: the waveform's height as drawn, and as the audio's
    min-to-max under that column says it should be (at least the one-pixel line); and the
    shape's half height at full scale, in pixels."""
    speech = session.speech
    assert speech is not None
    audio = speech.results[clip_id]
    assert audio.sample_rate > 0 and len(audio.samples)
    clip = session.schedule.clip_ranges[clip_id]
    row = view.lane_of("ann/speech")
    extents = waveform_extents(view, row, clip.start_s, clip.end_s)
    _, top = widget_x(view, 0, row + (1 - LANE_FILL) / 2)
    _, bottom = widget_x(view, 0, row + (1 + LANE_FILL) / 2)
    half_px = (bottom - top) / 2 - 1
    samples = audio.samples.astype(float) / 32768.0
    drawn, expected = [], []
    for x, extent in extents.items():
        # The audio under this column (its first sample at the clip's start).
        a = (widget_time(view, x, top) - clip.start_s) * audio.sample_rate
        b = (widget_time(view, x + 1, top) - clip.start_s) * audio.sample_rate
        under = samples[max(0, int(a)) : max(1, int(b) + 1)]
        if len(under):
            drawn.append(extent)
            expected.append(max(1.0, (under.max() - under.min()) * half_px))
    return np.array(drawn), np.array(expected), half_px


@needs_espeak
def test_the_waveform_follows_the_audio_loud_and_silent(qtbot: QtBot) -> None:
    session = Session(speech_project())
    view = open_view(qtbot, session)
    view.view_box.setXRange(0.0, session.schedule.clip_ranges["s1"].end_s + 0.3, padding=0)
    drawn_px, expected_px, half_px = drawn_and_expected(view, session, "s1")
    # The line has loud stretches and silent ones (the break is 0.9 s).
    loud, silent = expected_px > 0.4 * 2 * half_px, expected_px == 1.0
    assert loud.sum() > 10 and silent.sum() > 40
    assert drawn_px[loud].min() > 0.3 * 2 * half_px  # tall where the audio is loud
    # A flat line in silence (a word's text drawn over it may hide a column or two).
    assert drawn_px[silent].max() <= 2 and np.mean(drawn_px[silent] == 1) > 0.8
    # Column by column the height follows the audio's min-to-max (to a pixel or two).
    assert np.mean(np.abs(drawn_px - expected_px) <= 2.5) > 0.9
    assert np.corrcoef(drawn_px, expected_px)[0, 1] > 0.95


@needs_espeak
def test_the_waveform_moves_with_its_clip_and_is_built_once(qtbot: QtBot) -> None:
    session = Session(speech_project())
    view = open_view(qtbot, session)
    session.changed.connect(lambda _c: view.rebuild())
    was = session.schedule.clip_ranges["s1"]
    view.view_box.setXRange(0.0, was.end_s + 1.5, padding=0)
    envelope = view.waveforms()["s1"]
    view.start_drag("s1", "move")
    view.update_drag(1.0)
    assert view.finish_drag()
    now = session.schedule.clip_ranges["s1"]
    assert now.start_s == pytest.approx(was.start_s + 1.0)
    # At its new place the waveform follows the audio; where the clip began, none is left.
    drawn_px, expected_px, _ = drawn_and_expected(view, session, "s1")
    assert np.corrcoef(drawn_px, expected_px)[0, 1] > 0.95
    row = view.lane_of("ann/speech")
    assert not any(waveform_extents(view, row, was.start_s, now.start_s).values())
    # The audio did not change: the same envelope, not built again after the edit.
    assert view.waveforms()["s1"] is envelope


def test_without_a_speech_engine_the_lane_shows_words_only(
    qtbot: QtBot, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("STUDIO_TTS", "none")
    session = Session(speech_project())
    view = open_view(qtbot, session)
    assert view.waveforms() == {}
    clip = session.schedule.clip_ranges["s1"]
    view.view_box.setXRange(0.0, clip.end_s + 0.3, padding=0)
    row = view.lane_of("ann/speech")
    assert not any(waveform_extents(view, row, clip.start_s, clip.end_s).values())
    # The words are still there (estimated), drawn in the block.
    words = view.items[row].content.spans[0].words
    assert [w[0] for w in words][:2] == ["Hello", "there,"]
    image = pixels(view.grab().toImage())
    x0, top = widget_x(view, clip.start_s, row + (1 - LANE_FILL) / 2)
    x1, bottom = widget_x(view, clip.end_s, row + (1 + LANE_FILL) / 2)
    block = image[top + 2 : bottom - 1, x0 + 2 : x1 - 2, :3].sum(axis=2)
    assert (block < 200).sum() > 100  # dark text pixels on the light block


@pytest.mark.parametrize("column_s", [1e-5, 3e-4, 0.002, 0.01, 0.2, 2.0])
def test_the_envelope_gives_each_columns_min_and_max(column_s: float) -> None:
    rate = 22050
    t = np.arange(rate * 3) / rate
    # A tone that swells over the first second, then silence, then a loud burst.
    signal = np.sin(2 * np.pi * 220 * t) * np.where(t < 1, t, 0.0)
    signal[(t > 2.0) & (t < 2.5)] = 0.9 * np.sign(np.sin(2 * np.pi * 50 * t[(t > 2.0) & (t < 2.5)]))
    samples = (signal * 30000).astype(np.int16)
    envelope = WaveformEnvelope(samples, rate)
    n = min(2000, int(3.4 / column_s))
    first_s = -0.2 if column_s > 1e-3 else 0.9
    has, lo, hi = envelope.columns(first_s, column_s, n)
    assert len(has) == len(lo) == len(hi) > 0
    for k, col in enumerate(has.tolist()):
        a = (first_s + col * column_s) * rate
        b = (first_s + (col + 1) * column_s) * rate
        # Blocks (at most an eighth of a column) may shift a column's stretch of samples.
        slack = int(column_s * rate / 8) + 1 if column_s * rate >= 8 * BASE_BLOCK else 0
        start, end = max(0, int(a)), int(b)
        inner = samples[start : max(end - slack, start + 1)] / 32768.0
        outer = samples[max(0, start - slack) : end + 1] / 32768.0
        assert outer.min() - 1e-6 <= lo[k] <= inner.min() + 1e-6
        assert inner.max() - 1e-6 <= hi[k] <= outer.max() + 1e-6
    # Columns wholly before or after the audio have none.
    before = envelope.columns(-10.0, column_s, 3)
    assert len(before[0]) == 0

"""Trims on the timeline as video and animation editors do them (issue 18, point 5), driven
with the mouse on the real TimelineView: a start trim cuts into the clip (its in-point), a
loop's end shows and snaps to its pass boundaries, Alt+drag changes the pace, Ctrl+drag does
not snap, a press on an edge under the playhead takes the edge, every refusal says why, and a
trim that makes two clips clash counts among the status bar's warnings."""

from __future__ import annotations

import numpy as np
import pytest
from PySide6.QtCore import QEvent, QPointF, Qt
from PySide6.QtGui import QMouseEvent
from PySide6.QtTest import QTest
from PySide6.QtWidgets import QApplication, QLabel
from pytestqt.qtbot import QtBot

from studio.core.time import TimeExpr
from studio.engine.evaluate import Evaluator
from studio.formats.eml.writer import to_bytes
from studio.model.content import AnimationContent, CameraShotContent
from studio.model.markup import Markup
from studio.model.project import Character, Clip, Project, character_tracks
from studio.timeline.view import TimelineView
from studio.ui.session import Session

pytestmark = pytest.mark.gui

NONE = Qt.KeyboardModifier.NoModifier
ALT = Qt.KeyboardModifier.AltModifier
CTRL = Qt.KeyboardModifier.ControlModifier
WALK_PASS_S = 1.1  # the library walk's one pass
MOVE_INTERVAL_MS = 12


def _project() -> Project:
    """John walks three passes from 1 s (c1) and waves once from 1.5 s (c2); a shot (cam1)."""
    p = Project(title="Trims")
    p.insert_character(0, Character("john", "John"), character_tracks("john"))
    walk = Clip("c1", TimeExpr.at(1.0), AnimationContent("walk"), WALK_PASS_S, 3)
    wave = Clip("c2", TimeExpr.at(1.5), AnimationContent("wave"), 1.5)
    p.track("john/lower_body").clips.append(walk)
    p.track("john/right_arm").clips.append(wave)
    p.track("camera").clips.append(Clip("cam1", TimeExpr.at(0.0), CameraShotContent("john"), 4.0))
    return p


def _view(qtbot: QtBot, project: Project) -> tuple[TimelineView, list[str]]:
    session = Session(project)
    view = TimelineView(session)
    session.changed.connect(lambda _c: view.rebuild())
    qtbot.addWidget(view)
    view.resize(1000, 560)
    view.show()
    qtbot.waitExposed(view)
    view.view_box.setXRange(0.0, 6.0, padding=0)
    QApplication.processEvents()
    messages: list[str] = []
    view.message.connect(messages.append)
    return view, messages


def _px(view: TimelineView, t_s: float, row: float) -> QPointF:
    """Where time `t_s` on lane row `row` (rows, fractional) is in the view's viewport."""
    scene = view.view_box.mapViewToScene(QPointF(t_s, row))
    return QPointF(view.mapFromScene(scene))


def _send(
    view: TimelineView,
    kind: QEvent.Type,
    at: QPointF,
    button: Qt.MouseButton,
    buttons: Qt.MouseButton,
    mods: Qt.KeyboardModifier,
) -> None:
    global_at = QPointF(view.viewport().mapToGlobal(at.toPoint()))
    QApplication.sendEvent(view.viewport(), QMouseEvent(kind, at, global_at, button, buttons, mods))
    # pyqtgraph's scene takes at most 100 moves a second (mouseRateLimit), as a hand makes.
    QTest.qWait(MOVE_INTERVAL_MS)


def mouse_drag(
    view: TimelineView,
    track: str,
    from_s: float,
    to_s: float,
    mods: Qt.KeyboardModifier = NONE,
    check: object = None,
) -> None:
    """Hover, press at `from_s` on `track`'s lane, move in steps, release at `to_s`, as a hand
    on the mouse does; `check()` runs before the release (the drag is live then)."""
    row = view.lane_of(track) + 0.5
    left, no = Qt.MouseButton.LeftButton, Qt.MouseButton.NoButton
    a = _px(view, from_s, row)
    _send(view, QEvent.Type.MouseMove, a, no, no, mods)
    _send(view, QEvent.Type.MouseButtonPress, a, left, left, mods)
    for k in range(1, 7):
        at = _px(view, from_s + (to_s - from_s) * k / 6, row)
        _send(view, QEvent.Type.MouseMove, at, no, left, mods)
    if callable(check):
        check()
    _send(view, QEvent.Type.MouseButtonRelease, _px(view, to_s, row), left, no, mods)
    QApplication.processEvents()


def _span(view: TimelineView, clip_id: str) -> tuple[float, float]:
    r = view.session.schedule.clip_ranges[clip_id]
    return r.start_s, r.end_s


def test_trimming_a_start_cuts_into_the_clip_and_keeps_its_passes(qtbot: QtBot) -> None:
    view, messages = _view(qtbot, _project())
    session = view.session
    before = Evaluator(session.project).pose("john", 2.9).rotations
    mouse_drag(view, "john/lower_body", 1.0, 1.4, CTRL)  # Ctrl: exactly where the hand goes
    walk = session.project.clip("c1")
    assert _span(view, "c1") == (pytest.approx(1.4, abs=0.02), pytest.approx(4.3))  # end stays
    assert walk.duration_s == pytest.approx(WALK_PASS_S) and walk.loops == 3  # passes as they were
    assert walk.offset_s == pytest.approx(0.4, abs=0.02)
    assert isinstance(walk.content, AnimationContent) and walk.content.speed == 1.0
    assert "into its motion" in messages[-1]
    # The second pass plays as it did: the legs (every joint but the root) are where they were.
    after = Evaluator(session.project).pose("john", 2.9).rotations
    np.testing.assert_allclose(after[0, 1:], before[0, 1:], atol=1e-9)
    assert session.stack.count() == 1
    # The block's dashed pass lines stay where the passes end (2.1 s and 3.2 s), not spread evenly.
    row = view.lane_of("john/lower_body")
    span = next(s for s in view.items[row].content.spans if s.clip_id == "c1")
    lines = [span.start_s + (k - span.cut_passes) * WALK_PASS_S for k in (1, 2)]
    assert lines == [pytest.approx(2.1, abs=0.02), pytest.approx(3.2, abs=0.02)]
    session.stack.undo()
    assert session.project.clip("c1").offset_s == 0.0 and _span(view, "c1")[0] == 1.0


def test_a_start_cut_past_a_whole_pass_drops_that_pass(qtbot: QtBot) -> None:
    view, _ = _view(qtbot, _project())
    mouse_drag(view, "john/lower_body", 1.0, 2.6, CTRL)
    walk = view.session.project.clip("c1")
    assert walk.loops == 2 and walk.offset_s == pytest.approx(0.5, abs=0.02)
    assert _span(view, "c1")[1] == pytest.approx(4.3)


def test_extending_a_cut_start_stops_at_the_first_frame_and_says_so(qtbot: QtBot) -> None:
    view, messages = _view(qtbot, _project())
    session = view.session
    mouse_drag(view, "john/lower_body", 1.0, 1.5, CTRL)
    assert session.project.clip("c1").offset_s > 0.4
    seen: list[float] = []
    mouse_drag(
        view,
        "john/lower_body",
        1.5,
        0.3,
        CTRL,
        check=lambda: seen.append(view.ghost.rects[0].left()),
    )
    assert seen == [pytest.approx(1.0)]  # the ghost stops at the first frame
    assert session.project.clip("c1").offset_s == 0.0 and _span(view, "c1")[0] == 1.0
    assert "cannot start earlier" in messages[-1]
    undo_steps = session.stack.count()
    mouse_drag(view, "john/lower_body", 1.0, 0.5, CTRL)  # again: nothing left to uncover
    assert session.stack.count() == undo_steps and _span(view, "c1")[0] == 1.0
    assert "already starts at its first frame" in messages[-1]


def test_a_loop_end_shows_its_pass_boundaries_and_snaps_to_them(qtbot: QtBot) -> None:
    view, messages = _view(qtbot, _project())
    session = view.session
    before = to_bytes(session.project)
    live: dict[str, object] = {}

    def look() -> None:
        live["ticks"] = view.pass_ticks
        live["ghost_end"] = view.ghost.rects[0].right()

    # Less than half a pass short: the ghost's end stays on the boundary, the ticks show
    # where the passes end, and the release says why nothing changed.
    mouse_drag(view, "john/lower_body", 4.3, 4.3 - 0.4, check=look)
    assert live["ticks"] == [pytest.approx(2.1), pytest.approx(3.2), pytest.approx(4.3)]
    assert live["ghost_end"] == pytest.approx(4.3)
    assert to_bytes(session.project) == before
    assert "keeps its 3 passes" in messages[-1] and "half a pass" in messages[-1]
    # More than half a pass: one pass less, the ghost on the boundary before.
    mouse_drag(view, "john/lower_body", 4.3, 4.3 - 0.7, check=look)
    assert live["ghost_end"] == pytest.approx(3.2)
    assert session.project.clip("c1").loops == 2 and _span(view, "c1")[1] == pytest.approx(3.2)
    assert messages[-1] == "walk now loops 2 times"
    assert not view.pass_ticks  # gone with the ghost


def test_alt_drag_on_an_edge_changes_the_pace_instead_of_cutting(qtbot: QtBot) -> None:
    view, messages = _view(qtbot, _project())
    session = view.session
    old = Evaluator(session.project)
    mouse_drag(view, "john/right_arm", 3.0, 4.5, ALT | CTRL)  # the wave, 1.5 s -> 3 s
    wave = session.project.clip("c2")
    assert isinstance(wave.content, AnimationContent)
    assert wave.content.speed == pytest.approx(0.5, abs=0.01)
    assert wave.duration_s == pytest.approx(3.0, abs=0.02) and wave.offset_s == 0.0
    assert _span(view, "c2")[0] == pytest.approx(1.5)
    assert "50% of its natural pace" in messages[-1]
    # Half as fast: at the new clip's middle the arm is where it was at the old one's middle.
    new = Evaluator(session.project)
    (plan,) = [p for p in old.plans["john"].clips if p.clip_id == "c2"]
    arm = plan.columns  # the joints the wave drives (over the walk's arm swing)
    mid_new, mid_old = 1.5 + wave.duration_s / 2, 2.25
    np.testing.assert_allclose(
        new.pose("john", mid_new).rotations[0, arm],
        old.pose("john", mid_old).rotations[0, arm],
        atol=2e-3,
    )
    # On a shot there is no pace: refused, with the reason.
    steps = session.stack.count()
    mouse_drag(view, "camera", 4.0, 3.0, ALT)
    assert session.stack.count() == steps and "no pace" in messages[-1]


def test_ctrl_drag_does_not_snap_a_trim(qtbot: QtBot) -> None:
    """The wave's end, dragged to just short of the walk's second pass boundary (3.2 s, a clip
    edge elsewhere on the timeline is not one; the playhead at 3.2 s is): it snaps there, and
    with Ctrl it goes where the hand goes."""
    view, _ = _view(qtbot, _project())
    view.set_playhead(3.2)
    pixel_s = view.view_box.viewPixelSize()[0]
    near = 3.2 - 3 * pixel_s
    mouse_drag(view, "john/right_arm", 3.0, near)
    assert _span(view, "c2")[1] == pytest.approx(3.2, abs=1e-6)
    view.session.stack.undo()
    mouse_drag(view, "john/right_arm", 3.0, near, CTRL)
    assert _span(view, "c2")[1] == pytest.approx(near, abs=pixel_s)
    assert _span(view, "c2")[1] < 3.2 - pixel_s


def test_a_press_on_an_edge_under_the_playhead_takes_the_edge(qtbot: QtBot) -> None:
    view, _ = _view(qtbot, _project())
    view.set_playhead(3.0)  # exactly on the wave's end
    mouse_drag(view, "john/right_arm", 3.0, 2.5, CTRL)
    assert view.playhead.value() == pytest.approx(3.0)  # the playhead stayed
    assert _span(view, "c2")[1] == pytest.approx(2.5, abs=0.02)  # the edge was trimmed
    # Away from any edge the playhead is still dragged along its line.
    mouse_drag(view, "john/upper_body", 3.0, 3.6)
    assert view.playhead.value() == pytest.approx(3.6, abs=0.02)


def test_a_speech_clip_is_refused_with_its_reason(qtbot: QtBot) -> None:
    project = _project()
    speech = Clip("s1", TimeExpr.at(0.5), _speech_content("Hello there"))
    project.track("john/speech").clips.append(speech)
    view, messages = _view(qtbot, project)
    start, end = _span(view, "s1")
    mouse_drag(view, "john/speech", end, end - 0.2, CTRL)
    assert _span(view, "s1") == (start, end)
    assert "as long as its words" in messages[-1]


def _speech_content(text: str):  # type: ignore[no-untyped-def]
    from studio.model.content import SpeechContent

    return SpeechContent(Markup((text,)))


def test_a_trim_that_makes_clips_clash_counts_as_a_warning(qtbot: QtBot) -> None:
    """Two walks on John's legs, the second from 4.5 s: stretching the first one's end into it
    makes a registration conflict, which the window's status bar counts among its warnings."""
    from PySide6.QtWidgets import QMessageBox

    from studio.ui.main_window import MainWindow

    class QuietWindow(MainWindow):
        def _ask_unsaved(self) -> QMessageBox.StandardButton:  # closing discards the edit
            return QMessageBox.StandardButton.Discard

    project = _project()
    project.track("john/lower_body").clips.append(
        Clip("c3", TimeExpr.at(5.0), AnimationContent("walk"), WALK_PASS_S)
    )
    window = QuietWindow(project)
    qtbot.addWidget(window)
    window.resize(1366, 768)
    window.show()
    qtbot.waitExposed(window)
    view = window.timeline
    view.view_box.setXRange(0.0, 7.0, padding=0)
    QApplication.processEvents()
    label = window.findChild(QLabel, "warningsLabel")
    assert label is not None
    before = len(window.warnings)
    mouse_drag(view, "john/lower_body", 4.3, 5.4)  # the loop's end: one pass more, to 5.4 s
    assert window.session.project.clip("c1").loops == 4
    assert len(window.warnings) == before + 1
    assert "c3" in window.warnings[-1] and label.text().startswith(f"⚠ {before + 1} warning")


def test_esc_ends_a_loop_drag_and_its_ticks(qtbot: QtBot) -> None:
    view, _ = _view(qtbot, _project())
    view.start_drag("c1", "end")
    view.update_drag(-0.4, NONE)
    assert view.pass_ticks == [pytest.approx(2.1), pytest.approx(3.2), pytest.approx(4.3)]
    QTest.keyClick(view, Qt.Key.Key_Escape)
    assert view.pass_ticks == [] and not view.ghost.rects
    assert view.session.stack.count() == 0

"""The timeline: lanes per track, drops from the library, drag to move and trim, undo/redo."""

from __future__ import annotations

from pathlib import Path

import pytest
from PySide6.QtCore import QMimeData, QPoint, QPointF, QRectF, Qt
from PySide6.QtGui import QDropEvent
from pytestqt.qtbot import QtBot

from studio.formats import eml
from studio.formats.eml.writer import to_bytes
from studio.model.project import Character, Project, character_tracks
from studio.timeline.view import ANIMATION_MIME, TimelineView
from studio.ui.session import Session

pytestmark = pytest.mark.gui

WALK_AND_WAVE = Path(__file__).resolve().parents[2] / "projects_example" / "walk_and_wave.eml"


def open_session(path: Path = WALK_AND_WAVE) -> Session:
    result = eml.read(path)
    return Session(result.project, path, result.library)


@pytest.fixture
def view(qtbot: QtBot) -> TimelineView:
    session = open_session()
    v = TimelineView(session)
    session.changed.connect(lambda _c: v.rebuild())
    qtbot.addWidget(v)
    v.resize(900, 500)
    v.show()
    return v


def test_one_lane_per_track_grouped_per_character(view: TimelineView) -> None:
    labels = [lane.label.strip() for lane in view.lanes]
    assert labels[0] == "▾ John"
    assert labels[1:7] == [
        "whole body",
        "lower body",
        "upper body",
        "left arm",
        "right arm",
        "head",
    ]
    assert labels[7:11] == ["speech", "viseme", "expression", "gesture"]
    assert labels[-3:] == ["camera", "light", "music"]
    assert [s.clip_id for s in view.items[view.lane_of("john/lower_body")].content.spans] == ["c1"]
    assert view.lane_axis.tickStrings([2.5], 1, 1) == ["    lower body"]


def test_dropping_an_animation_puts_it_on_its_channel(view: TimelineView) -> None:
    session = view.session
    clip_id = view.drop_animation("nod", view.lane_of("john/lower_body"), 2.0)
    assert clip_id is not None
    track, _ = session.project.find_clip(clip_id)
    assert track.id == "john/head"  # nod moves the neck and head: the head channel
    assert session.schedule.clip_ranges[clip_id].start_s == pytest.approx(2.0)
    session.stack.undo()
    with pytest.raises(KeyError):
        session.project.clip(clip_id)


def test_dropping_on_a_lane_it_cannot_go_to_is_refused(view: TimelineView) -> None:
    messages: list[str] = []
    view.message.connect(messages.append)
    before = to_bytes(view.session.project)
    assert view.drop_animation("walk", view.lane_of("camera"), 1.0) is None
    assert to_bytes(view.session.project) == before
    assert "body lane" in messages[-1] and "camera" in messages[-1]


def test_a_real_drop_event_with_mime_data(view: TimelineView, qtbot: QtBot) -> None:
    lane = view.lane_of("john/right_arm")
    pos = view.mapFromScene(view.view_box.mapViewToScene(QPointF(3.0, lane + 0.5)))
    mime = QMimeData()
    mime.setData(ANIMATION_MIME, b"wave")
    event = QDropEvent(
        QPointF(pos),
        Qt.DropAction.CopyAction,
        mime,
        Qt.MouseButton.LeftButton,
        Qt.KeyboardModifier.NoModifier,
    )
    view.dropEvent(event)
    project = view.session.project
    (new,) = [c for c in project.track("john/right_arm").clips if c.id != "c2"]
    assert new.name == "wave"
    assert view.session.schedule.clip_ranges[new.id].start_s == pytest.approx(3.0, abs=0.05)
    _ = QPoint


def test_moving_a_clip_moves_what_its_relations_tie_to_it(view: TimelineView) -> None:
    session = view.session
    before = to_bytes(session.project)
    start_c1 = session.schedule.clip_ranges["c1"].start_s
    view.start_drag("c1", "move")
    view.update_drag(0.5)
    assert view.ghost.rects and view.ghost.rects[0].left() == pytest.approx(start_c1 + 0.5)
    assert view.finish_drag(Qt.KeyboardModifier.NoModifier)
    assert session.stack.count() == 1  # one command for the whole drag
    assert session.schedule.clip_ranges["c1"].start_s == pytest.approx(start_c1 + 0.5)
    # c2 is "during" c1: it stays inside.
    c1, c2 = session.schedule.clip_ranges["c1"], session.schedule.clip_ranges["c2"]
    assert c1.start_s < c2.start_s and c2.end_s < c1.end_s
    moved = to_bytes(session.project)
    session.stack.undo()
    assert to_bytes(session.project) == before
    session.stack.redo()
    assert to_bytes(session.project) == moved


def test_trimming_an_edge_resizes_and_undoes(view: TimelineView) -> None:
    session = view.session
    before = to_bytes(session.project)
    old = session.project.clip("cam1").duration_s
    assert old is not None
    view.start_drag("cam1", "end")
    view.update_drag(-0.8)
    assert view.finish_drag(Qt.KeyboardModifier.ControlModifier)  # Ctrl: no snapping
    assert session.project.clip("cam1").duration_s == pytest.approx(old - 0.8)
    session.stack.undo()
    assert to_bytes(session.project) == before


def test_dragging_the_end_of_a_loop_changes_the_loop_count(view: TimelineView) -> None:
    session = view.session
    clip = session.project.clip("c2")
    assert clip.loops == 2 and clip.duration_s is not None
    view.start_drag("c2", "end")
    view.update_drag(clip.duration_s)
    assert view.finish_drag(Qt.KeyboardModifier.ControlModifier)
    assert session.project.clip("c2").loops == 3


def test_delete_removes_the_selection_in_one_step(view: TimelineView) -> None:
    session = view.session
    view.select(["c2", "cam1"])
    assert view.delete_selection()
    assert {c.id for _, c in session.project.clips()} == {"c1"}
    session.stack.undo()
    assert {c.id for _, c in session.project.clips()} == {"c1", "c2", "cam1"}


def test_conflicts_show_with_the_joints(qtbot: QtBot) -> None:
    p = Project(title="Conflict")
    p.insert_character(0, Character("john", "John"), character_tracks("john"))
    session = Session(p)
    v = TimelineView(session)
    qtbot.addWidget(v)
    session.changed.connect(lambda _c: v.rebuild())
    a = v.drop_animation("wave", v.lane_of("john/right_arm"), 0.0)
    b = v.drop_animation("point", v.lane_of("john/right_arm"), 0.2)
    assert a and b
    assert "r_shoulder" in v.clip_tooltip(a) and b in v.clip_tooltip(a)
    assert a in v.items[v.lane_of("john/right_arm")].conflicts


def test_repaint_draws_clips(view: TimelineView) -> None:
    image = view.grab().toImage()
    assert image.width() > 0


class FakeDrag:
    """What LaneItem.mouseDragEvent reads of pyqtgraph's MouseDragEvent (view coordinates)."""

    def __init__(
        self,
        down: QPointF,
        pos: QPointF,
        mods: Qt.KeyboardModifier = Qt.KeyboardModifier.NoModifier,
        start: bool = False,
        finish: bool = False,
    ) -> None:
        self._down, self._pos, self._mods = down, pos, mods
        self._start, self._finish = start, finish
        self.accepted = False

    def button(self) -> Qt.MouseButton:
        return Qt.MouseButton.LeftButton

    def buttonDownPos(self) -> QPointF:
        return self._down

    def pos(self) -> QPointF:
        return self._pos

    def modifiers(self) -> Qt.KeyboardModifier:
        return self._mods

    def isStart(self) -> bool:
        return self._start

    def isFinish(self) -> bool:
        return self._finish

    def accept(self) -> None:
        self.accepted = True

    def ignore(self) -> None:
        self.accepted = False


def drag(item: object, a: QPointF, b: QPointF, mods: Qt.KeyboardModifier) -> list[FakeDrag]:
    """Press at `a`, move half way, release at `b`: the events the item got."""
    mid = (a + b) / 2
    events = [
        FakeDrag(a, a, mods, start=True),
        FakeDrag(a, mid, mods),
        FakeDrag(a, b, mods, finish=True),
    ]
    for ev in events:
        item.mouseDragEvent(ev)  # type: ignore[attr-defined]
    return events


def test_shift_drag_on_empty_space_selects_with_a_rubber_band(view: TimelineView) -> None:
    session = view.session
    empty = view.items[view.lane_of("john/upper_body")]
    a = QPointF(0.5, empty.row + 0.5)
    # A plain drag on empty space is left to the view box (it pans).
    plain = FakeDrag(a, a, start=True)
    empty.mouseDragEvent(plain)
    assert not plain.accepted and not view.band.isVisible()
    # Shift: a band from upper body down into the right arm's lane takes c2, not c1 above.
    shift = Qt.KeyboardModifier.ShiftModifier
    b = QPointF(1.2, view.lane_of("john/right_arm") + 0.5)
    empty.mouseDragEvent(FakeDrag(a, a, shift, start=True))
    empty.mouseDragEvent(FakeDrag(a, b, shift))
    assert view.band.isVisible() and view.band.rect() == QRectF(a, b)  # view coordinates
    assert view.band.pen().isCosmetic()
    empty.mouseDragEvent(FakeDrag(a, b, shift, finish=True))
    assert not view.band.isVisible()
    assert session.selection == {"c2"} and view.selection == {"c2"}
    # Ctrl+Shift adds: a band up into the lower body's lane takes c1 as well.
    ctrl_shift = Qt.KeyboardModifier.ShiftModifier | Qt.KeyboardModifier.ControlModifier
    drag(empty, a, QPointF(0.8, view.lane_of("john/lower_body") + 0.5), ctrl_shift)
    assert session.selection == {"c1", "c2"}
    # Shift alone replaces.
    drag(empty, a, QPointF(0.8, view.lane_of("john/lower_body") + 0.5), shift)
    assert session.selection == {"c1"}
    assert session.stack.count() == 0  # selecting is not an edit


def test_dragging_an_expression_key_moves_it_in_time_and_weight(view: TimelineView) -> None:
    session = view.session
    before = to_bytes(session.project)
    item = view.items[view.lane_of("john/expression")]
    (key,) = item.content.keys
    assert (key.index, key.t, key.weight) == (0, pytest.approx(1.0), pytest.approx(0.6))
    a = QPointF(key.t, item.weight_y(key.weight))
    b = QPointF(key.t + 0.5, item.weight_y(0.9))
    item.mouseDragEvent(FakeDrag(a, a, start=True))
    item.mouseDragEvent(FakeDrag(a, (a + b) / 2))
    assert item.key_preview == (0, pytest.approx(1.25), pytest.approx(0.75))  # live on the lane
    assert to_bytes(session.project) == before  # nothing changed yet
    item.mouseDragEvent(FakeDrag(a, b, finish=True))  # the release: one command
    assert session.stack.count() == 1
    moved_key = session.project.track("john/expression").keys[0]
    assert moved_key.time.offset_s == pytest.approx(1.5)
    assert moved_key.weight == pytest.approx(0.9)
    assert session.schedule.key_times[("john/expression", 0)] == pytest.approx(1.5)
    assert view.items[view.lane_of("john/expression")].key_preview is None
    moved = to_bytes(session.project)
    session.stack.undo()
    assert to_bytes(session.project) == before
    session.stack.redo()
    assert to_bytes(session.project) == moved
    # A drag only across is a MoveKey alone, the weight untouched.
    view.start_key_drag("john/expression", 0)
    view.update_key_drag(-0.25)
    assert view.finish_key_drag()
    key_now = session.project.track("john/expression").keys[0]
    assert key_now.time.offset_s == pytest.approx(1.25) and key_now.weight == pytest.approx(0.9)
    assert session.stack.undoText().startswith("Move key 0")


def test_collapsing_character_lanes_from_the_view_menu(qtbot: QtBot) -> None:
    from studio.ui.main_window import MainWindow
    from tests.conftest import EXAMPLES

    window = MainWindow(eml.read(EXAMPLES / "walk_and_wave.eml").project)
    qtbot.addWidget(window)
    rows = len(window.timeline.lanes)
    window.collapse_action.setChecked(True)
    assert len(window.timeline.lanes) < rows and window.timeline.collapsed == {"john"}
    window.collapse_action.setChecked(False)
    assert len(window.timeline.lanes) == rows

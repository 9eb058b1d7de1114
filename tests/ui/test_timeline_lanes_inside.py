"""Each lane keeps what it draws inside its own row: viseme and expression curves, their keys'
dots and their names never reach the neighbouring lanes; the director's key, fill and back
lights each get a row of a lane's height, with their names; and dragging a clip from the
library over a lane that refuses it shows "can't drop here" and says why, before the drop."""

from __future__ import annotations

import os

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")

from pathlib import Path

import numpy as np
import pytest
from PySide6.QtCore import QMimeData, QPointF, Qt
from PySide6.QtGui import QDragEnterEvent, QDragMoveEvent, QImage
from pytestqt.qtbot import QtBot

from studio.core.time import TimeExpr
from studio.director.director import direct
from studio.director.music import builtin_pieces
from studio.formats import eml
from studio.model.content import LightContent
from studio.model.kinds import LightRole
from studio.model.project import Clip
from studio.model.schedule import resolve
from studio.timeline.items import LANE_FILL
from studio.timeline.lane_edits import key_drag_command
from studio.timeline.lanes import lane_content, layout_lanes, track_stack
from studio.timeline.view import TimelineView
from studio.ui.library_dock import animation_mime, music_mime
from studio.ui.main_window import MainWindow
from studio.ui.session import Session

pytestmark = pytest.mark.gui

EXAMPLES = Path(__file__).resolve().parents[2] / "projects_example"
DIALOGUE = EXAMPLES / "dialogue.eml"
HELLO = EXAMPLES / "hello_world.eml"


def pixels(image: QImage) -> np.ndarray:
    """The image as rows × columns of 0xAARRGGBB."""
    image = image.convertToFormat(QImage.Format.Format_ARGB32)
    data = np.frombuffer(image.constBits(), np.uint32, image.sizeInBytes() // 4)
    return data.reshape(image.height(), image.bytesPerLine() // 4)[:, : image.width()].copy()


def row_pixels(view: TimelineView, row: float) -> float:
    """Where lane row `row` (view coordinates) falls in the view's viewport (pixels down)."""
    return float(view.mapFromScene(view.view_box.mapViewToScene(QPointF(0.0, row))).y())


def only_lane(view: TimelineView, row: int) -> np.ndarray:
    """The viewport's pixels with nothing shown but lane `row`'s item, blanked (to the
    background) outside the lanes' area (the ruler, the lane names)."""
    for item in view.view_box.childGroup.childItems():
        item.setVisible(item is view.items[row])
    view.viewport().repaint()
    image = pixels(view.viewport().grab().toImage())
    box = view.mapFromScene(view.view_box.sceneBoundingRect()).boundingRect()
    inside = np.full(image.shape, int(view.colours.background.rgba()), np.uint32)
    tick_px = 8  # the axes' ticks reach a few pixels into the lanes' area
    rows = slice(box.top() + tick_px, box.bottom() - 1)
    columns = slice(box.left() + tick_px, box.right() - 1)
    inside[rows, columns] = image[rows, columns]
    return inside


def spill_rows(view: TimelineView, row: int) -> list[int]:
    """The pixel rows outside lane `row` (more than a pixel beyond it) that it painted on."""
    image = only_lane(view, row)
    background = int(view.colours.background.rgba())
    painted = np.flatnonzero((image != background).any(axis=1))
    top, bottom = row_pixels(view, row), row_pixels(view, row + 1)
    return [int(y) for y in painted if y < top - 1 or y > bottom + 1]


@pytest.fixture
def dialogue(qtbot: QtBot) -> TimelineView:
    result = eml.read(DIALOGUE)
    session = Session(result.project, DIALOGUE, result.library)
    view = TimelineView(session)
    session.changed.connect(lambda _c: view.rebuild())
    qtbot.addWidget(view)
    view.resize(1100, 320)  # more lanes than fit: each at its least height
    view.show()
    qtbot.waitExposed(view)
    return view


KEY_LANES = ("mary/viseme", "mary/expression", "john/viseme", "john/expression")


def test_key_curves_and_their_names_stay_in_their_lane(dialogue: TimelineView) -> None:
    spilt = {}
    for track in KEY_LANES:
        row = dialogue.lane_of(track)
        dialogue.scroll_to_row(row - 3)
        lane_px = row_pixels(dialogue, row + 1) - row_pixels(dialogue, row)
        assert lane_px < dialogue.fontMetrics().height() + 6  # the least (default) height
        spilt[track] = spill_rows(dialogue, row)
    assert spilt == {track: [] for track in KEY_LANES}  # no name reaches the lane above


def test_a_key_dragged_to_full_weight_stays_at_the_top_of_its_lane(
    dialogue: TimelineView,
) -> None:
    # Every curve's first key at weight 1 puts its name right at the top of the lane.
    session, row = dialogue.session, dialogue.lane_of("mary/viseme")
    firsts = {k.name: k.index for k in reversed(dialogue.items[row].content.keys)}
    for index in firsts.values():
        command = key_drag_command(session.project, "mary/viseme", index, 0.0, 1.0)
        assert command is None or session.push(command)
    item = dialogue.items[row]
    assert {k.weight for k in item.content.keys if k.index in firsts.values()} == {1.0}
    assert row <= item.weight_y(1.0) < item.weight_y(0.0) <= row + 1
    assert spill_rows(dialogue, row) == []
    # and what it paints still shows inside: the curves are there
    image = only_lane(dialogue, row)
    top, bottom = round(row_pixels(dialogue, row)), round(row_pixels(dialogue, row + 1))
    background = int(dialogue.colours.background.rgba())
    assert (image[top:bottom] != background).sum() > 200


def test_a_track_takes_as_many_rows_as_its_clips_stack() -> None:
    # The layout counts a track's rows without stacking each clip: the counts must agree.
    rng = np.random.default_rng(7)
    for n in (2, 5, 40):
        project = eml.read(HELLO).project
        track = project.track("light")
        track.clips[:] = [
            Clip(
                f"l{k}",
                TimeExpr.at(float(rng.integers(0, 8))),
                LightContent(LightRole.KEY),
                float(d),
            )
            for k, d in enumerate(rng.integers(1, 4, n))
        ]
        schedule = resolve(project)
        content = lane_content(project, schedule, track)
        rows = [
            lane for lane in layout_lanes(project, schedule=schedule) if lane.track_id == "light"
        ]
        assert len(rows) == content.levels == track_stack(schedule, track)


def block_runs(column: np.ndarray, fill: int) -> list[int]:
    """The lengths of the runs of `fill` down one pixel column."""
    runs, n = [], 0
    for value in [*column.tolist(), -1]:
        if value == fill:
            n += 1
        elif n:
            runs.append(n)
            n = 0
    return runs


def test_the_three_lights_each_read_at_a_lanes_height(qtbot: QtBot) -> None:
    result = eml.read(HELLO)
    session = Session(result.project, None, result.library)
    assert session.push(direct(session.project, session.schedule))
    view = TimelineView(session)
    qtbot.addWidget(view)
    view.resize(1100, 700)
    view.show()
    qtbot.waitExposed(view)
    rows = [i for i, lane in enumerate(view.lanes) if lane.track_id == "light"]
    assert len(rows) == 3 and rows == list(range(rows[0], rows[0] + 3))
    assert [view.lanes[r].label for r in rows] == ["light", "", ""]  # named once
    role_of = {
        c.id: c.content.role
        for c in session.project.track("light").clips
        if isinstance(c.content, LightContent)
    }
    t = session.schedule.duration_s / 2
    picked = [view.items[r].span_at(t, 1e-3, r + 0.5)[0] for r in rows]
    assert len({role_of[s.clip_id] for s in picked if s is not None}) == 3  # one row each
    # Drawn: at the middle of the scene, three blocks down the light rows, each at least 14 px
    # tall at the default lane height, each with its light's name written in it.
    for item in view.view_box.childGroup.childItems():
        item.setVisible(item in view.items)
    view.viewport().repaint()
    image = pixels(view.viewport().grab().toImage())
    x = round(view.mapFromScene(view.view_box.mapViewToScene(QPointF(t, 0.0))).x())
    top, bottom = round(row_pixels(view, rows[0])), round(row_pixels(view, rows[-1] + 1))
    fill = int(view.colours.block.rgba())
    edge_px = 2  # a block's outline, top and bottom
    heights = [n + edge_px for n in block_runs(image[top:bottom, x], fill)]
    assert len(heights) == 3 and min(heights) >= 14, heights
    assert LANE_FILL * (row_pixels(view, rows[0] + 1) - row_pixels(view, rows[0])) >= 14
    for r, span in zip(rows, picked, strict=True):
        assert span is not None
        a = round(view.mapFromScene(view.view_box.mapViewToScene(QPointF(span.start_s, r))).x())
        y0 = round(row_pixels(view, r))
        inside = y0 + np.flatnonzero(image[y0 : round(row_pixels(view, r + 1)), x] == fill)
        block = image[inside.min() : inside.max() + 1, a + 3 : a + 60]
        assert (block != fill).sum() > 40, f"no name written in row {r}"  # its letters


def drag_over(view: TimelineView, mime: QMimeData, row: int, t_s: float) -> QDragMoveEvent:
    at = view.mapFromScene(view.view_box.mapViewToScene(QPointF(t_s, row + 0.5)))
    move = QDragMoveEvent(
        QPointF(at),
        Qt.DropAction.CopyAction,
        mime,
        Qt.MouseButton.LeftButton,
        Qt.KeyboardModifier.NoModifier,
    )
    move.accept()  # so that only an explicit refusal leaves it ignored
    view.dragMoveEvent(move)
    return move


def test_dragging_over_a_refusing_lane_says_so_before_the_drop(qtbot: QtBot) -> None:
    result = eml.read(DIALOGUE)
    window = MainWindow(result.project, DIALOGUE, library=result.library)
    qtbot.addWidget(window)
    window.resize(1366, 768)
    window.show()
    window.empty_lanes_action.setChecked(True)  # the body lanes, empty in dialogue.eml
    view = window.timeline
    messages: list[str] = []
    view.message.connect(messages.append)
    walk = next(iter(window.session.library))
    mime = animation_mime([walk])
    enter = QDragEnterEvent(
        QPointF(10, 10),
        Qt.DropAction.CopyAction,
        mime,
        Qt.MouseButton.LeftButton,
        Qt.KeyboardModifier.NoModifier,
    )
    view.dragEnterEvent(enter)
    assert enter.isAccepted()  # the timeline takes animations: where, each move decides
    speech = view.lane_of("mary/speech")
    move = drag_over(view, mime, speech, 1.0)
    assert not move.isAccepted()  # the "can't drop here" cursor
    assert "body lane" in messages[-1] and "speech" in messages[-1]
    assert "body lane" in window.statusBar().currentMessage()
    body = view.lane_of("mary/whole_body")
    assert drag_over(view, mime, body, 1.0).isAccepted()
    assert "body lane" not in messages[-1]  # the refusal is no longer shown
    before = len(messages)
    drag_over(view, mime, body, 1.2)
    assert len(messages) == before  # one message per change, not per mouse move
    # music over a body lane: refused, with why
    piece = music_mime([builtin_pieces()[0].name])
    view.dragEnterEvent(
        QDragEnterEvent(
            QPointF(10, 10),
            Qt.DropAction.CopyAction,
            piece,
            Qt.MouseButton.LeftButton,
            Qt.KeyboardModifier.NoModifier,
        )
    )
    assert not drag_over(view, piece, body, 1.0).isAccepted()
    assert "music lane" in messages[-1]
    assert len(window.project.track("mary/whole_body").clips) == 0  # nothing was dropped


def test_relation_names_that_would_overlap_are_written_once(qtbot: QtBot) -> None:
    """A run of `meets` between a walk's passes: one name where they crowd, each where it fits."""
    from PySide6.QtCore import QPointF
    from PySide6.QtGui import QFont, QFontMetricsF

    from studio.timeline.overlays import label_places

    metrics = QFontMetricsF(QFont())
    crowded = [(QPointF(100 + 8 * k, 50), QPointF(104 + 8 * k, 50)) for k in range(5)]
    apart = [(QPointF(100 + 200 * k, 90), QPointF(104 + 200 * k, 90)) for k in range(3)]
    written = label_places(crowded + apart, ["meets"] * 8, metrics)
    assert [at.y() for at, _ in written] == [50, 90, 90, 90]

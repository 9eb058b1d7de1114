"""The library lists the music library; a piece dragged onto the music lane becomes a music
clip there at the drop time, as long as the piece (one undo step); elsewhere it is refused."""

from __future__ import annotations

import os

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")

from pathlib import Path

import pytest
from PySide6.QtCore import QPointF, Qt
from PySide6.QtGui import QDropEvent
from PySide6.QtWidgets import QTreeWidgetItem
from pytestqt.qtbot import QtBot

from studio.director.music import builtin_pieces
from studio.formats import eml
from studio.formats.eml.writer import to_bytes
from studio.model.content import MusicContent
from studio.model.kinds import Valence
from studio.timeline.view import MUSIC_MIME, TimelineView
from studio.ui.library_dock import KIND_ROLE, MUSIC, NAME_ROLE, LibraryPanel, music_mime
from studio.ui.session import Session

pytestmark = pytest.mark.gui

WALK_AND_WAVE = Path(__file__).resolve().parents[2] / "projects_example" / "walk_and_wave.eml"


@pytest.fixture
def session() -> Session:
    result = eml.read(WALK_AND_WAVE)
    return Session(result.project, WALK_AND_WAVE, result.library)


def music_leaves(panel: LibraryPanel) -> list[QTreeWidgetItem]:
    group = next(
        panel.tree.topLevelItem(i)
        for i in range(panel.tree.topLevelItemCount())
        if panel.tree.topLevelItem(i).text(0) == MUSIC  # type: ignore[union-attr]
    )
    assert group is not None
    return [group.child(i) for i in range(group.childCount())]  # type: ignore[misc]


def test_the_library_lists_the_music_and_drags_a_piece(session: Session, qtbot: QtBot) -> None:
    panel = LibraryPanel(session)
    qtbot.addWidget(panel)
    leaves = music_leaves(panel)
    assert [leaf.text(0) for leaf in leaves] == [p.name for p in builtin_pieces()]
    assert all(leaf.data(0, KIND_ROLE) == "music" for leaf in leaves)
    sad = next(leaf for leaf in leaves if "slow-minor" in leaf.text(0))
    assert "negative mood, 66 bpm, minor mode" in sad.toolTip(0)
    mime = panel.tree.mimeData([sad])
    assert bytes(mime.data(MUSIC_MIME).data()).decode() == sad.data(0, NAME_ROLE)
    panel.search.setText("fast")
    shown = [leaf.text(0) for leaf in leaves if not leaf.isHidden()]
    assert shown and all("fast" in name for name in shown)


def test_dropping_a_piece_on_the_music_lane_adds_it(session: Session, qtbot: QtBot) -> None:
    view = TimelineView(session)
    session.changed.connect(lambda _c: view.rebuild())
    qtbot.addWidget(view)
    view.resize(900, 500)
    view.show()
    piece = next(p for p in builtin_pieces() if p.valence is Valence.POSITIVE)
    before = to_bytes(session.project)
    lane = view.lane_of("music")
    pos = view.mapFromScene(view.view_box.mapViewToScene(QPointF(2.0, lane + 0.5)))
    mime = music_mime([piece.name])
    event = QDropEvent(
        QPointF(pos),
        Qt.DropAction.CopyAction,
        mime,
        Qt.MouseButton.LeftButton,
        Qt.KeyboardModifier.NoModifier,
    )
    view.dropEvent(event)
    (clip,) = [c for c in session.project.track("music").clips if c.name == piece.name]
    assert isinstance(clip.content, MusicContent) and clip.content.tempo_bpm == piece.tempo_bpm
    span = session.schedule.clip_ranges[clip.id]
    assert span.start_s == pytest.approx(2.0, abs=0.05)
    assert span.duration_s == pytest.approx(piece.duration_s)
    assert any(s.clip_id == clip.id for s in view.items[lane].content.spans)  # drawn
    session.stack.undo()
    assert to_bytes(session.project) == before


def test_music_dropped_elsewhere_is_refused(session: Session, qtbot: QtBot) -> None:
    view = TimelineView(session)
    qtbot.addWidget(view)
    messages: list[str] = []
    view.message.connect(messages.append)
    before = to_bytes(session.project)
    name = builtin_pieces()[0].name
    assert view.drop_music(name, view.lane_of("john/lower_body"), 1.0) is None
    assert "music lane" in messages[-1] and "lower body" in messages[-1]
    assert view.drop_music("no-such-piece", view.lane_of("music"), 1.0) is None
    assert "no music 'no-such-piece'" in messages[-1]
    assert to_bytes(session.project) == before

"""What an edge drag adds to the timeline: small ticks on the ghost where the dragged clip's
passes end (so a loop's end can be seen snapping to them), and a playhead that gives way at
clip edges, so that a press there trims the clip even where the playhead stands."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import pyqtgraph as pg
from PySide6.QtCore import QPointF, QRectF
from PySide6.QtGui import QColor, QPainter, QPainterPath, QPen
from PySide6.QtWidgets import QGraphicsPathItem, QStyleOptionGraphicsItem, QWidget

TICK_SHARE = 0.25
"""How far into the ghost's height a tick reaches, from its top and from its bottom."""


class PassTicks(QGraphicsPathItem):
    """Ticks at pass boundaries on the ghost of a dragged clip, in view coordinates (x: project
    seconds, y: rows), drawn with a cosmetic 2 px pen over the ghost."""

    def __init__(self, colour: QColor, live: Callable[[], bool]) -> None:
        """`live()` says whether a drag is still on (Esc may end it without a word to us)."""
        super().__init__()
        self.live = live
        pen = QPen(colour, 2.0)
        pen.setCosmetic(True)
        self.setPen(pen)
        self.setZValue(16)  # over the ghost (10) and the band (15), under the playhead (20)
        self.times_s: list[float] = []
        self.setVisible(False)

    def show_on(self, ghost: QRectF, boundaries_s: Sequence[float]) -> None:
        """Ticks at those of `boundaries_s` that lie on `ghost` (ends included)."""
        self.times_s = [t for t in boundaries_s if ghost.left() - 1e-9 <= t <= ghost.right() + 1e-9]
        path, reach = QPainterPath(), TICK_SHARE * ghost.height()
        for t in self.times_s:
            path.moveTo(t, ghost.top())
            path.lineTo(t, ghost.top() + reach)
            path.moveTo(t, ghost.bottom())
            path.lineTo(t, ghost.bottom() - reach)
        self.setPath(path)
        self.setVisible(True)

    def hide_ticks(self) -> None:
        self.times_s = []
        self.setVisible(False)

    def paint(
        self, p: QPainter, option: QStyleOptionGraphicsItem, widget: QWidget | None = None
    ) -> None:
        if self.live():
            super().paint(p, option, widget)


def yield_at_edges(
    line: pg.InfiniteLine, edge_at: Callable[[QPointF], tuple[str, str] | None]
) -> None:
    """Make the draggable `line` (the playhead) give way where `edge_at(scene position)` finds a
    clip edge: it neither claims the drag on hover nor takes a drag that starts there, so the
    scene gives it to the lane under the line (LaneItem.hoverEvent claims it at edges)."""
    hover, drag = line.hoverEvent, line.mouseDragEvent

    def on_hover(ev: Any) -> None:
        if not ev.isExit() and edge_at(ev.scenePos()) is not None:
            line.setMouseHover(False)
            return
        hover(ev)

    def on_drag(ev: Any) -> None:
        if ev.isStart() and edge_at(ev.buttonDownScenePos()) is not None:
            ev.ignore()
            return
        drag(ev)

    line.hoverEvent, line.mouseDragEvent = on_hover, on_drag

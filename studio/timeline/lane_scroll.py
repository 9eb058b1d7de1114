"""The lanes' vertical scroll bar and the sticky character header: with more lanes than fit,
the bar beside them scrolls them (as Shift+wheel does), and a character's header ("▾ John")
stays pinned over the lane names while any of its lanes is at the top."""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

from PySide6.QtCore import QRect, Qt
from PySide6.QtGui import QPalette
from PySide6.QtWidgets import QAbstractScrollArea, QLabel, QScrollBar, QWidget

from studio.timeline.lanes import Lane
from studio.timeline.painting import TimelineColours

STEPS_PER_ROW = 100
"""The scroll bar's steps per lane, so a drag moves the lanes smoothly, not a row at a time."""


def sticky_label(lanes: Sequence[Lane], top_row: float) -> str | None:
    """The header of the character whose lane is at the top, when that header is scrolled
    (even partly) out of view; None when the header shows itself or the top lane is a scene's."""
    if not lanes:
        return None
    first = min(len(lanes) - 1, max(0, math.floor(top_row + 1e-9)))
    who = lanes[first].character_id
    if who is None:
        return None
    header = next(i for i, lane in enumerate(lanes) if lane.character_id == who)
    return lanes[header].label if header < top_row - 1e-9 else None


class LaneScrollBar(QScrollBar):
    """A vertical bar in the canvas' right margin; its value is the top lane (in 1/100 rows)."""

    def __init__(self, canvas: QAbstractScrollArea, scroll_to: Callable[[float], None]) -> None:
        super().__init__(Qt.Orientation.Vertical, canvas)
        self.setObjectName("laneScrollBar")
        self.setToolTip("Scroll the lanes (or Shift+wheel)")
        self._canvas = canvas
        canvas.setViewportMargins(0, 0, self.sizeHint().width(), 0)
        self.valueChanged.connect(lambda v: scroll_to(v / STEPS_PER_ROW))

    def place(self) -> None:
        """Beside the canvas' viewport, as tall as it (after every resize)."""
        viewport = self._canvas.viewport().geometry()
        width = self.sizeHint().width()
        self.setGeometry(QRect(viewport.right() + 1, viewport.top(), width, viewport.height()))

    def show_rows(self, top_row: float, rows_shown: float, rows: int) -> None:
        """Match the lanes shown: from `top_row`, `rows_shown` of `rows` (disabled if all fit)."""
        hidden = max(0.0, rows - rows_shown)
        self.blockSignals(True)  # the canvas set these rows: no need to be told back
        self.setRange(0, math.ceil(hidden * STEPS_PER_ROW))  # the last lane in reach
        self.setPageStep(max(1, round(rows_shown * STEPS_PER_ROW)))
        self.setSingleStep(STEPS_PER_ROW)
        self.setValue(round(top_row * STEPS_PER_ROW))
        self.blockSignals(False)
        self.setEnabled(hidden > 0)


class StickyHeader(QLabel):
    """The pinned header over the lane names, in the viewport's coordinates."""

    def __init__(self, viewport: QWidget) -> None:
        super().__init__(viewport)
        self.setObjectName("stickyHeader")
        self.setAttribute(Qt.WidgetAttribute.WA_TransparentForMouseEvents)
        self.setAutoFillBackground(True)  # over the lane's own label, which it hides
        font = self.font()
        font.setBold(True)
        self.setFont(font)
        self.hide()

    def set_colours(self, colours: TimelineColours) -> None:
        palette = self.palette()
        palette.setColor(QPalette.ColorRole.Window, colours.background)
        palette.setColor(QPalette.ColorRole.WindowText, colours.axis_text)
        self.setPalette(palette)

    def pin(self, label: str | None, where: QRect) -> None:
        """Show `label` in `where` (the top lane's name), or hide when there is none."""
        if label is None:
            self.hide()
            return
        self.setText(label)
        self.setGeometry(where)
        self.show()
        self.raise_()

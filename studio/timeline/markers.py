"""The timeline's markers and in/out range: each marker a vertical line with its name at the top
of the lanes (drag it to move it, double-click to rename, right-click for a menu), the range a
shaded band between the in and out points. Like every timeline item they never change the
project: they say what the user asked for by signal and the view pushes the command.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import pyqtgraph as pg
from PySide6.QtCore import QObject, QPoint, Qt, Signal
from PySide6.QtGui import QBrush, QColor

from studio.model.project import Marker
from studio.timeline.painting import TimelineColours, cosmetic_pen

MARKER_Z = 12
"""Above the clips and the ghost, below the playhead (which a press at its time still grabs)."""
RANGE_Z = -5
"""Behind the clips: the range tints the lanes, it does not cover them."""
RANGE_ALPHA = 45


class MarkerLine(pg.InfiniteLine):  # type: ignore[misc]
    """One marker: a movable vertical line labelled with the marker's name."""

    def __init__(self, marker: Marker, colour: QColor) -> None:
        super().__init__(
            marker.time_s,
            90,
            movable=True,
            pen=cosmetic_pen(colour, 1.5, Qt.PenStyle.DashLine),
            label=marker.name,
            labelOpts={"position": 0.97, "color": colour, "anchors": [(0, 0), (0, 0)]},
        )
        self.marker_id = marker.id
        self.setZValue(MARKER_Z)
        self.setToolTip(
            f"Marker {marker.name} at {marker.time_s:.2f} s: drag to move it,"
            " double-click to rename, right-click for more"
        )


class MarkerOverlay(QObject):
    """The markers and the in/out range drawn on a plot. Signals: `renameRequested(id)`,
    `removeRequested(id)`, `moved(id, seconds)`, `menuRequested(id, screen QPoint)`."""

    renameRequested = Signal(str)
    removeRequested = Signal(str)
    moved = Signal(str, float)
    menuRequested = Signal(str, object)

    def __init__(self, plot: pg.PlotItem, colours: TimelineColours) -> None:
        super().__init__()
        self.plot = plot
        self.colours = colours
        self.lines: dict[str, MarkerLine] = {}
        self._shown: tuple[Marker, ...] = ()
        self.range_s: tuple[float, float] | None = None
        self.region = pg.LinearRegionItem((0.0, 0.0), movable=False)
        self.region.setZValue(RANGE_Z)
        self.region.setToolTip("The in/out range: playback loops within it (I, O; Alt+X clears)")
        self.region.setVisible(False)
        plot.addItem(self.region, ignoreBounds=True)
        self.set_colours(colours)

    @property
    def marker_colour(self) -> QColor:
        return QColor(self.colours.link)

    def set_colours(self, colours: TimelineColours) -> None:
        self.colours = colours
        fill = QColor(colours.highlight)
        fill.setAlpha(RANGE_ALPHA)
        self.region.setBrush(QBrush(fill))
        for line in self.region.lines:
            line.setPen(cosmetic_pen(colours.highlight, 1.0))
        shown, self._shown = self._shown, ()
        self.show_markers(shown)  # again, in the new colour

    def show_markers(self, markers: Sequence[Marker]) -> None:
        """Draw exactly `markers` (unchanged ones are left as they are)."""
        wanted = tuple(markers)
        if wanted == self._shown:
            return
        for line in self.lines.values():
            self.plot.removeItem(line)
        self.lines = {}
        for marker in wanted:
            line = MarkerLine(marker, self.marker_colour)
            line.sigPositionChangeFinished.connect(self._on_moved)
            line.sigClicked.connect(self._on_clicked)
            self.plot.addItem(line, ignoreBounds=True)
            self.lines[marker.id] = line
        self._shown = wanted

    def show_range(self, range_s: tuple[float, float] | None) -> None:
        """Shade `range_s` (in, out seconds), or nothing."""
        self.range_s = range_s
        self.region.setVisible(range_s is not None)
        if range_s is not None:
            self.region.setRegion(range_s)

    def _on_moved(self, line: MarkerLine) -> None:
        self.moved.emit(line.marker_id, max(0.0, float(line.value())))

    def _on_clicked(self, line: MarkerLine, ev: Any) -> None:
        if ev.button() == Qt.MouseButton.RightButton:
            ev.accept()
            self.menuRequested.emit(line.marker_id, QPoint(*_screen_xy(ev)))
        elif ev.double():
            ev.accept()
            self.renameRequested.emit(line.marker_id)


def _screen_xy(ev: Any) -> tuple[int, int]:
    pos = ev.screenPos()
    return round(pos.x()), round(pos.y())

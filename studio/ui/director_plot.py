"""What the director sees over the whole project: each point of interest's priority and each
character's emotion intensities, sampled as the director samples them, on two pyqtgraph plots
that share the time axis, with a playhead line that follows (and sets) the session's playhead.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pyqtgraph as pg
from numpy.typing import NDArray
from PySide6.QtCore import QEvent, Qt, Signal
from PySide6.QtGui import QColor, QPalette, QPen
from PySide6.QtWidgets import QApplication, QVBoxLayout, QWidget

from studio.director.emotion import EMOTIONS, INDEX, EmotionTimeline, project_emotion_keys
from studio.director.poi import SampledPOIs, sample_points
from studio.director.rules import DirectorRules, rules_for
from studio.model.project import Project
from studio.model.schedule import Schedule

Float = NDArray[np.float64]
MAX_SAMPLES = 6000
"""A long project is plotted at fewer samples than the director takes (at most this many)."""
CHARACTER_STYLES = (
    Qt.PenStyle.SolidLine,
    Qt.PenStyle.DashLine,
    Qt.PenStyle.DotLine,
    Qt.PenStyle.DashDotLine,
)


def palette_colour(role: QPalette.ColorRole, alpha: int = 255) -> QColor:
    colour = QColor(QApplication.palette().color(role))
    colour.setAlpha(alpha)
    return colour


def cosmetic_pen(colour: QColor, width: float, style: Qt.PenStyle = Qt.PenStyle.SolidLine) -> QPen:
    pen = QPen(colour, width, style)
    pen.setCosmetic(True)  # as wide at any zoom
    return pen


@dataclass(frozen=True)
class DirectorSamples:
    """The director's inputs over the project: rules, emotions and the sampled points."""

    rules: DirectorRules
    timeline: EmotionTimeline
    points: SampledPOIs
    emotions: dict[str, Float]
    """Character id → (E, N) intensities at `points.times`, EMOTIONS order."""
    duration_s: float


def sample_times(duration_s: float, sample_hz: float) -> Float:
    """The director's sample times over [0, duration] (project seconds), thinned when long."""
    n = int(np.floor(max(0.0, duration_s) * sample_hz + 1e-9)) + 1
    if n > MAX_SAMPLES:
        return np.linspace(0.0, duration_s, MAX_SAMPLES)
    times: Float = np.arange(n) / sample_hz
    return times


def sample_director(project: Project, schedule: Schedule) -> DirectorSamples:
    """Sample what the director sees (DirectorRulesError when the project's rules are bad)."""
    rules = rules_for(project)
    timeline = EmotionTimeline(project, schedule, project_emotion_keys(project, schedule))
    duration = schedule.duration_s
    times = sample_times(duration, rules.timing["sample_hz"])
    points = sample_points(project, schedule, timeline, rules, times)
    emotions = {c: timeline.intensities(c, times) for c in timeline.character_ids}
    return DirectorSamples(rules, timeline, points, emotions, duration)


def _playhead_line() -> pg.InfiniteLine:
    line = pg.InfiniteLine(0.0, 90, movable=True)
    line.setPen(cosmetic_pen(palette_colour(QPalette.ColorRole.Highlight), 2.0))
    line.setToolTip("The playhead: drag it to scrub")
    line.setZValue(20)
    return line


class DirectorPlot(QWidget):
    """Priorities over time (one curve per point of interest) above emotion intensities (one
    curve per character and felt emotion: colour the emotion, line style the character)."""

    playheadMoved = Signal(float)

    def __init__(self, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.view = pg.GraphicsLayoutWidget(self)
        self.view.setObjectName("directorPlot")
        self.view.setBackground(palette_colour(QPalette.ColorRole.Base))
        self.view.setFocusPolicy(Qt.FocusPolicy.NoFocus)
        self.view.setToolTip(
            "What the director sees: each point of interest's priority (the highest is filmed) "
            "and each character's emotions over the project; drag the line to move the playhead"
        )
        self.priority_plot = self.view.addPlot(row=0, col=0)
        self.emotion_plot = self.view.addPlot(row=1, col=0)
        self.emotion_plot.setXLink(self.priority_plot)
        self.priority_plot.setLabel("left", "priority")
        self.emotion_plot.setLabel("left", "intensity")
        self.emotion_plot.setLabel("bottom", "time", units="s")
        self.playheads: list[pg.InfiniteLine] = []
        self.legends: list[pg.LegendItem] = []
        for plot in (self.priority_plot, self.emotion_plot):
            plot.setMenuEnabled(False)
            plot.hideButtons()
            plot.setMouseEnabled(x=True, y=False)
            plot.showGrid(x=True, y=True, alpha=0.2)
            self.legends.append(
                plot.addLegend(
                    offset=(-4, 4),
                    labelTextSize="8pt",
                    labelTextColor=palette_colour(QPalette.ColorRole.Text),
                    brush=palette_colour(QPalette.ColorRole.Base, 200),  # curves show through
                )
            )
            line = _playhead_line()
            line.sigDragged.connect(lambda ln: self.playheadMoved.emit(float(ln.value())))
            plot.addItem(line, ignoreBounds=True)
            self.playheads.append(line)
        self.threshold = pg.InfiniteLine(0.1, 0, movable=False)
        self.threshold.setPen(
            cosmetic_pen(palette_colour(QPalette.ColorRole.Mid), 1.0, Qt.PenStyle.DashLine)
        )
        self.threshold.setToolTip("The emotion threshold: below it a point of interest is neutral")
        self.emotion_plot.addItem(self.threshold, ignoreBounds=True)
        self.priority_curves: dict[str, pg.PlotDataItem] = {}
        self.emotion_curves: dict[tuple[str, str], pg.PlotDataItem] = {}
        layout = QVBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        layout.addWidget(self.view)
        self.setMinimumHeight(240)

    def changeEvent(self, event: QEvent) -> None:
        if event.type() == QEvent.Type.PaletteChange:  # the theme changed: follow it
            self.view.setBackground(palette_colour(QPalette.ColorRole.Base))
            for line in self.playheads:
                line.setPen(cosmetic_pen(palette_colour(QPalette.ColorRole.Highlight), 2.0))
        super().changeEvent(event)

    def clear(self) -> None:
        for plot, curves in (
            (self.priority_plot, self.priority_curves),
            (self.emotion_plot, self.emotion_curves),
        ):
            for curve in curves.values():
                plot.removeItem(curve)
        for legend in self.legends:
            legend.clear()
        self.priority_curves, self.emotion_curves = {}, {}

    def show_samples(self, samples: DirectorSamples | None) -> None:
        """Draw the curves of `samples` (nothing when None)."""
        self.clear()
        if samples is None:
            return
        points, times = samples.points, samples.points.times
        hues = max(3, len(points.pois))
        for i, poi in enumerate(points.pois):
            pen = cosmetic_pen(pg.intColor(i, hues=hues), 2.0)
            curve = self.priority_plot.plot(times, points.priority[i], pen=pen, name=poi.id)
            self.priority_curves[poi.id] = curve
        for c, (character, intensity) in enumerate(samples.emotions.items()):
            style = CHARACTER_STYLES[c % len(CHARACTER_STYLES)]
            for emotion in EMOTIONS:
                row = intensity[INDEX[emotion]]
                if not np.any(row > 0):
                    continue  # only what the character feels at some time
                colour = pg.intColor(INDEX[emotion], hues=len(EMOTIONS))
                curve = self.emotion_plot.plot(
                    times, row, pen=cosmetic_pen(colour, 2.0, style), name=f"{character} {emotion}"
                )
                self.emotion_curves[(character, emotion.value)] = curve
        self.threshold.setValue(samples.rules.emotion_threshold)
        end = max(samples.duration_s, 1.0)
        top = float(points.priority.max()) if points.priority.size else 1.0
        for plot in (self.priority_plot, self.emotion_plot):
            plot.setLimits(xMin=0.0, xMax=end)
        self.priority_plot.setXRange(0.0, end, padding=0.02)
        self.priority_plot.setYRange(0.0, max(top, 0.1) * 1.1, padding=0)
        self.emotion_plot.setYRange(0.0, 1.05, padding=0)

    def legend_names(self) -> list[str]:
        """The legends' texts, priorities first."""
        return [label.text for legend in self.legends for _sample, label in legend.items]

    def set_playhead(self, t_s: float) -> None:
        for line in self.playheads:
            if line.value() != t_s:
                line.setValue(t_s)

    @property
    def playhead_s(self) -> float:
        return float(self.playheads[0].value())

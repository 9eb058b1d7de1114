"""How the timeline paints: its colours, read from a palette (so that a light or dark theme
recolours it), the data-to-pixel mapping, and batched drawing of many rectangles and lines
(numpy straight into the arrays Qt reads); and a speech clip's waveform as one filled shape."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import QRectF, Qt
from PySide6.QtGui import QBrush, QColor, QPainter, QPalette, QPen, QTransform
from PySide6.QtWidgets import QApplication

from studio.timeline.waveform import WaveformEnvelope

try:  # pyqtgraph's array of QRectF backed by numpy memory (what BarGraphItem draws with)
    from pyqtgraph.Qt.internals import PrimitiveArray as _PrimitiveArray
except ImportError:  # pragma: no cover - older pyqtgraph: a list of QRectF instead
    _PrimitiveArray = None

_RECTS = _PrimitiveArray(QRectF, 4) if _PrimitiveArray is not None else None

Role = QPalette.ColorRole


def palette_colour(
    role: QPalette.ColorRole, alpha: int = 255, palette: QPalette | None = None
) -> QColor:
    """`role` of `palette` (the application's when None) with `alpha`."""
    c = QColor((palette or QApplication.palette()).color(role))
    c.setAlpha(alpha)
    return c


def cosmetic_pen(
    colour: QColor, width: float = 1.0, style: Qt.PenStyle = Qt.PenStyle.SolidLine
) -> QPen:
    pen = QPen(colour, width, style)
    pen.setCosmetic(True)
    return pen


@dataclass(frozen=True, eq=False)
class TimelineColours:
    """Every colour the timeline paints with, taken from one palette. A new palette makes a new
    object, so a lane image painted with other colours is told apart by identity."""

    background: QColor
    band: QColor
    block: QColor
    chosen: QColor
    edge: QColor
    text: QColor
    chosen_text: QColor
    wave: QColor
    wave_chosen: QColor
    highlight: QColor
    ghost: QColor
    band_fill: QColor
    link: QColor
    axis_text: QColor
    axis_line: QColor
    palette_key: int

    @classmethod
    def of(cls, palette: QPalette | None = None) -> TimelineColours:
        pal = palette or QApplication.palette()

        def c(role: QPalette.ColorRole, alpha: int = 255) -> QColor:
            return palette_colour(role, alpha, pal)

        # The waveform in the highlight's hue, lighter on a dark block so it still reads.
        wave = c(Role.Highlight, 160)
        if c(Role.Button).lightness() < 128:
            wave = wave.lighter(150)

        return cls(
            background=c(Role.Base),
            band=c(Role.AlternateBase, 120),
            block=c(Role.Button),
            chosen=c(Role.Highlight),
            edge=c(Role.Mid),
            text=c(Role.ButtonText),
            chosen_text=c(Role.HighlightedText),
            wave=wave,
            wave_chosen=c(Role.HighlightedText, 120),
            highlight=c(Role.Highlight),
            ghost=c(Role.Highlight, 140),
            band_fill=c(Role.Highlight, 60),
            link=c(Role.Link),
            axis_text=c(Role.Text),
            axis_line=c(Role.Mid),
            palette_key=int(pal.cacheKey()),
        )


class Pixels:
    """Data -> pixel mapping of a painter with no rotation."""

    def __init__(self, t: QTransform) -> None:
        self.sx, self.dx, self.sy, self.dy = t.m11(), t.dx(), t.m22(), t.dy()

    def x(self, time_s: float) -> float:
        return time_s * self.sx + self.dx

    def y(self, row: float) -> float:
        return row * self.sy + self.dy


def mark_columns(x0: np.ndarray, narrow: np.ndarray) -> np.ndarray:
    """Indices of the narrow spans drawn as a one-pixel mark: going through them in order, each
    that starts at least a pixel after the last mark drawn."""
    at = np.flatnonzero(narrow)
    if len(at) < 2:
        return at
    nx = x0[at]
    if bool(np.all(nx[1:] >= nx[:-1])):
        # Sorted (the usual case): jump straight to the first one a pixel on.
        chosen, k = [], 0
        while k < len(nx):
            chosen.append(k)
            k = int(np.searchsorted(nx, nx[k] + 1.0, side="left"))
        return at[chosen]
    out, dense_end = [], float("-inf")
    for k, x in enumerate(nx.tolist()):
        if x >= dense_end:
            out.append(k)
            dense_end = x + 1.0
    return at[out]


def draw_rects(p: QPainter, x: np.ndarray, w: np.ndarray, y0: float | np.ndarray, h: float) -> None:
    """One drawRects call for rectangles (x[i], y0 (or y0[i]), w[i], h), laid out straight
    into the QRectF array Qt reads (no Python object per rectangle)."""
    if _RECTS is None:
        ys = np.broadcast_to(np.asarray(y0, dtype=np.float64), x.shape).tolist()
        p.drawRects(
            [QRectF(a, y, b, h) for a, y, b in zip(x.tolist(), ys, w.tolist(), strict=True)]
        )
        return
    _RECTS.resize(len(x))
    out = _RECTS.ndarray()
    out[:, 0] = x
    out[:, 1] = y0
    out[:, 2] = w
    out[:, 3] = h
    p.drawRects(*_RECTS.drawargs())


def paint_waveform(
    p: QPainter,
    envelope: WaveformEnvelope,
    audio_x: float,
    px_per_s: float,
    span: tuple[float, float],
    box: tuple[float, float],
    colour: QColor,
    ratio: float = 1.0,
) -> None:
    """The envelope as one filled shape from its max down to its min, a point per device pixel
    column (`ratio` device pixels per logical one), at least a pixel thick so that silence reads
    as a flat line through the middle of `box` (top, height). The audio starts at pixel
    `audio_x`; only the columns within `span` (left, right pixels: the clip's block, cut to what
    is exposed) are drawn."""
    if px_per_s <= 0 or ratio <= 0:
        return
    left = max(span[0], audio_x)
    right = min(span[1], audio_x + envelope.duration_s * px_per_s)
    first, last = math.floor(left * ratio), math.ceil(right * ratio)
    if last <= first:
        return
    column_s = 1.0 / (ratio * px_per_s)
    start_s = (first / ratio - audio_x) / px_per_s
    has, lo, hi = envelope.columns(start_s, column_s, last - first)
    if not len(has):
        return
    x = (has + (first + 0.5)) / ratio
    y0, h = box
    mid, half = y0 + h / 2.0, h / 2.0 - 1.0
    top = np.minimum(mid - hi.astype(np.float64) * half, mid - 0.5)
    bottom = np.maximum(mid - lo.astype(np.float64) * half, mid + 0.5)
    outline = pg.functions.arrayToQPolygonF(
        np.concatenate([x, x[::-1]]), np.concatenate([top, bottom[::-1]])
    )
    p.setPen(Qt.PenStyle.NoPen)
    p.setBrush(QBrush(colour))
    p.drawPolygon(outline)

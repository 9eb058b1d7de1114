"""The timeline's graphics items, in data coordinates (x: project seconds, y: lane rows).

`LaneItem` paints one lane's clips (as named blocks, loops as repeats, speech words over the
line's waveform) or key curves, culled to what the screen shows and merged below a pixel, so
that 10,000 clips repaint in a frame; an unchanged lane is one blit of its image (lane_image.py). Items never change the model: they report presses, drags and releases by signal, and
the view turns a release into one command.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import QLineF, QPoint, QPointF, QRectF, Qt, Signal
from PySide6.QtGui import (
    QBrush,
    QColor,
    QFontMetricsF,
    QImage,
    QPainter,
    QPainterPath,
    QPen,
    QTransform,
)
from PySide6.QtWidgets import QGraphicsItem, QStyleOptionGraphicsItem, QWidget

from studio.timeline.lane_image import LaneImage, on_device, pixel_ratio
from studio.timeline.lanes import ClipSpan, KeyPoint, LaneContent
from studio.timeline.painting import (
    Pixels,
    TimelineColours,
    cosmetic_pen,
    draw_rects,
    mark_columns,
    paint_waveform,
    palette_colour,
)

__all__ = ["LANE_FILL", "LaneItem", "cosmetic_pen", "palette_colour"]

LANE_FILL = 0.8
"""The share of a lane's height a clip block covers."""
EDGE_PX = 5.0
"""How near (in pixels) to a clip's edge a press grabs the edge instead of the clip."""
KEY_PX = 6.0
"""How near (in pixels) to a key's point a press grabs the key."""
KEY_DEAD_PX = 3.0
"""A key drag changes the time (or the weight) only once the pointer has gone this far across
(or up or down), so that a drag in time does not nudge the weight and the other way round."""
TEXT_MIN_PX = 28.0
KEY_DOT_PX = 2.5
"""The radius of a key's dot on its curve (less on a thin row)."""
WAVE_MIN_PX = 3.0
"""A speech clip's block shows its waveform once it is this wide."""
CONFLICT = QColor(220, 40, 40)
CURVE_COLOURS = [QColor(c) for c in ("#e6194b", "#3cb44b", "#4363d8", "#f58231", "#911eb4")]


class LaneItem(pg.GraphicsObject):  # type: ignore[misc]
    """One lane: its clips or key curves. Signals carry the clip id and where it was grabbed."""

    sigPressed = Signal(object, str, object)  # lane item, clip id, modifiers
    sigDragStarted = Signal(object, str, str)  # lane item, clip id, "move" | "start" | "end"
    sigDragged = Signal(float, object)  # seconds from the press, keyboard modifiers
    sigDragFinished = Signal(object)  # keyboard modifiers at the release
    sigEmptyClicked = Signal()
    sigBand = Signal(object, object, object, bool)  # press point, pointer, modifiers, finished
    sigKeyDragStarted = Signal(object, int)  # lane item, key index
    sigKeyDragged = Signal(float, object)  # seconds from the press, weight (None: unchanged)
    sigKeyDragFinished = Signal()

    def __init__(
        self,
        row: int,
        content: LaneContent,
        is_header: bool = False,
        colours: TimelineColours | None = None,
    ) -> None:
        super().__init__()
        self.row, self.content, self.is_header = row, content, is_header
        self.selected: frozenset[str] = frozenset()
        self.conflicts: Mapping[str, str] = {}
        self.colours = colours or TimelineColours.of()
        self.cache_images = True
        """Keep the painted lane as an image (False: paint it afresh each time)."""
        self._drag_start_x = 0.0
        self._drag_mode = ""  # "clip" | "band" | "key" while a drag lasts
        self._key_moved = (False, False)  # the key drag has gone past KEY_DEAD_PX: across, up
        self._drag_key: KeyPoint | None = None
        self.key_preview: tuple[int, float, float] | None = None  # index, time, weight
        self._image = LaneImage()
        self._mask_cache: tuple[tuple[object, ...], np.ndarray, np.ndarray] | None = None
        self.setFlag(QGraphicsItem.GraphicsItemFlag.ItemUsesExtendedStyleOption, True)
        self.setAcceptHoverEvents(True)

    def set_content(self, content: LaneContent) -> None:
        # The bounding rectangle depends on the row only: no prepareGeometryChange.
        self.content = content
        self._image.drop()
        self.update()

    def set_colours(self, colours: TimelineColours) -> None:
        """Paint with `colours` from now on (a new palette): the lane image is dropped."""
        self.colours = colours
        self._image.drop()
        self.update()

    @property
    def lane_image(self) -> QImage | None:
        """The image the lane was last painted into (None: painted directly, or not yet)."""
        return self._image.image

    def boundingRect(self) -> QRectF:
        # Wide enough to take presses and drops anywhere in the lane.
        return QRectF(-1e6, self.row, 2e6, 1.0)

    def dataBounds(self, axis: int, frac: float = 1.0, orthoRange: Any = None) -> Any:
        if axis == 1:
            return (self.row, self.row + 1)
        spans = self.content.spans
        return (spans[0].start_s, self.content.max_end[-1]) if spans else None

    # -- painting ----------------------------------------------------------------------
    def paint(
        self, p: QPainter, option: QStyleOptionGraphicsItem, widget: QWidget | None = None
    ) -> None:
        exposed = on_device(p, option.exposedRect)
        transform = p.transform()
        px = Pixels(transform)
        p.save()
        p.resetTransform()
        image = self._cached_image(p, transform, exposed, px) if self.cache_images else None
        if image is not None:
            p.drawImage(image[0], image[1])
        else:
            self._paint_lane(p, px, exposed)
        p.restore()

    def _paint_lane(self, p: QPainter, px: Pixels, exposed: QRectF) -> None:
        """Everything the lane shows, in logical pixels (`p` with no transform but a shift),
        kept within the lane's own row: a key's dot or a curve's name never reaches the next."""
        top = px.y(self.row + (1 - LANE_FILL) / 2)
        bottom = px.y(self.row + (1 + LANE_FILL) / 2)
        y0, h = min(top, bottom), abs(bottom - top)
        row_top = min(px.y(self.row), px.y(self.row + 1))
        band = QRectF(px.x(exposed.left()), row_top, exposed.width() * px.sx, abs(px.sy))
        p.save()
        p.setClipRect(band, Qt.ClipOperation.IntersectClip)
        if self.row % 2:
            p.fillRect(band, self.colours.band)
        self._paint_spans(p, px, exposed.left(), exposed.right(), y0, h)
        if self.content.curves:
            self._paint_curves(p, px, exposed.left(), exposed.right())
        p.restore()

    def _cached_image(
        self, p: QPainter, transform: QTransform, exposed: QRectF, px: Pixels
    ) -> tuple[QPoint, QImage] | None:
        """The lane as an image to blit (see LaneImage), drawn afresh when the zoom, the
        scroll, the content, the selection, the conflicts, the colours, the font or the pixel
        ratio change; None for key curves (they are cheap, and change while dragged)."""
        if self.content.curves or not self.content.spans or p.device() is None:
            return None
        lane = QRectF(QPointF(0, px.y(self.row)), QPointF(0, px.y(self.row + 1))).normalized()
        refs = (self.content, self.selected, self.conflicts, self.colours)
        return self._image.get(
            p, transform, lane, exposed, refs, lambda q: self._paint_lane(q, px, exposed)
        )

    def _masks(self) -> tuple[np.ndarray, np.ndarray]:
        """Which spans are selected and which are in conflict, as boolean arrays (kept until the
        content, the selection or the conflicts are replaced)."""
        content, selected, conflicts = self.content, self.selected, self.conflicts
        cached = self._mask_cache
        if cached is not None and all(
            a is b for a, b in zip(cached[0], (content, selected, conflicts), strict=True)
        ):
            return cached[1], cached[2]
        spans = content.spans
        chosen = (
            np.fromiter((s.clip_id in selected for s in spans), bool, len(spans))
            if selected
            else np.zeros(len(spans), bool)
        )
        red = (
            np.fromiter((s.clip_id in conflicts for s in spans), bool, len(spans))
            if conflicts
            else np.zeros(len(spans), bool)
        )
        self._mask_cache = ((content, selected, conflicts), chosen, red)
        return chosen, red

    def _paint_spans(
        self, p: QPainter, px: Pixels, t0: float, t1: float, y0: float, h: float
    ) -> None:
        # Vectorised: the visible spans' pixel extents as numpy arrays, one drawRects per style,
        # text only where a block is wide enough to read (or loops, or shows words).
        visible = self.content.visible(t0, t1)
        lo, hi = visible.start, visible.stop
        if hi <= lo:
            return
        x0 = self.content.start_arr[lo:hi] * px.sx + px.dx
        x1 = self.content.end_arr[lo:hi] * px.sx + px.dx
        w = x1 - x0
        narrow = w < 2.0
        wide = ~narrow
        chosen_all, red_all = self._masks()
        chosen = wide & chosen_all[lo:hi]
        red = wide & red_all[lo:hi]
        # Below two pixels a clip is a mark: one column for all that fall on it.
        marks = np.zeros(len(w), bool)
        marks[mark_columns(x0, narrow)] = True
        plain = marks | (wide & ~chosen)
        rect_w = np.where(marks, 1.0, w)
        colours = self.colours
        edge = cosmetic_pen(colours.edge)
        # Clips that overlap in time (the three lights) are stacked in rows of the block.
        h = h / self.content.levels
        ys = y0 + self.content.level_arr[lo:hi] * h
        for mask, fill in ((plain, colours.block), (chosen, colours.chosen)):
            if mask.any():
                p.setPen(edge)
                p.setBrush(QBrush(fill))
                draw_rects(p, x0[mask], rect_w[mask], ys[mask], h)
        if red.any():
            # A 1 px outline over a red wash: Qt's raster engine draws 2 px outlines on a slow
            # path (about 4 µs a rectangle), which a conflict-heavy project cannot afford.
            wash = QColor(CONFLICT)
            wash.setAlpha(70)
            p.setPen(cosmetic_pen(CONFLICT, 1.0))
            p.setBrush(QBrush(wash))
            draw_rects(p, x0[red], w[red], ys[red], h)
        wide_at = np.flatnonzero(wide & ((w >= TEXT_MIN_PX) | self.content.fancy[lo:hi]))
        if not len(wide_at):
            return
        text_pen = cosmetic_pen(colours.text)
        metrics = QFontMetricsF(p.font())
        text_h = 0.8 * metrics.height()  # a stacked row too thin for a name: none
        seen = (px.x(t0), px.x(t1))
        ratio = pixel_ratio(p) or 1.0
        for j in wide_at.tolist():
            s = self.content.spans[lo + j]
            y0 = float(ys[j])
            rect = QRectF(float(x0[j]), y0, float(w[j]), h)
            if s.loops > 1:
                self._paint_loops(p, s, rect.left(), rect.right(), y0, h)
            if s.waveform is not None and rect.width() >= WAVE_MIN_PX:
                wave = colours.wave_chosen if chosen[j] else colours.wave
                span = (max(rect.left(), min(seen)), min(rect.right(), max(seen)))
                paint_waveform(p, s.waveform, rect.left(), px.sx, span, (y0, h), wave, ratio)
            if s.words:
                self._paint_words(p, px, s, y0, h, text_pen)
            elif rect.width() >= TEXT_MIN_PX and h >= text_h:
                p.setPen(text_pen)
                label = s.name if s.loops == 1 else f"{s.name} ×{s.loops}"
                inside = rect.adjusted(3, 0, -2, 0)
                label = metrics.elidedText(label, Qt.TextElideMode.ElideRight, inside.width())
                p.drawText(inside, Qt.AlignmentFlag.AlignVCenter, label)

    def _paint_loops(
        self, p: QPainter, s: ClipSpan, x0: float, x1: float, y0: float, h: float
    ) -> None:
        # A start trim cut `cut_passes` off the first pass: the block shows loops - cut passes.
        step = (x1 - x0) / max(s.loops - s.cut_passes, 1e-9)
        if step < 4.0:
            return
        p.setPen(cosmetic_pen(self.colours.edge, 1.0, Qt.PenStyle.DashLine))
        for k in range(1, s.loops):
            x = x0 + (k - s.cut_passes) * step
            p.drawLine(QLineF(x, y0 + 2, x, y0 + h - 2))

    def _paint_words(
        self, p: QPainter, px: Pixels, s: ClipSpan, y0: float, h: float, pen: QPen
    ) -> None:
        p.setPen(pen)
        metrics = QFontMetricsF(p.font())
        for text, a, b in s.words:
            wa, wb = px.x(a), px.x(b)
            p.drawLine(QLineF(wa, y0 + h * 0.7, wa, y0 + h))
            room = wb - wa - 2.0
            # A word is written only where it fits in its own time, so neighbours never overlap.
            if room >= 3.0 * len(text) and metrics.horizontalAdvance(text) <= room:
                p.drawText(QRectF(wa + 1, y0, room, h), Qt.AlignmentFlag.AlignVCenter, text)

    def weight_y(self, weight: float) -> float:
        """The y (rows) at which a key of `weight` is drawn: 0 at the block's bottom, 1 at its
        top, both inside the lane's own row."""
        return self.row + (1 + LANE_FILL) / 2 - min(1.0, max(0.0, weight)) * LANE_FILL

    def y_weight(self, y: float) -> float:
        """The weight a key dragged to `y` (rows) takes: weight_y's inverse, within 0-1."""
        return min(1.0, max(0.0, (self.row + (1 + LANE_FILL) / 2 - y) / LANE_FILL))

    def _shown_curves(self) -> dict[str, list[tuple[float, float]]]:
        """The curves, with the key being dragged (`key_preview`) where the drag has it."""
        preview = self.key_preview
        if preview is None:
            return self.content.curves
        curves: dict[str, list[tuple[float, float]]] = {}
        for k in self.content.keys:
            point = (preview[1], preview[2]) if k.index == preview[0] else (k.t, k.weight)
            curves.setdefault(k.name, []).append(point)
        for points in curves.values():
            points.sort()
        return curves

    def _paint_curves(self, p: QPainter, px: Pixels, t0: float, t1: float) -> None:
        """Each key curve as a line through its keys (a dot on each), named at its first key."""
        dot_px = min(KEY_DOT_PX, abs(px.sy) / 6)
        names: list[tuple[float, float, str, QColor]] = []
        for n, (name, points) in enumerate(sorted(self._shown_curves().items())):
            at = [QPointF(px.x(t), px.y(self.weight_y(w))) for t, w in points]
            path = QPainterPath(at[0])
            for pt in at[1:]:
                path.lineTo(pt)
            colour = CURVE_COLOURS[n % len(CURVE_COLOURS)]
            p.setPen(cosmetic_pen(colour, 1.5))
            p.setBrush(Qt.BrushStyle.NoBrush)  # a curve is a line: never filled
            p.drawPath(path)
            p.setBrush(QBrush(colour))
            for (t, _), pt in zip(points, at, strict=True):
                if t0 <= t <= t1:
                    p.drawEllipse(pt, dot_px, dot_px)
            names.append((at[0].x() + 4, at[0].y(), name, colour))
        self._paint_curve_names(p, px, names)

    def _paint_curve_names(
        self, p: QPainter, px: Pixels, names: list[tuple[float, float, str, QColor]]
    ) -> None:
        """Each curve's name (x, the y of its first key, name, colour) just above its first
        key, within the row, left to right, each cut short (…) before the next one starts;
        none on a row too thin for a line of text."""
        metrics = QFontMetricsF(p.font())
        text_h = metrics.height()
        row_top, row_h = min(px.y(self.row), px.y(self.row + 1)), abs(px.sy)
        if row_h < 0.8 * text_h:
            return
        names.sort(key=lambda item: (item[0], item[2]))
        free_x = -math.inf  # where the last name drawn ends
        for k, (x, y, name, colour) in enumerate(names):
            left = max(x, free_x + 4)
            right = names[k + 1][0] if k + 1 < len(names) else left + 1e4  # the last: all
            shown = metrics.elidedText(name, Qt.TextElideMode.ElideRight, right - left - 2)
            if not shown or shown == "…":
                continue
            top = min(max(y - 2 - text_h, row_top), row_top + row_h - text_h)
            width = metrics.horizontalAdvance(shown)
            p.setPen(cosmetic_pen(colour))
            p.drawText(QRectF(left, top, width + 1, text_h), Qt.AlignmentFlag.AlignLeft, shown)
            free_x = left + width

    # -- interaction (pyqtgraph events) ------------------------------------------------
    def span_at(
        self, x_s: float, pixel_s: float, y: float | None = None
    ) -> tuple[ClipSpan | None, str]:
        """The clip under time `x_s` (and height `y`, in rows, on a lane of stacked clips) and
        which part of it: its start or end edge, or the body."""
        level = None
        if y is not None and self.content.levels > 1:
            inside = (y - self.row - (1 - LANE_FILL) / 2) / LANE_FILL
            level = min(self.content.levels - 1, max(0, int(inside * self.content.levels)))
        s = self.content.at(x_s, pixel_s * EDGE_PX, level)
        if s is None:
            return None, ""
        if (s.end_s - s.start_s) / pixel_s > 3 * EDGE_PX:
            if abs(x_s - s.start_s) <= pixel_s * EDGE_PX:
                return s, "start"
            if abs(x_s - s.end_s) <= pixel_s * EDGE_PX:
                return s, "end"
        return s, "move"

    def key_at(self, x_s: float, y: float, pixel_s: float, pixel_y: float) -> KeyPoint | None:
        """The key whose point is nearest (x_s, y), within KEY_PX pixels; None on a header."""
        if self.is_header:
            return None
        best, best_d = None, KEY_PX * KEY_PX
        for k in self.content.keys:
            dx, dy = (k.t - x_s) / pixel_s, (self.weight_y(k.weight) - y) / pixel_y
            if dx * dx + dy * dy <= best_d:
                best, best_d = k, dx * dx + dy * dy
        return best

    def _pixel_s(self) -> float:
        px = self.pixelWidth()
        return float(px) if px else 1e-3

    def _pixel_y(self) -> float:
        py = abs(self.pixelHeight())
        return float(py) if py else 1e-3

    def mouseClickEvent(self, ev: Any) -> None:
        if ev.button() != Qt.MouseButton.LeftButton:
            return
        s, _ = self.span_at(ev.pos().x(), self._pixel_s(), ev.pos().y())
        ev.accept()
        if s is None:
            self.sigEmptyClicked.emit()
        else:
            self.sigPressed.emit(self, s.clip_id, ev.modifiers())

    def mouseDragEvent(self, ev: Any) -> None:
        if ev.button() != Qt.MouseButton.LeftButton:
            ev.ignore()
            return
        down = ev.buttonDownPos()
        if ev.isStart():
            self._drag_start_x = down.x()
            mods = Qt.KeyboardModifier(ev.modifiers())
            key = self.key_at(down.x(), down.y(), self._pixel_s(), self._pixel_y())
            s, part = self.span_at(down.x(), self._pixel_s(), down.y())
            if key is not None:
                self._drag_mode, self._key_moved, self._drag_key = "key", (False, False), key
                self.sigKeyDragStarted.emit(self, key.index)
            elif s is not None and not self.is_header:
                self._drag_mode = "clip"
                self.sigDragStarted.emit(self, s.clip_id, part)
            elif mods & Qt.KeyboardModifier.ShiftModifier:
                self._drag_mode = "band"  # Shift+drag on empty space: rubber-band selection
            else:
                self._drag_mode = ""
                ev.ignore()  # the view box pans instead
                return
        ev.accept()
        pos, mode = ev.pos(), self._drag_mode
        if mode == "band":
            self.sigBand.emit(QPointF(down), QPointF(pos), ev.modifiers(), ev.isFinish())
        elif mode == "key":
            across = self._key_moved[0] or abs(pos.x() - down.x()) >= KEY_DEAD_PX * self._pixel_s()
            up = self._key_moved[1] or abs(pos.y() - down.y()) >= KEY_DEAD_PX * self._pixel_y()
            self._key_moved = (across, up)
            key = self._drag_key
            start_y = self.weight_y(key.weight) if key is not None else down.y()
            weight = self.y_weight(start_y + pos.y() - down.y()) if up else None
            self.sigKeyDragged.emit(pos.x() - down.x() if across else 0.0, weight)
            if ev.isFinish():
                self.sigKeyDragFinished.emit()
        elif mode == "clip":
            # The modifiers travel with the drag: Shift (loops), Alt (pace), Ctrl (no snapping).
            mods = Qt.KeyboardModifier(ev.modifiers())
            self.sigDragged.emit(pos.x() - self._drag_start_x, mods)
            if ev.isFinish():
                self.sigDragFinished.emit(mods)
        if ev.isFinish():
            self._drag_mode = ""

    def hoverEvent(self, ev: Any) -> None:
        if ev.isExit():
            return
        key = self.key_at(ev.pos().x(), ev.pos().y(), self._pixel_s(), self._pixel_y())
        if key is not None:
            self.setToolTip(f"{key.name} {key.weight:.2f} at {key.t:.3f} s: drag to move it")
            self.setCursor(Qt.CursorShape.SizeAllCursor)
            return
        s, part = self.span_at(ev.pos().x(), self._pixel_s(), ev.pos().y())
        if s is None:
            self.setToolTip("")
            self.setCursor(Qt.CursorShape.ArrowCursor)
            return
        self.setToolTip(self.conflicts.get(s.clip_id, "") or f"{s.name} ({s.clip_id})")
        edge = part in ("start", "end")
        if edge and not self.is_header:
            # A press here takes the edge, before the playhead line over it (the view's
            # playhead gives way at clip edges).
            ev.acceptDrags(Qt.MouseButton.LeftButton)
        self.setCursor(Qt.CursorShape.SizeHorCursor if edge else Qt.CursorShape.OpenHandCursor)

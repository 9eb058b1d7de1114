"""The timeline's graphics items, in data coordinates (x: project seconds, y: lane rows).

`LaneItem` paints one lane's clips (as named blocks, loops as repeats, speech words) or key
curves, culled to the exposed rectangle and merged below a pixel, so that 10,000 clips repaint
in a frame. Items never change the model: they report presses, drags and releases by signal, and
the view turns a release into one command.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import QLineF, QPoint, QPointF, QRect, QRectF, Qt, Signal
from PySide6.QtGui import (
    QBrush,
    QColor,
    QImage,
    QPaintEngine,
    QPainter,
    QPainterPath,
    QPalette,
    QPen,
    QTransform,
)
from PySide6.QtWidgets import QApplication, QGraphicsItem, QStyleOptionGraphicsItem, QWidget

from studio.timeline.lanes import ClipSpan, KeyPoint, LaneContent

try:  # pyqtgraph's array of QRectF backed by numpy memory (what BarGraphItem draws with)
    from pyqtgraph.Qt.internals import PrimitiveArray as _RectArray
except ImportError:  # pragma: no cover - older pyqtgraph: a list of QRectF instead
    _RectArray = None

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
CONFLICT = QColor(220, 40, 40)
CURVE_COLOURS = [QColor(c) for c in ("#e6194b", "#3cb44b", "#4363d8", "#f58231", "#911eb4")]
_RECTS = _RectArray(QRectF, 4) if _RectArray is not None else None


def palette_colour(role: QPalette.ColorRole, alpha: int = 255) -> QColor:
    c = QColor(QApplication.palette().color(role))
    c.setAlpha(alpha)
    return c


def cosmetic_pen(
    colour: QColor, width: float = 1.0, style: Qt.PenStyle = Qt.PenStyle.SolidLine
) -> QPen:
    pen = QPen(colour, width, style)
    pen.setCosmetic(True)
    return pen


def _mark_columns(x0: np.ndarray, narrow: np.ndarray) -> np.ndarray:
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


def _draw_rects(p: QPainter, x: np.ndarray, w: np.ndarray, y0: float, h: float) -> None:
    """One drawRects call for rectangles (x[i], y0, w[i], h), laid out straight into the
    QRectF array Qt reads (no Python object per rectangle)."""
    n = len(x)
    if _RECTS is None:
        p.drawRects([QRectF(a, y0, b, h) for a, b in zip(x.tolist(), w.tolist(), strict=True)])
        return
    _RECTS.resize(n)
    out = _RECTS.ndarray()
    out[:, 0] = x
    out[:, 1] = y0
    out[:, 2] = w
    out[:, 3] = h
    p.drawRects(*_RECTS.drawargs())


class _Pixels:
    """Data -> pixel mapping of a painter with no rotation."""

    def __init__(self, t: QTransform) -> None:
        self.sx, self.dx, self.sy, self.dy = t.m11(), t.dx(), t.m22(), t.dy()

    def x(self, time_s: float) -> float:
        return time_s * self.sx + self.dx

    def y(self, row: float) -> float:
        return row * self.sy + self.dy


_UNROTATED = (
    QTransform.TransformationType.TxNone,
    QTransform.TransformationType.TxTranslate,
    QTransform.TransformationType.TxScale,
)


@dataclass
class _LaneImage:
    key: tuple[object, ...]
    refs: tuple[object, ...]
    region: QRect
    exposed: QRectF
    image: QImage


class LaneItem(pg.GraphicsObject):  # type: ignore[misc]
    """One lane: its clips or key curves. Signals carry the clip id and where it was grabbed."""

    sigPressed = Signal(object, str, object)  # lane item, clip id, modifiers
    sigDragStarted = Signal(object, str, str)  # lane item, clip id, "move" | "start" | "end"
    sigDragged = Signal(float)  # seconds from the press
    sigDragFinished = Signal()
    sigEmptyClicked = Signal()
    sigBand = Signal(object, object, object, bool)  # press point, pointer, modifiers, finished
    sigKeyDragStarted = Signal(object, int)  # lane item, key index
    sigKeyDragged = Signal(float, object)  # seconds from the press, weight (None: unchanged)
    sigKeyDragFinished = Signal()

    def __init__(self, row: int, content: LaneContent, is_header: bool = False) -> None:
        super().__init__()
        self.row, self.content, self.is_header = row, content, is_header
        self.selected: frozenset[str] = frozenset()
        self.conflicts: dict[str, str] = {}
        self._drag_start_x = 0.0
        self._drag_mode = ""  # "clip" | "band" | "key" while a drag lasts
        self._key_moved = (False, False)  # the key drag has gone past KEY_DEAD_PX: across, up
        self._drag_key: KeyPoint | None = None
        self.key_preview: tuple[int, float, float] | None = None  # index, time, weight
        self._image: _LaneImage | None = None
        self._mask_cache: tuple[tuple[object, ...], np.ndarray, np.ndarray] | None = None
        self.setFlag(QGraphicsItem.GraphicsItemFlag.ItemUsesExtendedStyleOption, True)
        self.setAcceptHoverEvents(True)

    def set_content(self, content: LaneContent) -> None:
        self.prepareGeometryChange()
        self.content = content
        self._image = None
        self.update()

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
        exposed = option.exposedRect
        transform = p.transform()
        px = _Pixels(transform)
        p.save()
        p.resetTransform()
        image = self._cached_image(p, transform, exposed, px)
        if image is not None:
            p.drawImage(image[0], image[1])
        else:
            self._paint_lane(p, px, exposed)
        p.restore()

    def _paint_lane(self, p: QPainter, px: _Pixels, exposed: QRectF) -> None:
        """Everything the lane shows, in device pixels (`p` with no transform but a shift)."""
        top = px.y(self.row + (1 - LANE_FILL) / 2)
        bottom = px.y(self.row + (1 + LANE_FILL) / 2)
        y0, h = min(top, bottom), abs(bottom - top)
        if self.row % 2:
            band = palette_colour(QPalette.ColorRole.AlternateBase, 120)
            p.fillRect(
                QRectF(
                    px.x(exposed.left()),
                    min(px.y(self.row), px.y(self.row + 1)),
                    exposed.width() * px.sx,
                    abs(px.sy),
                ),
                band,
            )
        self._paint_spans(p, px, exposed.left(), exposed.right(), y0, h)
        if self.content.curves:
            self._paint_curves(p, px, exposed.left(), exposed.right())

    def _cached_image(
        self, p: QPainter, transform: QTransform, exposed: QRectF, px: _Pixels
    ) -> tuple[QPoint, QImage] | None:
        """The lane as painted for this zoom and scroll, kept as an image of the painted device
        pixels, so that a repaint of an unchanged lane is one blit. An image is drawn afresh when
        the zoom, the scroll, the content, the selection, the conflicts, the palette or the font
        change. None where painting directly is as good (key curves, a rotated or scaled
        device, a partial repaint the image does not cover)."""
        device = p.device()
        if (
            self.content.curves
            or not self.content.spans
            or device is None
            or transform.type() not in _UNROTATED
            or p.paintEngine().type() != QPaintEngine.Type.Raster
            or device.devicePixelRatioF() != 1.0
        ):
            return None
        lane = QRectF(QPointF(0, px.y(self.row)), QPointF(0, px.y(self.row + 1))).normalized()
        bounds = (
            p.clipBoundingRect()
            if p.hasClipping()
            else QRectF(0, 0, device.width(), device.height())
        )
        region = (
            QRectF(bounds.left(), lane.top() - 2, bounds.width(), lane.height() + 4)
            .intersected(bounds)
            .toAlignedRect()
        )
        if region.isEmpty():
            return None
        key = (
            transform.m11(),
            transform.m22(),
            transform.dx(),
            transform.dy(),
            QApplication.palette().cacheKey(),
            p.font().key(),
            p.renderHints(),
            device.logicalDpiX(),
            device.logicalDpiY(),
        )
        refs = (self.content, self.selected, self.conflicts)
        c = self._image
        same = (
            c is not None
            and c.key == key
            and all(a is b for a, b in zip(c.refs, refs, strict=True))
        )
        if c is not None and same and c.region.contains(region) and c.exposed.contains(exposed):
            return c.region.topLeft(), c.image
        if c is not None and same and c.region.width() > region.width():
            return None  # a small repaint (under a dragged ghost): keep the image of the lane
        image = QImage(region.size(), QImage.Format.Format_ARGB32_Premultiplied)
        image.setDotsPerMeterX(round(device.logicalDpiX() / 0.0254))
        image.setDotsPerMeterY(round(device.logicalDpiY() / 0.0254))
        if (image.logicalDpiX(), image.logicalDpiY()) != (
            device.logicalDpiX(),
            device.logicalDpiY(),
        ):
            return None
        image.fill(0)
        q = QPainter(image)
        q.setRenderHints(p.renderHints())
        q.setFont(p.font())
        q.setPen(p.pen())
        q.setBrush(p.brush())
        q.translate(-region.x(), -region.y())
        self._paint_lane(q, px, exposed)
        q.end()
        self._image = _LaneImage(key, refs, region, QRectF(exposed), image)
        return region.topLeft(), image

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
        self, p: QPainter, px: _Pixels, t0: float, t1: float, y0: float, h: float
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
        marks[_mark_columns(x0, narrow)] = True
        plain = marks | (wide & ~chosen)
        rect_w = np.where(marks, 1.0, w)
        edge = cosmetic_pen(palette_colour(QPalette.ColorRole.Mid))
        for mask, role in (
            (plain, QPalette.ColorRole.Button),
            (chosen, QPalette.ColorRole.Highlight),
        ):
            if mask.any():
                p.setPen(edge)
                p.setBrush(QBrush(palette_colour(role)))
                _draw_rects(p, x0[mask], rect_w[mask], y0, h)
        if red.any():
            # A 1 px outline over a red wash: Qt's raster engine draws 2 px outlines on a slow
            # path (about 4 µs a rectangle), which a conflict-heavy project cannot afford.
            wash = QColor(CONFLICT)
            wash.setAlpha(70)
            p.setPen(cosmetic_pen(CONFLICT, 1.0))
            p.setBrush(QBrush(wash))
            _draw_rects(p, x0[red], w[red], y0, h)
        wide_at = np.flatnonzero(wide & ((w >= TEXT_MIN_PX) | self.content.fancy[lo:hi]))
        if not len(wide_at):
            return
        text_pen = cosmetic_pen(palette_colour(QPalette.ColorRole.ButtonText))
        for j in wide_at.tolist():
            s = self.content.spans[lo + j]
            rect = QRectF(float(x0[j]), y0, float(w[j]), h)
            if s.loops > 1:
                self._paint_loops(p, s, rect.left(), rect.right(), y0, h)
            if s.words:
                self._paint_words(p, px, s, y0, h, text_pen)
            elif rect.width() >= TEXT_MIN_PX:
                p.setPen(text_pen)
                label = s.name if s.loops == 1 else f"{s.name} ×{s.loops}"
                p.drawText(rect.adjusted(3, 0, -2, 0), Qt.AlignmentFlag.AlignVCenter, label)

    def _paint_loops(
        self, p: QPainter, s: ClipSpan, x0: float, x1: float, y0: float, h: float
    ) -> None:
        step = (x1 - x0) / s.loops
        if step < 4.0:
            return
        p.setPen(cosmetic_pen(palette_colour(QPalette.ColorRole.Mid), 1.0, Qt.PenStyle.DashLine))
        for k in range(1, s.loops):
            x = x0 + k * step
            p.drawLine(QLineF(x, y0 + 2, x, y0 + h - 2))

    def _paint_words(
        self, p: QPainter, px: _Pixels, s: ClipSpan, y0: float, h: float, pen: QPen
    ) -> None:
        p.setPen(pen)
        for text, a, b in s.words:
            wa, wb = px.x(a), px.x(b)
            p.drawLine(QLineF(wa, y0 + h * 0.7, wa, y0 + h))
            if wb - wa >= 4.0 * len(text):
                p.drawText(QRectF(wa + 1, y0, wb - wa, h), Qt.AlignmentFlag.AlignVCenter, text)

    def weight_y(self, weight: float) -> float:
        """The y (rows) at which a key of `weight` is drawn: 0 at the block's bottom, 1 at top."""
        return self.row + (1 + LANE_FILL) / 2 - weight * LANE_FILL

    def y_weight(self, y: float) -> float:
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

    def _paint_curves(self, p: QPainter, px: _Pixels, t0: float, t1: float) -> None:
        base = self.row + (1 + LANE_FILL) / 2
        for n, (name, points) in enumerate(sorted(self._shown_curves().items())):
            path = QPainterPath()
            for k, (t, w) in enumerate(points):
                pt = QPointF(px.x(t), px.y(base - w * LANE_FILL))
                if k == 0:
                    path.moveTo(pt)
                else:
                    path.lineTo(pt)
            colour = CURVE_COLOURS[n % len(CURVE_COLOURS)]
            p.setPen(cosmetic_pen(colour, 1.5))
            p.drawPath(path)
            p.setBrush(QBrush(colour))
            for t, w in points:
                if t0 <= t <= t1:
                    p.drawEllipse(QPointF(px.x(t), px.y(base - w * LANE_FILL)), 2.5, 2.5)
            first = points[0]
            p.drawText(QPointF(px.x(first[0]) + 4, px.y(base - first[1] * LANE_FILL) - 2), name)

    # -- interaction (pyqtgraph events) ------------------------------------------------
    def span_at(self, x_s: float, pixel_s: float) -> tuple[ClipSpan | None, str]:
        """The clip under time `x_s` and which part of it: its start or end edge, or the body."""
        s = self.content.at(x_s, pixel_s * EDGE_PX)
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
        s, _ = self.span_at(ev.pos().x(), self._pixel_s())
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
            s, part = self.span_at(down.x(), self._pixel_s())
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
            self.sigDragged.emit(pos.x() - self._drag_start_x)
            if ev.isFinish():
                self.sigDragFinished.emit()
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
        s, part = self.span_at(ev.pos().x(), self._pixel_s())
        if s is None:
            self.setToolTip("")
            self.setCursor(Qt.CursorShape.ArrowCursor)
            return
        self.setToolTip(self.conflicts.get(s.clip_id, "") or f"{s.name} ({s.clip_id})")
        edge = part in ("start", "end")
        self.setCursor(Qt.CursorShape.SizeHorCursor if edge else Qt.CursorShape.OpenHandCursor)


class GhostItem(pg.GraphicsObject):  # type: ignore[misc]
    """The clips being dragged, drawn where they would go (a small item: cheap to move)."""

    def __init__(self) -> None:
        super().__init__()
        self.rects: list[QRectF] = []
        self.setZValue(10)
        self.paints = 0

    def set_rects(self, rects: list[QRectF]) -> None:
        self.prepareGeometryChange()
        self.rects = rects
        self.update()

    def boundingRect(self) -> QRectF:
        out = QRectF()
        for r in self.rects:
            out = out.united(r)
        return out

    def paint(
        self, p: QPainter, option: QStyleOptionGraphicsItem, widget: QWidget | None = None
    ) -> None:
        self.paints += 1
        colour = palette_colour(QPalette.ColorRole.Highlight, 140)
        p.setPen(
            cosmetic_pen(
                palette_colour(QPalette.ColorRole.HighlightedText), 1.0, Qt.PenStyle.DashLine
            )
        )
        p.setBrush(QBrush(colour))
        for r in self.rects:
            p.drawRect(r)


class LinksItem(pg.GraphicsObject):  # type: ignore[misc]
    """Allen relations between clips as curved links from one clip's block to the other's."""

    def __init__(self) -> None:
        super().__init__()
        self.links: list[tuple[QPointF, QPointF, str]] = []
        self.setZValue(5)

    def set_links(self, links: list[tuple[QPointF, QPointF, str]]) -> None:
        self.prepareGeometryChange()
        self.links = links
        self.update()

    def boundingRect(self) -> QRectF:
        out = QRectF()
        for a, b, _ in self.links:
            out = out.united(QRectF(a, b).normalized().adjusted(-1, -0.5, 1, 0.5))
        return out

    def paint(
        self, p: QPainter, option: QStyleOptionGraphicsItem, widget: QWidget | None = None
    ) -> None:
        px = _Pixels(p.transform())
        p.save()
        p.resetTransform()
        p.setPen(cosmetic_pen(palette_colour(QPalette.ColorRole.Link), 1.2, Qt.PenStyle.DotLine))
        for a, b, label in self.links:
            pa, pb = QPointF(px.x(a.x()), px.y(a.y())), QPointF(px.x(b.x()), px.y(b.y()))
            path = QPainterPath(pa)
            mid = (pa.x() + pb.x()) / 2
            path.cubicTo(QPointF(mid, pa.y()), QPointF(mid, pb.y()), pb)
            p.drawPath(path)
            p.drawText((pa + pb) / 2, label)
        p.restore()

"""A lane kept as an image of its painted pixels, so that repainting an unchanged lane is one
blit; drawn at the device's pixel ratio (image size × ratio, `setDevicePixelRatio`), so that
it is as crisp on a High-DPI screen as painting directly."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from PySide6.QtCore import QPoint, QRect, QRectF
from PySide6.QtGui import QImage, QPaintEngine, QPainter, QPixmap, QTransform

_UNROTATED = (
    QTransform.TransformationType.TxNone,
    QTransform.TransformationType.TxTranslate,
    QTransform.TransformationType.TxScale,
)


def stored_ratio(device: Any) -> float:
    """An image's or pixmap's width() counts its device pixels; a widget's, logical ones."""
    return float(device.devicePixelRatioF()) if isinstance(device, QImage | QPixmap) else 1.0


def pixel_ratio(p: QPainter) -> float | None:
    """Device pixels per logical pixel of what `p` paints on, from the painter's own transforms
    (its device transform has the ratio, its world transform not), which stay right when a
    widget's painting is redirected onto an image. None under a window-viewport mapping."""
    if p.viewTransformEnabled() and p.window() != p.viewport():
        return None
    world, device = p.transform().m11(), p.deviceTransform().m11()
    if not world or not device:
        return None
    return round(abs(device / world), 4)


def on_device(p: QPainter, exposed: QRectF) -> QRectF:
    """The part of `exposed` (item coordinates) that can reach the device: the painter's clip,
    or the device (a render onto an image may expose the whole lane, a million seconds)."""
    if p.hasClipping():
        return exposed.intersected(p.clipBoundingRect())
    device = p.device()
    stored = stored_ratio(device)
    shown = QRectF(0, 0, device.width() / stored, device.height() / stored)
    inverse, ok = p.transform().inverted()
    return exposed.intersected(inverse.mapRect(shown)) if ok else exposed


@dataclass
class _Kept:
    key: tuple[object, ...]
    refs: tuple[object, ...]
    region: QRect
    exposed: QRectF
    image: QImage


class LaneImage:
    """The last image a lane was painted into, and when it may be blitted again: the same
    zoom, scroll, pixel ratio, font, render hints and DPI, and the same `refs` (compared by
    identity: the content, selection, conflicts and colours the lane was painted with)."""

    def __init__(self) -> None:
        self._kept: _Kept | None = None

    @property
    def image(self) -> QImage | None:
        return self._kept.image if self._kept is not None else None

    def drop(self) -> None:
        self._kept = None

    def get(
        self,
        p: QPainter,
        transform: QTransform,
        lane: QRectF,
        exposed: QRectF,
        refs: tuple[object, ...],
        paint: Callable[[QPainter], None],
    ) -> tuple[QPoint, QImage] | None:
        """Where to draw which image of the lane (`lane`: its rows in logical pixels of `p`,
        which has no transform; `paint` paints it on a painter like `p`), drawing it afresh
        when anything it shows changed. None where painting directly is as good (a rotated or
        scaled device, a partial repaint the image does not cover)."""
        device = p.device()
        ratio = pixel_ratio(p)
        if (
            ratio is None
            or transform.type() not in _UNROTATED
            or p.paintEngine().type() != QPaintEngine.Type.Raster
        ):
            return None
        if p.hasClipping():
            bounds = p.clipBoundingRect()
        else:
            stored = stored_ratio(device)
            bounds = QRectF(0, 0, device.width() / stored, device.height() / stored)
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
            ratio,
            p.font().key(),
            p.renderHints(),
            device.logicalDpiX(),
            device.logicalDpiY(),
        )
        c = self._kept
        same = (
            c is not None
            and c.key == key
            and all(a is b for a, b in zip(c.refs, refs, strict=True))
        )
        if c is not None and same and c.region.contains(region) and c.exposed.contains(exposed):
            return c.region.topLeft(), c.image
        if c is not None and same and c.region.width() > region.width():
            return None  # a small repaint (under a dragged ghost): keep the image of the lane
        image = _painted(p, device, region, ratio, paint)
        if image is None:
            return None
        self._kept = _Kept(key, refs, region, QRectF(exposed), image)
        return region.topLeft(), image


def _painted(
    p: QPainter, device: Any, region: QRect, ratio: float, paint: Callable[[QPainter], None]
) -> QImage | None:
    """A new image of `region` (logical pixels) × `ratio`, painted by `paint`."""
    image = QImage(
        max(1, round(region.width() * ratio)),
        max(1, round(region.height() * ratio)),
        QImage.Format.Format_ARGB32_Premultiplied,
    )
    image.setDevicePixelRatio(ratio)
    image.setDotsPerMeterX(round(device.logicalDpiX() / 0.0254))
    image.setDotsPerMeterY(round(device.logicalDpiY() / 0.0254))
    if (image.logicalDpiX(), image.logicalDpiY()) != (device.logicalDpiX(), device.logicalDpiY()):
        return None  # text would come out another size than painted directly
    image.fill(0)
    q = QPainter(image)
    q.setRenderHints(p.renderHints())
    q.setFont(p.font())
    q.setPen(p.pen())
    q.setBrush(p.brush())
    q.translate(-region.x(), -region.y())
    paint(q)
    q.end()
    return image

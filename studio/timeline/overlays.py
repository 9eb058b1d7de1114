"""What the timeline draws over its lanes: the ghost of the clips being dragged, and the links
of Allen relations between clips (small items, cheap to move and repaint)."""

from __future__ import annotations

import pyqtgraph as pg
from PySide6.QtCore import QPointF, QRectF, Qt
from PySide6.QtGui import QBrush, QFontMetricsF, QPainter, QPainterPath
from PySide6.QtWidgets import QStyleOptionGraphicsItem, QWidget

from studio.timeline.painting import Pixels, TimelineColours, cosmetic_pen


class GhostItem(pg.GraphicsObject):  # type: ignore[misc]
    """The clips being dragged, drawn where they would go (a small item: cheap to move)."""

    def __init__(self) -> None:
        super().__init__()
        self.rects: list[QRectF] = []
        self.colours = TimelineColours.of()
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
        p.setPen(cosmetic_pen(self.colours.chosen_text, 1.0, Qt.PenStyle.DashLine))
        p.setBrush(QBrush(self.colours.ghost))
        for r in self.rects:
            p.drawRect(r)


class LinksItem(pg.GraphicsObject):  # type: ignore[misc]
    """Allen relations between clips as curved links from one clip's block to the other's."""

    def __init__(self) -> None:
        super().__init__()
        self.links: list[tuple[QPointF, QPointF, str]] = []
        self.colours = TimelineColours.of()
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
        px = Pixels(p.transform())
        p.save()
        p.resetTransform()
        p.setPen(cosmetic_pen(self.colours.link, 1.2, Qt.PenStyle.DotLine))
        ends = []
        for a, b, _label in self.links:
            pa, pb = QPointF(px.x(a.x()), px.y(a.y())), QPointF(px.x(b.x()), px.y(b.y()))
            path = QPainterPath(pa)
            mid = (pa.x() + pb.x()) / 2
            path.cubicTo(QPointF(mid, pa.y()), QPointF(mid, pb.y()), pb)
            p.drawPath(path)
            ends.append((pa, pb))
        metrics = QFontMetricsF(p.font())
        for at, label in label_places(ends, [lab for _a, _b, lab in self.links], metrics):
            p.drawText(at, label)
        p.restore()


def label_places(
    ends: list[tuple[QPointF, QPointF]], labels: list[str], metrics: QFontMetricsF
) -> list[tuple[QPointF, str]]:
    """Where each link's relation name is written (midway along it), leaving out a name that
    would overlap one already written: a run of `meets` between a walk's passes reads as one
    "meets", not "meetsmeetsmeets"."""
    placed: list[QRectF] = []
    out: list[tuple[QPointF, str]] = []
    for (pa, pb), label in zip(ends, labels, strict=True):
        at = (pa + pb) / 2
        box = metrics.boundingRect(label).translated(at).adjusted(-2, -1, 2, 1)
        if any(box.intersects(other) for other in placed):
            continue
        placed.append(box)
        out.append((at, label))
    return out

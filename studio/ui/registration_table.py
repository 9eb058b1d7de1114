"""The registration-table editor: rows are the animations (library and imported), columns the
H-Anim joints grouped by body region (a heading row names each region, the joints' short names
stand upright under it, the full names are their tooltips), cells 0/1/2. A click cycles a cell,
typing sets it; each edit is one SetRegistration on the undo stack. Joints where current clips
conflict are marked.
"""

from __future__ import annotations

from typing import Any

from PySide6.QtCore import (
    QAbstractTableModel,
    QModelIndex,
    QObject,
    QPersistentModelIndex,
    QRect,
    QSize,
    QSortFilterProxyModel,
    Qt,
)
from PySide6.QtGui import QColor, QFont, QPainter, QPaintEvent, QPalette
from PySide6.QtWidgets import (
    QApplication,
    QCheckBox,
    QHeaderView,
    QStyle,
    QStyleOptionHeader,
    QTableView,
    QVBoxLayout,
    QWidget,
)

from studio.edit import SetRegistration
from studio.engine.humanoid import Skeleton
from studio.engine.registration import Conflict
from studio.model.content import AnimationContent
from studio.model.project import Project
from studio.ui.session import Session

REGION_ORDER = (
    "pelvis",
    "spine",
    "neck",
    "head",
    "left_arm",
    "left_hand",
    "right_arm",
    "right_hand",
    "left_leg",
    "right_leg",
)
# Translucent, so they read on light and dark palettes alike.
VALUE_COLOURS = {1: QColor(240, 180, 0, 90), 2: QColor(0, 140, 255, 110)}
CONFLICT_COLOUR = QColor(230, 30, 30, 170)
REGION_ROLE = Qt.ItemDataRole.UserRole + 1
"""A column's body region, as its heading says it ("left arm")."""
SHORT_NAMES = {
    "HumanoidRoot": "root",
    "sacroiliac": "sacrum",
    "sternoclavicular": "sterno",
    "acromioclavicular": "acromio",
    "skullbase": "skull",
    "subtalar": "subtal",
    "midtarsal": "midtars",
    "metatarsal": "metatars",
}
Index = QModelIndex | QPersistentModelIndex
_ROOT = QModelIndex()


def joint_columns() -> list[tuple[str, str]]:
    """(joint, region) in region order, then skeleton order."""
    body = Skeleton.standard(2)
    pairs = list(zip(body.names, body.regions, strict=True))
    rank = {r: i for i, r in enumerate(REGION_ORDER)}
    return sorted(pairs, key=lambda p: rank.get(p[1], len(rank)))


def short_name(joint: str) -> str:
    """The joint's name under its region's heading: without the side (the heading has it),
    long anatomical names shortened (`l_acromioclavicular` -> `acromio`)."""
    bare = joint[2:] if joint[:2] in ("l_", "r_") else joint
    return SHORT_NAMES.get(bare, bare)


def region_title(region: str) -> str:
    return region.replace("_", " ")


def conflict_warnings(project: Project, conflicts: list[Conflict]) -> list[str]:
    """The conflicts as the status bar's warnings list them ("conflict: wave (c2) and walk (c1)
    both hold l_hip"); the clips' names looked up once for all of them."""
    if not conflicts:
        return []
    names = {clip.id: clip.name for _track, clip in project.clips()}

    def named(clip_id: str) -> str:
        return f"{names[clip_id]} ({clip_id})" if clip_id in names else clip_id

    return [
        f"conflict: {named(c.a)} and {named(c.b)} both hold {', '.join(c.joints)}"
        for c in conflicts
    ]


class RegistrationModel(QAbstractTableModel):
    def __init__(self, session: Session, parent: QObject | None = None) -> None:
        super().__init__(parent)
        self.session = session
        self.columns = joint_columns()
        self.rows: list[str] = []
        self.in_use: set[str] = set()
        self.conflicts: dict[str, set[str]] = {}
        session.changed.connect(lambda _c: self.refresh())
        session.reset.connect(self.refresh)
        self.refresh()

    def refresh(self) -> None:
        self.beginResetModel()
        project, library = self.session.project, self.session.library
        self.rows = sorted(library)
        self.in_use = {
            c.content.animation
            for _, c in project.clips()
            if isinstance(c.content, AnimationContent)
        }
        self.conflicts = {}
        for c in self.session.conflicts:
            for clip_id in (c.a, c.b):
                content = project.clip(clip_id).content
                if isinstance(content, AnimationContent):
                    self.conflicts.setdefault(content.animation, set()).update(c.joints)
        self.endResetModel()

    def rowCount(self, parent: Index = _ROOT) -> int:
        return 0 if parent.isValid() else len(self.rows)

    def columnCount(self, parent: Index = _ROOT) -> int:
        return 0 if parent.isValid() else len(self.columns)

    def value(self, row: int, column: int) -> int:
        animation, joint = self.rows[row], self.columns[column][0]
        override = self.session.project.registration.get(animation, {})
        if joint in override:
            return override[joint]
        return int(self.session.library[animation].registration.get(joint, 0))

    def is_conflict(self, row: int, column: int) -> bool:
        return self.columns[column][0] in self.conflicts.get(self.rows[row], set())

    def data(self, index: Index, role: int = Qt.ItemDataRole.DisplayRole) -> Any:
        if not index.isValid():
            return None
        r, c = index.row(), index.column()
        if role in (Qt.ItemDataRole.DisplayRole, Qt.ItemDataRole.EditRole):
            return self.value(r, c)
        if role == Qt.ItemDataRole.BackgroundRole:
            if self.is_conflict(r, c):
                return CONFLICT_COLOUR
            return VALUE_COLOURS.get(self.value(r, c))
        if role == Qt.ItemDataRole.FontRole and self.is_conflict(r, c):
            font = QFont(QApplication.font())
            font.setBold(True)
            return font
        if role == Qt.ItemDataRole.TextAlignmentRole:
            return int(Qt.AlignmentFlag.AlignCenter)
        if role == Qt.ItemDataRole.ToolTipRole:
            joint, region = self.columns[c]
            note = " — conflicts with another clip at this time" if self.is_conflict(r, c) else ""
            return f"{self.rows[r]}, {joint} ({region}): {self.value(r, c)}{note}"
        return None

    def headerData(
        self, section: int, orientation: Qt.Orientation, role: int = Qt.ItemDataRole.DisplayRole
    ) -> Any:
        horizontal = orientation == Qt.Orientation.Horizontal
        if role == Qt.ItemDataRole.DisplayRole:
            return short_name(self.columns[section][0]) if horizontal else self.rows[section]
        if role == REGION_ROLE and horizontal:
            return region_title(self.columns[section][1])
        if role == Qt.ItemDataRole.ToolTipRole:
            if horizontal:
                joint, region = self.columns[section]
                return f"{joint}, in the {region_title(region)} region"
            in_use = " (in use)" if self.rows[section] in self.in_use else ""
            return f"The animation {self.rows[section]}{in_use}"
        return None

    def flags(self, index: Index) -> Qt.ItemFlag:
        return super().flags(index) | Qt.ItemFlag.ItemIsEditable

    def setData(self, index: Index, value: Any, role: int = Qt.ItemDataRole.EditRole) -> bool:
        if role != Qt.ItemDataRole.EditRole or not index.isValid():
            return False
        try:
            v = int(str(value).strip())
        except ValueError:
            self.session.refused.emit(f"A registration value is 0, 1 or 2, not {value!r}")
            return False
        animation, joint = self.rows[index.row()], self.columns[index.column()][0]
        if v == self.value(index.row(), index.column()):
            return False
        return self.session.push(SetRegistration(animation, joint, v))

    def cycle(self, index: Index) -> bool:
        """0 → 1 → 2 → 0."""
        return self.setData(index, (self.value(index.row(), index.column()) + 1) % 3)


class InUseFilter(QSortFilterProxyModel):
    def __init__(self, parent: QObject | None = None) -> None:
        super().__init__(parent)
        self.only_in_use = False

    def set_only_in_use(self, on: bool) -> None:
        begin = getattr(self, "beginFilterChange", None)
        if begin is not None:  # Qt 6.10 and later
            begin()
            self.only_in_use = on
            self.endFilterChange()
        else:
            self.only_in_use = on
            self.invalidateRowsFilter()

    def filterAcceptsRow(self, source_row: int, source_parent: Index) -> bool:
        model = self.sourceModel()
        if not self.only_in_use or not isinstance(model, RegistrationModel):
            return True
        return model.rows[source_row] in model.in_use


class RegionHeader(QHeaderView):
    """The columns' header in two rows: each body region's name over its joints, and each
    joint's short name upright, so narrow columns show every name whole."""

    def __init__(self, parent: QWidget | None = None) -> None:
        super().__init__(Qt.Orientation.Horizontal, parent)
        self.setSectionsClickable(False)
        self.setHighlightSections(False)

    def band_h(self) -> int:
        """The region row's height."""
        return self.fontMetrics().height() + 6

    def regions(self) -> list[tuple[str, int, int]]:
        """(title, first column, last column) of each region, left to right."""
        model, spans = self.model(), list[tuple[str, int, int]]()
        for col in range(model.columnCount() if model is not None else 0):
            title = str(model.headerData(col, Qt.Orientation.Horizontal, REGION_ROLE))
            if spans and spans[-1][0] == title:
                spans[-1] = (title, spans[-1][1], col)
            else:
                spans.append((title, col, col))
        return spans

    def sizeHint(self) -> QSize:
        model, metrics = self.model(), self.fontMetrics()
        names = [
            str(model.headerData(c, Qt.Orientation.Horizontal))
            for c in range(model.columnCount() if model is not None else 0)
        ]
        longest = max((metrics.horizontalAdvance(n) for n in names), default=0)
        return QSize(super().sizeHint().width(), self.band_h() + longest + 10)

    def paintSection(self, painter: QPainter | None, rect: QRect, logicalIndex: int) -> None:
        if painter is None:
            return
        below = rect.adjusted(0, self.band_h(), 0, 0)
        self._paint_cell(painter, below, "")
        model = self.model()
        name = str(model.headerData(logicalIndex, Qt.Orientation.Horizontal)) if model else ""
        painter.save()
        painter.translate(below.center().x() + self.fontMetrics().ascent() // 2, below.bottom() - 5)
        painter.rotate(-90)  # upright, read from the bottom up as in a spreadsheet
        painter.drawText(0, 0, name)
        painter.restore()

    def paintEvent(self, e: QPaintEvent) -> None:
        super().paintEvent(e)
        painter = QPainter(self.viewport())
        for title, first, last in self.regions():
            x = self.sectionViewportPosition(first)
            right = self.sectionViewportPosition(last) + self.sectionSize(last)
            if right < 0 or x > self.viewport().width():
                continue
            band = QRect(x, 0, right - x, self.band_h())
            self._paint_cell(
                painter,
                band,
                self.fontMetrics().elidedText(title, Qt.TextElideMode.ElideRight, band.width() - 4),
            )
        painter.end()

    def _paint_cell(self, painter: QPainter, rect: QRect, text: str) -> None:
        option = QStyleOptionHeader()
        self.initStyleOption(option)
        option.rect, option.text = rect, text
        option.textAlignment = Qt.AlignmentFlag.AlignCenter
        self.style().drawControl(QStyle.ControlElement.CE_Header, option, painter, self)

    def fit_regions(self) -> None:
        """Widen the columns of a region whose name would not fit over them (head: one)."""
        metrics = self.fontMetrics()
        for title, first, last in self.regions():
            count = last - first + 1
            need = -(-(metrics.horizontalAdvance(title) + 8) // count)
            for col in range(first, last + 1):
                self.resizeSection(col, max(self.defaultSectionSize(), need))


class RegistrationPanel(QWidget):
    def __init__(self, session: Session, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.model = RegistrationModel(session, self)
        self.proxy = InUseFilter(self)
        self.proxy.setSourceModel(self.model)
        self.only_in_use = QCheckBox("Only animations in use", self)
        self.only_in_use.setToolTip("Show only the animations that clips of this project play")
        self.only_in_use.toggled.connect(self.proxy.set_only_in_use)
        self.table = QTableView(self)
        self.table.setObjectName("registrationView")
        self.header = RegionHeader(self.table)
        self.table.setHorizontalHeader(self.header)
        self.table.setModel(self.proxy)
        self.table.setToolTip("Click a cell to cycle 0 → 1 → 2, or type a value (F2)")
        self.table.setEditTriggers(
            QTableView.EditTrigger.AnyKeyPressed | QTableView.EditTrigger.EditKeyPressed
        )
        self.table.clicked.connect(lambda i: self.model.cycle(self.proxy.mapToSource(i)))
        column_w = self.fontMetrics().height() + 8  # a digit, or an upright name
        self.header.setMinimumSectionSize(column_w)
        self.header.setDefaultSectionSize(column_w)
        self.header.fit_regions()
        self.proxy.modelReset.connect(self.header.fit_regions)  # a reset gives default widths
        self.table.verticalHeader().setDefaultSectionSize(self.fontMetrics().height() + 6)
        self.table.setAlternatingRowColors(False)
        self.table.setPalette(self.palette())
        layout = QVBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        layout.addWidget(self.only_in_use)
        layout.addWidget(self.table)
        _ = QPalette  # the cells' colours are translucent over the palette's base

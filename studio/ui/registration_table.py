"""The registration-table editor: rows are the animations (library and imported), columns the
H-Anim joints grouped by body region, cells 0/1/2. A click cycles a cell, typing sets it; each
edit is one SetRegistration on the undo stack. Joints where current clips conflict are marked.
"""

from __future__ import annotations

from typing import Any

from PySide6.QtCore import (
    QAbstractTableModel,
    QModelIndex,
    QObject,
    QPersistentModelIndex,
    QSortFilterProxyModel,
    Qt,
)
from PySide6.QtGui import QColor, QFont, QPalette
from PySide6.QtWidgets import QApplication, QCheckBox, QTableView, QVBoxLayout, QWidget

from studio.edit import SetRegistration
from studio.engine.humanoid import Skeleton
from studio.engine.registration import find_conflicts
from studio.model.content import AnimationContent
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
Index = QModelIndex | QPersistentModelIndex
_ROOT = QModelIndex()


def joint_columns() -> list[tuple[str, str]]:
    """(joint, region) in region order, then skeleton order."""
    body = Skeleton.standard(2)
    pairs = list(zip(body.names, body.regions, strict=True))
    rank = {r: i for i, r in enumerate(REGION_ORDER)}
    return sorted(pairs, key=lambda p: rank.get(p[1], len(rank)))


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
        for c in find_conflicts(project, library, self.session.schedule):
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
            return self.columns[section][0] if horizontal else self.rows[section]
        if role == Qt.ItemDataRole.ToolTipRole:
            if horizontal:
                return f"{self.columns[section][0]}, in the {self.columns[section][1]} region"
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
        self.table.setModel(self.proxy)
        self.table.setToolTip("Click a cell to cycle 0 → 1 → 2, or type a value (F2)")
        self.table.setEditTriggers(
            QTableView.EditTrigger.AnyKeyPressed | QTableView.EditTrigger.EditKeyPressed
        )
        self.table.clicked.connect(lambda i: self.model.cycle(self.proxy.mapToSource(i)))
        self.table.horizontalHeader().setDefaultSectionSize(
            self.fontMetrics().horizontalAdvance("r_midtarsal")
        )
        self.table.setAlternatingRowColors(False)
        self.table.setPalette(self.palette())
        layout = QVBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        layout.addWidget(self.only_in_use)
        layout.addWidget(self.table)
        _ = QPalette  # the cells' colours are translucent over the palette's base

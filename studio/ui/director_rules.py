"""The director's rules table, editable: each edit becomes the project's partial override (meta
`director_rules`, only what differs from the defaults), refused with a message when the rules
parser cannot use it, else one undo step (SetMeta) saved with the project.
"""

from __future__ import annotations

import json
from typing import Any

from PySide6.QtCore import QAbstractItemModel, QModelIndex, QPersistentModelIndex, Qt
from PySide6.QtGui import QAction, QColor, QFont, QKeySequence
from PySide6.QtWidgets import (
    QAbstractItemView,
    QColorDialog,
    QComboBox,
    QDoubleSpinBox,
    QHBoxLayout,
    QLabel,
    QLineEdit,
    QStyledItemDelegate,
    QStyleOptionViewItem,
    QToolButton,
    QTreeWidget,
    QTreeWidgetItem,
    QVBoxLayout,
    QWidget,
)

from studio.director.rules import META_KEY, DirectorRulesError, default_table, merge
from studio.director.rules import project_override as read_override
from studio.edit import Change, SetMeta
from studio.ui.director_rule_edits import (
    check_override,
    edited_override,
    is_overridden,
    reset_override,
)
from studio.ui.director_rule_rows import (
    RuleGroup,
    RuleKind,
    RuleRow,
    parse_text,
    row_value,
    rule_groups,
    value_text,
)
from studio.ui.session import Session

ROW_ROLE = Qt.ItemDataRole.UserRole + 1
Index = QModelIndex | QPersistentModelIndex


def _row_of(index: Index) -> RuleRow | None:
    row = index.sibling(index.row(), 0).data(ROW_ROLE)
    return row if isinstance(row, RuleRow) else None


def _rgb(value: Any) -> QColor | None:
    if isinstance(value, list | tuple) and len(value) == 3:
        try:
            return QColor.fromRgbF(*(min(1.0, max(0.0, float(c))) for c in value))
        except (TypeError, ValueError):
            return None
    return None


class RuleDelegate(QStyledItemDelegate):
    """The value column's editors: a list of choices, a number box, or typed text."""

    def createEditor(self, parent: QWidget, option: QStyleOptionViewItem, index: Index) -> QWidget:
        row = _row_of(index)
        if row is None or row.kind is RuleKind.COLOR:
            edit = QLineEdit(parent)
            edit.setToolTip("r, g, b (each 0 to 1) or #rrggbb; Enter applies, Esc cancels")
            return edit
        if row.kind is RuleKind.NUMBER:
            box = QDoubleSpinBox(parent)
            box.setRange(row.low, row.high)
            box.setDecimals(3)
            box.setSingleStep(row.step)
            box.setToolTip(f"{row.low:g} to {row.high:g}; Enter applies, Esc cancels")
            return box
        combo = QComboBox(parent)
        combo.addItems(list(row.choices))
        combo.setEditable(row.kind is RuleKind.MODES)
        combo.setToolTip("Choose (or type) a value; Enter applies, Esc cancels")
        if row.kind is RuleKind.CHOICE:  # a choice applies as soon as it is picked
            combo.activated.connect(lambda _i: self._finish(combo))
        return combo

    def _finish(self, editor: QWidget) -> None:
        self.commitData.emit(editor)
        self.closeEditor.emit(editor, QStyledItemDelegate.EndEditHint.NoHint)

    def setEditorData(self, editor: QWidget, index: Index) -> None:
        text = str(index.data(Qt.ItemDataRole.EditRole) or "")
        if isinstance(editor, QDoubleSpinBox):
            try:
                editor.setValue(float(text))
            except ValueError:
                editor.clear()
        elif isinstance(editor, QComboBox):
            editor.setCurrentText(text)
        elif isinstance(editor, QLineEdit):
            editor.setText(text)

    def setModelData(self, editor: QWidget, model: QAbstractItemModel, index: Index) -> None:
        if isinstance(editor, QDoubleSpinBox):
            text = f"{round(editor.value(), 6):g}"
        elif isinstance(editor, QComboBox):
            text = editor.currentText()
        elif isinstance(editor, QLineEdit):
            text = editor.text()
        else:
            return
        model.setData(index, text, Qt.ItemDataRole.EditRole)


class RulesEditor(QWidget):
    """The table of every rule, grouped; overridden rules in bold, each resettable."""

    def __init__(self, session: Session, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.session = session
        self.items: dict[tuple[str, ...], QTreeWidgetItem] = {}
        self._layout_key: list[tuple[str, list[tuple[str, ...]]]] = []
        self._filling = False
        self._problem = ""
        self.tree = QTreeWidget(self)
        self.tree.setObjectName("directorRules")
        self.tree.setHeaderLabels(["Rule", "Value"])
        self.tree.setToolTip(
            "The director's rules; Enter, F2 or a double-click edits the value, Delete resets "
            "it. Bold: this project's own value (saved with it); the others are the defaults."
        )
        self.tree.setEditTriggers(QAbstractItemView.EditTrigger.NoEditTriggers)
        self.tree.setItemDelegateForColumn(1, RuleDelegate(self.tree))
        self.tree.setAlternatingRowColors(True)
        self.tree.itemActivated.connect(lambda item, _col: self.edit_item(item))
        self.tree.itemChanged.connect(self._on_item_changed)
        self.tree.currentItemChanged.connect(lambda *_: self._enable())
        self.reset_action = self._action(
            "&Reset rule", "Give the chosen rule its default back (Delete in the table)"
        )
        self.reset_action.setShortcut(QKeySequence(QKeySequence.StandardKey.Delete))
        self.reset_action.setShortcutContext(Qt.ShortcutContext.WidgetShortcut)
        self.reset_action.triggered.connect(self.reset_current)
        self.reset_all_action = self._action("Reset &all", "Give every rule its default back")
        self.reset_all_action.triggered.connect(self.reset_all)
        self.colour_action = self._action("&Colour…", "Pick the chosen colour rule's colour")
        self.colour_action.triggered.connect(self.pick_colour)
        edit = QAction("Edit value", self.tree)
        edit.setShortcut(QKeySequence(Qt.Key.Key_F2))
        edit.setShortcutContext(Qt.ShortcutContext.WidgetShortcut)
        edit.triggered.connect(lambda: self.edit_item(self.tree.currentItem()))
        self.tree.addAction(edit)
        for action in (self.reset_action, self.colour_action, self.reset_all_action):
            self.tree.addAction(action)
        self.tree.setContextMenuPolicy(Qt.ContextMenuPolicy.ActionsContextMenu)
        buttons = QHBoxLayout()
        self.buttons: list[QToolButton] = []
        for action in (self.reset_action, self.reset_all_action, self.colour_action):
            button = QToolButton(self)
            button.setDefaultAction(action)
            button.setFocusPolicy(Qt.FocusPolicy.StrongFocus)
            buttons.addWidget(button)
            self.buttons.append(button)
        buttons.addStretch(1)
        self.message = QLabel(self)
        self.message.setObjectName("directorRulesMessage")
        self.message.setWordWrap(True)
        self.message.setToolTip(
            "Why the last rule edit was refused, or why the rules cannot be read"
        )
        layout = QVBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        layout.addWidget(self.tree, 1)
        layout.addLayout(buttons)
        layout.addWidget(self.message)
        session.changed.connect(self._on_changed)
        session.reset.connect(self.show_rules)
        self.show_rules()

    def _action(self, text: str, tip: str) -> QAction:
        action = QAction(text, self)
        action.setToolTip(tip)
        action.setStatusTip(tip)
        return action

    # -- showing -------------------------------------------------------------------------
    def override(self) -> tuple[dict[str, Any], str]:
        """The project's partial table and, when it cannot be read, why ({} then)."""
        try:
            return read_override(self.session.project), ""
        except DirectorRulesError as e:
            return {}, str(e)

    def current_row(self) -> RuleRow | None:
        item = self.tree.currentItem()
        return _row_of(self.tree.indexFromItem(item)) if item is not None else None

    def show_rules(self) -> None:
        """Fill the table from the defaults and the project's override."""
        override, problem = self.override()
        table = merge(default_table(), override)
        groups = rule_groups(table)
        key = [(g.title, [r.path for r in g.rows]) for g in groups]
        self._filling = True
        try:
            if key != self._layout_key:
                self._build(groups)
                self._layout_key = key
            bold = QFont(self.tree.font())
            bold.setBold(True)
            for group_index, group in enumerate(groups):
                top = self.tree.topLevelItem(group_index)
                assert top is not None, "the groups were just built"
                changed = 0
                for row in group.rows:
                    changed += self._show_row(self.items[row.path], row, table, override, bold)
                top.setText(1, f"{changed} changed" if changed else "")
                top.setFont(0, bold if changed else self.tree.font())
        finally:
            self._filling = False
        if problem:
            self.message.setText(f"{problem}. Reset all gives the defaults back.")
        elif self._problem:
            self.message.clear()
        self._problem = problem
        self._enable()

    def _build(self, groups: list[RuleGroup]) -> None:
        current = self.current_row()
        path = current.path if current is not None else None
        self.tree.clear()
        self.items = {}
        for group in groups:
            top = QTreeWidgetItem(self.tree, [group.title, ""])
            top.setToolTip(0, group.tip)
            top.setFlags(Qt.ItemFlag.ItemIsEnabled)
            for row in group.rows:
                item = QTreeWidgetItem(top, [row.label, ""])
                item.setData(0, ROW_ROLE, row)
                item.setFlags(
                    Qt.ItemFlag.ItemIsEnabled
                    | Qt.ItemFlag.ItemIsSelectable
                    | Qt.ItemFlag.ItemIsEditable
                )
                self.items[row.path] = item
        self.tree.expandAll()
        self.tree.resizeColumnToContents(0)
        if path is not None and path in self.items:
            self.tree.setCurrentItem(self.items[path])

    def _show_row(
        self,
        item: QTreeWidgetItem,
        row: RuleRow,
        table: dict[str, Any],
        override: dict[str, Any],
        bold: QFont,
    ) -> int:
        value = row_value(table, row)
        text = value_text(row, value)
        default = value_text(row, row_value(default_table(), row)) or "none"
        mine = is_overridden(override, row)
        item.setText(1, text)
        for column in (0, 1):
            item.setFont(column, bold if mine else self.tree.font())
        colour = _rgb(value) if row.kind is RuleKind.COLOR else None
        item.setData(1, Qt.ItemDataRole.DecorationRole, colour)
        whose = f"this project's value; the default is {default}" if mine else "the default"
        tip = f"{row.tip}.\n{row.name} = {text} ({whose})"
        item.setToolTip(0, tip)
        item.setToolTip(1, tip)
        return int(mine)

    def is_overridden(self, path: tuple[str, ...]) -> bool:
        """Whether the row at `path` shows the project's own value (bold)."""
        return self.items[path].font(0).bold()

    def _enable(self) -> None:
        row = self.current_row()
        override, problem = self.override()
        self.reset_action.setEnabled(row is not None and is_overridden(override, row))
        self.colour_action.setEnabled(row is not None and row.kind is RuleKind.COLOR)
        self.reset_all_action.setEnabled(bool(problem) or META_KEY in self.session.project.meta)

    def _on_changed(self, change: Change) -> None:
        if change.head:
            self.show_rules()

    # -- editing -------------------------------------------------------------------------
    def edit_item(self, item: QTreeWidgetItem | None) -> None:
        if item is not None and _row_of(self.tree.indexFromItem(item)) is not None:
            self.tree.editItem(item, 1)

    def _on_item_changed(self, item: QTreeWidgetItem, column: int) -> None:
        row = _row_of(self.tree.indexFromItem(item))
        if self._filling or column != 1 or row is None:
            return
        if not self.set_rule(row, item.text(1)):
            self.show_rules()  # a refused value: the table shows the rule as it is again

    def set_rule(self, row: RuleRow, text: str) -> bool:
        """Give `row` the value `text` stands for: one undo step, or refused with a message."""
        override, problem = self.override()
        if problem:
            return self._refuse(row, f"the project's rules cannot be read ({problem})")
        value = parse_text(row, text)
        label = f"Director rule {row.name} = {value_text(row, value)}"
        return self._push(row, edited_override(override, row, value), override, label)

    def reset_rule(self, row: RuleRow) -> bool:
        override, problem = self.override()
        if problem:
            return self.reset_all()
        label = f"Director rule {row.name} reset to default"
        return self._push(row, reset_override(override, row), override, label)

    def reset_current(self) -> bool:
        row = self.current_row()
        return row is not None and self.reset_rule(row)

    def reset_all(self) -> bool:
        if META_KEY not in self.session.project.meta:
            return False
        self.message.clear()
        return self.session.push(SetMeta(META_KEY, None, label="Director rules reset to defaults"))

    def _push(self, row: RuleRow, new: dict[str, Any], old: dict[str, Any], label: str) -> bool:
        if new == old:
            return False
        why = check_override(new)
        if why:
            return self._refuse(row, why)
        self.message.clear()
        text = json.dumps(new, ensure_ascii=False) if new else None
        return self.session.push(SetMeta(META_KEY, text, label=label))

    def _refuse(self, row: RuleRow, why: str) -> bool:
        message = f"Director rule {row.name} refused: {why}"
        self.message.setText(message)
        self.session.refused.emit(message)
        return False

    def pick_colour(self) -> bool:
        row = self.current_row()
        if row is None or row.kind is not RuleKind.COLOR:
            return False
        override, _ = self.override()
        initial = _rgb(row_value(merge(default_table(), override), row)) or QColor("white")
        colour = self._ask_colour(initial, f"Colour for {row.label}")
        return colour is not None and self.set_rule(row, colour.name())

    def _ask_colour(self, initial: QColor, title: str) -> QColor | None:
        colour = QColorDialog.getColor(initial, self, title)
        return colour if colour.isValid() else None

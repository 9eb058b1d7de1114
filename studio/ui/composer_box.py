"""The composer box: a line edit with history. Enter composes the text into the project at the
playhead (studio.composer's `compose`) as one undoable step and shows what was understood and
what could not be used.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable
from typing import Any

from PySide6.QtCore import QStringListModel, Qt
from PySide6.QtGui import QKeyEvent
from PySide6.QtWidgets import QCompleter, QLabel, QLineEdit, QVBoxLayout, QWidget

from studio.ui.session import Session

Compose = Callable[..., Any]


def find_compose() -> tuple[Compose | None, str]:
    """studio.composer's compose(text, project, at_s=None), or None and why not."""
    for module_name in ("studio.composer", "studio.composer.compose"):
        try:
            module = importlib.import_module(module_name)
        except ImportError:
            continue
        found = getattr(module, "compose", None)
        if callable(found):
            return found, ""
    return None, "composer not available (studio.composer has no compose() yet)"


class HistoryLineEdit(QLineEdit):
    """Up and Down walk through what was typed before."""

    def __init__(self, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.history: list[str] = []
        self._at = 0

    def remember(self, text: str) -> None:
        if text and (not self.history or self.history[-1] != text):
            self.history.append(text)
        self._at = len(self.history)

    def keyPressEvent(self, ev: QKeyEvent) -> None:
        if ev.key() in (Qt.Key.Key_Up, Qt.Key.Key_Down) and self.history:
            step = -1 if ev.key() == Qt.Key.Key_Up else 1
            self._at = max(0, min(len(self.history), self._at + step))
            self.setText(self.history[self._at] if self._at < len(self.history) else "")
            return
        super().keyPressEvent(ev)


class ComposerBox(QWidget):
    def __init__(self, session: Session, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.session = session
        self.compose, why = find_compose()
        self.line = HistoryLineEdit(self)
        self.line.setObjectName("composerLine")
        self.line.setPlaceholderText("John waved while he walked to the door")
        self.line.setToolTip(
            "Type a sentence and press Enter: it is composed at the playhead (Up: history)"
        )
        self._words = QStringListModel(self)
        self.line.setCompleter(QCompleter(self._words, self))
        self.understood = QLabel(self)
        self.understood.setObjectName("composerUnderstood")
        self.understood.setWordWrap(True)
        self.understood.setToolTip("What the composer understood")
        self.problems = QLabel(self)
        self.problems.setObjectName("composerProblems")
        self.problems.setWordWrap(True)
        self.problems.setToolTip("What the composer could not use")
        layout = QVBoxLayout(self)
        layout.addWidget(self.line)
        layout.addWidget(self.understood)
        layout.addWidget(self.problems)
        layout.addStretch(1)
        self.line.returnPressed.connect(lambda: self.submit(self.line.text()))
        if self.compose is None:
            self.understood.setText(why)
            self.line.setEnabled(False)

    def submit(self, text: str) -> bool:
        """Compose `text` at the playhead; True when it changed the project."""
        text = text.strip()
        if not text:
            return False
        if self.compose is None:
            self.understood.setText("composer not available")
            return False
        try:
            result = self.compose(text, self.session.project, at_s=self.session.playhead_s)
        except Exception as e:  # the composer's own errors are for the user to read
            self.problems.setText(f"Could not compose: {e}")
            return False
        self.line.remember(text)
        self._words.setStringList(self.line.history)
        self.understood.setText(_lines(getattr(result, "understood", ())) or "Nothing understood")
        self.problems.setText(_lines(getattr(result, "problems", ())))
        macro = getattr(result, "macro", None)
        if macro is None or not getattr(macro, "children", (1,)):
            return False
        if self.session.push(macro):
            self.line.clear()
            return True
        self.problems.setText(self.session.last_error)
        return False


def _lines(items: Any) -> str:
    if isinstance(items, str):
        return items
    return "\n".join(str(getattr(i, "text", i)) for i in items)

"""The composer box: a line edit with history. Enter composes the text into the project after
its end (or at the playhead) as one undoable step, the way `studio compose` does (speech
synthesised, relations kept, lines lip-synced: studio.speech.compose_speech, in the
background), and shows what was understood and what could not be used.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable
from typing import Any

from PySide6.QtCore import QStringListModel, Qt, Signal
from PySide6.QtGui import QKeyEvent
from PySide6.QtWidgets import (
    QComboBox,
    QCompleter,
    QHBoxLayout,
    QLabel,
    QLineEdit,
    QScrollArea,
    QSizePolicy,
    QVBoxLayout,
    QWidget,
)

from studio.model.content import SpeechContent
from studio.ui.jobs import BackgroundJob
from studio.ui.session import Session
from studio.ui.spoken_jobs import SpokenJobs

AFTER_THE_END, AT_THE_PLAYHEAD = "after the end", "at the playhead"
RESULT_LINES = 3
"""How many lines of what was understood show before the result scrolls."""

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
    """The line, where it places what it composes, and what it understood."""

    composed = Signal(bool)  # True when the composition changed the project

    def __init__(self, session: Session, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.session = session
        self.jobs = SpokenJobs(session, self)
        self.compose, why = find_compose()
        self.line = HistoryLineEdit(self)
        self.line.setObjectName("composerLine")
        self.line.setPlaceholderText("John waved while he walked to the door")
        self.line.setToolTip(
            "Type a sentence and press Enter: it is composed after the project's end or at the"
            " playhead, spoken and lip-synced as `studio compose` does (Up: history)"
        )
        self._words = QStringListModel(self)
        self.line.setCompleter(QCompleter(self._words, self))
        self.placement = QComboBox(self)
        self.placement.setObjectName("composerPlacement")
        self.placement.addItems([AFTER_THE_END, AT_THE_PLAYHEAD])
        self.placement.setToolTip(
            "Where the sentence goes: after everything the project holds (as `studio compose"
            " --into`), or from the playhead"
        )
        self.understood = _label(self, "composerUnderstood", "What the composer understood")
        self.problems = _label(self, "composerProblems", "What the composer could not use")
        row = QHBoxLayout()
        row.addWidget(self.line, 1)
        row.addWidget(self.placement)
        layout = QVBoxLayout(self)
        layout.setContentsMargins(4, 2, 4, 2)
        layout.setSpacing(2)
        layout.addLayout(row)
        self.results = _results(self, self.understood, self.problems)
        layout.addWidget(self.results)
        # Only as tall as what it shows: the spare height is the preview's and the timeline's;
        # a long result scrolls instead of growing the window past the screen.
        self.setSizePolicy(QSizePolicy.Policy.Preferred, QSizePolicy.Policy.Maximum)
        self._row = row
        self.line.returnPressed.connect(lambda: self.submit(self.line.text()))
        self.jobs.composed.connect(self._on_composed)
        self.jobs.failed.connect(self._on_failed)
        self._text = ""
        self._before: set[str] = set()
        if self.compose is None:
            self.understood.setText(why)
            self.line.setEnabled(False)
        self.fit_results()

    def fit_results(self) -> None:
        """Show the result as tall as its text, up to RESULT_LINES lines (then it scrolls);
        hide it while there is none."""
        shown = bool(self.understood.text() or self.problems.text())
        self.results.setVisible(shown)
        inner = self.results.widget()
        assert inner is not None  # set by _results
        width = max(self.results.viewport().width(), self.width() - 12, 200)
        content_h = inner.heightForWidth(width) if inner.hasHeightForWidth() else -1
        content_h = content_h if content_h > 0 else inner.sizeHint().height()
        most_h = RESULT_LINES * self.fontMetrics().lineSpacing()
        results_h = min(most_h, content_h)
        self.results.setFixedHeight(results_h)
        # No taller than that: a window made taller gives the height to the other docks.
        self.setMaximumHeight(self._row.sizeHint().height() + 4 + (results_h + 2 if shown else 0))

    def at_s(self) -> float | None:
        """Where the next composition starts (None: after the project's end)."""
        if self.placement.currentText() == AT_THE_PLAYHEAD:
            return self.session.playhead_s
        return None

    def submit(self, text: str) -> BackgroundJob | None:
        """Start composing `text`; the job (its `done` lands the edit), or None if not begun."""
        text = text.strip()
        if not text:
            return None
        if self.compose is None:
            self.understood.setText("composer not available")
            return None
        self._text = text
        self._before = {c.id for _, c in self.session.project.clips()}
        job = self.jobs.compose(text, self.compose, self.at_s())
        if job is not None:
            self.understood.setText(f"{job.title}…")
            self.problems.setText("")
            self.fit_results()
        return job

    def _on_failed(self, why: str) -> None:
        self.problems.setText(why)
        self.fit_results()
        self.composed.emit(False)

    def _on_composed(self, result: Any) -> None:
        composition = result.composition
        self.line.remember(self._text)
        self._words.setStringList(self.line.history)
        self.understood.setText(_lines(composition.understood) or "Nothing understood")
        problems = [*map(str, composition.problems), *result.warnings]
        added = {c.id for _, c in self.session.project.clips()} - self._before
        problems += self._overlaps(added)
        self.problems.setText(_lines(problems))
        self.fit_results()
        changed = bool(added) or (bool(result.edit.children) and not self.session.last_error)
        if changed:
            self.line.clear()
        self.composed.emit(changed)

    def _overlaps(self, added: set[str]) -> list[str]:
        """A new line that one voice would say over one of its own: said, as it is audible."""
        schedule, found = self.session.schedule, []
        for track in self.session.project.tracks:
            spans = {
                c.id: schedule.clip_ranges[c.id]
                for c in track.clips
                if isinstance(c.content, SpeechContent) and c.id in schedule.clip_ranges
            }
            for new in added & set(spans):
                for old, span in spans.items():
                    if old != new and old not in added and span.overlaps(spans[new]):
                        found.append(f"{new} is said over {old} on {track.id}: move one of them")
        return found


def _label(parent: QWidget, name: str, tip: str) -> QLabel:
    label = QLabel(parent)
    label.setObjectName(name)
    label.setWordWrap(True)
    label.setToolTip(tip)
    return label


def _results(parent: QWidget, *labels: QLabel) -> QScrollArea:
    """What the last sentence gave, in a scroll area at most RESULT_LINES lines tall."""
    inner = QWidget()
    column = QVBoxLayout(inner)
    column.setContentsMargins(0, 0, 0, 0)
    column.setSpacing(2)
    for label in labels:
        column.addWidget(label)
    area = QScrollArea(parent)
    area.setObjectName("composerResults")
    area.setWidget(inner)
    area.setWidgetResizable(True)
    area.setFrameShape(QScrollArea.Shape.NoFrame)
    area.setHorizontalScrollBarPolicy(Qt.ScrollBarPolicy.ScrollBarAlwaysOff)
    return area


def _lines(items: Any) -> str:
    if isinstance(items, str):
        return items
    return "\n".join(str(getattr(i, "text", i)) for i in items)

"""The studio's preferences (ruler units, autosave interval, theme), kept in QSettings, and the
Edit ▸ Preferences dialog that edits them.

Stored values are read tolerantly: anything that is not a value the studio knows (a hand-edited
or older settings file) falls back to its default rather than stopping the studio.
"""

from __future__ import annotations

import dataclasses
from typing import Any

from PySide6.QtCore import QSettings
from PySide6.QtWidgets import (
    QAbstractButton,
    QComboBox,
    QDialog,
    QDialogButtonBox,
    QFormLayout,
    QLabel,
    QSpinBox,
    QVBoxLayout,
    QWidget,
)

from studio.ui.theme import Theme

RULER_KEY = "ruler/frames"
AUTOSAVE_KEY = "autosave/interval_min"
THEME_KEY = "appearance/theme"
AUTOSAVE_MAX_MIN = 120


@dataclasses.dataclass(frozen=True)
class Preferences:
    """What the user chose; the defaults are what a first start shows."""

    ruler_frames: bool = False
    """The timeline ruler counts frames (at the project's frame rate) instead of seconds."""
    autosave_min: int = 1
    """Minutes between autosaves of unsaved work; 0: no autosave."""
    theme: Theme = Theme.SYSTEM

    @property
    def autosave_ms(self) -> int:
        return self.autosave_min * 60_000

    @classmethod
    def load(cls, stored: QSettings) -> Preferences:
        default = cls()
        return cls(
            ruler_frames=_as_bool(stored.value(RULER_KEY), default.ruler_frames),
            autosave_min=_as_minutes(stored.value(AUTOSAVE_KEY), default.autosave_min),
            theme=_as_theme(stored.value(THEME_KEY), default.theme),
        )

    def save(self, stored: QSettings) -> None:
        stored.setValue(RULER_KEY, self.ruler_frames)
        stored.setValue(AUTOSAVE_KEY, self.autosave_min)
        stored.setValue(THEME_KEY, self.theme.value)
        stored.sync()


def _as_bool(value: Any, default: bool) -> bool:
    if isinstance(value, bool):
        return value
    text = str(value).strip().lower() if isinstance(value, str | int) else ""
    if text in ("true", "1", "yes", "on"):
        return True
    if text in ("false", "0", "no", "off"):
        return False
    return default


def _as_minutes(value: Any, default: int) -> int:
    try:
        minutes = int(str(value).strip()) if isinstance(value, str | int) else default
    except ValueError:
        return default
    return minutes if 0 <= minutes <= AUTOSAVE_MAX_MIN else default


def _as_theme(value: Any, default: Theme) -> Theme:
    try:
        return Theme(str(value).strip().lower()) if isinstance(value, str) else default
    except ValueError:
        return default


class PreferencesDialog(QDialog):
    """Edit ▸ Preferences: OK applies and stores (by the window), Cancel changes nothing,
    Restore Defaults puts the defaults in the fields (OK still to apply them)."""

    def __init__(self, current: Preferences, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setObjectName("preferencesDialog")
        self.setWindowTitle("Preferences")
        self.ruler = QComboBox(self)
        self.ruler.setObjectName("rulerUnits")
        self.ruler.addItem("Seconds", "seconds")
        self.ruler.addItem("Frames", "frames")
        self.ruler.setToolTip(
            "How the timeline ruler counts time: seconds, or frames at the project's frame rate"
        )
        self.autosave = QSpinBox(self)
        self.autosave.setObjectName("autosaveMinutes")
        self.autosave.setRange(0, AUTOSAVE_MAX_MIN)
        self.autosave.setSuffix(" min")
        self.autosave.setSpecialValueText("Off")
        self.autosave.setToolTip(
            "Minutes between autosaves of unsaved work (to NAME.eml.autosave beside the"
            " project); 0 turns autosave off"
        )
        self.theme = QComboBox(self)
        self.theme.setObjectName("theme")
        for theme in Theme:
            self.theme.addItem(theme.label, theme.value)
        self.theme.setToolTip(
            "Light or dark colours; Follow the system changes with the system's setting"
        )
        form = QFormLayout()
        for text, field in (
            ("Timeline &ruler:", self.ruler),
            ("&Autosave every:", self.autosave),
            ("&Theme:", self.theme),
        ):
            label = QLabel(text, self)
            label.setBuddy(field)
            label.setToolTip(field.toolTip())
            form.addRow(label, field)
        Button = QDialogButtonBox.StandardButton
        self.buttons = QDialogButtonBox(
            Button.Ok | Button.Cancel | Button.RestoreDefaults, parent=self
        )
        for button, tip in (
            (Button.Ok, "Use these preferences now and keep them for the next start"),
            (Button.Cancel, "Close without changing anything"),
            (Button.RestoreDefaults, "Put the default values in the fields (OK to use them)"),
        ):
            widget = self.buttons.button(button)
            if widget is not None:
                widget.setToolTip(tip)
        self.buttons.accepted.connect(self.accept)
        self.buttons.rejected.connect(self.reject)
        self.buttons.clicked.connect(self._on_clicked)
        layout = QVBoxLayout(self)
        layout.addLayout(form)
        layout.addWidget(self.buttons)
        QWidget.setTabOrder(self.ruler, self.autosave)
        QWidget.setTabOrder(self.autosave, self.theme)
        QWidget.setTabOrder(self.theme, self.buttons)
        self.set_preferences(current)
        self.ruler.setFocus()

    @staticmethod
    def ask(current: Preferences, parent: QWidget | None = None) -> Preferences | None:
        """What the user chose, or None if they cancelled."""
        dialog = PreferencesDialog(current, parent)
        try:
            accepted = dialog.exec() == QDialog.DialogCode.Accepted
            return dialog.preferences() if accepted else None
        finally:
            dialog.deleteLater()

    def set_preferences(self, prefs: Preferences) -> None:
        self.ruler.setCurrentIndex(
            self.ruler.findData("frames" if prefs.ruler_frames else "seconds")
        )
        self.autosave.setValue(prefs.autosave_min)
        self.theme.setCurrentIndex(self.theme.findData(prefs.theme.value))

    def preferences(self) -> Preferences:
        """What the fields say now."""
        return Preferences(
            ruler_frames=self.ruler.currentData() == "frames",
            autosave_min=self.autosave.value(),
            theme=_as_theme(self.theme.currentData(), Theme.SYSTEM),
        )

    def _on_clicked(self, button: QAbstractButton) -> None:
        if self.buttons.standardButton(button) == QDialogButtonBox.StandardButton.RestoreDefaults:
            self.set_preferences(Preferences())

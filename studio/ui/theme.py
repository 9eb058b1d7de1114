"""The studio's light and dark themes: follow the system's colour scheme (Qt's style hints, live
as it changes), or force light or dark.

The platform is asked first (`QStyleHints.setColorScheme`, Qt 6.8 and later), so native parts
such as title bars follow where it can. Where what the platform then shows is not the scheme
wanted (it ignores the request, as the offscreen and plain X11 platforms do, or its style stays
light), the studio sets its own light or dark palette on the application, in the Fusion style
when the current style draws natively and would ignore a palette.
"""

from __future__ import annotations

import enum

from PySide6.QtCore import QObject, Qt, QTimer
from PySide6.QtGui import QColor, QGuiApplication, QPalette
from PySide6.QtWidgets import QApplication

Role, Group = QPalette.ColorRole, QPalette.ColorGroup

PALETTE_BLIND_STYLES = frozenset({"windowsvista", "macos"})
"""Styles that draw with the platform's theme engine and ignore most of a palette (Qt's docs)."""

DARK_BELOW_LIGHTNESS = 128
"""A palette whose window colour is darker than this (HSL lightness, 0–255) is a dark one."""


class Theme(enum.Enum):
    """What the user chose in Preferences; the value is what QSettings stores."""

    SYSTEM = "system"
    LIGHT = "light"
    DARK = "dark"

    @property
    def label(self) -> str:
        return {"system": "Follow the system", "light": "Light", "dark": "Dark"}[self.value]


_LIGHT = {
    Role.Window: "#efefef",
    Role.WindowText: "#1a1a1a",
    Role.Base: "#ffffff",
    Role.AlternateBase: "#f2f2f2",
    Role.ToolTipBase: "#ffffdc",
    Role.ToolTipText: "#1a1a1a",
    Role.PlaceholderText: "#7a7a7a",
    Role.Text: "#1a1a1a",
    Role.Button: "#efefef",
    Role.ButtonText: "#1a1a1a",
    Role.BrightText: "#ffffff",
    Role.Light: "#ffffff",
    Role.Midlight: "#e3e3e3",
    Role.Mid: "#a0a0a0",
    Role.Dark: "#9f9f9f",
    Role.Shadow: "#767676",
    Role.Highlight: "#308cc6",
    Role.HighlightedText: "#ffffff",
    Role.Link: "#0b57c2",
    Role.LinkVisited: "#7a2fb0",
}
_LIGHT_DISABLED = {
    Role.WindowText: "#8c8c8c",
    Role.Text: "#8c8c8c",
    Role.ButtonText: "#8c8c8c",
    Role.Highlight: "#b4b4b4",
    Role.HighlightedText: "#f0f0f0",
}
_DARK = {
    Role.Window: "#353535",
    Role.WindowText: "#e8e8e8",
    Role.Base: "#252525",
    Role.AlternateBase: "#303030",
    Role.ToolTipBase: "#454545",
    Role.ToolTipText: "#e8e8e8",
    Role.PlaceholderText: "#8c8c8c",
    Role.Text: "#e8e8e8",
    Role.Button: "#3c3c3c",
    Role.ButtonText: "#e8e8e8",
    Role.BrightText: "#ff6b6b",
    Role.Light: "#575757",
    Role.Midlight: "#474747",
    Role.Mid: "#707070",  # clip outlines in the timeline: visible on Base and on Button
    Role.Dark: "#1e1e1e",
    Role.Shadow: "#141414",
    Role.Highlight: "#2a82da",
    Role.HighlightedText: "#ffffff",
    Role.Link: "#6cb4ff",  # relation links in the timeline: readable on the dark Base
    Role.LinkVisited: "#c39bff",
}
_DARK_DISABLED = {
    Role.WindowText: "#7f7f7f",
    Role.Text: "#7f7f7f",
    Role.ButtonText: "#7f7f7f",
    Role.Highlight: "#505050",
    Role.HighlightedText: "#b4b4b4",
}


def studio_palette(scheme: Qt.ColorScheme) -> QPalette:
    """The studio's own palette for a light or a dark scheme (Unknown: light)."""
    dark = scheme == Qt.ColorScheme.Dark
    palette = QPalette()
    for role, colour in (_DARK if dark else _LIGHT).items():
        palette.setColor(role, QColor(colour))
    for role, colour in (_DARK_DISABLED if dark else _LIGHT_DISABLED).items():
        palette.setColor(Group.Disabled, role, QColor(colour))
    return palette


def is_dark(palette: QPalette) -> bool:
    return palette.color(Role.Window).lightness() < DARK_BELOW_LIGHTNESS


def scheme_to_show(theme: Theme, system: Qt.ColorScheme) -> Qt.ColorScheme:
    """The scheme the studio should look like: the forced one, else the system's (which may
    be Unknown: then the platform's palette is kept as it is)."""
    if theme is Theme.LIGHT:
        return Qt.ColorScheme.Light
    if theme is Theme.DARK:
        return Qt.ColorScheme.Dark
    return system


class ThemeController(QObject):
    """Keeps the application's palette on the chosen theme; one per QApplication (`of`)."""

    def __init__(self, app: QApplication) -> None:
        super().__init__(app)
        self.setObjectName("studioTheme")
        self.app = app
        self.theme = Theme.SYSTEM
        self.system = app.styleHints().colorScheme()
        self._native_style = app.style().name()
        self._overridden = False
        self._shown: tuple[Theme, Qt.ColorScheme] | None = None
        app.styleHints().colorSchemeChanged.connect(self.follow)

    @staticmethod
    def of(app: QApplication) -> ThemeController:
        found = app.findChild(ThemeController, "studioTheme")
        return found if isinstance(found, ThemeController) else ThemeController(app)

    def apply(self, theme: Theme) -> None:
        """Show `theme` now, and keep showing it as the system's scheme changes."""
        self.theme = theme
        hints = self.app.styleHints()
        if theme is Theme.SYSTEM:
            if hasattr(hints, "unsetColorScheme"):  # Qt 6.8 and later
                hints.unsetColorScheme()
        elif hasattr(hints, "setColorScheme"):
            hints.setColorScheme(scheme_to_show(theme, Qt.ColorScheme.Unknown))
        self.system = hints.colorScheme()
        if self._shown != (theme, self.system):  # each new window applies it again
            self._update()

    def follow(self, scheme: Qt.ColorScheme) -> None:
        """The system's scheme became `scheme` (styleHints().colorSchemeChanged)."""
        self.system = scheme
        # Later, so that Qt has put the platform's new palette in place before it is judged.
        QTimer.singleShot(0, self, self._update)

    def _update(self) -> None:
        self._shown = (self.theme, self.system)
        wanted = scheme_to_show(self.theme, self.system)
        if self._overridden:  # back to the platform's own palette and style, to judge them
            self._overridden = False
            if self.app.style().name() != self._native_style:
                self.app.setStyle(self._native_style)
            self.app.setPalette(QPalette())
        if wanted == Qt.ColorScheme.Unknown:
            return
        if is_dark(QGuiApplication.palette()) == (wanted == Qt.ColorScheme.Dark):
            return
        if self.app.style().name().lower() in PALETTE_BLIND_STYLES:
            self.app.setStyle("Fusion")
        self.app.setPalette(studio_palette(wanted))
        self._overridden = True


def apply_theme(theme: Theme) -> None:
    """Show `theme` in the running application (nothing without a QApplication)."""
    app = QApplication.instance()
    if isinstance(app, QApplication):
        ThemeController.of(app).apply(theme)

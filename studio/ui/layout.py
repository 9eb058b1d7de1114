"""The window's default arrangements of its docks, one per screen size (a laptop's 1366×768, a
desktop's 1920×1080 and anything larger), worked out from the screen's available size: the
preview gets the height, the timeline the width with the registration table beside it, the
composer only as tall as its content. Used at the first start and by View ▸ Reset Layout.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

from PySide6.QtCore import QEvent, QObject, QSettings, QSize, Qt
from PySide6.QtGui import QGuiApplication
from PySide6.QtWidgets import QDockWidget, QMainWindow, QScrollArea, QWidget

from studio.ui.app_settings import LAYOUT_KEYS

FRAME_H_PX = 32
"""What a window manager's title bar takes of the screen's height (the window is its inside)."""
BARS_H_PX = 80
"""The menu bar, toolbar and status bar together, about."""
PREVIEW_MIN_H_PX = 350
"""The preview dock's least height: its picture about 300 px, in which a face reads."""
PREVIEW_SHARE = 0.55
"""The preview's share of the height the composer leaves (the timeline has the rest)."""
LAYOUT_VERSION = 2
"""The kept dock state's version: one kept by an older arrangement (the registration table a
tab behind the timeline) is not restored, so its users get the new default."""
LAPTOP_MAX = QSize(1600, 900)
DESKTOP_MAX = QSize(2400, 1300)


@dataclass(frozen=True)
class Arrangement:
    """Where the docks go for one screen: sizes in pixels of the window's inside."""

    name: str  # "laptop", "desktop" or "large"
    window_w_px: int
    window_h_px: int
    side_w_px: int  # library, project and history (tabs), on the left of the preview
    face_w_px: int  # face and director (tabs), on the right of the preview
    preview_h_px: int  # the top row: library, preview, face
    registration_w_px: int  # beside the timeline, on its right

    @property
    def preview_w_px(self) -> int:
        return self.window_w_px - self.side_w_px - self.face_w_px

    @property
    def timeline_w_px(self) -> int:
        return self.window_w_px - self.registration_w_px


def _clamp(value: float, low: int, high: int) -> int:
    return int(max(low, min(high, round(value))))


def arrangement_for(available: QSize, composer_h_px: int = 60) -> Arrangement:
    """The default arrangement on a screen whose free area (without panels) is `available`;
    `composer_h_px` is the composer dock's height (its content's)."""
    w, h = available.width(), available.height() - FRAME_H_PX
    if w <= LAPTOP_MAX.width() or available.height() <= LAPTOP_MAX.height():
        name = "laptop"
    elif w <= DESKTOP_MAX.width() or available.height() <= DESKTOP_MAX.height():
        name = "desktop"
    else:
        name = "large"
    rest_h = h - BARS_H_PX - composer_h_px
    return Arrangement(
        name=name,
        window_w_px=w,
        window_h_px=h,
        side_w_px=_clamp(0.18 * w, 240, 420),
        face_w_px=_clamp(0.22 * w, 300, 480),
        preview_h_px=max(PREVIEW_MIN_H_PX, round(PREVIEW_SHARE * rest_h)),
        registration_w_px=_clamp(0.3 * w, 380, 900),
    )


def composer_height(docks: Mapping[str, QDockWidget]) -> int:
    """The composer dock's height for its content: its line, and the last result if any."""
    return docks["composer"].sizeHint().height()


def arrange(window: QMainWindow, docks: Mapping[str, QDockWidget], a: Arrangement) -> None:
    """Put every dock where `a` says, shown and docked: the composer along the top; library
    (with project and history as tabs), preview, face (with the director) in a row under it;
    the timeline along the bottom with the registration table beside it."""
    area, horizontal = Qt.DockWidgetArea, Qt.Orientation.Horizontal
    for dock in docks.values():
        dock.setFloating(False)
        window.removeDockWidget(dock)  # out of any tab or split it was put in
    window.addDockWidget(area.TopDockWidgetArea, docks["composer"])
    window.addDockWidget(area.LeftDockWidgetArea, docks["library"])
    window.addDockWidget(area.RightDockWidgetArea, docks["preview"])
    window.splitDockWidget(docks["preview"], docks["faceSliders"], horizontal)
    window.addDockWidget(area.BottomDockWidgetArea, docks["timeline"])
    window.splitDockWidget(docks["timeline"], docks["registrationTable"], horizontal)
    window.tabifyDockWidget(docks["library"], docks["project"])
    window.tabifyDockWidget(docks["project"], docks["history"])
    window.tabifyDockWidget(docks["faceSliders"], docks["director"])
    for dock in docks.values():
        dock.setFloating(False)
        dock.show()
    window.resize(a.window_w_px, a.window_h_px)
    resize_docks(window, docks, a)
    docks["library"].raise_()
    docks["faceSliders"].raise_()


def resize_docks(window: QMainWindow, docks: Mapping[str, QDockWidget], a: Arrangement) -> None:
    """The docks' sizes of `a` (again after the window is first shown: Qt lays docks out
    only then, and keeps proportions afterwards)."""
    horizontal, vertical = Qt.Orientation.Horizontal, Qt.Orientation.Vertical
    row = [docks["library"], docks["preview"], docks["faceSliders"]]
    window.resizeDocks(row, [a.side_w_px, a.preview_w_px, a.face_w_px], horizontal)
    bottom = [docks["timeline"], docks["registrationTable"]]
    window.resizeDocks(bottom, [a.timeline_w_px, a.registration_w_px], horizontal)
    timeline_h = a.window_h_px - BARS_H_PX - composer_height(docks) - a.preview_h_px
    column = [docks["composer"], docks["preview"], docks["timeline"]]
    heights = [composer_height(docks), a.preview_h_px, max(120, timeline_h)]
    window.resizeDocks(column, heights, vertical)


def scrolled(panel: QWidget) -> QScrollArea:
    """`panel` in a scroll area, so its dock can be made smaller than the panel's controls
    (the window then fits a laptop's screen) and scrolls instead."""
    area = QScrollArea()
    area.setWidget(panel)
    area.setWidgetResizable(True)
    area.setFrameShape(QScrollArea.Shape.NoFrame)
    area.setToolTip(panel.toolTip())
    return area


def make_docks(window: QMainWindow, **panels: tuple[str, QWidget]) -> dict[str, QDockWidget]:
    """A dock per panel (by object name: its title and widget), not yet placed: `arrange`
    puts each where it goes."""
    docks = {}
    for name, (title, widget) in panels.items():
        dock = QDockWidget(title, window)
        dock.setObjectName(name)
        dock.setWidget(widget)
        dock.setToolTip(title)
        docks[name] = dock
    return docks


def available_size(window: QMainWindow) -> QSize:
    """The free area of the screen the window is on (or of the primary screen)."""
    screen = window.screen() or QGuiApplication.primaryScreen()
    return screen.availableGeometry().size() if screen is not None else QSize(1366, 768)


class DockLayout(QObject):
    """The window's docks: arranged by default, or as they were kept between runs."""

    def __init__(self, window: QMainWindow, docks: Mapping[str, QDockWidget]) -> None:
        super().__init__(window)
        self.window, self.docks = window, docks
        self._sized = False
        self.arrangement = self.arrange()
        window.installEventFilter(self)

    def arrange(self, available: QSize | None = None) -> Arrangement:
        """The default arrangement for the window's screen (or one of free area `available`)."""
        free = available or available_size(self.window)
        self.arrangement = arrangement_for(free, composer_height(self.docks))
        arrange(self.window, self.docks, self.arrangement)
        self._sized = self.window.isVisible()  # else: once it shows (eventFilter)
        return self.arrangement

    def eventFilter(self, watched: QObject, event: QEvent) -> bool:
        if watched is self.window and event.type() == QEvent.Type.Show and not self._sized:
            self._sized = True  # Qt gives docks their sizes only in a shown window
            resize_docks(self.window, self.docks, self.arrangement)
        return False

    def restore(self, stored: QSettings) -> bool:
        """The size and docks the window had when it was last closed; False if none kept."""
        geometry, state = (stored.value(key) for key in LAYOUT_KEYS)
        if geometry is not None:
            self.window.restoreGeometry(geometry)
        restored = state is not None and self.window.restoreState(state, LAYOUT_VERSION)
        if restored:
            self._sized = True  # as the user left them, not the default's sizes
        return restored

    def save(self, stored: QSettings) -> None:
        kept = (self.window.saveGeometry(), self.window.saveState(LAYOUT_VERSION))
        for key, value in zip(LAYOUT_KEYS, kept, strict=True):
            stored.setValue(key, value)
        stored.sync()

    def fit_composer(self) -> None:
        """The composer dock as tall as what it shows now (its result scrolls past a few
        lines), the height it takes or gives back the timeline's: the preview keeps its own."""
        composer, preview, timeline = (self.docks[n] for n in ("composer", "preview", "timeline"))
        if composer.isFloating():
            return
        height = composer_height(self.docks)
        column, heights = [composer], [height]
        if not (preview.isFloating() or timeline.isFloating()):
            column += [preview, timeline]
            heights += [preview.height(), timeline.height() + composer.height() - height]
        self.window.resizeDocks(column, heights, Qt.Orientation.Vertical)

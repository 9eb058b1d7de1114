"""Edit ▸ Preferences: ruler units, autosave interval and theme, applied at once on OK, stored
for the next start, untouched by Cancel; stored values the studio does not know fall back."""

from __future__ import annotations

import dataclasses
import os

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")

from collections.abc import Callable, Iterator

import pytest
from PySide6.QtCore import Qt, QTimer
from PySide6.QtGui import QPalette
from PySide6.QtWidgets import QApplication, QDialogButtonBox, QLabel, QWidget
from pytestqt.qtbot import QtBot

from studio.model.project import Project
from studio.ui.app import start_window
from studio.ui.app_settings import settings
from studio.ui.main_window import MainWindow
from studio.ui.preferences import (
    AUTOSAVE_KEY,
    RULER_KEY,
    THEME_KEY,
    Preferences,
    PreferencesDialog,
)
from studio.ui.theme import Theme, ThemeController, apply_theme, scheme_to_show

pytestmark = pytest.mark.gui

Role = QPalette.ColorRole
Button = QDialogButtonBox.StandardButton
CHOSEN = Preferences(ruler_frames=True, autosave_min=5, theme=Theme.DARK)


class AnsweringWindow(MainWindow):
    """The main window with its Preferences dialog answered by the test."""

    answer: Preferences | None = None
    asked: list[Preferences]

    def _ask_preferences(self, current: Preferences) -> Preferences | None:
        self.asked = [*getattr(self, "asked", []), current]
        return self.answer


@pytest.fixture(autouse=True)
def platform_theme(qapp: QApplication) -> Iterator[QPalette]:
    """The platform's own palette; every test ends back on it (the QApplication is shared)."""
    apply_theme(Theme.SYSTEM)
    yield QPalette(QApplication.palette())
    apply_theme(Theme.SYSTEM)
    qapp.processEvents()


@pytest.fixture
def window(qtbot: QtBot) -> AnsweringWindow:
    w = AnsweringWindow(Project())
    qtbot.addWidget(w)
    w.show()
    return w


def choose(w: AnsweringWindow, prefs: Preferences | None) -> None:
    w.answer = prefs
    w.prefs_action.trigger()


def lightness(widget: QWidget, role: QPalette.ColorRole) -> int:
    return widget.palette().color(role).lightness()


def ruler_labels(w: MainWindow) -> list[str]:
    labels: list[str] = w.timeline.time_axis.tickStrings([0.0, 1.0, 2.0], 1.0, 1.0)
    return labels


def answer_dialog(act: Callable[[PreferencesDialog], None]) -> list[PreferencesDialog]:
    """Once the Preferences dialog is up (modal, in its own loop), let `act` work it."""
    seen: list[PreferencesDialog] = []

    def attempt(tries_left: int) -> None:
        dialog = QApplication.activeModalWidget()
        if isinstance(dialog, PreferencesDialog):
            seen.append(dialog)
            act(dialog)
            if dialog.isVisible():  # the act did not close it: never leave a test hanging
                dialog.reject()
        elif tries_left:
            QTimer.singleShot(20, lambda: attempt(tries_left - 1))

    QTimer.singleShot(0, lambda: attempt(250))
    return seen


def press(dialog: PreferencesDialog, which: QDialogButtonBox.StandardButton) -> None:
    button = dialog.buttons.button(which)
    assert button is not None
    button.click()


# -- the theme ---------------------------------------------------------------------------
def test_dark_makes_the_window_dark_and_light_makes_it_light(
    window: AnsweringWindow, qtbot: QtBot
) -> None:
    choose(window, Preferences(theme=Theme.DARK))
    qtbot.waitUntil(lambda: lightness(window, Role.Window) < 100)
    assert lightness(window, Role.Base) < 100
    assert lightness(window, Role.WindowText) > 180  # text stays readable on it
    table = window.registration.table
    qtbot.waitUntil(lambda: lightness(table, Role.Base) < 100)

    choose(window, Preferences(theme=Theme.LIGHT))
    qtbot.waitUntil(lambda: lightness(window, Role.Window) > 200)
    assert lightness(window, Role.Base) > 200
    assert lightness(window, Role.WindowText) < 80
    qtbot.waitUntil(lambda: lightness(table, Role.Base) > 200)


def test_following_the_system_again_gives_back_the_platforms_palette(
    window: AnsweringWindow, qtbot: QtBot, platform_theme: QPalette
) -> None:
    choose(window, Preferences(theme=Theme.DARK))
    qtbot.waitUntil(lambda: lightness(window, Role.Window) < 100)
    choose(window, Preferences(theme=Theme.SYSTEM))
    qtbot.waitUntil(
        lambda: window.palette().color(Role.Window) == platform_theme.color(Role.Window)
    )
    assert window.palette().color(Role.Base) == platform_theme.color(Role.Base)


def test_following_the_system_tracks_its_colour_scheme(
    window: AnsweringWindow, qtbot: QtBot, qapp: QApplication
) -> None:
    """The offscreen platform cannot change its colour scheme (it ignores setColorScheme and
    reports Unknown), so `colorSchemeChanged` cannot be raised here: this calls the slot the
    studio connects to it with the scheme Qt would pass, and checks what the window shows."""
    controller = ThemeController.of(qapp)
    controller.follow(Qt.ColorScheme.Dark)
    qtbot.waitUntil(lambda: lightness(window, Role.Window) < 100)
    controller.follow(Qt.ColorScheme.Light)
    qtbot.waitUntil(lambda: lightness(window, Role.Window) > 200)


def test_a_forced_theme_ignores_the_systems_scheme(
    window: AnsweringWindow, qtbot: QtBot, qapp: QApplication
) -> None:
    choose(window, Preferences(theme=Theme.LIGHT))
    ThemeController.of(qapp).follow(Qt.ColorScheme.Dark)
    qtbot.wait(50)
    assert lightness(window, Role.Window) > 200
    assert scheme_to_show(Theme.DARK, Qt.ColorScheme.Light) == Qt.ColorScheme.Dark
    assert scheme_to_show(Theme.SYSTEM, Qt.ColorScheme.Dark) == Qt.ColorScheme.Dark


# -- the ruler and autosave ----------------------------------------------------------------
def test_frames_make_the_ruler_count_frames(window: AnsweringWindow) -> None:
    assert ruler_labels(window) == ["0s", "1s", "2s"]
    choose(window, Preferences(ruler_frames=True))
    assert ruler_labels(window) == ["0f", "30f", "60f"]  # at the project's 30 frames a second
    choose(window, Preferences(ruler_frames=False))
    assert ruler_labels(window) == ["0s", "1s", "2s"]


def test_the_frame_ruler_follows_the_project_frame_rate(window: AnsweringWindow) -> None:
    from studio.edit import SetSettings

    choose(window, Preferences(ruler_frames=True))
    settings = window.project.settings
    assert window.session.push(SetSettings(dataclasses.replace(settings, frame_rate=25.0)))
    assert ruler_labels(window) == ["0f", "25f", "50f"]
    window.session.stack.setClean()  # nothing to ask about
    window.new_project()  # another project: its own rate (30)
    assert window.timeline.time_axis.frame_rate == window.project.settings.frame_rate == 30.0


def test_the_autosave_interval_sets_the_timer_and_0_stops_it(window: AnsweringWindow) -> None:
    assert window.autosave_timer.isActive()
    assert window.autosave_timer.interval() == 60_000  # the default: every minute
    choose(window, Preferences(autosave_min=5))
    assert window.autosave_timer.isActive()
    assert window.autosave_timer.interval() == 5 * 60_000
    choose(window, Preferences(autosave_min=0))
    assert not window.autosave_timer.isActive()
    choose(window, Preferences(autosave_min=2))
    assert window.autosave_timer.isActive()
    assert window.autosave_timer.interval() == 2 * 60_000


# -- storing, cancelling, bad values -------------------------------------------------------
def test_preferences_survive_a_new_window(window: AnsweringWindow, qtbot: QtBot) -> None:
    choose(window, CHOSEN)
    window.close()
    again = AnsweringWindow(Project())
    qtbot.addWidget(again)
    assert ruler_labels(again) == ["0f", "30f", "60f"]
    assert again.autosave_timer.interval() == 5 * 60_000
    again.prefs_action.trigger()
    assert again.asked == [CHOSEN]  # the dialog opens on what was stored


def test_the_next_start_shows_the_stored_theme(qtbot: QtBot) -> None:
    CHOSEN.save(settings())
    started = start_window(None)
    qtbot.addWidget(started)
    qtbot.waitUntil(lambda: lightness(started, Role.Window) < 100)
    assert ruler_labels(started) == ["0f", "30f", "60f"]


def test_ok_in_the_dialog_applies_and_stores_what_it_shows(qtbot: QtBot) -> None:
    w = MainWindow(Project())
    qtbot.addWidget(w)
    w.show()
    seen = answer_dialog(lambda d: (d.set_preferences(CHOSEN), press(d, Button.Ok)))
    w.prefs_action.trigger()
    assert seen, "the Preferences dialog did not open"
    assert ruler_labels(w) == ["0f", "30f", "60f"]
    assert w.autosave_timer.interval() == 5 * 60_000
    qtbot.waitUntil(lambda: lightness(w, Role.Window) < 100)
    assert Preferences.load(settings()) == CHOSEN


def test_cancel_changes_nothing(qtbot: QtBot, platform_theme: QPalette) -> None:
    w = MainWindow(Project())
    qtbot.addWidget(w)
    w.show()
    seen = answer_dialog(lambda d: (d.set_preferences(CHOSEN), press(d, Button.Cancel)))
    w.prefs_action.trigger()
    assert seen, "the Preferences dialog did not open"
    assert ruler_labels(w) == ["0s", "1s", "2s"]
    assert w.autosave_timer.isActive() and w.autosave_timer.interval() == 60_000
    qtbot.wait(20)
    assert w.palette().color(Role.Window) == platform_theme.color(Role.Window)
    stored = settings()
    assert [k for k in (RULER_KEY, AUTOSAVE_KEY, THEME_KEY) if stored.contains(k)] == []


@pytest.mark.parametrize(
    ("key", "value"),
    [
        (RULER_KEY, "maybe"),
        (RULER_KEY, "[1, 2]"),
        (AUTOSAVE_KEY, "soon"),
        (AUTOSAVE_KEY, "-3"),
        (AUTOSAVE_KEY, "100000"),
        (AUTOSAVE_KEY, "2.5"),
        (THEME_KEY, "purple"),
        (THEME_KEY, ""),
    ],
)
def test_bad_stored_values_fall_back_to_the_defaults(
    key: str, value: str, qtbot: QtBot, platform_theme: QPalette
) -> None:
    stored = settings()
    stored.setValue(key, value)
    stored.sync()
    assert Preferences.load(settings()) == Preferences()
    w = MainWindow(Project())
    qtbot.addWidget(w)
    assert ruler_labels(w) == ["0s", "1s", "2s"]
    assert w.autosave_timer.isActive() and w.autosave_timer.interval() == 60_000
    assert w.palette().color(Role.Window) == platform_theme.color(Role.Window)


def test_values_stored_by_hand_in_other_spellings_are_understood() -> None:
    stored = settings()
    for key, value in ((RULER_KEY, "True"), (AUTOSAVE_KEY, " 10 "), (THEME_KEY, "Dark")):
        stored.setValue(key, value)
    assert Preferences.load(stored) == Preferences(True, 10, Theme.DARK)


# -- the dialog itself ---------------------------------------------------------------------
def test_restore_defaults_puts_the_defaults_in_the_fields(qtbot: QtBot) -> None:
    dialog = PreferencesDialog(CHOSEN)
    qtbot.addWidget(dialog)
    dialog.show()
    assert dialog.preferences() == CHOSEN
    assert dialog.autosave.text() == "5 min"
    press(dialog, Button.RestoreDefaults)
    assert dialog.preferences() == Preferences()
    assert dialog.isVisible()  # still open: nothing is applied until OK
    dialog.autosave.setValue(0)
    assert dialog.autosave.text() == "Off"


def test_every_control_explains_itself_and_tab_walks_them_in_order(qtbot: QtBot) -> None:
    dialog = PreferencesDialog(Preferences())
    qtbot.addWidget(dialog)
    dialog.show()
    dialog.activateWindow()
    qtbot.waitUntil(lambda: QApplication.focusWidget() is dialog.ruler)
    controls: list[QWidget] = [dialog.ruler, dialog.autosave, dialog.theme]
    buttons: list[QWidget] = [
        b
        for b in map(dialog.buttons.button, (Button.Ok, Button.Cancel, Button.RestoreDefaults))
        if b is not None
    ]
    assert len(buttons) == 3
    for control in [*controls, *buttons]:
        assert control.toolTip(), f"{control.objectName() or control} has no tooltip"
    walked = []
    for _ in range(len(controls) + len(buttons) + 1):
        focus = QApplication.focusWidget()
        assert focus is not None
        walked.append(focus)
        qtbot.keyClick(focus, Qt.Key.Key_Tab)
    assert walked[:3] == controls  # the fields top to bottom, as they are shown
    assert set(walked[3:6]) == set(buttons)  # then the buttons (their order is the platform's)
    assert walked[6] is dialog.ruler


def test_the_fields_labels_take_the_keyboard_to_them(qtbot: QtBot) -> None:
    dialog = PreferencesDialog(Preferences())
    qtbot.addWidget(dialog)
    buddies = {label.text(): label.buddy() for label in dialog.findChildren(QLabel)}
    assert buddies == {
        "Timeline &ruler:": dialog.ruler,
        "&Autosave every:": dialog.autosave,
        "&Theme:": dialog.theme,
    }

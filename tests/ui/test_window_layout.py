"""The window's default arrangements on a laptop's and a desktop's screen: the preview gets the
height, the composer only its content's, the window never grows past a 1366×768 screen, the
Face dock shows every slider with its value, the registration table sits beside the timeline,
and conflicts count among the status bar's warnings; View ▸ Reset Layout forgets the kept one."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest
from PySide6.QtCore import QRect, QSize, Qt
from PySide6.QtWidgets import QApplication, QLabel, QMessageBox
from pytestqt.qtbot import QtBot

from studio.model.project import Project
from studio.ui.app_settings import LAYOUT_KEYS, settings
from studio.ui.composer_box import RESULT_LINES, find_compose
from studio.ui.layout import arrangement_for
from studio.ui.main_window import MainWindow
from studio.ui.registration_table import short_name

pytestmark = pytest.mark.gui

EXAMPLES = Path(__file__).resolve().parents[2] / "projects_example"
LAPTOP, DESKTOP, LARGE = QSize(1366, 768), QSize(1920, 1080), QSize(2560, 1440)


class QuietWindow(MainWindow):
    """Closing after an edit discards it, without a dialog."""

    def _ask_unsaved(self) -> QMessageBox.StandardButton:
        return QMessageBox.StandardButton.Discard


def open_copy(qtbot: QtBot, tmp_path: Path, name: str) -> QuietWindow:
    assets = EXAMPLES / name.replace(".eml", ".assets")
    if assets.is_dir():
        shutil.copytree(assets, tmp_path / assets.name)
    shutil.copy(EXAMPLES / name, tmp_path / name)
    w = QuietWindow(Project())
    qtbot.addWidget(w)
    w.show()
    assert w.open_path(tmp_path / name)
    return w


@pytest.fixture
def window(qtbot: QtBot, tmp_path: Path) -> QuietWindow:
    return open_copy(qtbot, tmp_path, "dialogue.eml")


def settle() -> None:
    for _ in range(3):
        QApplication.processEvents()


def test_each_screen_has_its_arrangement() -> None:
    laptop, desktop, large = (arrangement_for(s) for s in (LAPTOP, DESKTOP, LARGE))
    assert [a.name for a in (laptop, desktop, large)] == ["laptop", "desktop", "large"]
    for a, screen in ((laptop, LAPTOP), (desktop, DESKTOP), (large, LARGE)):
        assert a.window_w_px <= screen.width() and a.window_h_px <= screen.height()
        assert a.preview_w_px > a.side_w_px and a.preview_w_px > a.face_w_px
        assert a.timeline_w_px > a.registration_w_px  # the timeline keeps the width
    assert laptop.preview_h_px >= 340 and desktop.preview_h_px >= 490
    assert large.preview_h_px > desktop.preview_h_px > laptop.preview_h_px


@pytest.mark.parametrize(("screen", "picture_h_px"), [(LAPTOP, 300), (DESKTOP, 450)])
def test_the_preview_gets_the_space(window: QuietWindow, screen: QSize, picture_h_px: int) -> None:
    window.reset_layout(screen)
    settle()
    assert window.width() <= screen.width() and window.frameGeometry().height() <= screen.height()
    picture = window.preview.view if window.preview.view is not None else window.preview.image
    assert picture.height() >= picture_h_px, picture.size()
    assert picture.width() >= 1.5 * picture_h_px
    composer = window.docks["composer"]
    assert composer.height() <= composer.sizeHint().height() + 8  # no empty band
    assert window.docks["timeline"].height() >= 240
    assert window.timeline.rows_shown() >= 10  # lane names readable, the rest scroll


def test_reset_layout_forgets_the_kept_layout(window: QuietWindow, qtbot: QtBot) -> None:
    window.docks["history"].hide()
    window.docks["preview"].setFloating(True)
    window.save_layout()
    stored = settings()
    assert all(stored.value(k) is not None for k in LAYOUT_KEYS)
    window.reset_layout_action.trigger()
    assert all(settings().value(k) is None for k in LAYOUT_KEYS)
    assert not window.docks["history"].isHidden()
    assert not window.docks["preview"].isFloating()
    again = QuietWindow(Project())  # the next start arranges anew too
    qtbot.addWidget(again)
    again.show()
    assert not again.docks["history"].isHidden()


def test_the_window_fits_a_laptop_screen_after_a_long_composition(
    window: QuietWindow, qtbot: QtBot
) -> None:
    compose, why = find_compose()
    if compose is None:
        pytest.skip(why)
    window.reset_layout(LAPTOP)
    for dock in window.docks.values():
        dock.show()
    text = "John waved. Mary smiled. John walked to the door. Mary sat down. John jumped."
    with qtbot.waitSignal(window.composer.composed, timeout=60_000):
        assert window.composer.submit(text) is not None
    settle()
    assert window.composer.understood.text().count("\n") >= 3  # a result of several lines
    assert window.minimumSizeHint().height() <= LAPTOP.height(), window.minimumSizeHint()
    assert window.minimumHeight() <= LAPTOP.height()
    results = window.composer.results
    line_px = window.composer.fontMetrics().lineSpacing()
    assert results.isVisible() and 2 * line_px <= results.height() <= RESULT_LINES * line_px
    assert results.verticalScrollBar().maximum() > 0  # the rest scrolls
    window.resize(LAPTOP)
    settle()
    assert window.height() <= LAPTOP.height()


def test_every_face_slider_shows_with_its_value(window: QuietWindow) -> None:
    window.reset_layout(LAPTOP)
    settle()
    face = window.face
    area = window.docks["faceSliders"].widget()
    viewport = QRect(area.mapToGlobal(area.rect().topLeft()), area.size())
    assert [h.text() for h in face.headings.values()] == ["<b>Visemes</b>", "<b>Expressions</b>"]
    assert all(h.isVisible() for h in face.headings.values())
    assert len(face.sliders) == 3 + 6  # minimal visemes a, i, o; six expressions
    for key, slider in face.sliders.items():
        at = QRect(slider.mapToGlobal(slider.rect().topLeft()), slider.size())
        value = face.values[key]
        assert slider.isVisible() and viewport.contains(at), key
        assert value.isVisible() and value.text() == f"{slider.value() / 100:.2f}"
    face.set_value("expression", "joy", 0.71)
    assert face.values[("expression", "joy")].text() == "0.71"
    assert "joy 0.71" in window.preview.face.text()


def test_the_registration_table_sits_beside_the_timeline(window: QuietWindow) -> None:
    window.reset_layout(LAPTOP)
    settle()
    timeline, table = window.docks["timeline"], window.docks["registrationTable"]
    assert table not in window.tabifiedDockWidgets(timeline)
    assert timeline.isVisible() and table.isVisible()
    assert not timeline.visibleRegion().isEmpty() and not table.visibleRegion().isEmpty()
    assert not timeline.geometry().intersects(table.geometry())
    assert table.width() >= 380 and window.registration.table.viewport().height() >= 100


def test_the_registration_header_names_regions_and_whole_joints(window: QuietWindow) -> None:
    header = window.registration.header
    titles = [title for title, _first, _last in header.regions()]
    assert titles[:4] == ["pelvis", "spine", "neck", "head"]
    assert len(titles) == len(set(titles)) == 10  # each region once, its joints together
    metrics = header.fontMetrics()
    names = [short_name(j) for j, _region in window.registration.model.columns]
    assert "umanoidRo" not in names and "root" in names
    upright_px = header.sizeHint().height() - header.band_h()
    assert all(metrics.horizontalAdvance(n) <= upright_px for n in names)  # none cut
    for title, first, last in header.regions():
        width = sum(header.sectionSize(c) for c in range(first, last + 1))
        assert metrics.horizontalAdvance(title) <= width, title
    model = window.registration.model
    tip = model.headerData(0, Qt.Orientation.Horizontal, Qt.ItemDataRole.ToolTipRole)
    assert tip.startswith("HumanoidRoot")  # the full name, in its tooltip


def test_a_conflict_shows_on_the_timeline_and_counts_as_a_warning(
    qtbot: QtBot, tmp_path: Path
) -> None:
    window = open_copy(qtbot, tmp_path, "walk_and_wave.eml")
    window.reset_layout(LAPTOP)
    settle()
    label = window.findChild(QLabel, "warningsLabel")
    assert label is not None
    before = len(window.warnings)
    model = window.registration.model
    row, col = model.rows.index("wave"), [j for j, _ in model.columns].index("l_hip")
    assert model.setData(model.index(row, col), "2")  # wave and walk now both hold the hip
    assert window.docks["timeline"].isVisible() and window.docks["registrationTable"].isVisible()
    assert "l_hip" in window.timeline.clip_tooltip("c2")
    assert len(window.warnings) == before + 1
    assert label.isVisible() and label.text() == f"⚠ {before + 1} warning" + ("s" if before else "")
    assert "l_hip" in label.toolTip()
    window.undo_stack.undo()
    assert len(window.warnings) == before

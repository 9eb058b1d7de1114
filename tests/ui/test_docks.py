"""The window's docks: each with its objectName; library drags, registration edits, face keys,
the director, the composer, autosave and recovery."""

from __future__ import annotations

import os
from pathlib import Path

import pytest
from PySide6.QtWidgets import QDockWidget, QMessageBox
from pytestqt.qtbot import QtBot

from studio.formats import eml
from studio.formats.eml.writer import to_bytes
from studio.model.project import Project, VisemeKey
from studio.timeline.view import ANIMATION_MIME
from studio.ui.app_settings import autosave_path
from studio.ui.composer_box import find_compose
from studio.ui.library_dock import NAME_ROLE
from studio.ui.main_window import MainWindow

pytestmark = pytest.mark.gui

EXAMPLES = Path(__file__).resolve().parents[2] / "projects_example"
DOCKS = (
    "timeline",
    "library",
    "registrationTable",
    "faceSliders",
    "director",
    "composer",
    "preview",
    "history",
)


class QuietWindow(MainWindow):
    def __init__(self) -> None:
        super().__init__(Project())
        self.errors: list[tuple[str, str]] = []
        self.recover_answer = False

    def show_error(self, title: str, text: str) -> None:
        self.errors.append((title, text))

    def ask_recover(self, path: Path, autosave: Path) -> bool:
        return self.recover_answer

    def _ask_unsaved(self) -> QMessageBox.StandardButton:
        return QMessageBox.StandardButton.Discard


@pytest.fixture
def window(qtbot: QtBot, tmp_path: Path) -> QuietWindow:
    copy = tmp_path / "walk_and_wave.eml"
    copy.write_bytes((EXAMPLES / "walk_and_wave.eml").read_bytes())
    w = QuietWindow()
    qtbot.addWidget(w)
    w.show()
    assert w.open_path(copy)
    return w


def test_every_dock_has_its_object_name(window: QuietWindow) -> None:
    for name in DOCKS:
        dock = window.findChild(QDockWidget, name)
        assert dock is not None, name
        assert dock.widget() is not None and dock.toolTip()


def test_layout_is_kept_between_runs(window: QuietWindow, qtbot: QtBot) -> None:
    window.docks["history"].hide()
    window.save_layout()
    again = QuietWindow()
    qtbot.addWidget(again)
    again.show()
    assert again.docks["history"].isHidden()


def test_the_library_drags_animations_by_name(window: QuietWindow) -> None:
    tree = window.library.tree
    window.library.search.setText("wav")
    assert window.library.animation_names() == ["wave"]
    leaf = next(
        item
        for item in tree.findItems(
            "wave", __import__("PySide6.QtCore").QtCore.Qt.MatchFlag.MatchRecursive
        )
        if item.data(0, NAME_ROLE) == "wave"
    )
    mime = tree.mimeData([leaf])
    assert bytes(mime.data(ANIMATION_MIME).data()) == b"wave"


def test_a_registration_edit_makes_and_unmakes_a_conflict(window: QuietWindow) -> None:
    model = window.registration.model
    row, col = model.rows.index("wave"), [j for j, _ in model.columns].index("l_hip")
    index = model.index(row, col)
    assert model.value(row, col) == 0 and not model.is_conflict(row, col)
    assert model.setData(index, "2")  # wave now needs the left hip, which walk holds at 2
    assert window.project.registration["wave"]["l_hip"] == 2
    assert model.is_conflict(row, col)
    assert "l_hip" in window.timeline.clip_tooltip("c2")
    window.undo_stack.undo()
    assert not model.is_conflict(row, col) and window.timeline.clip_tooltip("c2") == ""
    assert "wave" not in window.project.registration
    assert model.cycle(index) and model.value(row, col) == 1
    window.save()
    assert eml.read(window.path or Path()).project.registration["wave"] == {"l_hip": 1}


def test_only_animations_in_use(window: QuietWindow) -> None:
    window.registration.only_in_use.setChecked(True)
    proxy = window.registration.proxy
    shown = {
        proxy.headerData(r, __import__("PySide6.QtCore").QtCore.Qt.Orientation.Vertical)
        for r in range(proxy.rowCount())
    }
    assert shown == {"walk", "wave"}


def test_key_a_viseme_slider_and_read_the_key_back(window: QuietWindow) -> None:
    window.session.set_playhead(1.25)
    faces: list[object] = []
    window.session.face_changed.connect(faces.append)
    window.face.set_value("viseme", "a", 0.8)
    assert faces and window.face.current_face()["viseme"]["a"] == pytest.approx(0.8)
    steps = window.undo_stack.count()
    assert window.face.key()
    assert window.undo_stack.count() == steps + 1
    (key,) = window.project.track("john/viseme").keys
    assert isinstance(key, VisemeKey) and key.viseme == "a"
    assert key.weight == pytest.approx(0.8) and key.time.offset_s == pytest.approx(1.25)
    window.session.set_playhead(0.0)
    window.session.set_playhead(2.0)  # the sliders follow the track: held after the last key
    assert window.face.sliders[("viseme", "a")].value() == 80


def test_direct_is_one_undoable_step(window: QuietWindow) -> None:
    before = to_bytes(window.project)
    if not window.director.direct():
        pytest.skip(f"the director could not run here: {window.session.last_error}")
    assert window.undo_stack.undoText() == "Direct camera, lights and music"
    window.undo_stack.undo()
    assert to_bytes(window.project) == before


def test_the_composer_adds_clips(window: QuietWindow, qtbot: QtBot) -> None:
    compose, why = find_compose()
    if compose is None:
        pytest.skip(f"studio.composer is missing: {why}")
    before = {c.id for _, c in window.project.clips()}
    with qtbot.waitSignal(window.composer.composed, timeout=60_000):  # composed in the background
        assert window.composer.submit("John waves.") is not None
    assert {c.id for _, c in window.project.clips()} > before
    assert window.composer.understood.text()


def test_autosave_and_recovery(window: QuietWindow, qtbot: QtBot) -> None:
    path = window.path
    assert path is not None
    window.timeline.select(["cam1"])
    assert window.timeline.delete_selection()
    saved = window.autosave()
    assert saved == autosave_path(path) and saved.is_file()
    os.utime(path, (1, 1))  # the project file is older: as after a crash
    window.undo_stack.setClean()
    again = QuietWindow()
    qtbot.addWidget(again)
    again.recover_answer = True
    assert again.open_path(path)
    assert "cam1" not in {c.id for _, c in again.project.clips()}
    assert again.isWindowModified() and again.path == path


def test_the_preview_dock_shows_the_scene_at_the_playhead(window: QuietWindow) -> None:
    import numpy as np

    panel = window.preview
    if panel.reason:
        pytest.skip(f"no off-screen GL here: {panel.reason}")
    window.docks["preview"].raise_()
    window.session.set_playhead(2.0)
    panel.refresh()
    image = panel.image.pixmap().toImage()
    assert not image.isNull() and image.width() > 100
    colours = {
        image.pixel(x, y) for x in range(0, image.width(), 7) for y in range(0, image.height(), 7)
    }
    assert len(colours) > 20  # a figure on a floor, not a blank frame
    before = np.array([image.pixel(x, 40) for x in range(image.width())])
    window.session.set_playhead(0.0)
    panel.refresh()
    after_img = panel.image.pixmap().toImage()
    after = np.array([after_img.pixel(x, 40) for x in range(after_img.width())])
    assert (before != after).any()  # the preview follows the playhead: the scene moved


def test_the_director_panel_lists_points_and_keys_what_a_character_feels(
    window: QuietWindow,
) -> None:
    from studio.model.project import EmotionKey

    panel = window.director
    window.session.set_playhead(2.0)
    panel.show_now()
    rows = [panel.points.topLevelItem(i).text(0) for i in range(panel.points.topLevelItemCount())]
    assert rows == ["character john", "scenery scenery"]  # highest priority first
    before = to_bytes(window.project)
    panel.feel_what.setCurrentText("pride")
    panel.feel_how.setValue(0.9)
    assert panel.key_emotion()
    keys = [k for k in window.project.track("john/expression").keys if isinstance(k, EmotionKey)]
    assert [(k.emotion.value, k.intensity) for k in keys] == [("pride", 0.9)]
    top = panel.points.topLevelItem(0)
    assert "pride" in top.text(2)
    window.session.stack.undo()
    assert to_bytes(window.project) == before


HIDPI_PREVIEW = """
import json, sys
from PySide6.QtWidgets import QApplication
app = QApplication([])
from studio.formats import eml
from studio.ui.preview_dock import PreviewPanel
from studio.ui.session import Session
result = eml.read(sys.argv[1])
session = Session(result.project, None, result.library)
panel = PreviewPanel(session)
panel.resize(400, 300)
panel.show()
panel.refresh()
app.processEvents()
pixmap = panel.image.pixmap()
print(json.dumps({"reason": panel.reason, "size": [pixmap.width(), pixmap.height()],
                  "ratio": pixmap.devicePixelRatio()}))
"""


def test_the_image_preview_is_sharp_on_a_high_dpi_screen() -> None:
    import json
    import subprocess
    import sys

    env = {**os.environ, "QT_QPA_PLATFORM": "offscreen", "QT_SCALE_FACTOR": "2"}
    walk = Path(__file__).resolve().parents[2] / "projects_example" / "walk_and_wave.eml"
    run = subprocess.run(
        [sys.executable, "-c", HIDPI_PREVIEW, str(walk)],
        capture_output=True,
        text=True,
        env=env,
        cwd=Path(__file__).resolve().parents[2],
        timeout=120,
        check=False,
    )
    assert run.returncode == 0, run.stderr
    out = json.loads(run.stdout.strip().splitlines()[-1])
    if out["reason"]:
        pytest.skip(f"no off-screen GL here: {out['reason']}")
    assert out["ratio"] == 2.0  # drawn in device pixels, and says so
    assert out["size"] == [640, 480]

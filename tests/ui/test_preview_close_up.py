"""The preview's face close-ups and the Face dock's sliders shown on the right character, in the
real window (off screen: the preview draws through EGL into its image)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from pytestqt.qtbot import QtBot

from studio.preview.scene import face_parameters
from tests.ui.windows import AnsweredWindow, open_window

pytestmark = pytest.mark.gui


@pytest.fixture
def window(qtbot: QtBot, tmp_path: Path) -> AnsweredWindow:
    w = open_window(qtbot, tmp_path, "dialogue.eml")
    w.docks["preview"].raise_()
    if w.preview.reason:
        pytest.skip(f"no off-screen GL here: {w.preview.reason}")
    return w


def skin_share(window: AnsweredWindow) -> float:
    """How much of the preview picture is skin-coloured (the face and hands)."""
    window.preview.refresh()
    image = window.preview.image.pixmap().toImage()
    pixels = np.array(
        [
            [image.pixelColor(x, y).getRgb()[:3] for x in range(0, image.width(), 4)]
            for y in range(0, image.height(), 4)
        ],
        dtype=float,
    )
    r, g, b = pixels[..., 0], pixels[..., 1], pixels[..., 2]
    skin = (r > 190) & (g > 150) & (b > 120) & (r - b > 25) & (r - g < 60)
    return float(skin.mean())


def test_a_close_up_fills_the_preview_with_the_face(window: AnsweredWindow) -> None:
    box = window.preview.camera_box
    texts = [box.itemText(i) for i in range(box.count())]
    assert texts == ["Director's camera", "Free camera", "Close-up: Mary", "Close-up: John"]
    window.session.set_playhead(1.0)
    wide = skin_share(window)
    box.setCurrentIndex(texts.index("Close-up: Mary"))
    close = skin_share(window)
    assert close > 0.1 and close > 8 * wide, (wide, close)
    # A new project has no Mary: the preview goes back to the director's camera.
    window.new_project()
    assert box.currentText() == "Director's camera"


def test_the_sliders_show_on_the_character_the_face_dock_names(window: AnsweredWindow) -> None:
    window.face.character.setCurrentIndex(window.face.character.findData("john"))
    window.face.set_value("expression", "joy", 0.9)
    scene = window.preview._scene(16 / 9)
    faces = {c.character_id: dict(c.face_parameters) for c in scene.characters}
    smiling = face_parameters({}, {"joy": 0.9})
    assert all(faces["john"][k] == pytest.approx(v) for k, v in smiling.items())
    assert any(faces["mary"].get(k) != pytest.approx(v) for k, v in smiling.items())

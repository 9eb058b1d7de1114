"""The preview dock: off-screen renders of the playhead time (studio.preview.renderer) shown as
an image, with the sliders' current face; or a label saying why there is no 3D preview.
"""

from __future__ import annotations

from typing import Any

from PySide6.QtCore import Qt
from PySide6.QtGui import QImage, QPixmap
from PySide6.QtWidgets import QLabel, QVBoxLayout, QWidget

from studio.ui.session import Session

SIZE = (320, 240)


class PreviewPanel(QWidget):
    def __init__(self, session: Session, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.session = session
        self.image = QLabel(self)
        self.image.setObjectName("previewImage")
        self.image.setAlignment(Qt.AlignmentFlag.AlignCenter)
        self.image.setToolTip("The scene at the playhead")
        self.face = QLabel(self)
        self.face.setObjectName("previewFace")
        self.face.setWordWrap(True)
        self.face.setToolTip("The face the sliders set")
        layout = QVBoxLayout(self)
        layout.addWidget(self.image, 1)
        layout.addWidget(self.face)
        self._renderer: Any = None
        self._builder: Any = None
        self._face: dict[str, dict[str, float]] = {}
        self.reason = self._start()
        if self.reason:
            self.image.setText(f"No 3D preview: {self.reason}")
            self.image.setWordWrap(True)
        session.playhead_changed.connect(lambda _t: self.refresh())
        session.changed.connect(self._on_change)
        session.reset.connect(lambda: self._on_change(None))
        session.face_changed.connect(self._on_face)

    def _start(self) -> str:
        try:
            from studio.preview import renderer
        except Exception as e:  # moderngl missing or broken: the rest of the studio works
            return f"studio.preview is not available ({e})"
        try:
            self._renderer = renderer.offscreen_renderer(*SIZE)
        except Exception as e:
            return str(e)
        return ""

    def _scene(self) -> Any:
        """The scene at the playhead; the builder is rebuilt after each change of the project."""
        from studio.engine.evaluate import Evaluator
        from studio.gesture.player import GesturePlayer
        from studio.preview.scene import SceneBuilder, with_face

        if self._builder is None:
            project, schedule = self.session.project, self.session.schedule
            evaluator = Evaluator(
                project, self.session.library, schedule, GesturePlayer(project, schedule)
            )
            self._builder = SceneBuilder(evaluator, SIZE[0] / SIZE[1])
        scene = self._builder.at(self.session.playhead_s)
        chars = self.session.project.characters
        if self._face and chars:
            face = self._face
            scene = with_face(
                scene, chars[0].id, face.get("viseme", {}), face.get("expression", {})
            )
        return scene

    def _on_face(self, face: dict[str, dict[str, float]]) -> None:
        self._face = face
        shown = [f"{n} {w:.2f}" for g in face.values() for n, w in g.items() if w > 0]
        self.face.setText("Face: " + (", ".join(shown) or "neutral"))
        self.refresh()

    def _on_change(self, _change: object) -> None:
        self._builder = None
        self.refresh()

    def refresh(self) -> None:
        if self._renderer is None or not self.isVisible():
            return
        try:
            pixels = self._renderer.render(self._scene())
        except Exception as e:
            self.image.setText(f"Cannot render: {e}")
            return
        h, w = pixels.shape[:2]
        image = QImage(pixels.tobytes(), w, h, 3 * w, QImage.Format.Format_RGB888)
        self.image.setPixmap(QPixmap.fromImage(image.copy()))

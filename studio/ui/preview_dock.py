"""The preview dock: the scene at the playhead, with the sliders' current face, drawn by the GL
widget of studio.preview.widget where the platform has windows with OpenGL, else as off-screen
(EGL) renders in an image, else a line saying why there is no 3D preview. A switch picks the
director's camera or the free orbit camera.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from PySide6.QtCore import QTimer
from PySide6.QtGui import QGuiApplication
from PySide6.QtWidgets import QComboBox, QHBoxLayout, QLabel, QSizePolicy, QVBoxLayout, QWidget

from studio.ui.session import Session

if TYPE_CHECKING:
    from studio.preview.widget import PreviewView
    from studio.ui.face_sliders import SliderFace

NO_GL_PLATFORMS = ("offscreen", "minimal")
CAMERAS = (("director", "Director's camera"), ("free", "Free camera"))
CLOSE_UP = "close-up:"  # studio.preview.widget's mode for a face close-up (not imported: GL)


def platform_has_gl() -> bool:
    """Whether widgets here can have an OpenGL context (not the offscreen/minimal platforms)."""
    return QGuiApplication.platformName() not in NO_GL_PLATFORMS


class PreviewPanel(QWidget):
    def __init__(
        self, session: Session, parent: QWidget | None = None, use_gl: bool | None = None
    ) -> None:
        super().__init__(parent)
        self.session = session
        self.camera_box = QComboBox(self)
        self.camera_box.setObjectName("previewCamera")
        self.camera_box.setToolTip(
            "Film with the director's camera, steer a free one, or watch a character's face"
        )
        self._fill_cameras()
        self.face = QLabel(self)
        self.face.setObjectName("previewFace")
        self.face.setToolTip("The face the sliders set")
        # Cut rather than widen the dock when many sliders are up (the tooltip has it all).
        self.face.setSizePolicy(QSizePolicy.Policy.Ignored, QSizePolicy.Policy.Preferred)
        self._builder: Any = None
        self._face: SliderFace | None = None
        layout = QVBoxLayout(self)
        layout.setContentsMargins(2, 2, 2, 2)
        layout.setSpacing(2)
        row = QHBoxLayout()  # one row above the picture, which has the rest of the height
        row.addWidget(self.camera_box)
        row.addWidget(self.face, 1)
        layout.addLayout(row)
        self.view, self._reason = self._start(platform_has_gl() if use_gl is None else use_gl)
        view = self.view
        if view is not None:
            self.image = view.image
            layout.addWidget(view, 1)
            self.camera_box.currentIndexChanged.connect(
                lambda i: view.set_camera_mode(self.camera_box.itemData(i))
            )
            if view.gl is not None:
                view.gl.camera_mode_changed.connect(self._show_mode)
        else:
            self.image = QLabel(self)
            self.image.setObjectName("previewImage")
            self.image.setWordWrap(True)
            self.image.setText(f"No 3D preview: {self._reason}")
            self.camera_box.setEnabled(False)
            layout.addWidget(self.image, 1)
        # Changes come in bursts (a new project: the reset, the sliders following, the
        # playhead): the picture is drawn once, when the burst is over.
        self._pending = QTimer(self)
        self._pending.setSingleShot(True)
        self._pending.setInterval(0)
        self._pending.timeout.connect(self.refresh)
        session.playhead_changed.connect(lambda _t: self._pending.start())
        session.changed.connect(self._on_change)
        session.reset.connect(lambda: self._on_change(None))
        session.face_changed.connect(self._on_face)

    def _start(self, use_gl: bool) -> tuple[PreviewView | None, str]:
        try:
            from studio.preview.widget import PreviewView
        except Exception as e:  # moderngl missing or broken: the rest of the studio works
            return None, f"studio.preview is not available ({e})"
        return PreviewView(self._scene, use_gl, self), ""

    @property
    def reason(self) -> str:
        """Why there is no 3D preview ("" when there is one)."""
        return self._reason or (self.view.reason if self.view is not None else "")

    def _show_mode(self, mode: str) -> None:
        index = self.camera_box.findData(mode)
        if index >= 0 and index != self.camera_box.currentIndex():
            self.camera_box.setCurrentIndex(index)

    def _scene(self, aspect: float) -> Any:
        """The scene at the playhead; the builder is rebuilt after each change of the project."""
        from studio.engine.evaluate import Evaluator
        from studio.gesture.player import GesturePlayer
        from studio.preview.scene import SceneBuilder, with_face

        if self._builder is None:
            project, schedule = self.session.project, self.session.schedule
            evaluator = Evaluator(
                project, self.session.library, schedule, GesturePlayer(project, schedule)
            )
            self._builder = SceneBuilder(evaluator, aspect)
        self._builder.aspect = aspect
        scene = self._builder.at(self.session.playhead_s)
        face = self._face
        if face is not None and face.character_id is not None:
            scene = with_face(scene, face.character_id, face.viseme, face.expression)
        return scene

    def _on_face(self, face: SliderFace) -> None:
        self._face = face
        shown = [f"{n} {w:.2f}" for g in face.groups().values() for n, w in g.items() if w > 0]
        self.face.setText("Face: " + (", ".join(shown) or "neutral"))
        self.face.setToolTip(f"The face the sliders set: {', '.join(shown) or 'neutral'}")
        self._pending.start()

    def _fill_cameras(self) -> None:
        """The director's and the free camera, then a close-up of each character's face."""
        chosen = self.camera_box.currentData()
        modes = [*CAMERAS] + [
            (f"{CLOSE_UP}{c.id}", f"Close-up: {c.name}") for c in self.session.project.characters
        ]
        if [
            (self.camera_box.itemData(i), self.camera_box.itemText(i))
            for i in range(self.camera_box.count())
        ] == modes:
            return
        self.camera_box.blockSignals(True)
        self.camera_box.clear()
        for mode, text in modes:
            self.camera_box.addItem(text, mode)
        index = self.camera_box.findData(chosen)
        self.camera_box.setCurrentIndex(max(index, 0))
        self.camera_box.blockSignals(False)
        if index < 0 and chosen is not None and self.view is not None:
            self.view.set_camera_mode("director")  # that character is gone

    def _on_change(self, _change: object) -> None:
        self._builder = None
        self._fill_cameras()
        self._pending.start()

    def refresh(self) -> None:
        """Draw the scene at the playhead now (changes draw it once the event loop is idle)."""
        self._pending.stop()
        if self.view is not None and self.isVisible():
            self.view.refresh()

"""The preview in Qt: a QOpenGLWidget that draws the renderer's scene straight into its own
framebuffer, with the director's camera or a free orbit camera the mouse steers; and
`PreviewView`, which shows that widget where the platform gives OpenGL, else off-screen (EGL)
renders as an image, else a line saying why there is no 3D preview.

Mouse (free camera): drag with the left button to orbit, with the right or middle button (or
Shift+left) to pan, wheel to zoom. Dragging while the director's camera films switches to the
free camera, starting from the director's view. Double-click goes back to the director's camera.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np
from PySide6.QtCore import QPointF, Qt, Signal
from PySide6.QtGui import QImage, QMouseEvent, QPixmap, QSurfaceFormat, QWheelEvent
from PySide6.QtOpenGLWidgets import QOpenGLWidget
from PySide6.QtWidgets import QLabel, QSizePolicy, QStackedWidget, QWidget

from studio.preview.camera import CameraView, orbit_camera
from studio.preview.renderer import BACKGROUND, Renderer, offscreen_renderer
from studio.preview.scene import Scene, close_up

IMAGE_SIZE = (320, 240)
"""The off-screen fallback's picture, in pixels."""
ORBIT_RAD_PER_PX = math.radians(0.4)
ZOOM_PER_STEP = 0.9  # one wheel notch brings the camera this much closer
MIN_DISTANCE_M, MAX_DISTANCE_M = 0.3, 150.0
MAX_PITCH_RAD = math.radians(89.0)

SceneSource = Callable[[float], Scene | None]
"""The scene to draw for a picture of this aspect (width / height); None: nothing to draw."""


class FreeCamera:
    """The free orbit camera's state: what it circles, yaw, pitch and distance. No Qt."""

    def __init__(self) -> None:
        self.target_m = (0.0, 1.0, 0.0)
        self.yaw_rad, self.pitch_rad, self.distance_m = 0.0, math.radians(10.0), 5.0
        self.field_of_view_rad = math.radians(45.0)

    def start_from(self, view: CameraView) -> None:
        """Take over the view a camera has (the director's), so switching does not jump."""
        eye, target = np.array(view.eye_m), np.array(view.target_m)
        offset = eye - target
        self.distance_m = max(float(np.linalg.norm(offset)), MIN_DISTANCE_M)
        self.yaw_rad = math.atan2(float(offset[0]), float(offset[2]))
        self.pitch_rad = math.asin(max(-1.0, min(1.0, float(offset[1]) / self.distance_m)))
        self.target_m = view.target_m
        self.field_of_view_rad = view.field_of_view_rad

    def view(self) -> CameraView:
        return orbit_camera(
            self.target_m, self.yaw_rad, self.pitch_rad, self.distance_m, self.field_of_view_rad
        )

    def orbit(self, dx_px: float, dy_px: float) -> None:
        """Dragging right turns the camera to the left around the target; up raises it."""
        self.yaw_rad -= dx_px * ORBIT_RAD_PER_PX
        pitch = self.pitch_rad + dy_px * ORBIT_RAD_PER_PX
        self.pitch_rad = max(-MAX_PITCH_RAD, min(MAX_PITCH_RAD, pitch))

    def pan(self, dx_px: float, dy_px: float, height_px: int) -> None:
        """Move the target in the picture's plane so what is under the mouse follows it."""
        right, up, _ = self.view().basis()
        metres_per_px = 2 * self.distance_m * math.tan(self.field_of_view_rad / 2) / height_px
        move = (-dx_px * right + dy_px * up) * metres_per_px
        t = np.array(self.target_m) + move
        self.target_m = (float(t[0]), float(t[1]), float(t[2]))

    def zoom(self, steps: float) -> None:
        """Positive steps (wheel forward) come closer."""
        d = self.distance_m * ZOOM_PER_STEP**steps
        self.distance_m = max(MIN_DISTANCE_M, min(MAX_DISTANCE_M, d))


class WidgetRenderer(Renderer):
    """The renderer drawing into a framebuffer it does not own (the widget's), right way up."""

    flip = False

    def _set_view(self, camera: CameraView, scene: Scene) -> None:
        super()._set_view(camera, scene)
        if not self.flip:  # the base class flips y for read-back; the screen wants it upright
            vp = camera.view_projection(self.width / self.height).T.astype("f4").tobytes()
            for program in (self.body_program, self.face_program):
                program["u_view_proj"].write(vp)

    def draw_into(
        self, fbo: Any, width: int, height: int, scene: Scene, camera: CameraView
    ) -> None:
        """Draw the scene through `camera` into `fbo` (width × height pixels)."""
        self.width, self.height = max(width, 1), max(height, 1)
        fbo.use()
        self.ctx.viewport = (0, 0, self.width, self.height)
        fbo.clear(*BACKGROUND, 1.0, depth=1.0)
        self.draw_scene(scene, camera)  # the renderer's draw: LOD, culling, the floor's offset


CLOSE_UP = "close-up:"  # a camera mode "close-up:ID" films that character's face


def check_camera_mode(mode: str) -> None:
    """Refuse a camera mode that is not "director", "free" or "close-up:CHARACTER_ID"."""
    if mode not in ("director", "free") and not (
        mode.startswith(CLOSE_UP) and mode[len(CLOSE_UP) :]
    ):
        raise ValueError(f"the camera is 'director', 'free' or '{CLOSE_UP}CHARACTER', not {mode!r}")


def mode_camera(mode: str, scene: Scene) -> CameraView:
    """The camera a non-free mode films with: a close-up of a face, else the director's."""
    if mode.startswith(CLOSE_UP):
        view = close_up(scene, mode[len(CLOSE_UP) :])
        if view is not None:
            return view
    return scene.camera


class GLPreview(QOpenGLWidget):
    """The renderer in a QOpenGLWidget. `failed(reason)` when no GL context can be had."""

    failed = Signal(str)
    camera_mode_changed = Signal(str)  # "director", "free" or "close-up:ID"

    def __init__(self, scene_source: SceneSource, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        fmt = QSurfaceFormat()
        fmt.setVersion(3, 3)
        fmt.setProfile(QSurfaceFormat.OpenGLContextProfile.CoreProfile)
        fmt.setDepthBufferSize(24)
        fmt.setSamples(4)
        self.setFormat(fmt)
        self.setObjectName("previewGL")
        self.setMinimumSize(160, 120)
        self.setToolTip(
            "Drag to orbit, right-drag to pan, wheel to zoom (free camera);"
            " double-click for the director's camera"
        )
        self.scene_source = scene_source
        self.free = FreeCamera()
        self.mode = "director"
        self.reason = ""
        self.ctx: Any = None
        self.renderer: WidgetRenderer | None = None
        self._last: Scene | None = None
        self._mouse: QPointF | None = None

    # -- GL ----------------------------------------------------------------------------
    def initializeGL(self) -> None:
        try:
            import moderngl

            self.ctx = moderngl.create_context(require=330)
            self.renderer = WidgetRenderer(self.ctx, 1, 1, samples=0)
        except Exception as e:  # no GL 3.3 here: the view falls back to the image path
            self.reason = f"no OpenGL 3.3 in this window ({e})"
            self.renderer = None
            self.failed.emit(self.reason)

    def paintGL(self) -> None:
        if self.renderer is None or self.ctx is None:
            return
        scene = self.scene_source(self.width() / max(self.height(), 1))
        self._last = scene
        ratio = self.devicePixelRatio()
        w, h = round(self.width() * ratio), round(self.height() * ratio)
        fbo = self.ctx.detect_framebuffer(self.defaultFramebufferObject())
        if scene is None:
            fbo.use()
            self.ctx.viewport = (0, 0, w, h)
            fbo.clear(*BACKGROUND, 1.0)
            return
        try:
            self.renderer.draw_into(fbo, w, h, scene, self.camera(scene))
        except Exception as e:  # a broken frame must not take the studio down
            self.reason = f"cannot draw: {e}"

    def camera(self, scene: Scene) -> CameraView:
        return self.free.view() if self.mode == "free" else mode_camera(self.mode, scene)

    # -- camera ------------------------------------------------------------------------
    def set_camera_mode(self, mode: str) -> None:
        check_camera_mode(mode)
        if mode == self.mode:
            return
        if mode == "free" and self._last is not None:
            self.free.start_from(self._last.camera)
        self.mode = mode
        self.camera_mode_changed.emit(mode)
        self.update()

    def mousePressEvent(self, event: QMouseEvent) -> None:
        self._mouse = event.position()
        if self.mode == "director":
            self.set_camera_mode("free")

    def mouseMoveEvent(self, event: QMouseEvent) -> None:
        if self._mouse is None:
            return
        d = event.position() - self._mouse
        self._mouse = event.position()
        buttons, shift = event.buttons(), event.modifiers() & Qt.KeyboardModifier.ShiftModifier
        if buttons & (Qt.MouseButton.RightButton | Qt.MouseButton.MiddleButton) or (
            buttons & Qt.MouseButton.LeftButton and shift
        ):
            self.free.pan(d.x(), d.y(), max(self.height(), 1))
        elif buttons & Qt.MouseButton.LeftButton:
            self.free.orbit(d.x(), d.y())
        self.update()

    def mouseReleaseEvent(self, event: QMouseEvent) -> None:
        self._mouse = None

    def mouseDoubleClickEvent(self, event: QMouseEvent) -> None:
        self.set_camera_mode("director")

    def wheelEvent(self, event: QWheelEvent) -> None:
        if self.mode == "director":
            self.set_camera_mode("free")
        self.free.zoom(event.angleDelta().y() / 120.0)
        self.update()


class PreviewView(QStackedWidget):
    """The GL widget where `use_gl` (and a context comes), else off-screen renders in `image`,
    else `image` says why (`reason`)."""

    def __init__(self, scene_source: SceneSource, use_gl: bool, parent: QWidget | None = None):
        super().__init__(parent)
        self.scene_source = scene_source
        self.image = QLabel(self)
        self.image.setObjectName("previewImage")
        self.image.setAlignment(Qt.AlignmentFlag.AlignCenter)
        self.image.setToolTip("The scene at the playhead")
        self.image.setWordWrap(True)
        # The picture may be cropped rather than hold the dock (and the window) at its size.
        self.image.setSizePolicy(QSizePolicy.Policy.Ignored, QSizePolicy.Policy.Ignored)
        self.image.setMinimumSize(160, 120)
        self.addWidget(self.image)
        self.gl: GLPreview | None = None
        self._renderer: Renderer | None = None
        self._ratio = 1.0
        self._free = FreeCamera()
        self.mode = "director"
        self.reason = ""
        if use_gl:
            self.gl = GLPreview(scene_source, self)
            self.gl.failed.connect(self._fall_back)
            self.addWidget(self.gl)
            self.setCurrentWidget(self.gl)
        else:
            self._start_image()

    @property
    def uses_gl(self) -> bool:
        return self.gl is not None and self.currentWidget() is self.gl

    def _start_image(self) -> None:
        try:
            # In device pixels, so the picture is sharp on a High-DPI screen.
            self._ratio = max(1.0, self.devicePixelRatioF())
            w, h = (round(n * self._ratio) for n in IMAGE_SIZE)
            self._renderer = offscreen_renderer(w, h)
        except Exception as e:
            self.reason = str(e)
            self.image.setText(f"No 3D preview: {self.reason}")
        self.setCurrentWidget(self.image)

    def _fall_back(self, why: str) -> None:
        """The window gave no GL context: draw off screen instead (or say why not)."""
        if self.gl is not None:
            self.mode = self.gl.mode
            self.removeWidget(self.gl)
            self.gl.deleteLater()
            self.gl = None
        self._start_image()
        if self.reason:
            self.reason = f"{why}; {self.reason}"
            self.image.setText(f"No 3D preview: {self.reason}")
        self.refresh()

    def set_camera_mode(self, mode: str) -> None:
        check_camera_mode(mode)
        if self.gl is not None:
            self.gl.set_camera_mode(mode)
            return
        if mode == "free" and self.mode != "free":
            scene = self.scene_source(IMAGE_SIZE[0] / IMAGE_SIZE[1])
            if scene is not None:
                self._free.start_from(scene.camera)
        self.mode = mode
        self.refresh()

    def refresh(self) -> None:
        """Draw the scene again (the GL widget at its next paint)."""
        if self.gl is not None:
            self.gl.update()
            return
        if self._renderer is None or not self.isVisible():
            return
        try:
            scene = self.scene_source(IMAGE_SIZE[0] / IMAGE_SIZE[1])
            if scene is None:
                return
            camera = self._free.view() if self.mode == "free" else mode_camera(self.mode, scene)
            pixels = self._renderer.render(scene, camera)
        except Exception as e:
            self.image.setText(f"Cannot render: {e}")
            return
        h, w = pixels.shape[:2]
        picture = QImage(pixels.tobytes(), w, h, 3 * w, QImage.Format.Format_RGB888).copy()
        picture.setDevicePixelRatio(self._ratio)
        self.image.setPixmap(QPixmap.fromImage(picture))

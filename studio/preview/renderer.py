"""The preview's renderer: draws a `Scene` with moderngl into an off-screen framebuffer (no Qt).

Geometry is uploaded once: the unit capsule, box and cylinder, the face mesh and its
displacement fields (a float texture). Each frame sends only instance rows (one rigid model
matrix per body segment, prop primitive and the floor) and each face's parameter weights. The
Qt widget and `studio render` both draw through this class.
"""

from __future__ import annotations

import time
from importlib import resources
from typing import Any

import numpy as np
from numpy.typing import NDArray

from studio.core.errors import StudioError
from studio.engine.humanoid import Skeleton
from studio.engine.props import UnknownPropError, catalogue
from studio.face.model import face_model
from studio.formats.world import looks
from studio.preview import geometry as geo
from studio.preview.camera import CameraView
from studio.preview.scene import Scene

BACKGROUND = looks.SKY_COLOR
AMBIENT = looks.AMBIENT
MSAA_SAMPLES = 4


class PreviewUnavailable(StudioError):
    """No OpenGL context could be had; the message says why and what to install."""


def shader_source(name: str) -> str:
    """The text of studio/preview/shaders/NAME."""
    return resources.files("studio.preview").joinpath("shaders", name).read_text("utf-8")


def _program(ctx: Any, vertex: tuple[str, ...], fragment: tuple[str, ...]) -> Any:
    """A program of shader files, each stage its files joined under one #version line."""

    def stage(names: tuple[str, ...]) -> str:
        return "#version 330\n" + "\n".join(shader_source(n) for n in names)

    return ctx.program(vertex_shader=stage(vertex), fragment_shader=stage(fragment))


def headless_context() -> Any:
    """A standalone moderngl context with no window: EGL first (no X needed), then the
    platform default. Raises PreviewUnavailable with the reasons when neither works."""
    try:
        import moderngl
    except ImportError as e:  # pragma: no cover - moderngl is a dependency
        raise PreviewUnavailable(f"the 3D preview needs moderngl ({e})") from None
    reasons = []
    create: Any = moderngl.create_standalone_context  # its stub types `backend` wrongly
    for backend in ("egl", None):
        try:
            if backend is None:
                return create(require=330)
            return create(require=330, backend=backend)
        except Exception as e:
            reasons.append(f"{backend or 'default'}: {e}")
    raise PreviewUnavailable(
        "no OpenGL 3.3 context could be made off screen ("
        + "; ".join(reasons)
        + "); install Mesa's EGL and DRI drivers (Debian: libegl1 libegl-mesa0 libgl1-mesa-dri"
        " libgbm1)"
    )


def offscreen_renderer(width: int, height: int) -> Renderer:
    """A renderer on a new headless context."""
    return Renderer(headless_context(), width, height)


class Renderer:
    """Draws scenes at `width` × `height` pixels into its own framebuffer (MSAA if available)."""

    def __init__(self, ctx: Any, width: int, height: int, samples: int = MSAA_SAMPLES) -> None:
        if width < 1 or height < 1:
            raise ValueError(f"a frame needs a positive size, not {width}x{height}")
        self.ctx, self.width, self.height = ctx, width, height
        self.samples = min(samples, int(ctx.max_samples)) if samples > 1 else 0
        self.body_program = _program(ctx, ("lighting.glsl", "body.vert.glsl"), ("body.frag.glsl",))
        self.face_program = _program(ctx, ("face.vert.glsl",), ("lighting.glsl", "face.frag.glsl"))
        self._tables: dict[tuple[int, float, int], geo.SegmentTable] = {}
        self._capacity: dict[geo.MeshKind, int] = {}
        self.timings: dict[str, float] = {"upload_s": 0.0, "draw_s": 0.0}
        self.upload_geometry()
        self._make_framebuffers()

    # -- once ------------------------------------------------------------------------------

    def upload_geometry(self) -> None:
        """Upload the static meshes and the face's fields (once; the benchmark's baseline
        calls it every frame to measure what instancing saves)."""
        ctx = self.ctx
        meshes = {
            geo.MeshKind.CAPSULE: geo.capsule_mesh(),
            geo.MeshKind.BOX: geo.box_mesh(),
            geo.MeshKind.CYLINDER: geo.cylinder_mesh(),
            geo.MeshKind.SMALL_CAPSULE: geo.capsule_mesh(6, 2),
            geo.MeshKind.FLOOR: geo.floor_mesh(),
        }
        self._meshes = {
            k: (ctx.buffer(v.tobytes()), ctx.buffer(i.tobytes())) for k, (v, i) in meshes.items()
        }
        self._instances: dict[geo.MeshKind, Any] = {}
        self._vaos: dict[geo.MeshKind, Any] = {}
        for kind in meshes:
            self._grow(kind, 256)
        face = face_model()
        verts, indices, fields = geo.face_vertex_data(face)
        self._face_names = sorted(face.atomic)
        self._face_vbo = ctx.buffer(verts.tobytes())
        self._face_ibo = ctx.buffer(indices.tobytes())
        self._face_vao = ctx.vertex_array(
            self.face_program,
            [(self._face_vbo, "3f 3f", "in_position", "in_color")],
            index_buffer=self._face_ibo,
            index_element_size=4,
        )
        v, p = fields.shape[:2]
        self._fields = ctx.texture((p, v), 3, fields.tobytes(), dtype="f4")
        self._fields.filter = (ctx.NEAREST, ctx.NEAREST)

    def _grow(self, kind: geo.MeshKind, count: int) -> None:
        """(Re)make the instance buffer of a mesh kind for at least `count` instances."""
        capacity = max(count, 2 * self._capacity.get(kind, 0), 64)
        old = self._instances.get(kind)
        if old is not None:
            old.release()
            self._vaos[kind].release()
        buffer = self.ctx.buffer(reserve=capacity * geo.INSTANCE_FLOATS * 4)
        self._instances[kind] = buffer
        self._capacity[kind] = capacity
        self._vaos[kind] = self.ctx.vertex_array(
            self.body_program,
            [
                (self._meshes[kind][0], "3f 3f 1f", "in_position", "in_normal", "in_cap"),
                (buffer, "16f 4f 4f/i", "in_model", "in_scale_len", "in_color"),
            ],
            index_buffer=self._meshes[kind][1],
            index_element_size=4,
        )

    def _make_framebuffers(self) -> None:
        ctx, size = self.ctx, (self.width, self.height)
        self._color = ctx.renderbuffer(size, 4)
        self._resolved = ctx.framebuffer(color_attachments=[self._color])
        if self.samples:
            self._msaa = ctx.framebuffer(
                color_attachments=[ctx.renderbuffer(size, 4, samples=self.samples)],
                depth_attachment=ctx.depth_renderbuffer(size, samples=self.samples),
            )
        else:
            self._msaa = ctx.framebuffer(
                color_attachments=[self._color], depth_attachment=ctx.depth_renderbuffer(size)
            )

    # -- per frame -------------------------------------------------------------------------

    def _table(self, skeleton: Skeleton, index: int) -> geo.SegmentTable:
        key = (skeleton.loa, skeleton.scale, index % len(geo.SHIRTS))
        table = self._tables.get(key)
        if table is None:
            table = geo.segment_table(skeleton, geo.SHIRTS[key[2]])
            self._tables[key] = table
        return table

    def instances(self, scene: Scene) -> dict[geo.MeshKind, NDArray[np.float32]]:
        """Every instance row of the scene, by mesh kind (body, props, floor)."""
        rows: dict[geo.MeshKind, list[NDArray[np.float32]]] = {k: [] for k in geo.MeshKind}
        centre = np.zeros(3)
        for c in scene.characters:
            table = self._table(c.skeleton, c.index)
            posed = geo.posed_segments(table, c.global_matrices, c.joint_positions)
            for kind in geo.MeshKind:
                rows[kind].append(posed[table.kinds == kind])
            centre = c.joint_positions[0]
        for p in scene.props:
            try:
                entry = catalogue()[p.kind]
            except (UnknownPropError, KeyError):
                continue
            colour = looks.prop_colour(p.kind)
            for kind, found in geo.prop_instances(
                entry.geometry, p.rotation, p.translation, colour
            ).items():
                rows[kind] += found
        rows[geo.MeshKind.FLOOR].append(geo.floor_instance(centre))
        return {
            k: np.concatenate(v) if v else np.zeros((0, geo.INSTANCE_FLOATS), np.float32)
            for k, v in rows.items()
        }

    def _set_view(self, camera: CameraView, scene: Scene) -> None:
        # Drawn upside down (y flipped in clip space) so the framebuffer reads back top row first.
        flip = np.diag([1.0, -1.0, 1.0, 1.0])
        vp = (flip @ camera.view_projection(self.width / self.height)).T.astype("f4").tobytes()
        positions = np.array([light.position_m for light in scene.lights], np.float32)
        colours = np.array(
            [np.array(light.color) * light.intensity for light in scene.lights], np.float32
        )
        positions = np.resize(positions, (3, 3)) if len(positions) else np.zeros((3, 3), np.float32)
        colours = np.resize(colours, (3, 3)) if len(colours) else np.zeros((3, 3), np.float32)
        for program in (self.body_program, self.face_program):
            program["u_view_proj"].write(vp)
            program["u_eye"].value = camera.eye_m
            program["u_light_position"].write(positions.tobytes())
            program["u_light_color"].write(colours.tobytes())
            program["u_ambient"].value = AMBIENT

    def _draw_faces(self, scene: Scene, camera: CameraView) -> None:
        face, program = face_model(), self.face_program
        self._fields.use(0)
        program["u_fields"].value = 0
        program["u_count"].value = len(self._face_names)
        eye = np.array(camera.eye_m)
        for c in scene.characters:
            j = c.skeleton.index("skullbase")
            model = np.identity(4)
            model[:3, :3] = c.global_matrices[j] * c.skeleton.scale
            model[:3, 3] = c.joint_positions[j]
            far = float(np.linalg.norm(c.joint_positions[j] - eye)) > face.lod_distance_m
            weights = np.zeros(64, np.float32)
            if not far:
                weights[: len(self._face_names)] = [
                    c.face_parameters.get(n, 0.0) for n in self._face_names
                ]
            program["u_model"].write(model.T.astype("f4").tobytes())
            program["u_weights"].write(weights.tobytes())
            self._face_vao.render()

    def render(self, scene: Scene, camera: CameraView | None = None) -> NDArray[np.uint8]:
        """The scene as an (height, width, 3) RGB image, row 0 at the top. `camera` overrides
        the scene's (the free orbit camera)."""
        start = time.perf_counter()
        camera = camera or scene.camera
        rows = self.instances(scene)
        for kind, data in rows.items():
            if len(data) > self._capacity[kind]:
                self._grow(kind, len(data))
            if len(data):
                self._instances[kind].write(data.tobytes())
        uploaded = time.perf_counter()
        ctx = self.ctx
        self._msaa.use()
        ctx.viewport = (0, 0, self.width, self.height)
        ctx.enable(ctx.DEPTH_TEST)
        self._msaa.clear(*BACKGROUND, 1.0, depth=1.0)
        self._set_view(camera, scene)
        for kind, data in rows.items():
            if len(data):
                if kind is geo.MeshKind.FLOOR:  # behind set floors lying on it (no stripes)
                    ctx.polygon_offset = geo.FLOOR_DEPTH_OFFSET
                self._vaos[kind].render(instances=len(data))
                ctx.polygon_offset = (0.0, 0.0)
        self._draw_faces(scene, camera)
        if self.samples:
            ctx.copy_framebuffer(self._resolved, self._msaa)
        raw = self._resolved.read(components=3, alignment=1)
        image = np.frombuffer(raw, np.uint8).reshape(self.height, self.width, 3)
        done = time.perf_counter()
        self.timings = {"upload_s": uploaded - start, "draw_s": done - uploaded}
        return image

    def _release_geometry(self) -> None:
        meshes = [b for pair in self._meshes.values() for b in pair]
        for obj in (*meshes, *self._instances.values(), *self._vaos.values()):
            obj.release()
        for obj in (self._face_vao, self._face_vbo, self._face_ibo, self._fields):
            obj.release()
        self._capacity.clear()

    def reupload_geometry(self) -> None:
        """Throw the static geometry away and upload it again (the benchmark's baseline)."""
        self._release_geometry()
        self.upload_geometry()

    def release(self) -> None:
        """Free the GL objects (the context stays the caller's)."""
        self._release_geometry()
        self._msaa.release()
        self._resolved.release()

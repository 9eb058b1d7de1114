"""The preview's renderer: draws a `Scene` with moderngl into an off-screen framebuffer (no Qt).

Geometry is uploaded once: the unit capsule, box and cylinder, the face mesh and its
displacement fields (a float texture). Each frame sends only instance rows (one rigid model
matrix per body segment, prop primitive and the floor) and each face's parameter weights. The
Qt widget and `studio render` both draw through this class.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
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
from studio.preview.figures import CastRows
from studio.preview.lod import (
    FACE_CELLS_M,
    FigureDetail,
    bounding_spheres,
    decimated_face,
    mesh_thresholds,
    plan,
    segment_meshes,
)
from studio.preview.scene import PropFrame, Scene

BACKGROUND = looks.SKY_COLOR
AMBIENT = looks.AMBIENT
MSAA_SAMPLES = 4
PROP_CACHE_SIZE = 512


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


DrawKey = tuple[geo.MeshKind, bool]
"""An instanced draw: the mesh kind, and whether its back faces are culled (closed body
segments only: a prop or a set may be seen from inside)."""


@dataclass(frozen=True)
class _FaceMesh:
    vao: Any
    buffers: tuple[Any, ...]
    fields: Any  # the displacement fields, one texel column per atomic parameter
    triangles: int


class Renderer:
    """Draws scenes at `width` × `height` pixels into its own framebuffer (MSAA if available).

    With `lod` (the default) figures outside the view are skipped, far ones drawn with coarser
    meshes (studio.preview.lod) and the back faces of body segments culled; `lod=False` draws
    every figure in full, as the renderer did before (the benchmark's baseline)."""

    flip = True
    """Whether y is flipped in clip space (read-back: top row first); it reverses winding."""

    def __init__(
        self, ctx: Any, width: int, height: int, samples: int = MSAA_SAMPLES, lod: bool = True
    ) -> None:
        if width < 1 or height < 1:
            raise ValueError(f"a frame needs a positive size, not {width}x{height}")
        self.ctx, self.width, self.height, self.lod = ctx, width, height, lod
        self.samples = min(samples, int(ctx.max_samples)) if samples > 1 else 0
        self.body_program = _program(ctx, ("lighting.glsl", "body.vert.glsl"), ("body.frag.glsl",))
        self.face_program = _program(ctx, ("face.vert.glsl",), ("lighting.glsl", "face.frag.glsl"))
        self._tables: dict[tuple[int, float, int], geo.SegmentTable] = {}
        self._cast_rows = CastRows()
        self._props: dict[tuple[str, bytes, bytes], dict[geo.MeshKind, list[Any]]] = {}
        self._meshes_of: dict[tuple[int, bool, int], NDArray[np.int64]] = {}
        self._bands: dict[int, NDArray[np.float64]] = {}
        self._capacity: dict[DrawKey, int] = {}
        self.timings: dict[str, float] = {"upload_s": 0.0, "draw_s": 0.0}
        self.triangles = 0
        """How many triangles the last frame drew (figures, props, floor and faces)."""
        self.details: list[FigureDetail | None] = []
        """How each character was drawn in the last frame (None: outside the view)."""
        self.upload_geometry()
        self._make_framebuffers()

    # -- once ------------------------------------------------------------------------------

    def upload_geometry(self) -> None:
        """Upload the static meshes and the face's fields (once; the benchmark's baseline
        calls it every frame to measure what instancing saves)."""
        ctx = self.ctx
        meshes = geo.unit_meshes()
        self._meshes = {
            k: (ctx.buffer(v.tobytes()), ctx.buffer(i.tobytes())) for k, (v, i) in meshes.items()
        }
        self._mesh_triangles = {k: len(i) // 3 for k, (_, i) in meshes.items()}
        self._instances: dict[DrawKey, Any] = {}
        self._vaos: dict[DrawKey, Any] = {}
        face = face_model()
        self._face_names = sorted(face.atomic)
        data = geo.face_vertex_data(face)
        self._faces = {
            cell: self._face_mesh(*(decimated_face(*data, cell) if cell else data))
            for cell in (0.0, *FACE_CELLS_M)
        }

    def _face_mesh(self, verts: NDArray[np.float32], indices: Any, fields: Any) -> _FaceMesh:
        ctx = self.ctx
        vbo, ibo = ctx.buffer(verts.tobytes()), ctx.buffer(indices.tobytes())
        vao = ctx.vertex_array(
            self.face_program,
            [(vbo, "3f 3f", "in_position", "in_color")],
            index_buffer=ibo,
            index_element_size=4,
        )
        v, p = fields.shape[:2]
        texture = ctx.texture((p, v), 3, fields.tobytes(), dtype="f4")
        texture.filter = (ctx.NEAREST, ctx.NEAREST)
        return _FaceMesh(vao, (vbo, ibo), texture, len(indices) // 3)

    def _grow(self, key: DrawKey, count: int) -> None:
        """(Re)make the instance buffer of a draw for at least `count` instances."""
        capacity = max(count, 2 * self._capacity.get(key, 0), 64)
        old = self._instances.get(key)
        if old is not None:
            old.release()
            self._vaos[key].release()
        buffer = self.ctx.buffer(reserve=capacity * geo.INSTANCE_FLOATS * 4)
        self._instances[key] = buffer
        self._capacity[key] = capacity
        self._vaos[key] = self.ctx.vertex_array(
            self.body_program,
            [
                (self._meshes[key[0]][0], "3f 3f 1f", "in_position", "in_normal", "in_cap"),
                (buffer, "16f 4f 4f/i", "in_model", "in_scale_len", "in_color"),
            ],
            index_buffer=self._meshes[key[0]][1],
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

    def figure_details(self, scene: Scene, camera: CameraView) -> list[FigureDetail | None]:
        """How each character is drawn through `camera` (None: outside the view); all in
        full without `lod`."""
        chars = scene.characters
        if not self.lod:
            return [FigureDetail(True, 0.0, 0.0)] * len(chars)
        scales = [c.skeleton.scale for c in chars]
        spheres = bounding_spheres([c.joint_positions for c in chars], scales)
        return plan(spheres, scales, camera, self.width, self.height)

    def instances(
        self, scene: Scene, camera: CameraView | None = None
    ) -> dict[DrawKey, NDArray[np.float32]]:
        """Every instance row of the scene by draw (bodies, props, floor), for `camera` (the
        scene's if None): with `lod`, the visible figures at their levels."""
        camera = camera or scene.camera
        self.details = self.figure_details(scene, camera)
        rows = self._figure_rows(scene, self.details) if self.lod else self._full_rows(scene)
        centre = scene.characters[-1].joint_positions[0] if scene.characters else np.zeros(3)
        for p in scene.props:
            for kind, found in self._prop_rows(p).items():
                rows.setdefault((kind, False), []).extend(found)
        rows.setdefault((geo.MeshKind.FLOOR, False), []).append(geo.floor_instance(centre))
        # Culled body draws first, then the rest, each in mesh kind order (as before LOD).
        order = sorted(rows, key=lambda k: (not k[1], k[0]))
        joined = {k: np.concatenate(rows[k]) for k in order}
        return {k: data for k, data in joined.items() if len(data)}

    def _figure_rows(
        self, scene: Scene, details: list[FigureDetail | None]
    ) -> dict[DrawKey, list[NDArray[np.float32]]]:
        """The visible figures' rows at their levels of detail, back faces culled."""
        shown = [(c, d) for c, d in zip(scene.characters, details, strict=True) if d is not None]
        tables = [self._table(c.skeleton, c.index) for c, _ in shown]
        posed = self._cast_rows.rows(
            tables,
            [self._segment_meshes(t, d) for t, (_, d) in zip(tables, shown, strict=True)],
            [c.global_matrices for c, _ in shown],
            [c.joint_positions for c, _ in shown],
        )
        return {(kind, True): [data] for kind, data in posed.items()}

    def _segment_meshes(self, table: geo.SegmentTable, detail: FigureDetail) -> NDArray[np.int64]:
        """lod.segment_meshes, kept by the band of sizes on screen over which it is the same."""
        bands = self._bands.get(id(table))
        if bands is None:
            bands = self._bands[id(table)] = mesh_thresholds(table)
        key = (id(table), detail.full, int(np.searchsorted(bands, detail.px_per_m)))
        found = self._meshes_of.get(key)
        if found is None:
            found = self._meshes_of[key] = segment_meshes(table, detail)
        return found

    def _full_rows(self, scene: Scene) -> dict[DrawKey, list[NDArray[np.float32]]]:
        """Every figure's rows in full, figure by figure (the path before LOD)."""
        rows: dict[DrawKey, list[NDArray[np.float32]]] = {}
        for c in scene.characters:
            table = self._table(c.skeleton, c.index)
            posed = geo.posed_segments(table, c.global_matrices, c.joint_positions)
            for kind in geo.MeshKind:
                rows.setdefault((kind, False), []).append(posed[table.kinds == kind])
        return rows

    def _prop_rows(self, prop: PropFrame) -> dict[geo.MeshKind, list[NDArray[np.float32]]]:
        """A prop's instance rows, kept while it stays where it is (most props stand still)."""
        key = (prop.kind, prop.rotation.tobytes(), prop.translation.tobytes())
        found = self._props.get(key)
        if found is None:
            try:
                entry = catalogue()[prop.kind]
            except (UnknownPropError, KeyError):
                return {}
            colour = looks.prop_colour(prop.kind)
            found = geo.prop_instances(entry.geometry, prop.rotation, prop.translation, colour)
            if len(self._props) > PROP_CACHE_SIZE:  # props that move: forget the old places
                self._props.clear()
            self._props[key] = found
        return found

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
        program["u_fields"].value = 0
        eye = np.array(camera.eye_m)
        bound = None
        for c, detail in zip(scene.characters, self.details, strict=True):
            if detail is None:
                continue
            mesh = self._faces[detail.face_cell_m]
            if mesh is not bound:
                mesh.fields.use(0)
                bound = mesh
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
            # A still face adds nothing per parameter: skip the loop (same picture).
            program["u_count"].value = 0 if far and self.lod else len(self._face_names)
            program["u_model"].write(model.T.astype("f4").tobytes())
            program["u_weights"].write(weights.tobytes())
            mesh.vao.render()
            self.triangles += mesh.triangles

    def draw_scene(self, scene: Scene, camera: CameraView) -> None:
        """Upload the frame's rows and draw the scene through `camera` into the framebuffer in
        use (cleared by the caller); sets `timings["upload_s"]`."""
        start = time.perf_counter()
        rows = self.instances(scene, camera)
        for key, data in rows.items():
            if len(data) > self._capacity.get(key, 0):
                self._grow(key, len(data))
            self._instances[key].write(data.tobytes())
        self.timings["upload_s"] = time.perf_counter() - start
        ctx = self.ctx
        ctx.enable(ctx.DEPTH_TEST)
        ctx.front_face = "cw" if self.flip else "ccw"
        self._set_view(camera, scene)
        self.triangles = 0
        for key, data in rows.items():
            self.triangles += len(data) * self._mesh_triangles[key[0]]
            if key[1]:
                ctx.enable(ctx.CULL_FACE)
            if key[0] is geo.MeshKind.FLOOR:  # behind set floors lying on it (no stripes)
                ctx.polygon_offset = geo.FLOOR_DEPTH_OFFSET
            self._vaos[key].render(instances=len(data))
            ctx.polygon_offset = (0.0, 0.0)
            ctx.disable(ctx.CULL_FACE)
        self._draw_faces(scene, camera)

    def render(self, scene: Scene, camera: CameraView | None = None) -> NDArray[np.uint8]:
        """The scene as an (height, width, 3) RGB image, row 0 at the top. `camera` overrides
        the scene's (the free orbit camera)."""
        start = time.perf_counter()
        ctx = self.ctx
        self._msaa.use()
        ctx.viewport = (0, 0, self.width, self.height)
        self._msaa.clear(*BACKGROUND, 1.0, depth=1.0)
        self.draw_scene(scene, camera or scene.camera)
        if self.samples:
            ctx.copy_framebuffer(self._resolved, self._msaa)
        raw = self._resolved.read(components=3, alignment=1)
        image = np.frombuffer(raw, np.uint8).reshape(self.height, self.width, 3)
        upload_s = self.timings["upload_s"]
        self.timings = {"upload_s": upload_s, "draw_s": time.perf_counter() - start - upload_s}
        return image

    def _release_geometry(self) -> None:
        meshes = [b for pair in self._meshes.values() for b in pair]
        for obj in (*meshes, *self._instances.values(), *self._vaos.values()):
            obj.release()
        for face in self._faces.values():
            for obj in (face.vao, *face.buffers, face.fields):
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

"""What the preview draws, as plain numpy: the unit meshes (capsule, box, cylinder) uploaded once,
the segment table that dresses a skeleton in shaded capsules and boxes (the dress and every
colour are studio.formats.world.looks, which the exports draw too), the face mesh's static
data, and the per-frame instance rows (a rigid model matrix, a scale + length, a colour).

A capsule instance is the unit sphere split at its equator: the vertex shader scales it by
(rx, ry, rz) and lifts its upper half by `length` along +Y, so a limb keeps round ends whatever
its length. A box instance is the unit cube scaled by its size; a sphere is a capsule of length 0.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from enum import IntEnum

import numpy as np
from numpy.typing import NDArray

from studio.engine import quaternion as quat
from studio.engine.humanoid import Skeleton
from studio.engine.props import Primitive
from studio.face.model import FaceModel
from studio.formats.world import looks

Float = NDArray[np.float64]
F32 = NDArray[np.float32]
INSTANCE_FLOATS = 24
"""Per instance: model matrix (16, column-major), scale xyz + length (4), colour rgb + pattern."""


class MeshKind(IntEnum):
    CAPSULE = 0
    BOX = 1
    CYLINDER = 2
    SMALL_CAPSULE = 3
    """Fingers: a coarser capsule (they span a few pixels even in a close-up)."""
    FLOOR = 4
    """A grid of quads, fine enough to light per vertex."""
    CAPSULE_MEDIUM = 5
    """Level-of-detail stand-ins (studio.preview.lod) for segments that cover few pixels:
    fewer sides and rings, widened to the round limb's mean width (CAPSULE_DETAIL)."""
    CAPSULE_LOW = 6
    CAPSULE_COARSE = 7
    CAPSULE_MINIMAL = 8


SHIRTS = looks.SHIRTS
PROP_COLOURS = looks.PROP_COLOURS
Mesh = tuple[F32, NDArray[np.int32]]


def _indexed(rows: Sequence[tuple[float, ...]]) -> Mesh:
    """Shared vertices and indices of a triangle list (equal rows become one vertex)."""
    verts, inverse = np.unique(np.array(rows, np.float32), axis=0, return_inverse=True)
    return verts, inverse.reshape(-1).astype(np.int32)


FLOOR_DEPTH_OFFSET = (1.0, 4.0)
"""glPolygonOffset (factor, units) of the checkered floor: behind anything coplanar with it."""


def capsule_mesh(around: int = 12, rings: int = 3, widened: bool = False) -> Mesh:
    """Unit capsule: (x, y, z, nx, ny, nz, cap) vertex rows and triangle indices, wound
    counter-clockwise seen from outside (so back faces can be culled). The zero-area triangles
    at the poles are left out: they draw nothing, but a software rasteriser still sets each up.
    `widened` scales the positions (not the normals) by `widening(around)`, so that a limb's
    outline is on average as wide as the round limb's rather than always a little narrower."""
    scale = widening(around) if widened else 1.0
    lats = [(-90.0 + 90.0 * i / rings, 0.0) for i in range(rings + 1)]
    lats += [(90.0 * i / rings, 1.0) for i in range(rings + 1)]
    verts = []
    for lat, cap in lats:
        phi = math.radians(lat)
        for k in range(around + 1):
            theta = 2.0 * math.pi * k / around
            n = (math.cos(phi) * math.sin(theta), math.sin(phi), math.cos(phi) * math.cos(theta))
            verts.append((*(np.array(n) * scale), *n, cap))
    width, indices, top = around + 1, [], len(lats) - 2
    for r in range(len(lats) - 1):
        for k in range(around):
            a, b = r * width + k, r * width + k + 1
            c, d = b + width, a + width
            indices += ([] if r == 0 else [a, b, c]) + ([] if r == top else [a, c, d])
    return np.array(verts, np.float32), np.array(indices, np.int32)


def box_mesh() -> Mesh:
    """Unit cube (-0.5..0.5): (x, y, z, nx, ny, nz, cap=0) rows and triangle indices, wound
    counter-clockwise seen from outside."""
    rows = []
    for axis in range(3):
        for sign in (-1.0, 1.0):
            n = np.zeros(3)
            n[axis] = sign
            u, v = np.roll(np.eye(3), 1, axis=0)[axis], np.roll(np.eye(3), 2, axis=0)[axis]
            corners = [
                0.5 * n + 0.5 * (su * u + sv * v) for su, sv in ((-1, -1), (1, -1), (1, 1), (-1, 1))
            ]
            outward = float(np.dot(np.cross(u, v), n)) > 0.0
            for i in (0, 1, 2, 0, 2, 3) if outward else (0, 2, 1, 0, 3, 2):
                rows.append((*corners[i], *n, 0.0))
    return _indexed(rows)


def cylinder_mesh(around: int = 20) -> Mesh:
    """Unit cylinder (radius 1, y -0.5..0.5) with caps: vertex rows and indices."""
    rows = []
    for k in range(around):
        t0, t1 = (2.0 * math.pi * i / around for i in (k, k + 1))
        p0, p1 = (math.sin(t0), math.cos(t0)), (math.sin(t1), math.cos(t1))
        side = [(p0, -0.5), (p1, -0.5), (p1, 0.5), (p0, 0.5)]
        for i in (0, 1, 2, 0, 2, 3):
            (x, z), y = side[i]
            rows.append((x, y, z, x, 0.0, z, 0.0))
        for y, ny in ((0.5, 1.0), (-0.5, -1.0)):
            for x, z in ((0.0, 0.0), p0, p1):
                rows.append((x, y, z, 0.0, ny, 0.0, 0.0))
    return _indexed(rows)


def widening(sides: int) -> float:
    """How much wider than a circle a regular polygon inscribed in it must be drawn to be as
    wide on average over the directions it is seen from (its perimeter over π: 2r)."""
    return math.pi / (sides * math.sin(math.pi / sides))


CAPSULE_DETAIL = {
    MeshKind.CAPSULE: (12, 3, False),
    MeshKind.SMALL_CAPSULE: (6, 2, False),
    MeshKind.CAPSULE_MEDIUM: (8, 2, True),
    MeshKind.CAPSULE_LOW: (6, 2, True),
    MeshKind.CAPSULE_COARSE: (4, 1, True),
    MeshKind.CAPSULE_MINIMAL: (3, 1, True),
}
"""Sides around, rings per half and widening of each capsule mesh."""


def unit_meshes() -> dict[MeshKind, Mesh]:
    """Every mesh kind's unit mesh, as uploaded once by the renderer."""
    return {
        **{kind: capsule_mesh(*detail) for kind, detail in CAPSULE_DETAIL.items()},
        MeshKind.BOX: box_mesh(),
        MeshKind.CYLINDER: cylinder_mesh(),
        MeshKind.FLOOR: floor_mesh(),
    }


@dataclass(frozen=True)
class SegmentTable:
    """How a skeleton is dressed: per segment, the joint it rides on, its rest rotation and
    offset in that joint's frame, its scale + length, colour and mesh kind."""

    joints: NDArray[np.int64]
    rotations: Float  # (S, 3, 3) turning the unit mesh's +Y along the segment at rest
    offsets: Float  # (S, 3) from the joint centre, world axes at rest
    scale_len: Float  # (S, 4)
    colors: Float  # (S, 4)
    kinds: NDArray[np.int64]


def segment_table(skeleton: Skeleton, shirt: tuple[float, float, float]) -> SegmentTable:
    """The segments that dress `skeleton` (LOA1 or LOA2) as a person (studio.formats.world.
    looks.dress, which the exports draw too), sorted by mesh kind."""
    rows = sorted(
        (
            (
                p.joint,
                p.rotation,
                p.offset_m,
                p.scale_len,
                (*p.color, 0.0),
                MeshKind.BOX
                if p.shape == "box"
                else MeshKind.SMALL_CAPSULE
                if p.small
                else MeshKind.CAPSULE,
            )
            for p in looks.dress(skeleton, shirt)
        ),
        key=lambda r: r[5],
    )
    return SegmentTable(
        np.array([r[0] for r in rows], np.int64),
        quat.to_matrix(np.array([r[1] for r in rows], np.float64)),
        np.array([r[2] for r in rows], np.float64),
        np.array([r[3] for r in rows], np.float64),
        np.array([r[4] for r in rows], np.float64),
        np.array([r[5] for r in rows], np.int64),
    )


def instance_rows(rotations: Float, positions: Float, scale_len: Float, colors: Float) -> F32:
    """(N, INSTANCE_FLOATS) rows of rigid transforms (rotation matrices (N, 3, 3) and
    positions (N, 3)) and their looks."""
    n = len(positions)
    out = np.zeros((n, INSTANCE_FLOATS), np.float32)
    # GL reads a matrix column by column: column c of the rotation goes to out[4c : 4c + 3].
    out[:, [0, 1, 2, 4, 5, 6, 8, 9, 10]] = rotations.transpose(0, 2, 1).reshape(n, 9)
    out[:, 12:15] = positions
    out[:, 15] = 1.0
    out[:, 16:20] = scale_len
    out[:, 20:24] = colors
    return out


def posed_segments(table: SegmentTable, global_matrices: Float, joint_positions: Float) -> F32:
    """The instance rows of a dressed skeleton in a pose: world rotation matrices (J, 3, 3)
    and joint centres (J, 3); one numpy pass over all segments."""
    g = global_matrices[table.joints]
    rotations = g @ table.rotations
    positions = joint_positions[table.joints] + np.einsum("sij,sj->si", g, table.offsets)
    return instance_rows(rotations, positions, table.scale_len, table.colors)


def prop_instances(
    primitives: tuple[Primitive, ...],
    rotation: Float,
    translation: Float,
    color: tuple[float, float, float],
) -> dict[MeshKind, list[F32]]:
    """Instance rows of a prop's catalogue primitives at a world transform, by mesh kind; each
    in its own catalogue colour where it has one, else in `color`."""
    out: dict[MeshKind, list[F32]] = {}
    for prim in primitives:
        look = color if prim.color is None else prim.color
        size = np.array(prim.size_m)
        centre = translation + quat.rotate(rotation, np.array(prim.offset_m))
        if prim.shape == "box":
            kind, scale = MeshKind.BOX, (*size, 0.0)
        elif prim.shape == "sphere":
            kind, scale = MeshKind.CAPSULE, (*(size[[0, 0, 0]] / 2.0), 0.0)
        else:
            kind, scale = MeshKind.CYLINDER, (size[0] / 2.0, size[1], size[0] / 2.0, 0.0)
        matrix = quat.to_matrix(rotation)[None]
        row = instance_rows(matrix, centre[None], np.array([scale]), np.array([(*look, 0.0)]))
        out.setdefault(kind, []).append(row)
    return out


def floor_mesh(cells: int = 48) -> Mesh:
    """The unit floor (-0.5..0.5 in x and z, y = 0, normal +Y) as a grid of `cells`² quads."""
    ticks = np.linspace(-0.5, 0.5, cells + 1)
    x, z = np.meshgrid(ticks, ticks)
    verts = np.zeros((x.size, 7), np.float32)
    verts[:, 0], verts[:, 2], verts[:, 4] = x.ravel(), z.ravel(), 1.0
    w, indices = cells + 1, []
    for r in range(cells):
        for c in range(cells):
            a = r * w + c
            indices += [a, a + w, a + w + 1, a, a + w + 1, a + 1]
    return verts, np.array(indices, np.int32)


def floor_instance(centre_m: Float, size_m: float = looks.FLOOR_SIZE_M) -> F32:
    """The checkered floor (y = 0) around a point, on whole metres so its lighting stays put.
    The renderer draws it pushed back in depth (`FLOOR_DEPTH_OFFSET`), so that whatever lies
    on it (a set's floor, a house's base) is drawn over it instead of fighting it in stripes."""
    centre = np.array([round(float(centre_m[0])), 0.0, round(float(centre_m[2]))])
    scale = np.array([[size_m, 1.0, size_m, 0.0]])
    return instance_rows(np.identity(3)[None], centre[None], scale, np.array([(*looks.FLOOR, 1.0)]))


def face_vertex_data(face: FaceModel) -> tuple[F32, NDArray[np.int32], F32]:
    """(V, 6) rest position + colour rows, (T*3,) indices, and the displacement fields as a
    (V, P, 3) float32 array (P atomic parameters in `sorted(face.atomic)` order)."""
    colours = looks.face_colours(face)
    verts = np.concatenate([face.rest, colours], axis=1).astype(np.float32)
    fields = np.stack([face.field(n) for n in sorted(face.atomic)], axis=1).astype(np.float32)
    return verts, face.triangles.reshape(-1).astype(np.int32), fields

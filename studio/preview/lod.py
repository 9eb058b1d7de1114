"""Level of detail and view-frustum culling for the preview's figures. Pure numpy, no GL.

Each figure is bounded by a sphere around its posed joints. A figure whose sphere lies wholly
outside the camera's view is not drawn at all. A near figure (its sphere spans at least
`NEAR_FRACTION` of the picture's height) is drawn exactly as it always was. Any other figure
is drawn segment by segment with the coarsest capsule mesh whose outline stays within
`ERROR_BUDGET_PX` of a true round limb at the figure's distance, with a face of fewer
triangles on the same budget, and without fingers once they are thinner than half a pixel.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from studio.preview.camera import CameraView
from studio.preview.geometry import CAPSULE_DETAIL, MeshKind, SegmentTable, widening

Float = NDArray[np.float64]
Ints = NDArray[np.int64]

NEAR_FRACTION = 0.5
"""A figure whose bounding sphere spans this much of the picture's height (at its centre's
depth) is drawn in full."""
ERROR_BUDGET_PX = 1.0
"""How far (pixels) a coarser mesh's outline may stray from the round surface it stands for."""
FINGER_DROP_WIDTH_PX = 0.5
"""Fingers thinner than this on screen are left out (the palm stays)."""
DRESS_MARGIN_M = 0.35
"""How far the dress (torso, skull, feet) reaches beyond the joint centres, at scale 1."""
FACE_CELLS_M = (0.05, 0.03, 0.02, 0.015, 0.01)
"""The coarser faces, coarsest first: the face mesh with its vertices merged on a grid of
this cell (metres, at scale 1); one is used where half a cell spans at most the budget."""
NOT_DRAWN = -1


def _polygon_error(sides: int, rings: int, widened: bool) -> float:
    """Largest gap, relative to the radius, between a round capsule and its mesh (sides
    around, rings per half, widened or not: geometry.capsule_mesh), across and along."""
    scale = widening(sides) if widened else 1.0
    return max(max(scale - 1.0, 1.0 - scale * math.cos(math.pi / n)) for n in (sides, 4 * rings))


CAPSULE_ERROR = {kind: _polygon_error(*detail) for kind, detail in CAPSULE_DETAIL.items()}
"""Each capsule mesh's outline error relative to the radius."""
BODY_LADDER = (
    MeshKind.CAPSULE,
    MeshKind.CAPSULE_MEDIUM,
    MeshKind.CAPSULE_LOW,
    MeshKind.CAPSULE_COARSE,
    MeshKind.CAPSULE_MINIMAL,
)
"""The meshes a reduced figure's body capsules may take, finest first."""
FINGER_LADDER = (MeshKind.CAPSULE_LOW, MeshKind.CAPSULE_COARSE, MeshKind.CAPSULE_MINIMAL)
"""... and its fingers (at least as coarse as a near figure's SMALL_CAPSULE)."""


@dataclass(frozen=True)
class FigureDetail:
    """How a visible figure is drawn: in full, or reduced for `px_per_m` pixels a metre at
    its nearest point; `face_cell_m` is the face's merging cell (0: the whole face)."""

    full: bool
    px_per_m: float
    face_cell_m: float


def _coarsest_fit(ladder: tuple[MeshKind, ...], radius_px: Float) -> Ints:
    """Per radius (pixels), the coarsest mesh of `ladder` within budget (else its first)."""
    chosen = np.full(len(radius_px), int(ladder[0]), np.int64)
    for kind in ladder[1:]:
        fits = CAPSULE_ERROR[kind] * radius_px <= ERROR_BUDGET_PX
        chosen = np.where(fits, int(kind), chosen)
    return chosen


def segment_meshes(table: SegmentTable, detail: FigureDetail) -> Ints:
    """(S,) the mesh kind each segment of a dressed figure is drawn with (NOT_DRAWN: left out)."""
    kinds = table.kinds.astype(np.int64)
    if detail.full:
        return kinds
    radius_px = table.scale_len[:, :3].max(axis=1) * detail.px_per_m
    out = kinds.copy()
    for start, ladder in ((MeshKind.CAPSULE, BODY_LADDER), (MeshKind.SMALL_CAPSULE, FINGER_LADDER)):
        mine = kinds == start
        out[mine] = _coarsest_fit(ladder, radius_px[mine])
    thin = (kinds == MeshKind.SMALL_CAPSULE) & (2.0 * radius_px <= FINGER_DROP_WIDTH_PX)
    out[thin] = NOT_DRAWN
    return out


def mesh_thresholds(table: SegmentTable) -> Float:
    """The sorted sizes on screen (pixels a metre) at which `segment_meshes` of a reduced
    figure can change: between two of them it gives the same meshes."""
    radius_m = table.scale_len[:, :3].max(axis=1)
    capsules = radius_m[(table.kinds == MeshKind.CAPSULE) | (table.kinds == MeshKind.SMALL_CAPSULE)]
    fingers = radius_m[table.kinds == MeshKind.SMALL_CAPSULE]
    steps = [ERROR_BUDGET_PX / (CAPSULE_ERROR[kind] * capsules) for kind in BODY_LADDER]
    steps.append(FINGER_DROP_WIDTH_PX / (2.0 * fingers))
    out: Float = np.unique(np.concatenate(steps))
    return out


def face_cell_m(px_per_m: float, scale: float) -> float:
    """The coarsest face cell within the budget at this size on screen (0: the whole face)."""
    for cell in FACE_CELLS_M:
        if 0.5 * cell * scale * px_per_m <= ERROR_BUDGET_PX:
            return cell
    return 0.0


def frustum_planes(view_projection: Float) -> Float:
    """The six planes (a, b, c, d) of a camera's view volume, normals pointing inwards and
    unit length: a point p is inside when a·p + d ≥ 0 for all six (Gribb and Hartmann)."""
    m = np.asarray(view_projection, np.float64)
    planes = np.array(
        [m[3] + m[0], m[3] - m[0], m[3] + m[1], m[3] - m[1], m[3] + m[2], m[3] - m[2]]
    )
    norms = np.linalg.norm(planes[:, :3], axis=1, keepdims=True)
    out: Float = planes / np.maximum(norms, 1e-12)
    return out


def bounding_spheres(joint_positions: Sequence[Float], scales: Sequence[float]) -> Float:
    """(C, 4) spheres (centre xyz, radius, metres) around each figure's posed joints and
    what its dress adds around them."""
    out = np.empty((len(joint_positions), 4))
    if not len(joint_positions):
        return out
    if len({len(j) for j in joint_positions}) == 1:  # one joint tree: all figures at once
        groups = [(np.arange(len(joint_positions)), np.stack(joint_positions))]
    else:
        groups = [(np.array([i]), j[None]) for i, j in enumerate(joint_positions)]
    for rows, joints in groups:
        centre = 0.5 * (joints.min(axis=1) + joints.max(axis=1))
        out[rows, :3] = centre
        out[rows, 3] = np.linalg.norm(joints - centre[:, None], axis=2).max(axis=1)
    out[:, 3] += DRESS_MARGIN_M * np.asarray(scales, np.float64)
    return out


def visible(spheres: Float, planes: Float) -> NDArray[np.bool_]:
    """Which spheres reach into the view volume (conservative: a sphere beside a corner of
    the volume counts as visible)."""
    distances = spheres[:, :3] @ planes[:, :3].T + planes[:, 3]
    seen: NDArray[np.bool_] = np.all(distances >= -spheres[:, 3:4], axis=1)
    return seen


def pixels_per_metre(
    spheres: Float, camera: CameraView, height_px: int, aspect: float, nearest: bool = True
) -> Float:
    """(C,) how many pixels a metre spans at each sphere's nearest point (its centre if not
    `nearest`), facing the camera."""
    _, _, forward = camera.basis()
    depth = (spheres[:, :3] - np.array(camera.eye_m)) @ forward - (spheres[:, 3] if nearest else 0)
    focal_px = 0.5 * height_px / math.tan(0.5 * camera.vertical_fov_rad(aspect))
    out: Float = focal_px / np.maximum(depth, camera.near_m)
    return out


def plan(
    spheres: Float,
    scales: Sequence[float],
    camera: CameraView,
    width_px: int,
    height_px: int,
) -> list[FigureDetail | None]:
    """Per figure, how it is drawn through `camera`, or None where it is outside the view."""
    if not len(spheres):
        return []
    aspect = width_px / height_px
    seen = visible(spheres, frustum_planes(camera.view_projection(aspect)))
    ppm = pixels_per_metre(spheres, camera, height_px, aspect)
    span_px = 2.0 * spheres[:, 3] * pixels_per_metre(spheres, camera, height_px, aspect, False)
    out: list[FigureDetail | None] = []
    for scale, px, span, shown in zip(scales, ppm, span_px, seen, strict=True):
        if not shown:
            out.append(None)
        elif span >= NEAR_FRACTION * height_px:
            out.append(FigureDetail(True, float(px), 0.0))
        else:
            out.append(FigureDetail(False, float(px), face_cell_m(float(px), scale)))
    return out


def decimated_face(
    verts: NDArray[np.float32],
    indices: NDArray[np.int32],
    fields: NDArray[np.float32],
    cell_m: float,
) -> tuple[NDArray[np.float32], NDArray[np.int32], NDArray[np.float32]]:
    """The face mesh with its vertices merged on a grid of `cell_m` (vertex clustering): each
    cell's vertices become one, at their mean rest position and colour, moved by the mean of
    their displacement fields, so the coarse face still speaks; triangles that collapse go."""
    cells = np.floor(verts[:, :3] / cell_m).astype(np.int64)
    _, group = np.unique(cells, axis=0, return_inverse=True)
    group = group.reshape(-1)
    count = np.bincount(group).astype(np.float32)
    merged = np.zeros((len(count), verts.shape[1]), np.float32)
    np.add.at(merged, group, verts)
    merged /= count[:, None]
    moved = np.zeros((len(count), *fields.shape[1:]), np.float32)
    np.add.at(moved, group, fields)
    moved /= count[:, None, None]
    tris = group[indices.reshape(-1, 3)]
    kept = (tris[:, 0] != tris[:, 1]) & (tris[:, 1] != tris[:, 2]) & (tris[:, 0] != tris[:, 2])
    return merged, tris[kept].reshape(-1).astype(np.int32), moved

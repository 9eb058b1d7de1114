"""Builds the studio's face model, studio/data/face_model.json: a low-poly mesh of rows of
constant height and columns of constant angle around the head, its named regions, and the
atomic parameters' displacements (studio.face.expressions' muscle fields) with the viseme and
expression poses. `python -m tools.make_face_model` writes the file; the studio only reads it
(studio.face.model), and tests/face/test_face_model.py keeps the file equal to what this builds.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt

from studio.face.expressions import (
    ATOMIC_PARTS,
    EXPRESSION_POSES,
    VISEME_POSES,
    Landmarks,
    atomic_fields,
)
from studio.face.model import FACE_LOD_DISTANCE_M, FACE_MODEL_FILE

Floats = npt.NDArray[np.float64]
DATA = Path(__file__).resolve().parents[1] / "studio" / "data" / FACE_MODEL_FILE

# -- the mesh: rows of constant height, columns of constant angle around the head ----------

ROWS_Y = (-0.100, -0.088, -0.076, -0.065, -0.055, -0.045, -0.036, -0.027, -0.018, -0.008,
          0.003, 0.012, 0.022, 0.032, 0.045, 0.062, 0.080, 0.098, 0.113, 0.124)  # fmt: skip
"""Row heights (m above skullbase). After the H-Anim reference figure's sites: supramenton at
-0.08, infraorbitale at -0.004, sellion at +0.011, skull tip at +0.13."""
DEPTH_Z = (0.040, 0.050, 0.056, 0.058, 0.061, 0.063, 0.063, 0.060, 0.058, 0.056,
           0.053, 0.055, 0.060, 0.060, 0.057, 0.050, 0.040, 0.025, 0.008, -0.008)  # fmt: skip
"""How far forward the face reaches on each row, at the midline (before the nose)."""
WIDTH_X = (0.025, 0.040, 0.052, 0.058, 0.061, 0.063, 0.066, 0.069, 0.071, 0.072,
           0.073, 0.074, 0.074, 0.074, 0.073, 0.070, 0.064, 0.054, 0.040, 0.025)  # fmt: skip
COLUMN_DEG = (0, 6, 12, 18, 24, 30, 37, 45, 55, 67, 80, 95)
"""Column angles from the front, mirrored for the right side."""
BACK_Z = -0.03
MOUTH_ROW, EYE_ROW, BROW_ROW = 5, 10, 12
MOUTH_COLS = (-18, -12, -6, 0, 6, 12, 18)  # between the lip corners at +-24 degrees
EYE_COLS = (18, 24, 30)  # between the eye corners at 12 and 37 degrees
EYE_RADIUS_M = 0.012
LID_OPEN_M = ((18, 0.003, 0.0022), (24, 0.0042, 0.003), (30, 0.003, 0.0022))
"""Per eye column: how far the upper and the lower lid stand from the lid line at rest."""


def _columns() -> list[int]:
    return [-a for a in reversed(COLUMN_DEG[1:])] + list(COLUMN_DEG)


def _bumps(x: Floats, y: Floats) -> Floats:
    """Forward relief: nose, eye sockets, brow ridges, lips, chin."""

    def g(cx: float, cy: float, sx: float, sy: float, amp: float) -> Floats:
        return amp * np.exp(-(((x - cx) / sx) ** 2) - ((y - cy) / sy) ** 2)

    z = g(0, -0.014, 0.009, 0.017, 0.02) + g(0, -0.045, 0.018, 0.008, 0.004)
    z += g(0, -0.086, 0.014, 0.01, 0.004)
    for side in (1, -1):
        z += g(side * 0.0297, 0.003, 0.011, 0.009, -0.006)
        z += g(side * 0.028, 0.022, 0.02, 0.006, 0.003)
    return z


def _grid() -> Floats:
    cols = np.radians(np.array(_columns(), dtype=np.float64))
    pts = np.zeros((len(ROWS_Y), len(cols), 3))
    for r, (y, d, w) in enumerate(zip(ROWS_Y, DEPTH_Z, WIDTH_X, strict=True)):
        pts[r, :, 0] = w * np.sin(cols)
        pts[r, :, 1] = y
        pts[r, :, 2] = BACK_Z + (d - BACK_Z) * np.sign(np.cos(cols)) * np.abs(np.cos(cols)) ** 0.7
    pts[:, :, 2] += _bumps(pts[:, :, 0], pts[:, :, 1]) * (np.cos(cols) > 0.5)
    return pts.reshape(-1, 3)


@dataclass
class _Mesh:
    vertices: list[list[float]]
    triangles: list[list[int]]
    regions: dict[str, list[int]]
    eye_centres: dict[str, list[float]]


def _build_mesh() -> _Mesh:
    cols = _columns()
    nc = len(cols)
    verts = _grid().tolist()
    col = {a: i for i, a in enumerate(cols)}
    below: dict[int, int] = {}  # grid index on a seam -> its copy below the seam
    regions: dict[str, list[int]] = {}

    def split(row: int, angles: tuple[int, ...], name: str) -> None:
        for a in angles:
            g = row * nc + col[a]
            below[g] = len(verts)
            verts.append(list(verts[g]))
        regions[f"upper_{name}"] = [row * nc + col[a] for a in angles]
        regions[f"lower_{name}"] = [below[row * nc + col[a]] for a in angles]

    split(MOUTH_ROW, MOUTH_COLS, "lip_line")
    for side, suffix in ((1, "l"), (-1, "r")):
        split(EYE_ROW, tuple(side * a for a in EYE_COLS), f"lid_{suffix}")
        for (_, up, down), g in zip(LID_OPEN_M, regions[f"upper_lid_{suffix}"], strict=True):
            verts[g][1] += up
            verts[below[g]][1] -= down
    tris: list[list[int]] = []
    for r in range(len(ROWS_Y) - 1):
        for c in range(nc - 1):
            quad = [r * nc + c, r * nc + c + 1, (r + 1) * nc + c + 1, (r + 1) * nc + c]
            quad[2:] = [below.get(q, q) for q in quad[2:]]  # the row above a seam: lower copy
            tris += [[quad[0], quad[1], quad[2]], [quad[0], quad[2], quad[3]]]
    eye_centres = {}
    for side, suffix in ((1, "l"), (-1, "r")):
        front = np.array(verts[EYE_ROW * nc + col[side * 24]])
        centre = [float(front[0]), ROWS_Y[EYE_ROW], float(front[2]) - EYE_RADIUS_M - 0.0015]
        eye_centres[suffix] = centre
        regions[f"eye_{suffix}"], regions[f"iris_{suffix}"] = _eyeball(verts, tris, centre)
    regions["mouth_cavity"] = _cavity(verts, tris, verts[MOUTH_ROW * nc + col[0]][2] - 0.012)
    _grid_regions(regions, cols)
    return _Mesh(verts, tris, regions, eye_centres)


def _eyeball(
    verts: list[list[float]], tris: list[list[int]], centre: list[float]
) -> tuple[list[int], list[int]]:
    """A low-poly sphere looking along +Z: front pole, five rings of eight, back pole."""
    first, n = len(verts), 8
    cx, cy, cz = centre
    verts.append([cx, cy, cz + EYE_RADIUS_M])
    for k in range(1, 6):
        polar = math.radians(30 * k)
        for j in range(n):
            az = 2 * math.pi * j / n
            s = EYE_RADIUS_M * math.sin(polar)
            z = cz + EYE_RADIUS_M * math.cos(polar)
            verts.append([cx + s * math.cos(az), cy + s * math.sin(az), z])
    verts.append([cx, cy, cz - EYE_RADIUS_M])
    ring = [[first + 1 + k * n + j for j in range(n)] for k in range(5)]
    back = len(verts) - 1
    for j in range(n):
        j1 = (j + 1) % n
        tris.append([first, ring[0][j], ring[0][j1]])
        for k in range(4):
            a, b, c, d = ring[k][j], ring[k + 1][j], ring[k + 1][j1], ring[k][j1]
            tris += [[a, b, c], [a, c, d]]
        tris.append([ring[4][j], back, ring[4][j1]])
    return list(range(first, back + 1)), [first, *ring[0]]


def _cavity(verts: list[list[float]], tris: list[list[int]], z: float) -> list[int]:
    """A dark cupped wall behind the lips, so an open mouth does not show the inside of the head."""
    first, my = len(verts), ROWS_Y[MOUTH_ROW]
    for y in (-0.016, 0.0, 0.011):
        verts += [[x, my + y, z - 0.35 * abs(x) - 0.3 * abs(y)] for x in (-0.026, 0.0, 0.026)]
    for r in range(2):
        for c in range(2):
            a = first + 3 * r + c
            tris += [[a, a + 1, a + 4], [a, a + 4, a + 3]]
    return list(range(first, first + 9))


def _grid_regions(regions: dict[str, list[int]], cols: list[int]) -> None:
    nc, m, b = len(cols), MOUTH_ROW, BROW_ROW

    def cells(rows: range, angles: set[int]) -> list[int]:
        return [r * nc + c for r in rows for c, a in enumerate(cols) if a in angles]

    lips = {a for a in cols if abs(a) <= 18}
    regions["upper_lip"] = regions["upper_lip_line"] + cells(range(m + 1, m + 2), lips)
    regions["lower_lip"] = regions["lower_lip_line"] + cells(range(m - 1, m), lips)
    regions["jaw"] = cells(range(m), {a for a in cols if abs(a) <= 67}) + regions["lower_lip_line"]
    regions["nose"] = cells(range(m + 2, EYE_ROW), {-12, -6, 0, 6, 12})
    for side, s in ((1, "l"), (-1, "r")):
        regions[f"lip_corner_{s}"] = [m * nc + cols.index(side * 24)]
        regions[f"brow_inner_{s}"] = cells(range(b, b + 2), {side * 6, side * 12, side * 18})
        regions[f"brow_outer_{s}"] = cells(range(b, b + 2), {side * 30, side * 37, side * 45})
        regions[f"cheek_{s}"] = cells(range(m + 1, EYE_ROW), {side * 30, side * 37, side * 45})


def _round(values: Floats) -> list[Any]:
    return (np.round(values, 5) + 0.0).tolist()  # type: ignore[no-any-return]


def build_face_model_data() -> dict[str, Any]:
    """The face model as the JSON stores it (generated: edit this, not the file)."""
    mesh = _build_mesh()
    rest = np.array(mesh.vertices)
    corner = mesh.vertices[mesh.regions["lip_corner_l"][0]]
    landmarks = Landmarks(
        mouth_y=ROWS_Y[MOUTH_ROW],
        eye_y=ROWS_Y[EYE_ROW],
        fold_y=ROWS_Y[EYE_ROW + 1],
        brow_y=ROWS_Y[BROW_ROW],
        lip_corner_x=corner[0],
        eye_x=mesh.eye_centres["l"][0],
    )
    fields = atomic_fields(rest, mesh.regions, mesh.eye_centres, landmarks)
    if set(fields) != set(ATOMIC_PARTS):
        raise AssertionError(f"fields and parts differ: {set(fields) ^ set(ATOMIC_PARTS)}")
    atomic = {}
    for name in ATOMIC_PARTS:
        moved = np.flatnonzero(np.abs(fields[name]).max(axis=1) >= 5e-6)
        atomic[name] = {
            "part": ATOMIC_PARTS[name].value,
            "indices": moved.tolist(),
            "offsets": _round(fields[name][moved]),
        }
    return {
        "schema_version": 1,
        "description": "Low-poly parametric face: mesh, regions, atomic and group parameters",
        "units": "metres from the H-Anim skullbase joint; Y up, facing +Z, +X is the face's left",
        "generator": "python -m tools.make_face_model (tools.make_face_model.build_face_model_data)",
        "lod_distance_m": FACE_LOD_DISTANCE_M,
        "vertices": _round(rest),
        "triangles": mesh.triangles,
        "regions": mesh.regions,
        "eye_centres": {k: _round(np.array(v)) for k, v in mesh.eye_centres.items()},
        "atomic": atomic,
        "visemes": VISEME_POSES,
        "expressions": {e.value: pose for e, pose in EXPRESSION_POSES.items()},
    }


def dumps_face_model(data: Mapping[str, Any]) -> str:
    """JSON with one vertex, triangle or offset per line (readable diffs, a small file)."""

    def dump(obj: object, pad: str) -> str:
        if isinstance(obj, dict) and obj:
            items = [f'{pad}  "{k}": {dump(v, pad + "  ")}' for k, v in obj.items()]
            return "{\n" + ",\n".join(items) + f"\n{pad}}}"
        if isinstance(obj, list) and obj and isinstance(obj[0], list):
            return "[\n" + ",\n".join(f"{pad}  {json.dumps(i)}" for i in obj) + f"\n{pad}]"
        return json.dumps(obj)

    return dump(data, "") + "\n"


def write_face_model(path: Path = DATA) -> None:
    path.write_text(dumps_face_model(build_face_model_data()), encoding="utf-8")


if __name__ == "__main__":
    write_face_model()

"""The instance rows of a cast of figures with the meshes their level of detail asks for, by mesh kind, in one numpy
pass over every drawn segment. Pure numpy, no GL.

What does not change from frame to frame while the same figures are drawn with the same meshes
(which segment rides on which joint, its rest rotation, offset, size, colour and the mesh it is
drawn with) is gathered once and kept; each frame only poses it.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from studio.preview import geometry as geo
from studio.preview.lod import NOT_DRAWN

Float = NDArray[np.float64]
F32 = NDArray[np.float32]
Ints = NDArray[np.int64]


@dataclass(frozen=True)
class _Gathered:
    """The static columns of every drawn segment of a cast, sorted by the mesh drawn."""

    joints: NDArray[np.int64]  # into the cast's joints, stacked figure after figure
    rotations: Float
    offsets: Float
    scale_len: Float
    colors: Float
    spans: tuple[tuple[geo.MeshKind, int, int], ...]  # mesh kind, first row, end row


def _gather(
    tables: Sequence[geo.SegmentTable], meshes: Sequence[Ints], joint_counts: Sequence[int]
) -> _Gathered:
    counts = np.array(joint_counts, np.int64)
    starts = np.cumsum(counts) - counts
    parts: list[tuple[Ints, Ints, geo.SegmentTable]] = []
    for table, drawn in zip(tables, meshes, strict=True):
        keep = np.flatnonzero(drawn != NOT_DRAWN)
        parts.append((keep, drawn[keep], table))
    mesh = np.concatenate([m for _, m, _ in parts]) if parts else np.zeros(0, np.int64)
    order = np.argsort(mesh, kind="stable")

    def column(name: str, shift: bool = False) -> NDArray[np.float64]:
        pieces = [
            getattr(t, name)[keep] + (start if shift else 0)
            for (keep, _, t), start in zip(parts, starts, strict=True)
        ]
        return np.concatenate(pieces)[order]

    sorted_mesh = mesh[order]
    kinds, firsts = np.unique(sorted_mesh, return_index=True)
    ends = [*firsts[1:], len(sorted_mesh)]
    return _Gathered(
        column("joints", shift=True).astype(np.int64),
        column("rotations"),
        column("offsets"),
        column("scale_len"),
        column("colors"),
        tuple(
            (geo.MeshKind(int(k)), int(a), int(b))
            for k, a, b in zip(kinds, firsts, ends, strict=True)
        ),
    )


class CastRows:
    """Poses the segments of the figures drawn in a frame; keeps the gathered static columns
    for as long as the same figures are drawn with the same meshes."""

    def __init__(self) -> None:
        self._key: tuple[object, ...] | None = None
        self._gathered: _Gathered | None = None

    def rows(
        self,
        tables: Sequence[geo.SegmentTable],
        meshes: Sequence[Ints],
        global_matrices: Sequence[Float],
        joint_positions: Sequence[Float],
    ) -> dict[geo.MeshKind, F32]:
        """Instance rows by mesh kind of figures posed by their world rotations (J, 3, 3) and
        joint centres (J, 3), each dressed by its table, segment s drawn with `meshes[s]`
        (lod.segment_meshes; NOT_DRAWN: left out)."""
        if not tables:
            return {}
        counts = [len(g) for g in global_matrices]
        key = (*(id(t) for t in tables), *counts, b"".join(m.tobytes() for m in meshes))
        if key != self._key or self._gathered is None:
            self._gathered = _gather(tables, meshes, counts)
            self._key = key
        found = self._gathered
        if not len(found.joints):
            return {}
        g = np.concatenate(global_matrices)[found.joints]
        positions = np.concatenate(joint_positions)[found.joints]
        positions += np.einsum("sij,sj->si", g, found.offsets)
        rows = geo.instance_rows(g @ found.rotations, positions, found.scale_len, found.colors)
        return {kind: rows[a:b] for kind, a, b in found.spans}

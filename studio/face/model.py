"""The parametric face the preview and the VRML export deform: a low-poly mesh, named regions,
atomic parameters (sparse per-vertex displacements, Waters-style muscles) and group parameters
(visemes, expressions: studio.face.expressions), read from studio/data/face_model.json.

Coordinates are head-local metres relative to the H-Anim `skullbase` joint: Y up, the face
looks along +Z, +X is the face's own left. The studio only reads the JSON:
tools/make_face_model.py builds it, and a test keeps the two equal.
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from dataclasses import dataclass
from enum import StrEnum
from functools import cache
from importlib import resources
from typing import Any

import numpy as np
import numpy.typing as npt

from studio.face.expressions import FaceRegion, Pose, combine
from studio.model.kinds import VisemeSet

Floats = npt.NDArray[np.float64]
Ints = npt.NDArray[np.int64]

FACE_MODEL_FILE = "face_model.json"
FACE_LOD_DISTANCE_M = 8.0
"""Beyond this distance from the camera the face is not animated (CONFUCIUS' level of detail):
a 0.2 m face 8 m away spans about 1/40 of a 50 degree view, its mouth a few pixels at 1080p."""


class FaceLod(StrEnum):
    """How much of the face a character at some distance animates."""

    FULL = "full"
    NONE = "none"


@dataclass(frozen=True)
class AtomicParameter:
    name: str
    part: FaceRegion
    indices: Ints
    offsets: Floats
    """(len(indices), 3) metres: where each moved vertex goes at weight 1."""


@dataclass(frozen=True)
class FaceModel:
    rest: Floats
    """(V, 3) rest positions, metres relative to skullbase."""
    triangles: Ints
    regions: Mapping[str, Ints]
    atomic: Mapping[str, AtomicParameter]
    visemes: Mapping[str, Mapping[str, Pose]]
    """Per viseme set, per viseme: its group parameter."""
    expressions: Mapping[str, Pose]
    lod_distance_m: float = FACE_LOD_DISTANCE_M

    @staticmethod
    def from_data(data: Mapping[str, Any]) -> FaceModel:
        atomic = {
            name: AtomicParameter(
                name,
                FaceRegion(a["part"]),
                np.array(a["indices"], dtype=np.int64),
                np.array(a["offsets"], dtype=np.float64).reshape(-1, 3),
            )
            for name, a in data["atomic"].items()
        }
        return FaceModel(
            rest=np.array(data["vertices"], dtype=np.float64),
            triangles=np.array(data["triangles"], dtype=np.int64),
            regions={k: np.array(v, dtype=np.int64) for k, v in data["regions"].items()},
            atomic=atomic,
            visemes=data["visemes"],
            expressions=data["expressions"],
            lod_distance_m=float(data["lod_distance_m"]),
        )

    def parameters(
        self,
        viseme_weights: Mapping[str, float],
        expression_weights: Mapping[str, float],
        viseme_set: VisemeSet | str = VisemeSet.MINIMAL,
    ) -> dict[str, float]:
        """The atomic parameter values (0..1), combined by studio.face.expressions' rule."""
        name = viseme_set.value if isinstance(viseme_set, VisemeSet) else viseme_set
        if name not in self.visemes:
            raise ValueError(f"unknown viseme set '{name}' (known: {', '.join(self.visemes)})")
        parts = {n: a.part for n, a in self.atomic.items()}
        return combine(
            viseme_weights, expression_weights, self.visemes[name], self.expressions, parts
        )

    def displacements(
        self,
        viseme_weights: Mapping[str, float],
        expression_weights: Mapping[str, float],
        viseme_set: VisemeSet | str = VisemeSet.MINIMAL,
    ) -> Floats:
        """(V, 3) metres to add to `rest` for this mix of visemes and expressions."""
        out = np.zeros_like(self.rest)
        for name, value in self.parameters(viseme_weights, expression_weights, viseme_set).items():
            a = self.atomic[name]
            out[a.indices] += value * a.offsets
        return out

    def vertices(
        self,
        viseme_weights: Mapping[str, float],
        expression_weights: Mapping[str, float],
        viseme_set: VisemeSet | str = VisemeSet.MINIMAL,
        distance_m: float = 0.0,
    ) -> Floats:
        """The deformed mesh; the rest face for a character beyond the LOD distance."""
        if self.lod(distance_m) is FaceLod.NONE:
            return self.rest.copy()
        return self.rest + self.displacements(viseme_weights, expression_weights, viseme_set)

    def field(self, name: str) -> Floats:
        """Atomic parameter `name` as a dense (V, 3) field (a VRML morph target's offsets)."""
        a = self.atomic[name]
        out = np.zeros_like(self.rest)
        out[a.indices] = a.offsets
        return out

    def lod(self, distance_m: float) -> FaceLod:
        """CONFUCIUS' level of detail: no facial animation beyond `lod_distance_m`."""
        return FaceLod.FULL if distance_m <= self.lod_distance_m else FaceLod.NONE


@cache
def face_model() -> FaceModel:
    """The studio's face model (studio/data/face_model.json), loaded once."""
    text = resources.files("studio.data").joinpath(FACE_MODEL_FILE).read_text("utf-8")
    return FaceModel.from_data(json.loads(text))

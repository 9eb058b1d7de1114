"""The Spec being authored for one motion: metadata, Euler tracks on key times, and its JSON form."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

from studio.engine.motion import Motion

from .curves import key_times, tracks_from_keys
from .rig import Float, Pose


class Spec:
    """One motion being authored: metadata, Euler tracks on key times, root translation."""

    def __init__(self, name: str, category: str, duration_s: float, loop: str, **meta: Any):
        self.name, self.category, self.duration_s, self.loop = name, category, duration_s, loop
        self.bounded: bool = meta.pop("bounded", True)
        self.repeatable: bool = meta.pop("repeatable", False)
        self.description: str = meta.pop("description", "")
        self.at2: list[str] = list(meta.pop("at2", []))
        self.at1: list[str] = list(meta.pop("at1", []))
        # Postures other than standing ("seated", "lying", "kneeling"): an end that lasts.
        self.ends_in: str = meta.pop("ends_in", "standing")
        self.starts_in: str = meta.pop("starts_in", "standing")
        self.t = key_times(duration_s)
        self.tracks: dict[str, Float] = {}
        self.root: Callable[[Motion], Float] | None = None

    def keys(self, keys: Sequence[tuple[float, Pose]]) -> Spec:
        self.tracks.update(tracks_from_keys(keys, self.t, self.loop == "cycle"))
        return self

    def to_json(self, translation: tuple[Float, Float] | None) -> dict[str, Any]:
        registration = {j: 2 for j in self.at2}
        for j in [*self.at1, *self.tracks]:
            registration.setdefault(j, 1)
        lo2 = any(_loa(j) == 2 for j in self.tracks)
        doc: dict[str, Any] = {
            "format": "studio-motion",
            "version": 1,
            "name": self.name,
            "category": self.category,
            "description": self.description,
            "duration_s": self.duration_s,
            "loop": self.loop,
            "bounded": self.bounded,
            "repeatable": self.repeatable,
            "loa": 2 if lo2 else 1,
            **({"ends_in": self.ends_in} if self.ends_in != "standing" else {}),
            **({"starts_in": self.starts_in} if self.starts_in != "standing" else {}),
            "registration": registration,
            "rotations": {
                j: {
                    "times": [round(float(x), 4) for x in self.t],
                    "order": "XYZ",
                    "euler_deg": [[round(float(v), 3) + 0.0 for v in row] for row in e],
                    "interpolation": "smooth",
                }
                for j, e in self.tracks.items()
            },
        }
        if translation is not None:
            tt, values = translation
            doc["translation"] = {
                "times": [round(float(x), 4) for x in tt],
                "values": [[round(float(v), 5) + 0.0 for v in row] for row in values],
            }
        return doc


def _loa(joint: str) -> int:
    from studio.engine.humanoid import reference_joints

    return next(j.loa for j in reference_joints() if j.name == joint)

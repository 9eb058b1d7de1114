"""The face's weights at a time, from a character's viseme and expression keys.

Per viseme (or expression) name, its keys are a curve: 0 before the first key, each key's
`interpolation` (step, linear, smooth) towards the next, the last value held after.
"""

from __future__ import annotations

import itertools

from studio.model.kinds import Interpolation, TrackKind
from studio.model.project import ExpressionKey, Project, VisemeKey
from studio.model.schedule import Schedule


def _name(key: VisemeKey | ExpressionKey) -> str:
    return key.viseme if isinstance(key, VisemeKey) else key.expression.value


def curve_value(keys: list[tuple[float, float, Interpolation]], t: float) -> float:
    """The value at `t` of (time, value, interpolation) keys sorted by time."""
    if not keys or t < keys[0][0]:
        return 0.0
    for (t0, v0, how), (t1, v1, _) in itertools.pairwise(keys):
        if t0 <= t < t1:
            if how is Interpolation.STEP or t1 <= t0:
                return v0
            u = (t - t0) / (t1 - t0)
            if how is Interpolation.SMOOTH:
                u = u * u * (3.0 - 2.0 * u)
            return v0 + (v1 - v0) * u
    return keys[-1][1]


def face_weights(
    project: Project, schedule: Schedule, character_id: str, t: float
) -> dict[str, dict[str, float]]:
    """{"viseme": {name: weight}, "expression": {name: weight}} at project time `t`."""
    out: dict[str, dict[str, float]] = {"viseme": {}, "expression": {}}
    for track in project.tracks_of(character_id):
        if track.kind not in (TrackKind.VISEME, TrackKind.EXPRESSION):
            continue
        curves: dict[str, list[tuple[float, float, Interpolation]]] = {}
        for i, key in enumerate(track.keys):
            time = schedule.key_times.get((track.id, i))
            if time is not None and isinstance(key, VisemeKey | ExpressionKey):
                curves.setdefault(_name(key), []).append((time, key.weight, key.interpolation))
        group = out[track.kind.value]
        for name, keys in sorted(curves.items()):
            keys.sort(key=lambda k: k[0])
            group[name] = round(curve_value(keys, t), 6)
    return out

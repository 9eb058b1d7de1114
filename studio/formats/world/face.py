"""The face morph: the studio's face model on one character, sampled where its viseme and
expression keys are: per part (the mouth visemes move, the rest) its points over time.
"""

from __future__ import annotations

import itertools

import numpy as np
from numpy.typing import NDArray

from studio.engine.evaluate import Evaluator
from studio.engine.face_keys import curve_value  # noqa: F401  (the curve rule face_curves follows)
from studio.engine.humanoid import Skeleton
from studio.face.model import face_model
from studio.formats.world import looks
from studio.formats.world.records import (
    CUT_S,
    FaceMorph,
    FacePart,
    Float,
    reduced,
)
from studio.model.kinds import Interpolation, TrackKind, VisemeSet
from studio.model.project import Character, ExpressionKey, VisemeKey

SMOOTH_SAMPLES = 4
"""Extra samples inside a smooth key's segment (linear and step keys are exact at the knots)."""

FaceKeys = dict[str, list[tuple[float, float, Interpolation]]]


def _face_keys(ev: Evaluator, character_id: str, kind: TrackKind) -> FaceKeys:
    curves: FaceKeys = {}
    for track in ev.project.tracks_of(character_id):
        if track.kind is not kind:
            continue
        for i, key in enumerate(track.keys):
            time = ev.schedule.key_times.get((track.id, i))
            if time is None or not isinstance(key, VisemeKey | ExpressionKey):
                continue
            name = key.viseme if isinstance(key, VisemeKey) else key.expression.value
            curves.setdefault(name, []).append((time, key.weight, key.interpolation))
    for keys in curves.values():
        keys.sort(key=lambda k: k[0])
    return curves


def curve_at(keys: list[tuple[float, float, Interpolation]], times: Float) -> Float:
    """studio.engine.face_keys.curve_value at many times at once."""
    kt = np.array([k[0] for k in keys])
    kv = np.array([k[1] for k in keys])
    step = np.array([k[2] is Interpolation.STEP for k in keys])
    smooth = np.array([k[2] is Interpolation.SMOOTH for k in keys])
    i = np.searchsorted(kt, times, side="right") - 1
    inside = (i >= 0) & (i < len(kt) - 1)
    i0 = np.clip(i, 0, len(kt) - 1)
    i1 = np.minimum(i0 + 1, len(kt) - 1)
    span = np.where(kt[i1] > kt[i0], kt[i1] - kt[i0], 1.0)
    u = np.clip((times - kt[i0]) / span, 0.0, 1.0)
    u = np.where(smooth[i0], u * u * (3.0 - 2.0 * u), np.where(step[i0], 0.0, u))
    out = np.where(inside, kv[i0] + (kv[i1] - kv[i0]) * u, kv[i0])
    return np.where(i < 0, 0.0, out)


def _knots(curves: list[FaceKeys], duration_s: float) -> Float:
    found = [0.0, duration_s]
    for group in curves:
        for keys in group.values():
            for (t0, _, how), (t1, _, _) in itertools.pairwise(keys):
                found.append(t0)
                if how is Interpolation.SMOOTH and t1 > t0:
                    found += list(np.linspace(t0, t1, SMOOTH_SAMPLES + 2)[1:-1])
                if how is Interpolation.STEP:
                    found.append(max(t0, t1 - CUT_S))
            found += [keys[-1][0]] if keys else []
    t = np.unique(np.clip(np.array(found), 0.0, duration_s))
    return t


def _displacements(
    visemes: FaceKeys, expressions: FaceKeys, times: Float, viseme_set: VisemeSet
) -> Float:
    """(K, V*3) offsets of every face vertex at `times`."""
    model = face_model()
    names = list(model.atomic)
    fields = np.stack([model.field(n).ravel() for n in names])
    vis = {n: curve_at(k, times) for n, k in visemes.items()}
    exp = {n: curve_at(k, times) for n, k in expressions.items()}
    params = np.zeros((len(times), len(names)))
    column = {n: i for i, n in enumerate(names)}
    for f in range(len(times)):
        values = model.parameters(
            {n: float(v[f]) for n, v in vis.items()},
            {n: float(v[f]) for n, v in exp.items()},
            viseme_set,
        )
        for name, value in values.items():
            params[f, column[name]] = value
    out: Float = params @ fields
    return out


def _split(viseme_set: VisemeSet) -> list[tuple[str, NDArray[np.int64]]]:
    """Triangles touching a vertex that a viseme moves ("mouth"), and the others ("upper")."""
    model = face_model()
    moved = np.zeros(len(model.rest), bool)
    for pose in model.visemes[viseme_set.value].values():
        for name in pose:
            moved[model.atomic[name].indices] = True
    mouth = moved[model.triangles].any(axis=1)
    return [("mouth", model.triangles[mouth]), ("upper", model.triangles[~mouth])]


def face_morph(
    ev: Evaluator, character: Character, duration_s: float, viseme_set: VisemeSet
) -> FaceMorph:
    """The face of one character as two morphing point sets, keyed where its keys are."""
    model = face_model()
    visemes = _face_keys(ev, character.id, TrackKind.VISEME)
    expressions = _face_keys(ev, character.id, TrackKind.EXPRESSION)
    parts = []
    for name, triangles in _split(viseme_set):
        used = np.unique(triangles)
        local = np.searchsorted(used, triangles)
        groups = [visemes, expressions] if name == "mouth" else [expressions]
        times = _knots(groups, duration_s)
        moves = _displacements(visemes, expressions, times, viseme_set).reshape(len(times), -1, 3)
        points = model.rest[used][None] + moves[:, used]
        keys = reduced(times, points.reshape(len(times), -1))
        parts.append(FacePart(name, local, keys, looks.face_colours(model)[used]))
    skeleton = Skeleton.standard(character.loa, character.scale)
    return FaceMorph(tuple(parts), skeleton.center("skullbase"), character.scale)

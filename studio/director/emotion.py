"""Characters' emotional states over time, after the OCC theory (Ortony, Clore and Collins), and
the scene's global arousal and mood.

Each emotion has a valence sign and an intensity in [0, 1] at every instant. Sources, combined
by taking the larger intensity per emotion:

1. What the face shows: a character's expression keys (studio.engine.face_keys' curves: 0
   before the first key, step/linear/smooth between keys, the last value held), read through
   `FACE_EMOTIONS` (a face of anger is anger and, weaker, reproach).
2. `TimedEmotion`s given to the `EmotionTimeline`: the project's emotion keys once their
   times are resolved (`project_emotion_keys`) and the composer's appraisals.

Global variables (docs/director.md):
- valence v(t) = Σ s_e·I_e(t) / max(1, Σ I_e(t)), in [-1, 1], s_e the emotion's sign;
- arousal a(t) = min(1, Σ α_e·I_e(t)), α_e how activating the emotion is (`AROUSAL`);
- mood m: the running (exponential) average of valence with time constant τ, starting when
  something is first felt (0 before; the emptiness before is not averaged in):
  m(t_k) = m(t_{k-1}) + (1 - exp(-Δt/τ))·(v(t_k) - m(t_{k-1})), m(t_f) = v(t_f).
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from studio.model.kinds import Emotion, Expression, Interpolation, TrackKind
from studio.model.project import EmotionKey, ExpressionKey, Project
from studio.model.schedule import Schedule

Float = NDArray[np.float64]


EMOTIONS: tuple[Emotion, ...] = tuple(Emotion)
INDEX: dict[Emotion, int] = {e: i for i, e in enumerate(EMOTIONS)}

VALENCE_SIGN: dict[Emotion, float] = {
    Emotion.JOY: 1.0,
    Emotion.SADNESS: -1.0,
    Emotion.ANGER: -1.0,
    Emotion.FEAR: -1.0,
    Emotion.DISGUST: -1.0,
    # Surprise is neither pleasant nor unpleasant until appraised: it adds no valence.
    Emotion.SURPRISE: 0.0,
    Emotion.PRIDE: 1.0,
    Emotion.SHAME: -1.0,
    Emotion.HOPE: 1.0,
    Emotion.RELIEF: 1.0,
    Emotion.DISTRESS: -1.0,
    Emotion.GRATITUDE: 1.0,
    Emotion.REPROACH: -1.0,
    Emotion.ADMIRATION: 1.0,
}

AROUSAL: dict[Emotion, float] = {
    Emotion.JOY: 0.7,
    Emotion.SADNESS: 0.3,
    Emotion.ANGER: 0.9,
    Emotion.FEAR: 0.9,
    Emotion.DISGUST: 0.5,
    Emotion.SURPRISE: 0.9,
    Emotion.PRIDE: 0.6,
    Emotion.SHAME: 0.4,
    Emotion.HOPE: 0.5,
    Emotion.RELIEF: 0.3,
    Emotion.DISTRESS: 0.5,
    Emotion.GRATITUDE: 0.5,
    Emotion.REPROACH: 0.6,
    Emotion.ADMIRATION: 0.5,
}
"""How activating each emotion is (0 calm, 1 excited), for the arousal formula."""

FACE_EMOTIONS: dict[Expression, tuple[tuple[Emotion, float], ...]] = {
    Expression.JOY: ((Emotion.JOY, 1.0),),
    Expression.SADNESS: ((Emotion.SADNESS, 1.0), (Emotion.DISTRESS, 0.8)),
    Expression.ANGER: ((Emotion.ANGER, 1.0), (Emotion.REPROACH, 0.6)),
    Expression.FEAR: ((Emotion.FEAR, 1.0),),
    Expression.DISGUST: ((Emotion.DISGUST, 1.0), (Emotion.REPROACH, 0.3)),
    Expression.SURPRISE: ((Emotion.SURPRISE, 1.0),),
}
"""An expression's weight -> the emotions it shows and how strongly (fraction of the weight)."""

_STEP, _LINEAR, _SMOOTH = 0, 1, 2
_CODE = {Interpolation.STEP: _STEP, Interpolation.LINEAR: _LINEAR, Interpolation.SMOOTH: _SMOOTH}


@dataclass(frozen=True)
class TimedEmotion:
    """An emotion of one character at `time_s` (project seconds), on to the next as
    `interpolation` says: an EML emotion key (studio.model.project.EmotionKey) once its time is
    resolved, or one of the composer's appraisals."""

    character_id: str
    time_s: float
    emotion: Emotion
    intensity: float
    interpolation: Interpolation = Interpolation.LINEAR


@dataclass(frozen=True)
class KeyCurve:
    """Keys of one value, sorted by time: the face_keys curve, evaluated for many times at once."""

    times: Float
    values: Float
    codes: NDArray[np.int8]

    @staticmethod
    def of(keys: Iterable[tuple[float, float, Interpolation]]) -> KeyCurve:
        ordered = sorted(keys, key=lambda k: k[0])
        return KeyCurve(
            np.array([k[0] for k in ordered], np.float64),
            np.clip(np.array([k[1] for k in ordered], np.float64), 0.0, 1.0),
            np.array([_CODE[k[2]] for k in ordered], np.int8),
        )

    def __call__(self, t: Float) -> Float:
        n = len(self.times)
        if n == 0:
            return np.zeros_like(t)
        i = np.searchsorted(self.times, t, side="right") - 1
        here = np.clip(i, 0, n - 1)
        after = np.clip(i + 1, 0, n - 1)
        t0, t1 = self.times[here], self.times[after]
        span = t1 - t0
        u = np.clip(np.where(span > 0, (t - t0) / np.where(span > 0, span, 1.0), 0.0), 0.0, 1.0)
        code = self.codes[here]
        u = np.where(code == _STEP, 0.0, np.where(code == _SMOOTH, u * u * (3 - 2 * u), u))
        v0 = self.values[here]
        out = v0 + (self.values[after] - v0) * u
        return np.where(i < 0, 0.0, out)


def face_curves(
    project: Project, schedule: Schedule, character_id: str
) -> dict[Expression, KeyCurve]:
    """The character's expression keys as one curve per expression."""
    keys: dict[Expression, list[tuple[float, float, Interpolation]]] = {}
    for track in project.tracks_of(character_id):
        if track.kind is not TrackKind.EXPRESSION:
            continue
        for i, key in enumerate(track.keys):
            time = schedule.key_times.get((track.id, i))
            if time is not None and isinstance(key, ExpressionKey):
                keys.setdefault(key.expression, []).append((time, key.weight, key.interpolation))
    return {x: KeyCurve.of(k) for x, k in keys.items()}


class EmotionTimeline:
    """Every character's emotion intensities as functions of time."""

    def __init__(
        self, project: Project, schedule: Schedule, extra_keys: Iterable[TimedEmotion] = ()
    ) -> None:
        self.character_ids = tuple(c.id for c in project.characters)
        self._face = {c: face_curves(project, schedule, c) for c in self.character_ids}
        explicit: dict[tuple[str, Emotion], list[tuple[float, float, Interpolation]]] = {}
        for k in extra_keys:
            explicit.setdefault((k.character_id, k.emotion), []).append(
                (k.time_s, k.intensity, k.interpolation)
            )
        self._explicit = {key: KeyCurve.of(v) for key, v in explicit.items()}

    def intensities(self, character_id: str, times: Float) -> Float:
        """(E, N) intensities, EMOTIONS order, of one character at `times` (project seconds)."""
        t = np.asarray(times, np.float64)
        out = np.zeros((len(EMOTIONS), len(t)))
        for expression, curve in self._face.get(character_id, {}).items():
            weight = curve(t)
            for emotion, share in FACE_EMOTIONS[expression]:
                row = out[INDEX[emotion]]
                np.maximum(row, share * weight, out=row)
        for (cid, emotion), curve in self._explicit.items():
            if cid == character_id:
                row = out[INDEX[emotion]]
                np.maximum(row, curve(t), out=row)
        return out

    def state(self, character_id: str, t: float) -> dict[Emotion, float]:
        """{emotion: intensity} of one character at one time (emotions above 0 only)."""
        column = self.intensities(character_id, np.array([t]))[:, 0]
        return {e: float(column[i]) for i, e in enumerate(EMOTIONS) if column[i] > 0}


_SIGNS = np.array([VALENCE_SIGN[e] for e in EMOTIONS])
_AROUSALS = np.array([AROUSAL[e] for e in EMOTIONS])


def valence(intensity: Float) -> Float:
    """(N,) signed valence in [-1, 1] of (E, N) intensities."""
    total = intensity.sum(axis=0)
    signed: Float = (_SIGNS @ intensity) / np.maximum(1.0, total)
    return signed


def arousal(intensity: Float) -> Float:
    """(N,) arousal in [0, 1] of (E, N) intensities."""
    value: Float = np.minimum(1.0, _AROUSALS @ intensity)
    return value


def mood(valence_: Float, times: Float, time_constant_s: float) -> Float:
    """(N,) running exponential average of a valence sampled at increasing `times`."""
    out = np.empty_like(valence_)
    if len(out) == 0:
        return out
    dt = np.diff(times, prepend=times[0])
    gain = 1.0 - np.exp(-dt / max(time_constant_s, 1e-9))
    felt = np.flatnonzero(np.abs(valence_) > 1e-12)
    first = int(felt[0]) if len(felt) else len(out)
    out[:first] = 0.0
    m = float(valence_[first]) if first < len(out) else 0.0
    for k in range(first, len(out)):
        m += float(gain[k]) * (float(valence_[k]) - m)
        out[k] = m
    return out


def strongest(intensity: Float, threshold: float) -> tuple[NDArray[np.intp], Float]:
    """Per sample, the index of the strongest emotion (-1 where none reaches `threshold`)."""
    if intensity.shape[1] == 0:
        return np.zeros(0, np.intp), np.zeros(0)
    index = np.argmax(intensity, axis=0)
    value = intensity[index, np.arange(intensity.shape[1])]
    return np.where(value >= threshold, index, -1), value


def emotion_at(index: int) -> Emotion | None:
    return EMOTIONS[index] if index >= 0 else None


def project_emotion_keys(project: Project, schedule: Schedule) -> list[TimedEmotion]:
    """The explicit emotion keys on the characters' expression tracks, in project seconds."""
    found = []
    for character in project.characters:
        for track in project.tracks_of(character.id):
            if track.kind is not TrackKind.EXPRESSION:
                continue
            for i, key in enumerate(track.keys):
                time = schedule.key_times.get((track.id, i))
                if isinstance(key, EmotionKey) and time is not None:
                    found.append(
                        TimedEmotion(
                            character.id, time, key.emotion, key.intensity, key.interpolation
                        )
                    )
    return found

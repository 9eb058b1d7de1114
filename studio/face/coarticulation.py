"""The EML paper's co-articulation model, turned into viseme keys for a character's track: each
voiced phoneme moves the face towards its viseme and on to the next, or back to neutral before
silence (docs/face.md, "Co-articulation", with a worked example).
"""

from __future__ import annotations

import itertools
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field

from studio.core.time import TIME_TOLERANCE_S, TimeExpr
from studio.engine.face_keys import curve_value
from studio.face.visemes import NEUTRAL_VISEMES, VisemeTable, normalise_phoneme
from studio.model.kinds import Interpolation
from studio.model.project import VisemeKey
from studio.model.speech_timing import SILENCE, SpeechTiming, TimedUnit

MIN_PAUSE_S = 0.02
"""A gap between two phonemes longer than this is silence (shorter ones are timing jitter)."""

State = dict[str, float]
"""The face's viseme weights at one instant: viseme -> 0..1 (absent = 0)."""


@dataclass(frozen=True)
class _Voiced:
    viseme: str
    start_s: float
    end_s: float

    @property
    def middle_s(self) -> float:
        return 0.5 * (self.start_s + self.end_s)


@dataclass(frozen=True)
class CoarticulationModel:
    """How strongly the mouth articulates.

    `amplitudes` gives a viseme's full weight (default 1); `strength` scales all of them, for
    emphasis or mumbling (0.6 is a lazy mouth); weights are clipped to 0..1.
    """

    amplitudes: Mapping[str, float] = field(default_factory=dict)
    strength: float = 1.0
    min_pause_s: float = MIN_PAUSE_S

    def __post_init__(self) -> None:
        if not 0.0 <= self.strength <= 2.0:
            raise ValueError(f"strength {self.strength} is outside 0..2")

    def amplitude(self, viseme: str) -> float:
        return min(1.0, max(0.0, self.amplitudes.get(viseme, 1.0) * self.strength))

    def keys(self, timing: SpeechTiming, table: VisemeTable, start_s: float) -> list[VisemeKey]:
        """Viseme keys for a line that starts at `start_s` (seconds on the project's clock)."""
        points: list[tuple[float, State]] = []
        for run in _runs(timing.phonemes, table, self.min_pause_s):
            points.extend(self._run_points(run))
        return _keys_from_points(points, start_s)

    def _run_points(self, run: list[_Voiced]) -> list[tuple[float, State]]:
        """The face's state at each phoneme's start and middle, and neutral at the run's end."""
        full = [{v.viseme: self.amplitude(v.viseme)} for v in run]
        points: list[tuple[float, State]] = [(run[0].start_s, {run[0].viseme: 0.0})]
        for k, v in enumerate(run):
            if k > 0:
                prev = run[k - 1]
                u = _fraction(prev.middle_s, v.middle_s, v.start_s)
                points.append((v.start_s, _blend(full[k - 1], full[k], u)))
            points.append((v.middle_s, full[k]))
        points.append((run[-1].end_s, {run[-1].viseme: 0.0}))
        return points


DEFAULT_MODEL = CoarticulationModel()


def viseme_keys(
    timing: SpeechTiming,
    table: VisemeTable,
    start_s: float,
    model: CoarticulationModel = DEFAULT_MODEL,
) -> list[VisemeKey]:
    """The keys `model` makes for `timing` spoken from `start_s`, sorted by time."""
    return model.keys(timing, table, start_s)


def _fraction(t0: float, t1: float, t: float) -> float:
    return 0.0 if t1 - t0 <= TIME_TOLERANCE_S else min(1.0, max(0.0, (t - t0) / (t1 - t0)))


def _blend(a: State, b: State, u: float) -> State:
    """The straight line from state `a` to state `b`, at fraction `u`."""
    out = {name: w * (1.0 - u) for name, w in a.items()}
    for name, w in b.items():
        out[name] = out.get(name, 0.0) + w * u
    return out


def _runs(phonemes: Iterable[TimedUnit], table: VisemeTable, pause_s: float) -> list[list[_Voiced]]:
    """The voiced phonemes in stretches of speech without silence between them."""
    runs: list[list[_Voiced]] = [[]]
    last_end: float | None = None
    for p in phonemes:
        if p.end_s - p.start_s <= TIME_TOLERANCE_S:
            continue
        symbol = normalise_phoneme(p.text)
        silent = symbol == SILENCE or (last_end is not None and p.start_s - last_end > pause_s)
        if silent and runs[-1]:
            runs.append([])
        last_end = p.end_s
        viseme = None if symbol == SILENCE else table.viseme_of(symbol)
        if viseme is not None and viseme not in NEUTRAL_VISEMES:
            runs[-1].append(_Voiced(viseme, p.start_s, p.end_s))
    return [r for r in runs if r]


def _keys_from_points(points: list[tuple[float, State]], start_s: float) -> list[VisemeKey]:
    """One key per viseme at each point where its curve is non-zero or about to be.

    Between two consecutive points a viseme that is non-zero at either end needs keys at both,
    so that linear interpolation of its own keys reproduces the straight line between states.
    """
    slots: dict[tuple[float, str], float] = {}
    for (t0, s0), (t1, s1) in itertools.pairwise(points):
        for name in s0.keys() | s1.keys():
            if s0.get(name, 0.0) > 0.0 or s1.get(name, 0.0) > 0.0:
                slots[(round(t0, 6), name)] = s0.get(name, 0.0)
                slots[(round(t1, 6), name)] = s1.get(name, 0.0)
    return [
        VisemeKey(
            TimeExpr.at(round(start_s + t, 6)),
            name,
            round(min(1.0, max(0.0, w)), 6),
            Interpolation.LINEAR,
        )
        for (t, name), w in sorted(slots.items())
    ]


def viseme_weights_at(keys: Iterable[VisemeKey], t_s: float) -> dict[str, float]:
    """Each viseme's weight at project time `t_s`, from keys with absolute times.

    The same curves studio.engine.face_keys evaluates on a project, for the preview of keys
    that are not on a track yet.
    """
    curves: dict[str, list[tuple[float, float, Interpolation]]] = {}
    for key in keys:
        if not key.time.is_absolute:
            raise ValueError(f"key time {key.time} refers to a time id; resolve it first")
        curves.setdefault(key.viseme, []).append((key.time.offset_s, key.weight, key.interpolation))
    out: dict[str, float] = {}
    for name, curve in sorted(curves.items()):
        curve.sort(key=lambda k: k[0])
        out[name] = curve_value(curve, t_s)
    return out

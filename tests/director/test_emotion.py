"""Emotion states from the face, explicit keys, and the global arousal and mood."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from studio.director.emotion import (
    INDEX,
    Emotion,
    EmotionTimeline,
    KeyCurve,
    TimedEmotion,
    arousal,
    mood,
    valence,
)
from studio.engine.face_keys import curve_value
from studio.model.kinds import Expression, Interpolation
from studio.model.schedule import resolve
from tests.director import cast, feel


def test_an_angry_face_is_anger_and_some_reproach() -> None:
    p = cast("john")
    feel(p, "john", Expression.ANGER, [(1.0, 0.8)])
    timeline = EmotionTimeline(p, resolve(p))
    assert timeline.state("john", 0.5) == {}
    state = timeline.state("john", 2.0)
    assert state[Emotion.ANGER] == 0.8
    assert 0 < state[Emotion.REPROACH] < state[Emotion.ANGER]


def test_explicit_emotion_keys_plug_in_beside_the_face() -> None:
    p = cast("john")
    feel(p, "john", Expression.JOY, [(0.0, 0.4)])
    keys = [
        TimedEmotion("john", 1.0, Emotion.PRIDE, 0.9),
        TimedEmotion("john", 2.0, Emotion.JOY, 0.7),
    ]
    timeline = EmotionTimeline(p, resolve(p), keys)
    at_3 = timeline.state("john", 3.0)
    assert at_3[Emotion.PRIDE] == 0.9
    assert at_3[Emotion.JOY] == 0.7  # the larger of face (0.4) and key (0.7)
    assert timeline.state("john", 0.5) == {Emotion.JOY: 0.4}


key_lists = st.lists(
    st.tuples(
        st.floats(0, 10, allow_nan=False),
        st.floats(0, 1, allow_nan=False),
        st.sampled_from(list(Interpolation)),
    ),
    max_size=6,
)


@settings(max_examples=80, deadline=None)
@given(key_lists, st.lists(st.floats(-1, 12, allow_nan=False), min_size=1, max_size=8))
def test_the_vectorised_curve_is_the_face_curve(
    keys: list[tuple[float, float, Interpolation]], times: list[float]
) -> None:
    ordered = sorted(keys, key=lambda k: k[0])
    got = KeyCurve.of(ordered)(np.array(times))
    want = [curve_value(ordered, t) for t in times]
    assert np.allclose(got, want)


def test_valence_arousal_and_mood_follow_their_formulas() -> None:
    joy, sad = np.zeros((len(INDEX), 1)), np.zeros((len(INDEX), 1))
    joy[INDEX[Emotion.JOY]] = 1.0
    sad[INDEX[Emotion.SADNESS]] = 0.5
    assert valence(joy)[0] == 1.0 and valence(sad)[0] == -0.5
    assert arousal(joy)[0] > arousal(sad)[0]
    times = np.arange(0, 20, 0.1)
    v = np.where(times < 10, 1.0, -1.0)
    m = mood(v, times, time_constant_s=2.0)
    assert m[0] == 1.0 and m[99] > 0.99
    assert m[101] > 0.0  # a running average lags behind a sudden change
    assert m[-1] < -0.9

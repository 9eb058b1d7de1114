"""Points of interest: dialogues from speech, priorities, shared emotional states."""

from __future__ import annotations

import numpy as np

from studio.director.emotion import INDEX, EmotionTimeline
from studio.director.poi import POIKind, SpeechTurn, find_dialogues, sample_points
from studio.director.rules import default_rules
from studio.model.kinds import Emotion, Expression
from studio.model.schedule import resolve
from tests.director import cast, feel, say


def _turn(cid: str, who: str, a: float, b: float) -> SpeechTurn:
    return SpeechTurn(cid, who, a, b)


def test_speech_of_two_characters_within_two_seconds_is_one_dialogue() -> None:
    turns = [
        _turn("s1", "john", 0.0, 2.0),
        _turn("s2", "mary", 3.5, 5.0),
        _turn("s3", "john", 6.9, 8.0),
        _turn("s4", "mary", 10.5, 11.0),  # 2.5 s later: a new stretch, alone
    ]
    dialogues = find_dialogues(turns, 2.0)
    assert len(dialogues) == 1
    assert dialogues[0].participants == ("john", "mary")
    assert dialogues[0].active == (0.0, 8.0)
    assert find_dialogues([_turn("s1", "john", 0, 1), _turn("s2", "john", 1.5, 2)], 2.0) == []


def test_priorities_speaking_emotion_dialogue_and_scenery() -> None:
    p = cast("john", "mary", "bob")
    say(p, "john", "s1", 0.0, "Hello there, how are you today?")
    say(p, "mary", "s2", 3.0, "Fine thank you, and you?")
    feel(p, "bob", Expression.FEAR, [(0.0, 0.9)])
    schedule = resolve(p)
    times = np.arange(0, 60) / 10.0
    sp = sample_points(p, schedule, EmotionTimeline(p, schedule), default_rules(), times)
    kinds = [poi.kind for poi in sp.pois]
    assert kinds == [POIKind.SCENERY, *[POIKind.CHARACTER] * 3, POIKind.DIALOGUE]
    scenery, john, mary, bob, dialogue = range(5)
    k = 5  # 0.5 s: john speaks, mary is silent
    assert sp.priority[john, k] > sp.priority[mary, k] > sp.priority[scenery, k]
    assert sp.priority[bob, k] > sp.priority[mary, k]  # a strong emotion gets more
    assert sp.priority[dialogue, k] > max(sp.priority[john, k], sp.priority[mary, k])
    assert sp.target[dialogue, k] == 0 and sp.target[dialogue, 35] == 1  # the speaker
    assert np.all(sp.priority[scenery] == np.min(sp.priority[:4]))


def test_a_dialogues_emotion_is_the_average_of_its_participants() -> None:
    p = cast("john", "mary")
    say(p, "john", "s1", 0.0, "Hello")
    say(p, "mary", "s2", 1.0, "Hi")
    feel(p, "john", Expression.JOY, [(0.0, 0.8)])
    schedule = resolve(p)
    sp = sample_points(p, schedule, EmotionTimeline(p, schedule), default_rules(), np.array([0.5]))
    dialogue = sp.index("dialogue1")
    assert sp.intensity[dialogue, INDEX[Emotion.JOY], 0] == 0.4
    assert sp.intensity[sp.index("scenery"), INDEX[Emotion.JOY], 0] == 0.4

"""Explicit emotion keys (what a character feels, shown on the face or not) drive the director."""

from __future__ import annotations

from studio.core.time import TimeExpr
from studio.director.director import plan
from studio.formats import eml
from studio.formats.eml.writer import to_bytes
from studio.model.content import AnimationContent
from studio.model.kinds import CameraAngle, Emotion
from studio.model.project import Character, Clip, EmotionKey, Project, character_tracks
from studio.model.schedule import resolve


def _project(emotion: Emotion) -> Project:
    p = Project(title="proud")
    p.insert_character(0, Character("john", "John"), character_tracks("john"))
    p.track("john/lower_body").clips.append(
        Clip("c1", TimeExpr.at(0), AnimationContent("stand"), 6.0)
    )
    p.track("john/expression").keys.append(EmotionKey(TimeExpr.at(0.0), emotion, 0.9))
    return p


def test_pride_felt_but_not_shown_gives_a_low_angle() -> None:
    p = _project(Emotion.PRIDE)
    shots = plan(p, resolve(p)).shots
    assert shots and shots[0].angle is CameraAngle.LOW and "pride" in shots[0].rule


def test_emotion_keys_save_and_load() -> None:
    p = _project(Emotion.HOPE)
    data = to_bytes(p)
    assert b'<emotion-key time="0s" emotion="hope" intensity="0.9"/>' in data
    assert to_bytes(eml.read_bytes(data, "e.eml").project) == data

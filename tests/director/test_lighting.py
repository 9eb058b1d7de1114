"""Three-point lighting: colour and brightness from emotion, lights placed around the shot."""

from __future__ import annotations

import math

import numpy as np

from studio.director import direct, plan
from studio.director.camera import lights_at
from studio.director.lighting import light_contents, three_point_positions
from studio.director.rules import default_rules
from studio.model.content import LightContent
from studio.model.kinds import Emotion, Expression, LightRole
from studio.model.schedule import resolve
from tests.director import cast, feel


def _key_at(t: float, expression: Expression, weight: float) -> LightContent:
    p = cast("john")
    feel(p, "john", expression, [(0.0, weight), (10.0, weight)])
    cues = plan(p, resolve(p)).lights
    key = [c for c in cues if c.start_s <= t < c.end_s and c.content.role is LightRole.KEY]
    assert len(key) == 1
    assert isinstance(key[0].content, LightContent)
    return key[0].content


def _yellowness(c: LightContent) -> float:
    r, g, b = c.color
    return (r + g) / 2 - b


def test_joy_turns_the_key_light_yellow_and_brighter() -> None:
    neutral = _key_at(1.0, Expression.JOY, 0.0)
    joy = _key_at(1.0, Expression.JOY, 0.9)
    assert neutral.color == (1.0, 1.0, 1.0)
    assert _yellowness(joy) > _yellowness(neutral) + 0.4
    assert joy.intensity > neutral.intensity
    stronger = light_contents(default_rules(), Emotion.JOY, 1.0)[0]
    assert _yellowness(stronger) > _yellowness(joy) and stronger.intensity >= joy.intensity


def test_sadness_darkens_the_scene_and_turns_it_blue() -> None:
    neutral = _key_at(1.0, Expression.SADNESS, 0.0)
    sad = _key_at(1.0, Expression.SADNESS, 0.9)
    assert sad.intensity < neutral.intensity
    r, g, b = sad.color
    assert b > r and b > g


def test_each_emotion_has_its_colour() -> None:
    rules = default_rules()
    red = light_contents(rules, Emotion.ANGER, 1.0)[0].color
    green = light_contents(rules, Emotion.DISGUST, 1.0)[0].color
    assert red[0] > 0.9 > 0.3 > red[1] and green[1] > max(green[0], green[2])
    key, fill, back = light_contents(rules, Emotion.FEAR, 0.8)
    assert (key.role, fill.role, back.role) == (LightRole.KEY, LightRole.FILL, LightRole.BACK)
    assert fill.intensity < key.intensity


def test_the_three_lights_stand_around_the_subject() -> None:
    camera, subject = (0.0, 1.6, 4.0), (0.0, 1.5, 0.0)
    places = three_point_positions(camera, subject)
    key, fill, back = (np.array(places[r]) for r in LightRole)
    cam, sub = np.array(camera), np.array(subject)
    assert math.dist(key, cam) < math.dist(sub, cam)  # between the subject and the camera
    assert key[1] > sub[1] and key[0] * fill[0] < 0  # raised, and on the other side to the fill
    assert np.dot(back - sub, cam - sub) < 0  # behind the subject


def test_lights_at_places_the_directed_lights() -> None:
    p = cast("john")
    feel(p, "john", Expression.JOY, [(0.0, 0.8), (6.0, 0.8)])
    direct(p, resolve(p)).do(p)
    lights = lights_at(p, resolve(p), 3.0)
    assert sorted(light.role.value for light in lights) == ["back", "fill", "key"]
    key = next(light for light in lights if light.role is LightRole.KEY)
    assert key.position_m[1] > 1.5 and key.position_m[2] > 0.0

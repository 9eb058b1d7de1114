"""The scene state and its staging on their own: walks that stop on the spot, turns that are
clips, seats under the hip, places named by two words, pronouns that learn a gender, and what a
seated figure cannot do."""

from __future__ import annotations

import math

import numpy as np
import pytest

from studio.composer.compose import compose
from studio.composer.plan import Chain
from studio.composer.staging import Stager
from studio.composer.world import Figure, World, turn_between
from studio.edit import AddCharacter, AddProp
from studio.engine.evaluate import Evaluator
from studio.engine.library import builtin_library
from studio.model.content import AnimationContent
from studio.model.kinds import PropClass
from studio.model.project import Character, Project, Prop


def _stager(world: World) -> Stager:
    return Stager(world, builtin_library(), {}, [], [])


def _played(items: list, character: Character) -> Evaluator:
    p = Project()
    AddCharacter(character).do(p)
    for item in items:
        item.clip_id = f"c{len(p.track(item.track).clips) + 100 + items.index(item)}"
        p.track(item.track).clips.append(item.clip())
    return Evaluator(p)


@pytest.mark.parametrize("distance_m", [0.5, 1.9, 3.0, 4.37])
def test_a_walk_to_a_point_stops_on_it(distance_m: float) -> None:
    john = Character("john", "John")
    world = World.of([john], [])
    stager, chain = _stager(world), Chain()
    target = np.array([distance_m * math.sin(0.6), distance_m * math.cos(0.6)])
    stager.walk_to(chain, "john", target, "walked")
    ev = _played(chain.items, john)
    root = ev.pose("john", chain.end_s + 1.0).root_translation[0]
    # The root's centre stands 2.8 cm ahead of the ground point; the part-pass is cut to 5 mm.
    assert math.hypot(root[0] - target[0], root[2] - target[1]) < 0.06
    assert np.allclose(world.figures["john"].ground, target, atol=0.06)
    names = [i.content.animation for i in chain.items if isinstance(i.content, AnimationContent)]
    assert names[0] == "turn" and set(names[1:]) == {"walk"}


def test_a_turn_is_a_clip_that_the_engine_plays_to_the_heading() -> None:
    john = Character("john", "John")
    world = World.of([john], [])
    stager, chain = _stager(world), Chain()
    stager.turn_to(chain, "john", 120.0, "turned")
    (item,) = chain.items
    assert isinstance(item.content, AnimationContent) and item.content.turn_deg == 120.0
    ev = _played(chain.items, john)
    assert ev.heading_deg("john", np.array([item.end_s + 0.5]))[0] == pytest.approx(120.0)
    assert abs(turn_between(world.figures["john"].heading_deg, 120.0)) < 1e-9


def test_sitting_on_a_chair_already_there_puts_the_hip_on_its_seat() -> None:
    p = Project()
    AddCharacter(Character("john", "John", position=(-2.0, 0.0, 1.0), heading_deg=90.0)).do(p)
    AddProp(Prop("chair1", "chair", PropClass.BIG, "chair", (1.0, 0.0, 2.0), -30.0)).do(p)
    c = compose("John sat down on the chair.", p)
    c.macro.do(p)
    assert c.problems == []
    ev = Evaluator(p)
    root = ev.pose("john", ev.schedule.duration_s + 1.0).root_translation[0]
    assert math.hypot(root[0] - 1.0, root[2] - 2.0) < 0.08
    heading = ev.heading_deg("john", np.array([ev.schedule.duration_s]))[0]
    assert abs(turn_between(heading, -30.0)) < 12.5  # seated facing the way the chair does


def test_a_place_named_by_two_words_is_its_set() -> None:
    p = Project()
    compose("Mary walked into the living room.", p).macro.do(p)
    assert [prop.kind for prop in p.props] == ["living_room"]


def test_a_pronoun_teaches_an_unknown_name_its_gender() -> None:
    p = Project()
    compose("Omar waved at Priya. She smiled. He jumped and she clapped.", p).macro.do(p)
    assert {t.character_id for t, c in p.clips() if c.name == "jump"} == {"omar"}
    assert {t.character_id for t, c in p.clips() if c.name == "clap"} == {"priya"}
    assert any(k.expression.value == "joy" for k in p.track("priya/expression").keys)


def test_a_seated_figure_asked_to_face_someone_behind_says_it_cannot() -> None:
    anna = Character("anna", "Anna")
    tom = Character("tom", "Tom", position=(0.0, 0.0, -2.0))
    world = World.of([anna, tom], [])
    world.figures["anna"].posture = "seated"
    stager, chain = _stager(world), Chain()
    stager.face(chain, "anna", world.figures["tom"].ground, "tom", "looked at him")
    assert chain.items == []
    assert any("anna is seated" in m and "does not turn" in m for m in stager.problems)


def test_a_figure_faces_a_point_measured_from_its_body() -> None:
    fig = Figure("anna", np.array([0.0, 0.0]), 0.0, posture="seated")
    fig.seat_at = np.array([0.0, -0.4])
    assert fig.off_deg(np.array([1.0, -0.4])) == pytest.approx(90.0)

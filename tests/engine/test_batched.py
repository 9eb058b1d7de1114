"""Evaluation batched across the cast (issue 19) gives every character the pose the
per-character evaluation gives, to 1e-9: at one time and over many, through turns, postures
that hold, part-pass and looping walks, gesture keys, composed stories with props."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from studio.composer.compose import compose
from studio.core.time import TimeExpr
from studio.engine.cast import CHUNK_FRAMES, CastEvaluator
from studio.engine.evaluate import Evaluator, evaluate
from studio.engine.library import builtin_library
from studio.engine.registration import channel_for, registration_row
from studio.gesture.player import GesturePlayer
from studio.model.content import AnimationContent
from studio.model.project import Character, Clip, Project, character_tracks
from studio.model.schedule import resolve
from studio.pipeline.spoken import evaluator_for, load_spoken
from studio.preview.scene import SceneBuilder, forward_kinematics
from tests.stories.stories import STORIES

LIB = builtin_library()
EXAMPLES = Path(__file__).parents[2] / "projects_example"
TOLERANCE = 1e-9


def _clip(
    p: Project, who: str, n: int, anim: str, start: float, duration: float, **kw: object
) -> None:  # type: ignore[no-untyped-def]
    loops = int(kw.pop("loops", 1))  # type: ignore[call-overload]
    channel = channel_for(registration_row(LIB[anim]))
    content = AnimationContent(anim, **kw)  # type: ignore[arg-type]
    clip = Clip(f"{who}{n}", TimeExpr.at(start), content, duration, loops)
    p.track(f"{who}/{channel.value}").clips.append(clip)


def _mixed_cast() -> Project:
    """Four figures of both LOAs, sizes and placements: turns, a turn then a walk, a walk that
    turns, part passes at other speeds, sitting with a wave over it then standing up, lying."""
    p = Project()
    cast = [
        Character("anna", "Anna", 2, position=(1.0, 0.0, 2.0), heading_deg=30.0),
        Character("tom", "Tom", 1, position=(-1.0, 0.0, 0.5), heading_deg=-90.0, scale=1.1),
        Character("sue", "Sue", 2, position=(0.0, 0.0, -2.0), heading_deg=180.0, scale=0.9),
        Character("max", "Max", 1),
    ]
    for i, c in enumerate(cast):
        p.insert_character(i, c, character_tracks(c.id))
    _clip(p, "anna", 0, "turn", 0.0, 1.0, turn_deg=90.0)
    _clip(p, "anna", 1, "walk", 1.0, 1.1, loops=3, speed=1.3)
    _clip(p, "anna", 2, "wave", 1.5, 2.0, weight=0.6)
    _clip(p, "anna", 3, "walk", 5.0, 0.7, loops=2, turn_deg=-45.0)
    _clip(p, "tom", 0, "sit_down", 0.5, 1.5)
    _clip(p, "tom", 1, "wave", 2.5, 1.5)
    _clip(p, "tom", 2, "stand_up", 5.0, 1.5)
    _clip(p, "tom", 3, "run", 6.6, 0.8, loops=3)
    _clip(p, "sue", 0, "sleep", 0.2, 2.0)
    _clip(p, "sue", 1, "nod", 0.4, 0.5, loops=4, speed=0.7, priority=2)
    _clip(p, "max", 0, "walk", 0.0, 1.2, loops=5, turn_deg=180.0)
    _clip(p, "max", 1, "knock", 1.0, 0.45, loops=3, speed=2.0)
    return p


def _agree_at(ev: Evaluator, cast: CastEvaluator, times: list[float]) -> None:
    for t in times:
        got = cast.poses(t)
        for cid in ev.plans:
            want = ev.pose(cid, t)
            assert got[cid].rotations.shape == want.rotations.shape == (1, len(want.skeleton), 4)
            np.testing.assert_allclose(got[cid].rotations, want.rotations, rtol=0, atol=TOLERANCE)
            np.testing.assert_allclose(
                got[cid].root_translation, want.root_translation, rtol=0, atol=TOLERANCE
            )


def _agree_over(ev: Evaluator, cast: CastEvaluator, times: np.ndarray) -> None:
    got = cast.poses(times)
    for cid in ev.plans:
        want = ev.pose(cid, times)
        np.testing.assert_allclose(got[cid].rotations, want.rotations, rtol=0, atol=TOLERANCE)
        np.testing.assert_allclose(
            got[cid].root_translation, want.root_translation, rtol=0, atol=TOLERANCE
        )


def _edges(ev: Evaluator) -> list[float]:
    """Clip starts, ends, pass boundaries and the ends of holds and eases: where paths split."""
    found: set[float] = set()
    for plan in ev.plans.values():
        for p in plan.clips:
            found.update(p.start_s + k * p.pass_s for k in range(p.loops + 1))
            if np.isfinite(p.active_until_s):
                found.add(p.active_until_s)
    return sorted(found)


def test_a_mixed_cast_agrees_at_every_edge_and_between() -> None:
    ev = Evaluator(_mixed_cast(), LIB)
    cast = CastEvaluator(ev.plans)
    _agree_at(ev, cast, _edges(ev) + list(np.arange(-0.5, 10.0, 0.13)))
    _agree_over(ev, cast, np.arange(-0.5, 10.0, 1 / 60))


def test_the_mixed_cast_really_moves_turns_and_sits() -> None:
    """Guards the comparison above against a scene where nothing happens."""
    poses = CastEvaluator(Evaluator(_mixed_cast(), LIB).plans).poses(np.array([0.0, 4.0]))
    anna = poses["anna"].root_translation
    assert np.linalg.norm(anna[1] - anna[0]) > 1.0  # she walked
    tom = poses["tom"]
    assert tom.root_translation[1, 1] < tom.root_translation[0, 1] - 0.2  # he sits
    assert not np.allclose(poses["max"].rotations[0, 0], poses["max"].rotations[1, 0])


def test_many_times_are_evaluated_in_chunks_without_seams() -> None:
    ev = Evaluator(_mixed_cast(), LIB)
    times = np.linspace(0.0, 9.0, 2 * CHUNK_FRAMES + 7)
    _agree_over(ev, CastEvaluator(ev.plans), times)


@pytest.mark.parametrize("story", STORIES, ids=[s.name for s in STORIES])
def test_composed_stories_agree(story) -> None:  # type: ignore[no-untyped-def]
    project = Project()
    compose(story.text, project).macro.do(project)
    schedule = resolve(project)
    ev = Evaluator(project, LIB, schedule, procedural=GesturePlayer(project, schedule))
    cast = CastEvaluator(ev.plans)
    end_s = schedule.duration_s + 1.0
    _agree_at(ev, cast, list(np.arange(0.0, end_s, 0.37)))
    _agree_over(ev, cast, np.arange(0.0, end_s, 1 / 30))


@pytest.mark.parametrize("name", ["hello_world", "props", "walk_and_wave"])
def test_example_projects_agree_gesture_keys_included(name: str) -> None:
    result, _, schedule = load_spoken(EXAMPLES / f"{name}.eml")
    ev = evaluator_for(result, schedule)
    cast = CastEvaluator(ev.plans)
    end_s = schedule.duration_s + 0.5
    _agree_at(ev, cast, list(np.arange(0.0, end_s, 0.1)))
    _agree_over(ev, cast, np.arange(0.0, end_s, 1 / 30))


def test_evaluate_and_the_preview_use_the_batched_poses() -> None:
    project = _mixed_cast()
    ev = Evaluator(project, LIB)
    poses = evaluate(project, 3.3, LIB)
    builder = SceneBuilder(ev)
    frames = builder.characters(3.3)
    assert [f.character_id for f in frames] == list(ev.plans)
    for frame in frames:
        want = ev.pose(frame.character_id, 3.3)
        np.testing.assert_allclose(poses[frame.character_id].rotations, want.rotations, atol=1e-9)
        rot, pos = forward_kinematics(want.skeleton, want.rotations[0], want.root_translation[0])
        np.testing.assert_allclose(frame.global_matrices, rot, atol=1e-9)
        np.testing.assert_allclose(frame.joint_positions, pos, atol=1e-9)


def test_an_empty_project_and_a_cast_without_clips() -> None:
    assert CastEvaluator(Evaluator(Project(), LIB).plans).poses(1.0) == {}
    p = Project()
    p.insert_character(0, Character("solo", "Solo", 2, heading_deg=45.0), character_tracks("solo"))
    ev = Evaluator(p, LIB)
    _agree_at(ev, CastEvaluator(ev.plans), [0.0, 1.0])

"""The director: shots from emotions, focus with hysteresis, pinned shots, one undoable edit."""

from __future__ import annotations

import json

import pytest

from studio.core.time import TimeExpr
from studio.director import direct, plan
from studio.director.rules import DirectorRulesError
from studio.formats.eml.writer import to_bytes
from studio.model.content import CameraShotContent
from studio.model.kinds import CameraAngle, Expression, ShotDistance
from studio.model.project import Clip, Project
from studio.model.schedule import resolve
from tests.director import cast, feel, say


def _shots(p: Project) -> list[tuple[float, float, str, ShotDistance, CameraAngle]]:
    return [(s.start_s, s.end_s, s.target, s.shot, s.angle) for s in plan(p, resolve(p)).shots]


def _at(p: Project, t: float) -> tuple[str, ShotDistance, CameraAngle]:
    for a, b, target, shot, angle in _shots(p):
        if a <= t < b:
            return target, shot, angle
    raise AssertionError(f"no shot at {t}")


def test_anger_films_from_below_and_fear_from_above() -> None:
    p = cast("john")
    feel(p, "john", Expression.ANGER, [(0.0, 0.8), (5.0, 0.0)])
    feel(p, "john", Expression.FEAR, [(5.0, 0.0), (6.0, 0.8), (10.0, 0.8)])
    assert _at(p, 1.0)[2] is CameraAngle.LOW
    assert _at(p, 8.0)[2] is CameraAngle.HIGH
    rules = [s.rule for s in plan(p, resolve(p)).shots]
    assert rules[0] == "anger 0.8: low angle, extreme close-up"


def test_a_rising_intensity_comes_closer() -> None:
    p = cast("john")
    feel(p, "john", Expression.JOY, [(0.0, 0.3), (4.0, 0.6), (8.0, 0.9), (12.0, 0.9)])
    shots = [_at(p, t)[1] for t in (1.0, 5.0, 10.0)]
    assert shots == [ShotDistance.MEDIUM, ShotDistance.CLOSE_UP, ShotDistance.EXTREME_CLOSE_UP]
    assert _at(p, 1.0)[2] is CameraAngle.EYE


def test_near_equal_priorities_do_not_flicker() -> None:
    p = cast("john", "mary")
    john = [(0.5 * i, 0.5 if i % 2 else 0.6) for i in range(40)]
    mary = [(0.5 * i, 0.6 if i % 2 else 0.5) for i in range(40)]
    feel(p, "john", Expression.SADNESS, john)
    feel(p, "mary", Expression.SADNESS, mary)
    assert {target for _, _, target, _, _ in _shots(p)} == {"john"}


def test_a_clearly_higher_priority_cuts_after_the_minimum_shot_length() -> None:
    p = cast("john", "mary")
    feel(p, "john", Expression.JOY, [(0.0, 0.0), (20.0, 0.0)])
    feel(p, "mary", Expression.FEAR, [(0.5, 1.0), (6.0, 0.0)])
    feel(p, "john", Expression.ANGER, [(9.0, 1.0)])
    shots = _shots(p)
    assert shots[0][:3] == (0.0, 2.0, "john")  # mary's fear at 0.5 s waits for 2 s
    assert shots[1][2] == "mary"
    cut_back = next(s for s in shots[2:] if s[2] == "john")
    assert cut_back[0] == pytest.approx(9.0)  # long after the last cut: at once
    assert all(b - a >= 2.0 - 1e-9 for a, b, *_ in shots[:-1])


def test_a_dialogue_alternates_between_its_speakers() -> None:
    p = cast("john", "mary")
    say(p, "john", "s1", 0.0, "Good morning, how was your journey here today?")
    say(p, "mary", "s2", 3.5, "Long, but the mountains were beautiful this time of year.")
    say(p, "john", "s3", 8.0, "I am glad you came all this way to see us.")
    schedule = resolve(p)
    shots = plan(p, schedule).shots
    assert [s.target for s in shots] == ["john", "mary", "john"]
    assert shots[1].start_s == pytest.approx(3.5) and shots[2].start_s == pytest.approx(8.0)
    assert all("dialogue dialogue1" in s.rule for s in shots)


def test_pinned_shots_survive_and_the_director_works_around_them() -> None:
    p = cast("john", "mary")
    feel(p, "john", Expression.ANGER, [(0.0, 0.9), (12.0, 0.9)])
    pinned = Clip("cam9", TimeExpr.at(3.0), CameraShotContent("mary", pinned=True), 4.0)
    p.track("camera").clips.append(pinned)
    schedule = resolve(p)
    direct(p, schedule).do(p)
    camera = p.track("camera").clips
    assert pinned in camera
    schedule = resolve(p)
    for clip in camera:
        if clip is not pinned:
            span = schedule.clip_ranges[clip.id]
            assert span.end_s <= 3.0 + 1e-6 or span.start_s >= 7.0 - 1e-6
    starts = sorted(schedule.clip_ranges[c.id].start_s for c in camera)
    assert starts == [0.0, 3.0, 7.0]


def test_one_undo_restores_the_tracks_byte_for_byte() -> None:
    p = cast("john", "mary")
    feel(p, "john", Expression.JOY, [(0.0, 0.2), (3.0, 0.9), (9.0, 0.1)])
    feel(p, "mary", Expression.SADNESS, [(4.0, 0.9), (14.0, 0.2)])
    say(p, "mary", "s1", 5.0, "I lost my keys again")
    direct(p, resolve(p)).do(p)  # an earlier direction, which the next one replaces
    before = to_bytes(p)
    macro = direct(p, resolve(p))
    macro.do(p)
    after = to_bytes(p)
    assert after == before  # directing is idempotent
    macro.undo(p)
    assert to_bytes(p) == before
    feel(p, "john", Expression.ANGER, [(1.0, 1.0)])
    macro = direct(p, resolve(p))
    old = to_bytes(p)
    macro.do(p)
    assert to_bytes(p) != old
    macro.undo(p)
    assert to_bytes(p) == old


def test_the_rules_table_is_overridden_by_project_data() -> None:
    p = cast("john")
    feel(p, "john", Expression.ANGER, [(0.0, 0.8), (5.0, 0.8)])
    p.meta["director_rules"] = json.dumps({"angle": {"anger": "high"}})
    assert _at(p, 1.0)[2] is CameraAngle.HIGH
    override = {"distance": [{"min_intensity": 0.0, "shot": "long"}]}
    assert plan(p, resolve(p), override).shots[0].shot is ShotDistance.LONG
    p.meta["director_rules"] = "{not json"
    with pytest.raises(DirectorRulesError, match="director_rules"):
        plan(p, resolve(p))
    p.meta["director_rules"] = json.dumps({"angle": {"anger": "sideways"}})
    with pytest.raises(DirectorRulesError, match="sideways"):
        plan(p, resolve(p))


def test_a_project_without_time_gets_no_scene_clips() -> None:
    p = cast("john")
    macro = direct(p, resolve(p))
    macro.do(p)
    assert all(p.track(t).is_empty for t in ("camera", "light", "music"))


def test_the_papers_hello_world_gets_a_close_bright_yellow_happy_scene() -> None:
    from studio.formats import eml
    from studio.model.content import LightContent, MusicContent
    from studio.model.kinds import LightRole, Valence
    from tests.conftest import EXAMPLES

    p = eml.read(EXAMPLES / "hello_world.eml").project
    result = plan(p, resolve(p))
    assert result.shots[0].shot is ShotDistance.EXTREME_CLOSE_UP
    key = next(c.content for c in result.lights if c.content.role is LightRole.KEY)  # type: ignore[union-attr]
    assert isinstance(key, LightContent) and key.intensity > 0.9 and key.color[2] < 0.5
    music = result.music[0].content
    assert isinstance(music, MusicContent) and music.valence is Valence.POSITIVE


@pytest.mark.parametrize(
    ("override", "words"),
    [
        ({"timing": {"sample_hz": 0}}, "timing.sample_hz must be above 0"),
        ({"music": {"negative": {"tempo_bpm": 66, "modes": "minor"}}}, "modes must be a list"),
        ({"music": {"negative": {"tempo_bpm": 66, "modes": [3]}}}, "modes must be a list"),
    ],
)
def test_rules_the_director_cannot_use_are_refused(override: dict[str, object], words: str) -> None:
    p = cast("john")
    with pytest.raises(DirectorRulesError, match=words):
        plan(p, resolve(p), override)

"""Who the director films: the speaker during a line, whoever starts to act when nobody speaks,
the conversant who reacts between a dialogue's lines; and how: framed where the target is
during the shot (seated, turned round), never with its head out of the picture."""

from __future__ import annotations

import numpy as np
import pytest

from studio.director import plan
from studio.director.camera import camera_at
from studio.director.emotion import EmotionTimeline
from studio.director.placing import check_times
from studio.director.poi import sample_points
from studio.director.rules import default_rules
from studio.director.tracking import tracks_for
from studio.model.kinds import Expression, ShotDistance
from studio.model.project import Project
from studio.model.schedule import Schedule, resolve
from studio.preview.camera import CameraView, from_shot
from tests.director import act, cast, feel, say


def _target(p: Project, schedule: Schedule, t: float) -> str:
    for shot in plan(p, schedule).shots:
        if shot.start_s <= t < shot.end_s:
            return shot.target
    raise AssertionError(f"no shot at {t}")


def _head_in_picture(p: Project, schedule: Schedule, t: float, who: str) -> bool:
    camera: CameraView = from_shot(camera_at(p, schedule, t))
    head = tracks_for(p, schedule).head(who, np.array([t]))[0]
    right, up, forward = camera.basis()
    v = head - np.array(camera.eye_m)
    depth = float(v @ forward)
    limit = np.tan(camera.field_of_view_rad / 2)
    return depth > 0 and abs(v @ right) / depth <= limit and abs(v @ up) / depth <= limit


def _directed(p: Project) -> Schedule:
    from studio.director import direct

    direct(p, resolve(p)).do(p)
    return resolve(p)


def test_a_character_who_starts_to_walk_gets_the_camera_at_once() -> None:
    p = cast("john", "mary")
    feel(p, "mary", Expression.JOY, [(0.0, 0.5), (10.0, 0.5)])
    act(p, "john", "c1", 5.0, "walk", "lower_body", loops=2)
    schedule = resolve(p)
    assert _target(p, schedule, 1.0) == "mary"
    assert "john" in {_target(p, schedule, 5.0 + d) for d in (0.0, 0.25, 0.5)}
    rules = default_rules()
    shots = plan(p, schedule).shots
    assert all(s.end_s - s.start_s >= rules.timing["min_cut_s"] - 1e-9 for s in shots[:-1])


def test_the_speaker_is_the_strongest_point_even_beside_an_angry_actor() -> None:
    p = cast("john", "mary")
    say(p, "john", "s1", 1.0, "Hello there, how are you today, my dear old friend?")
    act(p, "mary", "c1", 1.5, "wave", "right_arm")
    act(p, "mary", "c2", 1.2, "walk", "lower_body", loops=3)
    feel(p, "mary", Expression.ANGER, [(0.0, 1.0), (10.0, 1.0)])
    schedule = resolve(p)
    line = schedule.clip_ranges["s1"]
    times = np.arange(line.start_s, line.end_s, 0.1)
    sp = sample_points(p, schedule, EmotionTimeline(p, schedule), default_rules(), times)
    john, mary = sp.index("john"), sp.index("mary")
    assert np.all(sp.priority[john] > sp.priority[mary])
    filmed = [_target(p, schedule, float(t)) for t in times]
    assert filmed.count("john") >= 0.9 * len(filmed)


def test_between_a_dialogues_lines_the_camera_films_who_reacts() -> None:
    p = cast("john", "mary")
    say(p, "john", "s1", 0.0, "You ate my cake!")
    act(p, "mary", "c1", 2.5, "shrug", "upper_body")
    say(p, "mary", "s2", 5.0, "It was very good.")
    schedule = resolve(p)
    result = plan(p, schedule)
    dialogue = result.points.pois[result.points.index("dialogue1")]
    assert dialogue.participants == ("john", "mary")
    john_end = schedule.clip_ranges["s1"].end_s
    assert _target(p, schedule, 1.0) == "john"
    assert _target(p, schedule, max(john_end, 2.5) + 0.3) == "mary"  # her shrug
    assert all("dialogue dialogue1" in s.rule for s in result.shots)


def test_a_close_up_of_someone_sitting_down_keeps_the_head_in_the_picture() -> None:
    p = cast("anna")
    feel(p, "anna", Expression.JOY, [(0.0, 0.9), (10.0, 0.9)])
    act(p, "anna", "c1", 1.0, "sit_down")
    schedule = _directed(p)
    shots = plan(p, schedule).shots
    assert any("widened" in s.rule for s in shots)  # the extreme close-up cannot follow her
    for t in check_times(0.0, 10.0).tolist():
        assert _head_in_picture(p, schedule, t, "anna"), t


def test_a_shot_after_she_sat_down_is_framed_at_her_seated_head() -> None:
    standing, seated = cast("anna"), cast("anna")
    for p in (standing, seated):
        feel(p, "anna", Expression.JOY, [(0.0, 0.0), (5.0, 0.9), (10.0, 0.9)])
    act(seated, "anna", "c1", 0.5, "sit_down")
    heights = []
    for p in (standing, seated):
        schedule = _directed(p)
        late = [s for s in plan(p, schedule).shots if s.start_s >= 5.0 - 1e-6]
        assert late[0].shot is ShotDistance.EXTREME_CLOSE_UP
        heights.append(camera_at(p, schedule, 7.0).position_m[1])
        assert _head_in_picture(p, schedule, 7.0, "anna")
    assert heights[0] - heights[1] > 0.3


def test_a_shot_is_framed_anew_when_its_target_turns_round() -> None:
    p = cast("john")
    feel(p, "john", Expression.JOY, [(0.0, 0.3), (9.0, 0.3)])
    act(p, "john", "c1", 2.0, "turn", "lower_body", turn_deg=180.0)
    schedule = _directed(p)
    shots = plan(p, schedule).shots
    assert any("reframed: John turned" in s.rule for s in shots)
    # Turned round, John faces -Z: the camera films his face from his new front.
    after = camera_at(p, schedule, 7.0)
    root = tracks_for(p, schedule).root("john", np.array([7.0]))[0]
    assert after.position_m[2] < root[2] - 1.0
    for t in check_times(0.0, 9.0).tolist():
        assert _head_in_picture(p, schedule, t, "john"), t


@pytest.mark.parametrize("gap_s", [3.0, 6.0])
def test_lines_a_few_seconds_apart_are_one_dialogue(gap_s: float) -> None:
    p = cast("john", "mary")
    say(p, "john", "s1", 0.0, "Hello")
    end = resolve(p).clip_ranges["s1"].end_s
    say(p, "mary", "s2", end + gap_s, "Hi")
    ids = [poi.id for poi in plan(p, resolve(p)).points.pois]
    assert ("dialogue1" in ids) is (gap_s <= default_rules().timing["dialogue_gap_s"])

"""Resolving EML times: references, offsets, word markers, the project's clock origin."""

from __future__ import annotations

import pytest

from studio.formats import eml
from studio.model.schedule import SECONDS_PER_LETTER, resolve


def _schedule(body: str):  # type: ignore[no-untyped-def]
    project = eml.read_bytes(f"<eml>{body}</eml>".encode(), "t.eml").project
    return project, resolve(project)


def test_offsets_from_time_ids() -> None:
    _, s = _schedule(
        "<gesture-key id='a' time='2s' timeId='t1' duration='1' handedness='left'/>"
        "<gesture-key id='b' time='t1+0.5s' duration='1' handedness='left'/>"
        "<gesture-key id='c' time='t1-0.25s' duration='1' handedness='left'/>"
    )
    assert s.origin_s == 0.0
    assert s.clip_ranges["b"].start_s == pytest.approx(2.5)
    assert s.clip_ranges["c"].start_s == pytest.approx(1.75)


def test_marker_resolves_to_the_start_of_the_next_word() -> None:
    _, s = _schedule(
        "<voice-text id='s' time='1'>Hello <tm name='w'/>world</voice-text>"
        "<gesture-key id='g' time='w' duration='0.2' handedness='right'/>"
    )
    hello, world = s.words["s"]
    assert hello.start_s == pytest.approx(1.0)
    assert s.time_ids["w"] == pytest.approx(world.start_s)
    assert s.clip_ranges["g"].start_s == pytest.approx(world.start_s)
    assert world.start_s > hello.start_s + 4 * SECONDS_PER_LETTER
    assert any("estimated" in w.message for w in s.warnings)


def test_on_end_marker_is_the_end_of_the_word_before() -> None:
    _, s = _schedule("<voice-text id='s'>Hello<tm name='e' event='onEnd'/> world</voice-text>")
    assert s.time_ids["e"] == pytest.approx(s.words["s"][0].end_s)


def test_clock_starts_at_the_earliest_event(hello_world_path) -> None:  # type: ignore[no-untyped-def]
    project = eml.read(hello_world_path).project
    s = resolve(project)
    assert s.origin_s == pytest.approx(-0.1)
    gesture_1, gesture_2 = (s.clip_ranges[c.id] for c in project.track("actor/gesture").clips)
    speech = s.clip_ranges["s1"]
    assert gesture_1.start_s == pytest.approx(0.0)
    assert speech.start_s - gesture_1.start_s == pytest.approx(0.1)
    assert gesture_2.start_s == pytest.approx(s.words["s1"][1].start_s)
    (joy_time,) = s.key_times.values()
    assert joy_time == pytest.approx(speech.start_s)


def test_loops_multiply_the_clip_length() -> None:
    _, s = _schedule(
        "<character id='j'/><timeline><track kind='body' character='j' channel='lower_body'>"
        "<animation id='w' name='walk' time='1' duration='1.5' loops='3'/></track></timeline>"
    )
    assert s.clip_ranges["w"].end_s == pytest.approx(5.5)
    assert s.duration_s == pytest.approx(5.5)


def test_relation_that_does_not_hold_is_a_warning() -> None:
    result = eml.read_bytes(
        b"<eml><gesture-key id='a' time='0' duration='1' handedness='left'/>"
        b"<gesture-key id='b' time='3' duration='1' handedness='left'/>"
        b"<relations><relation a='a' b='b' type='meets'/></relations></eml>",
        "r.eml",
    )
    (w,) = eml.warnings_of(result)
    assert "'a meets b' does not hold" in w.message and "precedes" in w.message

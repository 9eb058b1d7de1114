"""A clip's in-point (`Clip.offset_s`, EML `clipBegin`): a trimmed start cuts into the clip's
first pass instead of pacing it up; the passes after the cut play as they did; root travel
counts from the in-point; the batched and the one-frame evaluation agree on it."""

from __future__ import annotations

import numpy as np
import pytest

from studio.core.time import TimeExpr
from studio.engine.cast import CastEvaluator
from studio.engine.evaluate import Evaluator
from studio.engine.library import builtin_library
from studio.model.content import AnimationContent
from studio.model.project import Character, Clip, Project, character_tracks
from studio.model.schedule import resolve

LIB = builtin_library()
TOLERANCE = 1e-9


def _walker(offset_s: float, start_s: float, loops: int = 3, speed: float = 1.0) -> Project:
    p = Project()
    p.insert_character(0, Character("ann", "Ann", 2, heading_deg=30.0), character_tracks("ann"))
    walk = Clip("w", TimeExpr.at(start_s), AnimationContent("walk", speed), 1.1, loops)
    walk.offset_s = offset_s
    p.track("ann/lower_body").clips.append(walk)
    wave = Clip("v", TimeExpr.at(0.3), AnimationContent("wave", 1.3), 1.2, 2)
    wave.offset_s = 0.45
    p.track("ann/right_arm").clips.append(wave)
    return p


def test_the_clip_lasts_its_passes_less_the_cut() -> None:
    span = resolve(_walker(0.4, 1.4)).clip_ranges["w"]
    assert (span.start_s, span.end_s) == (pytest.approx(1.4), pytest.approx(1.0 + 3 * 1.1))


def test_a_cut_start_plays_the_passes_after_it_as_before() -> None:
    """Walk from 1 s, three passes; cut 0.4 s from its start: from 1.4 s every joint but the
    root turns as it did (the pace is unchanged), and the root has not jumped ahead."""
    whole, cut = Evaluator(_walker(0.0, 1.0), LIB), Evaluator(_walker(0.4, 1.4), LIB)
    times = np.arange(1.65, 4.0, 0.05)  # past the cut clip's ease-in
    a, b = whole.pose("ann", times), cut.pose("ann", times)
    legs = [whole.plans["ann"].skeleton.index(j) for j in ("l_hip", "r_knee", "l_ankle")]
    np.testing.assert_allclose(b.rotations[:, legs], a.rotations[:, legs], atol=1e-9)
    # It walks the same steps, from where it stood at the cut: the travel differs by what
    # the cut part would have covered, and at the cut it has not moved yet.
    travelled = a.root_translation - b.root_translation
    np.testing.assert_allclose(travelled, travelled[:1].repeat(len(times), 0), atol=1e-6)
    assert np.linalg.norm(travelled[0]) > 0.1
    start = cut.pose("ann", 1.4).root_translation[0]
    np.testing.assert_allclose(start[[0, 2]], [0.0, 0.0], atol=1e-9)


def test_batched_and_one_frame_agree_on_cut_clips() -> None:
    for project in (_walker(0.4, 1.4), _walker(1.05, 2.0, loops=2, speed=0.8)):
        ev = Evaluator(project, LIB)
        cast = CastEvaluator(ev.plans)
        edges = [
            p.start_s + k * p.pass_s - p.offset_s
            for plan in ev.plans.values()
            for p in plan.clips
            for k in range(p.loops + 1)
        ]
        for t in [*edges, *np.arange(0.0, 6.0, 0.11)]:
            got, want = cast.poses(float(t))["ann"], ev.pose("ann", float(t))
            np.testing.assert_allclose(got.rotations, want.rotations, rtol=0, atol=TOLERANCE)
            np.testing.assert_allclose(
                got.root_translation, want.root_translation, rtol=0, atol=TOLERANCE
            )
        times = np.arange(0.0, 6.0, 1 / 60)
        got_all, want_all = cast.poses(times)["ann"], ev.pose("ann", times)
        np.testing.assert_allclose(got_all.rotations, want_all.rotations, rtol=0, atol=TOLERANCE)
        np.testing.assert_allclose(
            got_all.root_translation, want_all.root_translation, rtol=0, atol=TOLERANCE
        )


def test_relations_and_repeats_keep_a_cut_clip_cut() -> None:
    """Repeating or pacing a cut clip keeps its cut: its passes stay whole after the first."""
    from studio.edit import Macro
    from studio.engine.temporal import make_equals, repeat

    p = _walker(0.4, 1.4)
    Macro("r", [repeat(p, "w", 4)]).do(p)
    span = resolve(p).clip_ranges["w"]
    assert span.end_s - span.start_s == pytest.approx(4 * 1.1 - 0.4)  # one more whole pass
    assert p.clip("w").duration_s == pytest.approx(1.1)
    Macro("e", [make_equals(p, "v", "w")]).do(p)
    schedule = resolve(p)
    a, b = schedule.clip_ranges["v"], schedule.clip_ranges["w"]
    assert (b.start_s, b.end_s) == (pytest.approx(a.start_s), pytest.approx(a.end_s))
